#!/usr/bin/env bash
# The viewer page of a run, loaded by headless Chromium: the page must report that it plays the
# crowd, no error, and its screenshot must show the bodies (tests/web).
# Usage: check_viewer.sh dir/crowd.html "expected title" source-dir
set -euo pipefail
page=$1
expected=$2
web=$3/tests/web
dir=$(dirname "$page")

# Chromium as root in a sandbox without a network: no sandbox, no background connections,
# WebGL on SwiftShader; the page reads its .glb beside it from disk. --virtual-time-budget
# lets the page load and play before the DOM is dumped or the screenshot taken.
chromium_run() {
  timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --use-angle=swiftshader --enable-unsafe-swiftshader --allow-file-access-from-files \
    --window-size=1024,640 --virtual-time-budget=8000 --user-data-dir="$dir/chromium-$1" "${@:2}" \
    "file://$page" 2>"$dir/chromium-$1.log"
}
title=$(chromium_run dom --dump-dom | grep -o '<title>[^<]*</title>' || true)
echo "viewer page: $title"
if [ "$title" != "<title>$expected</title>" ]; then
  echo "FAILED: the viewer page did not report '$expected'"
  exit 1
fi
chromium_run shot --screenshot="$dir/viewer.png" >/dev/null
node "$web/check_screenshot.mjs" "$dir/viewer.png" 500
