#!/usr/bin/env bash
# Kills `crowdik crowd` at moments spread over the writing of its pictures, and checks that every
# picture it left is whole (a PNG ends with its IEND chunk): files are written to a ".part" name
# and renamed when complete. Each kill waits for the run to say it has begun the pictures (the
# kernel's build before them takes seconds to minutes), so that the kills land among the writes.
# Usage: killed_write.sh path/to/crowdik scratch-dir
set -u
crowdik=$1
dir=$2
rm -rf "$dir"
mkdir -p "$dir"
failed=0
whole_seen=0  # kills after which some picture was already whole
# Two kills at fixed moments into the pictures, and one as soon as the first picture is whole
# (while the others are being written): that one does not depend on the machine's speed.
for delay in 0.1 0.25 first; do
  rm -f "$dir"/*.png "$dir"/*.part
  "$crowdik" crowd --count 300 --frames 10 --out-dir "$dir" >/dev/null 2>"$dir/log" &
  pid=$!
  waited=0
  until grep -q "pictures first" "$dir/log" 2>/dev/null &&
      { [ "$delay" != first ] || ls "$dir"/*.png >/dev/null 2>&1; }; do
    if ! kill -0 "$pid" 2>/dev/null || [ "$waited" -ge 6000 ]; then
      echo "FAILED: crowdik crowd ended or stalled before the moment to kill it: $(cat "$dir/log")"
      exit 1
    fi
    sleep 0.05
    waited=$((waited + 1))
  done
  [ "$delay" != first ] && sleep "$delay"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  when="${delay} s into the pictures"
  [ "$delay" = first ] && when="once the first picture was whole"
  pictures=0
  for png in "$dir"/*.png; do
    [ -e "$png" ] || continue
    pictures=$((pictures + 1))
    if [ "$(tail -c 8 "$png" | od -An -tx1 | tr -d ' \n')" != "49454e44ae426082" ]; then
      echo "FAILED: killed $when, $png is not a whole PNG"
      failed=1
    fi
  done
  echo "killed $when: ${pictures} whole pictures, $(ls "$dir" | grep -c '\.part$') partial files under .part names"
  [ "$pictures" -gt 0 ] && whole_seen=$((whole_seen + 1))
done
# A check that never saw a picture written would test nothing.
if [ "$whole_seen" -eq 0 ]; then
  echo "FAILED: no kill came after a picture was written"
  failed=1
fi
exit $failed
