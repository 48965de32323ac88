#!/usr/bin/env bash
# The viewer page of a run, loaded by headless Chromium: the page must report that it plays the
# crowd, no error; opened at the slider's last position (?frame=last) it must show the .glb's
# last frame (the pose it reports, tests/web/check_viewer_pose.mjs); and its screenshot must
# show the bodies (tests/web).
# Usage: check_viewer.sh dir/crowd.html "expected title" source-dir
set -euo pipefail
page=$1
expected=$2
web=$3/tests/web
dir=$(dirname "$page")
glb=${page%.html}.glb

# Chromium as root in a sandbox without a network: no sandbox, no background connections,
# WebGL on SwiftShader; the page reads its .glb beside it from disk. --virtual-time-budget
# lets the page load and play before the DOM is dumped or the screenshot taken. $2: the page's
# query.
chromium_run() {
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --use-angle=swiftshader --enable-unsafe-swiftshader --allow-file-access-from-files \
    --window-size=1024,640 --virtual-time-budget=8000 --user-data-dir="$dir/chromium-$1" "${@:3}" \
    "file://$page$2" 2>"$dir/chromium-$1.log"
}
chromium_run dom '?frame=last' --dump-dom >"$dir/viewer.html" || true
title=$(grep -o '<title>[^<]*</title>' "$dir/viewer.html" || true)
echo "viewer page: $title"
if [ "$title" != "<title>$expected</title>" ]; then
  echo "FAILED: the viewer page did not report '$expected'"
  exit 1
fi
frame=$(grep -o ' data-frame="[0-9]*"' "$dir/viewer.html" | grep -o '[0-9]*' || true)
root=$(grep -o ' data-root="[^"]*"' "$dir/viewer.html" | cut -d'"' -f2 || true)
node "$web/check_viewer_pose.mjs" "$glb" "$frame" "$root"
chromium_run shot '' --screenshot="$dir/viewer.png" >/dev/null
node "$web/check_screenshot.mjs" "$dir/viewer.png" 500
