// A run's walker.bvh as its readers pose it, against the solved poses: humanoid 0 of the run's
// .glb as three.js's GLTFLoader poses it (the .glb is read back within 1.3e-6 m, ctest -R
// export_gltf). The readers: three.js's BVHLoader, here; and, each given as a file, assimp's
// reading of the BVH converted to glTF by `assimp export` (posed here by GLTFLoader) and the
// world positions of the project's own reader as JSON ({"joints": [name, ...], "frames":
// [[[x, y, z] per joint] per frame]}, tests/io/bvh_test.cpp). At the first, a middle and the
// last frame every joint of the BVH must lie within 1e-5 m of the solved pose's; each reader's
// largest distance is printed.
// Usage: node pose_bvh.mjs crowd.glb walker.bvh [assimp=file.glb] [project=poses.json]
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { crowdClip, glbNodes, keyTimes, loadGlb, pose } from './three_pose.mjs';

const kTolerance = 1e-5;

const [glbPath, bvhPath, ...others] = process.argv.slice(2);
const readings = [];  // { reader, frames: [Map name -> Vector3] }

const { skeleton, clip: bvhClip } = new BVHLoader().parse(readFileSync(bvhPath, 'utf8'));
const frameCount = keyTimes(bvhClip).length;
const frames = [...new Set([0, Math.floor((frameCount - 1) / 2), frameCount - 1])];
const bvhJoints = new Map(skeleton.bones.filter((b) => b.name !== 'ENDSITE').map((b) => [b.name, b]));
readings.push({ reader: 'three.js BVHLoader', frames: pose(skeleton.bones[0], bvhClip, bvhJoints, frames) });

// The truth: humanoid 0's joints (the first skin's), named in the .glb "<walker>/<joint>".
const crowd = await loadGlb(glbPath);
const skinJoints = new Set(crowd.parser.json.skins[0].joints);
const truthNodes = await glbNodes(crowd, (i) => skinJoints.has(i));
const truthJoints = new Map([...truthNodes].map(([name, o]) => [name.slice(name.lastIndexOf('/') + 1), o]));
const glbClip = crowdClip(crowd);
if (keyTimes(glbClip).length !== frameCount)
  throw new Error(`${glbPath} has ${keyTimes(glbClip).length} frames, ${bvhPath} ${frameCount}`);
const truth = pose(crowd.scene, glbClip, truthJoints, frames);

for (const other of others) {
  const [reader, path] = other.split(/=(.*)/s);
  if (reader === 'assimp') {
    const gltf = await loadGlb(path);
    const joints = await glbNodes(gltf, (i, node) => bvhJoints.has(node.name));
    readings.push({ reader: 'assimp', frames: pose(gltf.scene, gltf.animations[0], joints, frames) });
  } else if (reader === 'project') {
    const json = JSON.parse(readFileSync(path, 'utf8'));
    readings.push({
      reader: 'project reader',
      frames: frames.map((f) => new Map(json.joints.map((name, k) => [name, new THREE.Vector3(...json.frames[f][k])]))),
    });
  } else {
    throw new Error(`unknown reader '${reader}' (assimp=file.glb or project=poses.json)`);
  }
}

let failed = false;
for (const { reader, frames: posed } of readings) {
  let worst = 0, where = '';
  for (const [k, f] of frames.entries()) {
    for (const name of bvhJoints.keys()) {
      const expected = truth[k].get(name), got = posed[k].get(name);
      if (!expected || !got) {
        console.log(`FAILED: ${reader}: joint ${name} missing (${expected ? 'reader' : 'glb'})`);
        failed = true;
        continue;
      }
      const d = got.distanceTo(expected);
      if (!(d <= worst)) [worst, where] = [d, `${name} at frame ${f}`];
    }
  }
  const ok = worst <= kTolerance;
  failed ||= !ok;
  console.log(`${ok ? '' : 'FAILED: '}${reader}: ${bvhJoints.size} joints at frames ${frames.join(', ')}: ` +
              `worst ${worst.toExponential(2)} m (${where}), tolerance ${kTolerance.toExponential()} m`);
}
process.exit(failed ? 1 : 0);
