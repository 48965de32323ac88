// Runs the Khronos glTF validator (npm gltf-validator, pinned in package-lock.json) on each .glb
// given, prints its counts and issues, and fails when any file has an error.
// Usage: node validate.mjs file.glb...
import { readFile } from 'node:fs/promises';
import validator from 'gltf-validator';

let failed = false;
for (const path of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(path));
  const report = await validator.validateBytes(bytes, { maxIssues: 100 });
  const i = report.issues;
  console.log(`${path}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
              `${i.numHints} hints (${report.info.animationCount} animations, ` +
              `${report.info.totalVertexCount} vertices)`);
  for (const m of i.messages)
    console.log(`  ${['error', 'warning', 'info', 'hint'][m.severity]} ${m.code} at ${m.pointer ?? m.offset}: ${m.message}`);
  if (i.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
