#!/usr/bin/env bash
# The Vulkan backend under an address-space limit (ulimit -v): a run of 100,000 walkers of the
# shipped scene's crowd ends with one sentence saying it is out of memory and what it was allocating,
# or succeeds; never a signal (lavapipe's pipeline build dereferences the null of an allocation
# that fails, so the host refuses before it: host/src/address_space.h).
# Usage: vulkan_memory_limit.sh path/to/crowdik scratch_dir source_dir [sanitized]
set -u
crowdik=$1 scratch=$2 source=$3
if [ "${4:-}" = sanitized ]; then
  echo "skipped: AddressSanitizer reserves terabytes of address space: no limit can be set"
  exit 77
fi
if ! "$crowdik" devices > /dev/null 2>&1; then
  echo "skipped: no Vulkan device"
  exit 77
fi
# The shipped scene's crowd, terrain and character with no output but the stats (a build
# without the viewer page still runs it), beside copies of the files it names; spacing 0, since
# 100,000 walkers do not fit its hills at shoulder width and the memory is what is tested.
scene_dir="$scratch/scene"
rm -rf "$scene_dir"
mkdir -p "$scene_dir"
cp -r "$source/scenes/hills.png" "$source/scenes/characters" "$scene_dir/"
cat > "$scene_dir/hills.json" << 'SCENE'
{
  "name": "hills under a memory limit",
  "character": { "gltf": "characters/tall.gltf", "roles": "characters/tall.roles.json" },
  "motion": { "clip": "walk", "rate": [0.85, 1.15] },
  "terrain": { "type": "png", "file": "hills.png", "origin": [0, 0, -4], "cell": 0.05, "height": 1.5 },
  "crowd": { "count": 100000, "seed": 1, "scale": [0.85, 1.15], "max_heading": 6, "spacing": 0 },
  "frames": 2,
  "fps": 60,
  "backend": "vulkan",
  "check": 64,
  "outputs": { "stats": "stats.json" }
}
SCENE
status=0
# KiB: neither holds lavapipe's start and the humanoid kernel's build (the refusal names which).
for limit in ${CROWDIK_MEMORY_LIMITS:-300000 600000}; do
  out_dir="$scratch/limit_$limit"
  rm -rf "$out_dir"
  mkdir -p "$out_dir"
  out=$(
    ulimit -v "$limit"
    "$crowdik" run "$scene_dir/hills.json" --out-dir "$out_dir" 2>&1
  )
  rc=$?
  echo "ulimit -v $limit: exit code $rc"
  echo "$out" | tail -n 4
  if [ "$rc" -ge 128 ]; then
    echo "FAIL: ulimit -v $limit: killed by signal $((rc - 128))"
    status=1
  elif [ "$rc" -ne 0 ] && [[ "$out" != *"crowdik: out of memory: "* ]]; then
    echo "FAIL: ulimit -v $limit: exit code $rc without a sentence saying out of memory"
    status=1
  elif [ "$rc" -ne 0 ] && [ "$(printf '%s\n' "$out" | grep -c 'out of memory')" -ne 1 ]; then
    echo "FAIL: ulimit -v $limit: not one sentence"
    status=1
  fi
done
exit $status
