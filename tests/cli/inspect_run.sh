#!/bin/bash
# `crowdik inspect` then `crowdik run` with the role map it wrote: inspect_run.sh CROWDIK
# FILE.glb|.gltf [CLIP]. The file is copied into a folder of its own with the scene; inspect
# --json --roles-out must exit 0 with the file's facing and joints, and a CPU run of a few
# frames of the built-in walk (and of CLIP, by its index, when given) must accept the
# written role map unchanged and exit 0.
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
echo "inspect and run: $file"
