#!/usr/bin/env bash
# A scene's .glb in parts ("glb_per_file"): 10 walkers of the tall character in files of 4 are
# crowd/crowd_0000.glb (h0-h3, with the terrain), crowd_0004.glb (h4-h7) and crowd_0008.glb
# (h8, h9), each passing the Khronos glTF validator, and each walker in them keyed exactly as
# in the one .glb of the same run (every channel's keys, bit for bit).
# Usage: glb_parts.sh path/to/crowdik scratch-dir source-dir
set -euo pipefail
crowdik=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
cp "$src/scenes/characters/tall.gltf" "$src/scenes/characters/tall.roles.json" "$dir/"
for parts in 0 4; do
  extra=""
  [[ $parts != 0 ]] && extra=", \"glb_per_file\": $parts"
  cat >"$dir/scene.json" <<JSON
{"terrain": {"type": "plane"}, "character": {"gltf": "tall.gltf", "roles": "tall.roles.json"},
 "crowd": {"count": 10}, "frames": 6, "backend": "cpu",
 "outputs": {"glb": "crowd.glb", "glb_count": 10$extra}}
JSON
  "$crowdik" run "$dir/scene.json" --out-dir "$dir/out$parts" >"$dir/run$parts.log" 2>&1 ||
    { cat "$dir/run$parts.log"; exit 1; }
done
for first in 0000 0004 0008; do
  node "$src/tests/web/validate_gltf.mjs" "$dir/out4/crowd/crowd_$first.glb"
done
python3 - "$dir/out0/crowd.glb" "$dir/out4/crowd" <<'PY'
import json, struct, sys

def read(path):
    data = open(path, "rb").read()
    length = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + length])
    return doc, data[28 + length:]

def keys(path):
    """Per (node name, path): the sampler's output bytes; the walkers' root names; meshes."""
    doc, binary = read(path)
    def bytes_of(accessor):
        a = doc["accessors"][accessor]
        view = doc["bufferViews"][a["bufferView"]]
        size = {"SCALAR": 1, "VEC3": 3, "VEC4": 4}[a["type"]] * 4 * a["count"]
        start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
        return binary[start:start + size]
    out = {}
    for anim in doc.get("animations", []):
        for ch in anim["channels"]:
            name = doc["nodes"][ch["target"]["node"]]["name"]
            out[(name, ch["target"]["path"])] = bytes_of(anim["samplers"][ch["sampler"]]["output"])
    roots = [doc["nodes"][n]["name"] for n in doc["scenes"][0]["nodes"]]
    walkers = sorted(r for r in roots if "/" not in r and r.startswith("h"))
    return out, walkers, any(m.get("name") == "terrain" for m in doc.get("meshes", []))

whole, whole_walkers, _ = keys(sys.argv[1])
expected = {"0000": ["h0", "h1", "h2", "h3"], "0004": ["h4", "h5", "h6", "h7"], "0008": ["h8", "h9"]}
seen = 0
for first, names in expected.items():
    part, walkers, terrain = keys(f"{sys.argv[2]}/crowd_{first}.glb")
    if walkers != names:
        sys.exit(f"FAILED: crowd_{first}.glb holds {walkers}, not {names}")
    if terrain != (first == "0000"):
        sys.exit(f"FAILED: crowd_{first}.glb {'lacks' if first == '0000' else 'repeats'} the terrain")
    for key, value in part.items():
        if whole.get(key) != value:
            sys.exit(f"FAILED: crowd_{first}.glb keys {key} unlike the one .glb")
        seen += 1
if seen != len(whole):
    sys.exit(f"FAILED: the parts key {seen} channels, the one .glb {len(whole)}")
print(f"glb parts: 3 files, {seen} channels keyed as in the one .glb")
PY
