#!/usr/bin/env bash
# `crowdik crowd` end to end: the walk solved and checked against the CPU reference, the
# pictures, the first walker as BVH, the solved walk as a .glb that the Khronos glTF validator
# passes with no error, and
# the viewer page beside it, loaded by headless Chromium: the page must report that it plays
# the crowd, no error, and its screenshot must show the bodies (tests/web).
# Usage: crowd_glb.sh path/to/crowdik scratch-dir source-dir
set -euo pipefail
crowdik=$1
dir=$2
web=$3/tests/web
rm -rf "$dir"
mkdir -p "$dir"
"$crowdik" crowd --count 500 --frames 20 --out-dir "$dir/pictures" --glb "$dir/crowd.glb" \
  --glb-count 50 --viewer --bvh "$dir/walker.bvh"
if [ "$(head -c 9 "$dir/walker.bvh")" != HIERARCHY ] || ! grep -q "^Frames: 20$" "$dir/walker.bvh"; then
  echo "FAILED: $dir/walker.bvh is not the BVH of 20 frames"
  exit 1
fi
if [ ! -d "$web/node_modules/gltf-validator" ]; then
  echo "FAILED: the web checks are not installed (scripts/dev.sh runs npm ci in tests/web)"
  exit 1
fi
node "$web/validate_gltf.mjs" "$dir/crowd.glb"

# Chromium as root in a sandbox without a network: no sandbox, no background connections,
# WebGL on SwiftShader; the page reads crowd.glb beside it from disk. --virtual-time-budget
# lets the page load and play before the DOM is dumped or the screenshot taken.
chromium_run() {
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --use-angle=swiftshader --enable-unsafe-swiftshader --allow-file-access-from-files \
    --window-size=1024,640 --virtual-time-budget=8000 --user-data-dir="$dir/chromium-$1" "${@:2}" \
    "file://$dir/crowd.html" 2>"$dir/chromium-$1.log"
}
title=$(chromium_run dom --dump-dom | grep -o '<title>[^<]*</title>' || true)
echo "viewer page: $title"
case "$title" in
  "<title>crowdik viewer ok: playing: 50 humanoids, 20 frames</title>") ;;
  *) echo "FAILED: the viewer page did not report playing the crowd"; exit 1 ;;
esac
chromium_run shot --screenshot="$dir/viewer.png" >/dev/null
node "$web/check_screenshot.mjs" "$dir/viewer.png" 500
