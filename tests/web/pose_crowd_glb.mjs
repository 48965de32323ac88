// A crowd .glb as three.js's GLTFLoader poses it (three_pose.mjs), against the solved poses it
// was written from: a JSON of every walker's joint world positions at some frames ({"fps": 60,
// "walkers": N, "joints": [name, ...], "frames": [{"frame": f, "positions": [[[x, y, z] per
// joint] per walker]}]}, tests/io/crowd_glb_character_test.cpp "[.glb-poses]"). Each frame's key
// must lie at frame / fps and every joint, the node "h<walker>/<joint>", within 1e-5 m of its
// solved position there; the largest distance is printed.
// Usage: node pose_crowd_glb.mjs crowd.glb poses.json
import { readFileSync } from 'node:fs';
import { crowdClip, glbNodes, keyTimes, loadGlb, pose } from './three_pose.mjs';

const kTolerance = 1e-5;
const kTimeTolerance = 1e-6;  // seconds: float32 key times

const [glbPath, posesPath] = process.argv.slice(2);
const truth = JSON.parse(readFileSync(posesPath, 'utf8'));
const gltf = await loadGlb(glbPath);
const clip = crowdClip(gltf);
const failures = [];

const names = [];
for (let h = 0; h < truth.walkers; ++h) for (const joint of truth.joints) names.push(`h${h}/${joint}`);
const wanted = new Set(names);
const joints = await glbNodes(gltf, (i, node) => wanted.has(node.name));
for (const name of names) if (!joints.has(name)) failures.push(`no node ${name}`);
const skins = (gltf.parser.json.skins || []).length;
if (skins !== truth.walkers) failures.push(`${skins} skins for ${truth.walkers} walkers`);

const frames = truth.frames.map((f) => f.frame);
const times = keyTimes(clip);
for (const f of frames)
  if (!(Math.abs(times[f] - f / truth.fps) <= kTimeTolerance))
    failures.push(`frame ${f}'s key at ${times[f]} s, not ${f / truth.fps} s`);

const posed = pose(gltf.scene, clip, joints, frames);
let worst = 0, where = '';
for (const [k, { frame, positions }] of truth.frames.entries())
  for (const [h, walker] of positions.entries())
    for (const [j, [x, y, z]] of walker.entries()) {
      const name = `h${h}/${truth.joints[j]}`;
      const got = posed[k].get(name);
      if (!got) continue;
      const d = Math.hypot(got.x - x, got.y - y, got.z - z);
      if (!(d <= worst)) [worst, where] = [d, `${name} at frame ${frame}`];
    }
if (!(worst <= kTolerance)) failures.push(`${where} is ${worst.toExponential(2)} m from its solved position`);

for (const f of failures.slice(0, 10)) console.log(`FAILED: ${f}`);
if (failures.length > 10) console.log(`FAILED: and ${failures.length - 10} more`);
console.log(`three.js GLTFLoader: ${truth.walkers} walkers x ${truth.joints.length} joints at frames ` +
            `${frames.join(', ')}: worst ${worst.toExponential(2)} m (${where}), tolerance ` +
            `${kTolerance.toExponential()} m`);
process.exit(failures.length ? 1 : 0);
