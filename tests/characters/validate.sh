#!/usr/bin/env bash
# The characters as they come pass the Khronos glTF validator with no error (infos allowed:
# the validator cannot check the Draco extension that draco.glb declares).
# Usage: validate.sh source-dir file.glb...
set -euo pipefail
web=$1/tests/web
shift
if [ ! -d "$web/node_modules/gltf-validator" ]; then
  echo "FAILED: the web checks are not installed (scripts/dev.sh runs npm ci in tests/web)"
  exit 1
fi
node "$web/validate_gltf.mjs" "$@"
