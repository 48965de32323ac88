#!/bin/bash
# `crowdik inspect` then `crowdik run` with the role map it wrote: inspect_run.sh CROWDIK
# FILE.glb|.gltf [CLIP]. The file is copied into a folder of its own with the scene; inspect
# --json --roles-out must exit 0 with the file's facing and joints, and a CPU run of a few
# frames of the built-in walk (and of CLIP, by its index, when given) must accept the
# written role map unchanged and exit 0; a scene naming the file alone (its role map
# inferred), playing CLIP or the walk, must run on both backends with the same poses (their
# FNV-1a hashes) and no humanoid-frame of the Vulkan run's sample differing from the CPU
# reference, writing a .glb with the character's own body (boxes only for a compressed mesh).
set -euo pipefail
crowdik=$1 file=$2 clip=${3:-}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
name=character.${file##*.}
cp "$file" "$dir/$name"
# A .gltf's external buffers travel with it.
if [[ $name == *.gltf ]]; then
  for buffer in $(grep -o '"uri" *: *"[^"]*"' "$file" | sed 's/.*"\([^"]*\)"$/\1/' | grep -v '^data:' || true); do
    cp "$(dirname "$file")/$buffer" "$dir/"
  done
fi
"$crowdik" inspect --json --roles-out "$dir/character.roles.json" "$dir/$name" >"$dir/inspect.json"
grep -q '"forward": "[+-][xz]"' "$dir/inspect.json" || { echo "no facing in the JSON"; exit 1; }
grep -q '"joints": \[' "$dir/inspect.json" || { echo "no joints in the JSON"; exit 1; }
"$crowdik" inspect "$dir/$name" >"$dir/inspect.txt"
grep -q '^inferred chains:$' "$dir/inspect.txt" || { echo "no chains in the text"; exit 1; }
motion=""
[[ -n $clip ]] && motion=", \"motion\": {\"clip\": $clip}"
for m in "" "$motion"; do
  cat >"$dir/scene.json" <<JSON
{"terrain": {"type": "plane"}, "character": {"gltf": "$name", "roles": "character.roles.json"},
 "crowd": {"count": 4}, "frames": 12, "backend": "cpu"$m}
JSON
  "$crowdik" run "$dir/scene.json" --out-dir "$dir/out" >"$dir/run.log" 2>&1 ||
    { cat "$dir/run.log"; echo "crowdik run refused the written role map"; exit 1; }
done
# The glTF file alone, its role map inferred, playing CLIP (or the walk) on both backends: the
# same poses.
cat >"$dir/alone.json" <<JSON
{"terrain": {"type": "plane"}, "character": {"gltf": "$name"},
 "crowd": {"count": 4}, "frames": 12$motion, "outputs": {"glb": "crowd.glb", "glb_count": 2}}
JSON
for backend in vulkan cpu; do
  "$crowdik" run "$dir/alone.json" --backend $backend --out-dir "$dir/$backend" \
    >"$dir/$backend.log" 2>&1 ||
    { cat "$dir/$backend.log"; echo "crowdik run of the glTF file alone failed ($backend)"; exit 1; }
done
grep -q "^mismatching: 0 of [1-9][0-9]* humanoid-frames checked" "$dir/vulkan.log" ||
  { cat "$dir/vulkan.log"; echo "the Vulkan run did not match the CPU reference"; exit 1; }
[[ "$(grep '^poses: ' "$dir/vulkan.log")" == "$(grep '^poses: ' "$dir/cpu.log")" ]] ||
  { grep '^poses: ' "$dir/vulkan.log" "$dir/cpu.log"; echo "the backends' poses differ"; exit 1; }
# The .glb carries the character's own body, or boxes where it cannot be copied, saying why.
[[ -f "$dir/cpu/crowd.glb" ]] || { cat "$dir/cpu.log"; echo "no crowd.glb written"; exit 1; }
if grep -q '^glb: box bodies' "$dir/cpu.log"; then
  grep -q '^glb: box bodies, as the character.s own cannot be copied: .*compressed' "$dir/cpu.log" ||
    { cat "$dir/cpu.log"; echo "box bodies for a body that could be copied"; exit 1; }
fi
echo "inspect and run: $file"
