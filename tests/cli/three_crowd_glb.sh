#!/usr/bin/env bash
# The crowd .glb with the tall character's own body (20 walkers, 30 frames, io_tests'
# "[.glb-poses]" case, which also writes the solved joint positions) posed by three.js's
# GLTFLoader in node at the first, a middle and the last frame: every walker's every joint
# within 1e-5 m of the solved pose (tests/web/pose_crowd_glb.mjs).
# Usage: three_crowd_glb.sh path/to/io_tests scratch-dir source-dir
set -euo pipefail
io_tests=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
CROWDIK_GLB_FILE="$dir/crowd.glb" CROWDIK_GLB_POSES="$dir/crowd_poses.json" \
  "$io_tests" "[glb-poses]" >"$dir/io_tests.out" 2>&1 ||
  { echo "FAILED: io_tests [glb-poses]"; cat "$dir/io_tests.out"; exit 1; }
node "$src/tests/web/pose_crowd_glb.mjs" "$dir/crowd.glb" "$dir/crowd_poses.json"
