#!/usr/bin/env bash
# walker.bvh as the readers that users open it with pose it: `crowdik run` on the shipped scene
# cut to 3 walkers and 24 frames on the CPU reference, then its BVH posed by three.js's
# BVHLoader, by assimp (Debian's assimp-utils: `assimp export` to glTF, posed by three.js's
# GLTFLoader) and by the reader of tests/io/bvh_test.cpp (io_tests "[bvh-file]"), each at the
# first, the middle and the last frame against humanoid 0 of the run's crowd.glb: every joint
# within 1e-5 m (tests/web/pose_bvh.mjs).
# Usage: bvh_readers.sh path/to/crowdik path/to/io_tests scratch-dir source-dir
set -euo pipefail
crowdik=$1
io_tests=$2
dir=$3
src=$4
rm -rf "$dir"
mkdir -p "$dir"
command -v assimp >/dev/null || { echo "FAILED: no assimp (apt-get install assimp-utils)"; exit 1; }
"$crowdik" run "$src/scenes/hills.json" --count 3 --frames 24 --backend cpu --out-dir "$dir" \
  >"$dir/run.out" 2>"$dir/run.err" || { echo "FAILED: crowdik run"; cat "$dir/run.err"; exit 1; }
assimp export "$dir/walker.bvh" "$dir/walker_assimp.glb" -f glb2 >"$dir/assimp.out" 2>&1 ||
  { echo "FAILED: assimp export"; cat "$dir/assimp.out"; exit 1; }
CROWDIK_BVH_FILE="$dir/walker.bvh" CROWDIK_BVH_POSES="$dir/walker_poses.json" \
  "$io_tests" "[bvh-file]" >"$dir/io_tests.out" 2>&1 ||
  { echo "FAILED: io_tests [bvh-file]"; cat "$dir/io_tests.out"; exit 1; }
node "$src/tests/web/pose_bvh.mjs" "$dir/crowd.glb" "$dir/walker.bvh" \
  "assimp=$dir/walker_assimp.glb" "project=$dir/walker_poses.json"
