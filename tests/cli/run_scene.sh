#!/usr/bin/env bash
# `crowdik run` on the shipped scene (scenes/hills.json: the PNG heightfield, the walk),
# cut to 300 humanoids and 24 frames, on both backends: progress printed, every pose the same
# bits (the runs' pose hashes and their .glb files equal), the .glb passing the Khronos glTF
# validator and read by assimp as its 100 walkers, one skinned mesh each bound to its own
# walker's joints (assimp_walkers.sh), the BVH file, the stats JSON, and the viewer page beside
# it shown by headless Chromium (check_viewer.sh).
# Usage: run_scene.sh path/to/crowdik scratch-dir source-dir
set -euo pipefail
crowdik=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
for backend in vulkan cpu; do
  "$crowdik" run "$src/scenes/hills.json" --count 300 --frames 24 --backend $backend \
    --out-dir "$dir/$backend" >"$dir/$backend.out" 2>"$dir/$backend.err"
  cat "$dir/$backend.out"
  grep -q "^crowdik: frame 24 of 24, " "$dir/$backend.err" || {
    echo "FAILED: the $backend run printed no progress:"; cat "$dir/$backend.err"; exit 1; }
  grep -q '"humanoids": 300' "$dir/$backend/stats.json" || {
    echo "FAILED: $dir/$backend/stats.json does not say 300 humanoids"; exit 1; }
  if [ "$(head -c 9 "$dir/$backend/walker.bvh")" != HIERARCHY ] ||
    ! grep -q "^Frames: 24$" "$dir/$backend/walker.bvh"; then
    echo "FAILED: $dir/$backend/walker.bvh is not the BVH of 24 frames"; exit 1
  fi
done
grep -q "^mismatching: 0 of 1536 humanoid-frames checked" "$dir/vulkan.out" || {
  echo "FAILED: the Vulkan run's sample did not match the CPU reference"; exit 1; }
vulkan_hash=$(grep "^poses: " "$dir/vulkan.out")
cpu_hash=$(grep "^poses: " "$dir/cpu.out")
if [ "$vulkan_hash" != "$cpu_hash" ]; then
  echo "FAILED: the backends' poses differ: vulkan '$vulkan_hash', cpu '$cpu_hash'"; exit 1
fi
cmp "$dir/vulkan/crowd.glb" "$dir/cpu/crowd.glb"
node "$src/tests/web/validate_gltf.mjs" "$dir/cpu/crowd.glb"
bash "$src/tests/cli/assimp_walkers.sh" "$dir/cpu/crowd.glb" 100
echo "both backends: $cpu_hash"
bash "$src/tests/cli/check_viewer.sh" "$dir/cpu/crowd.html" \
  "crowdik viewer ok: playing: 100 humanoids, 24 frames" "$src"
