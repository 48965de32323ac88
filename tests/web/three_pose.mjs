// Files posed as three.js poses them, for the checks of tests/web: a .glb read by GLTFLoader,
// a clip played at its key times, world positions out.
import { readFileSync } from 'node:fs';
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';

export function loadGlb(path) {
  const bytes = readFileSync(path);
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  return new Promise((resolve, reject) => new GLTFLoader().parse(buffer, '', resolve, reject));
}

// The crowd's clip of a .glb the project wrote ("crowd"; else the file's first).
export function crowdClip(gltf) {
  return gltf.animations.find((a) => a.name === 'crowd') || gltf.animations[0];
}

// The key times of the clip's longest track: one per frame.
export function keyTimes(clip) {
  return clip.tracks.reduce((longest, t) => (t.times.length > longest.length ? t.times : longest), []);
}

// Poses `joints` (name -> Object3D under `root`) at each frame of `frames` by playing `clip` at
// that frame's key time: world positions, one Map name -> Vector3 per frame. The action plays
// once and is clamped, as the viewer plays it (tools/viewer/viewer.js): under three.js's default
// LoopRepeat the last key's time wraps to the first frame. A clamped action pauses itself at its
// end and a paused one ignores setTime: it is unpaused before each.
export function pose(root, clip, joints, frames) {
  const times = keyTimes(clip);
  const mixer = new THREE.AnimationMixer(root);
  const action = mixer.clipAction(clip);
  action.setLoop(THREE.LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  return frames.map((f) => {
    if (f >= times.length) throw new Error(`the clip has ${times.length} keys, no frame ${f}`);
    action.paused = false;
    mixer.setTime(times[f]);
    root.updateMatrixWorld(true);
    return new Map([...joints].map(([name, o]) => [name, o.getWorldPosition(new THREE.Vector3())]));
  });
}

// The nodes of a loaded glTF that pass `keep`, by the name the file gives them (GLTFLoader's
// objects carry names made safe for its animation bindings).
export async function glbNodes(gltf, keep) {
  const nodes = new Map();
  const json = gltf.parser.json;
  for (const [i, node] of (json.nodes || []).entries())
    if (keep(i, node)) nodes.set(node.name, await gltf.parser.getDependency('node', i));
  return nodes;
}
