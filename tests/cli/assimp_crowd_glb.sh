#!/usr/bin/env bash
# The crowd .glb with the tall character's own body, as io_tests' "[character_glb]" case writes it
# (3 walkers), read by assimp (assimp_walkers.sh: one mesh and one skin per walker, each mesh on
# its walker's node and its bones all that walker's joints, each walker under a root node of its
# own); and the Khronos glTF validator's 0 errors and 0 warnings.
# Usage: assimp_crowd_glb.sh path/to/io_tests scratch-dir source-dir
set -euo pipefail
io_tests=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
TMPDIR=$dir "$io_tests" "[character_glb]" >"$dir/io_tests.out" || {
  cat "$dir/io_tests.out"; exit 1; }
glb=$dir/crowdik_gltf_test/character_crowd.glb
bash "$src/tests/cli/assimp_walkers.sh" "$glb" 3
if [ ! -d "$src/tests/web/node_modules/gltf-validator" ]; then
  echo "FAILED: the web checks are not installed (scripts/dev.sh runs npm ci in tests/web)"
  exit 1
fi
node "$src/tests/web/validate_gltf.mjs" "$glb" | tee "$dir/validator.out"
grep -q ": 0 errors, 0 warnings," "$dir/validator.out" || {
  echo "FAILED: the validator reports errors or warnings"; exit 1; }
