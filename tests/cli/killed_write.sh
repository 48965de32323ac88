#!/usr/bin/env bash
# Kills `crowdik run` (the shipped scene, 300 walkers, on the CPU reference: no Vulkan, no kernel
# to build) at moments spread over the writing of its outputs, and checks that every file it left
# under its own name is whole (a .glb is as long as its header says, a BVH ends with its last
# frame's line): each output is written to a ".part" name and renamed when complete
# (crowdik/write_file.h, the writer of every file the tools write, pictures included). The outputs
# are written after the last frame: walker.bvh, then the 17 MB crowd.glb, its viewer page, the
# stats.
# Usage: killed_write.sh path/to/crowdik scratch-dir source-dir
set -u
crowdik=$1
dir=$2
scene=$3/scenes/hills.json
rm -rf "$dir"
mkdir -p "$dir"
failed=0
# Each kill waits for one file to appear, so that it lands at a known point of the writes
# whatever the machine's speed: the BVH whole (the .glb about to be written), the .glb's part
# (its bytes being written), the .glb whole (the viewer page and stats being written).
for moment in walker.bvh crowd.glb.part crowd.glb; do
  rm -rf "${dir:?}/out"
  "$crowdik" run "$scene" --backend cpu --count 300 --out-dir "$dir/out" >/dev/null 2>"$dir/log" &
  pid=$!
  waited=0
  until [ -e "$dir/out/$moment" ]; do
    if ! kill -0 "$pid" 2>/dev/null || [ "$waited" -ge 60000 ]; then
      echo "FAILED: crowdik run ended or stalled before $moment appeared: $(cat "$dir/log")"
      exit 1
    fi
    sleep 0.001
    waited=$((waited + 1))
  done
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  when="once $moment appeared"
  whole=0
  for file in "$dir"/out/*; do
    case "$file" in
      *.part) continue ;;
      *.glb)
        # The .glb's header: magic, version, then the file's length (little-endian).
        length=$(od -An -tu4 -j8 -N4 "$file" | tr -d ' ')
        if [ "$length" != "$(stat -c %s "$file")" ]; then
          echo "FAILED: killed $when, $file is $(stat -c %s "$file") bytes, its header says $length"
          failed=1
        fi ;;
      *.bvh)
        if [ "$(tail -c 1 "$file" | od -An -c | tr -d ' ')" != '\n' ] ||
          [ "$(grep -c '' "$file")" -lt 240 ]; then
          echo "FAILED: killed $when, $file is not a whole BVH"
          failed=1
        fi ;;
    esac
    whole=$((whole + 1))
  done
  echo "killed $when: $whole whole files, $(ls "$dir/out" | grep -c '\.part$') partial files under .part names"
done
exit $failed
