#!/usr/bin/env bash
# Kills `crowdik crowd` at moments spread over its run, pictures included, and checks that
# every picture it left is whole (a PNG ends with its IEND chunk): files are written to a
# ".part" name and renamed when complete. Usage: killed_write.sh path/to/crowdik scratch-dir
set -u
crowdik=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
failed=0
for delay in 0.3 0.6 0.9 1.1 1.3 1.5 1.7 1.9 2.2 2.6; do
  "$crowdik" crowd --count 300 --frames 10 --out-dir "$dir" >/dev/null 2>&1 &
  pid=$!
  sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  for png in "$dir"/*.png; do
    [ -e "$png" ] || continue
    if [ "$(tail -c 8 "$png" | od -An -tx1 | tr -d ' \n')" != "49454e44ae426082" ]; then
      echo "FAILED: killed after ${delay} s, $png is not a whole PNG"
      failed=1
    fi
  done
done
ls "$dir"
exit $failed
