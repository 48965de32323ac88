#!/usr/bin/env bash
# `crowdik crowd` end to end: the walk solved and checked against the CPU reference, the
# pictures, the first walker as BVH, the solved walk as a .glb that the Khronos glTF validator
# passes with no error. (The viewer page is checked on the shipped scene's run: run_scene.sh.)
# Usage: crowd_glb.sh path/to/crowdik scratch-dir source-dir
set -euo pipefail
crowdik=$1
dir=$2
web=$3/tests/web
rm -rf "$dir"
mkdir -p "$dir"
"$crowdik" crowd --count 500 --frames 20 --out-dir "$dir/pictures" --glb "$dir/crowd.glb" \
  --glb-count 50 --bvh "$dir/walker.bvh"
if [ "$(head -c 9 "$dir/walker.bvh")" != HIERARCHY ] || ! grep -q "^Frames: 20$" "$dir/walker.bvh"; then
  echo "FAILED: $dir/walker.bvh is not the BVH of 20 frames"
  exit 1
fi
if [ ! -d "$web/node_modules/gltf-validator" ]; then
  echo "FAILED: the web checks are not installed (scripts/dev.sh runs npm ci in tests/web)"
  exit 1
fi
node "$web/validate_gltf.mjs" "$dir/crowd.glb"
