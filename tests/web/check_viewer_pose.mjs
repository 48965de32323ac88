// The pose the viewer page reports at the slider's last position (its body's data-frame and
// data-root, tools/viewer/viewer.js) against the .glb it shows, posed by three.js's GLTFLoader
// (three_pose.mjs): the frame must be the file's last, the first walker's root joint there within
// 1e-6 m of the file's, and more than 1 cm from where it stands at frame 0, so that a page which
// shows the first frame at the slider's end fails.
// Usage: node check_viewer_pose.mjs crowd.glb frame "x y z"
import * as THREE from 'three';
import { crowdClip, keyTimes, loadGlb, pose } from './three_pose.mjs';

const [glbPath, frameText, rootText] = process.argv.slice(2);
const gltf = await loadGlb(glbPath);
const clip = crowdClip(gltf);
const last = keyTimes(clip).length - 1;
const root = await gltf.parser.getDependency('node', gltf.parser.json.skins[0].joints[0]);
const [atLast, atFirst] = pose(gltf.scene, clip, new Map([['root', root]]), [last, 0]).map((m) => m.get('root'));
const shown = new THREE.Vector3(...(rootText || '').split(' ').map(Number));
const off = shown.distanceTo(atLast), fromFirst = shown.distanceTo(atFirst);
console.log(`viewer at frame ${frameText} of ${last}: walker 0's root at ${rootText}, ` +
            `${off.toExponential(2)} m from the file's frame ${last}, ${fromFirst.toFixed(3)} m from its frame 0`);
if (Number(frameText) !== last || !(off <= 1e-6) || !(fromFirst > 0.01)) {
  console.log('FAILED: the viewer does not show the last frame at the slider\'s last position');
  process.exit(1);
}
