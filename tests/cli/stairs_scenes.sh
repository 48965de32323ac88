#!/usr/bin/env bash
# The shipped clip scenes on stairs and a ramp (scenes/stairs.json, scenes/ramp.json), cut to 8
# walkers and 150 frames, on both backends: every pose the same bits (the runs' pose hashes), the
# Vulkan run's check against the CPU reference clean, the stats written.
# Usage: stairs_scenes.sh path/to/crowdik scratch-dir source-dir
set -euo pipefail
crowdik=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
for scene in stairs ramp; do
  for backend in vulkan cpu; do
    "$crowdik" run "$src/scenes/$scene.json" --count 8 --frames 150 --backend $backend \
      --out-dir "$dir/$scene-$backend" >"$dir/$scene-$backend.out" 2>"$dir/$scene-$backend.err" || {
      echo "FAILED: $scene on $backend:"; cat "$dir/$scene-$backend.err"; exit 1; }
    grep -q '"humanoids": 8' "$dir/$scene-$backend/stats.json" || {
      echo "FAILED: $dir/$scene-$backend/stats.json does not say 8 humanoids"; exit 1; }
  done
  grep -q "^mismatching: 0 of 1200 humanoid-frames checked" "$dir/$scene-vulkan.out" || {
    echo "FAILED: the $scene Vulkan run did not match the CPU reference:"
    cat "$dir/$scene-vulkan.out"; exit 1; }
  vulkan_hash=$(grep "^poses: " "$dir/$scene-vulkan.out")
  cpu_hash=$(grep "^poses: " "$dir/$scene-cpu.out")
  if [ "$vulkan_hash" != "$cpu_hash" ]; then
    echo "FAILED: $scene: the backends' poses differ: vulkan '$vulkan_hash', cpu '$cpu_hash'"
    exit 1
  fi
  echo "$scene, both backends: $cpu_hash"
  cat "$dir/$scene-cpu.out"
done
