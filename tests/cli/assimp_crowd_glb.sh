#!/usr/bin/env bash
# The crowd .glb with the tall character's own body, as io_tests' "[character_glb]" case writes it
# (3 walkers), read by assimp (Debian's assimp-utils, `assimp dump`): one mesh and one skin per
# walker, each mesh on its walker's node and its bones all that walker's joints, each walker
# under a root node of its own; and the Khronos glTF validator's 0 errors and 0 warnings.
# Usage: assimp_crowd_glb.sh path/to/io_tests scratch-dir source-dir
set -euo pipefail
io_tests=$1
dir=$2
src=$3
rm -rf "$dir"
mkdir -p "$dir"
if ! command -v assimp >/dev/null; then
  echo "FAILED: assimp is not installed (Debian's assimp-utils)"
  exit 1
fi
TMPDIR=$dir "$io_tests" "[character_glb]" >"$dir/io_tests.out" || {
  cat "$dir/io_tests.out"; exit 1; }
glb=$dir/crowdik_gltf_test/character_crowd.glb
assimp dump "$glb" "$dir/crowd.assxml" >"$dir/assimp.out" 2>&1 || {
  cat "$dir/assimp.out"; exit 1; }
python3 - "$dir/crowd.assxml" 3 <<'PY'
import re, sys
import xml.etree.ElementTree as ET
path, walkers = sys.argv[1], int(sys.argv[2])
scene = ET.parse(path).getroot().find("Scene")
meshes = scene.find("MeshList").findall("Mesh")
skinned = {}  # mesh index -> walker whose node shows it
failed = []
def visit(node, depth):
    name = node.get("name")
    refs = node.find("MeshRefs")
    match = re.match(r"h(\d+)/", name)
    if refs is not None and match:
        for index in map(int, refs.text.split()):
            bones = meshes[index].find("BoneList")
            if bones is None:
                failed.append(f"mesh {index} of {name} has no bones")
                continue
            names = [b.get("name") for b in bones.findall("Bone")]
            strangers = [b for b in names if not b.startswith(match.group(0))]
            if strangers:
                failed.append(f"mesh {index} of {name} is bound to {strangers[:3]}")
            if index in skinned:
                failed.append(f"mesh {index} is shown by walkers {skinned[index]} and {match.group(1)}")
            skinned[index] = int(match.group(1))
    if depth == 1 and re.fullmatch(r"h\d+", name or ""):
        children = node.find("NodeList")
        kids = [] if children is None else [c.get("name") for c in children.findall("Node")]
        if kids != [name + "/Hips"]:
            failed.append(f"walker node {name} holds {kids}, not its root joint alone")
    children = node.find("NodeList")
    for child in [] if children is None else children.findall("Node"):
        visit(child, depth + 1)
visit(scene.find("Node"), 0)
if sorted(skinned.values()) != list(range(walkers)):
    failed.append(f"skinned meshes per walker: {sorted(skinned.values())}, not one each of {walkers}")
for f in failed:
    print("FAILED:", f)
print(f"assimp: {len(meshes)} meshes, {len(skinned)} skinned, one per walker: {not failed}")
sys.exit(1 if failed else 0)
PY
if [ ! -d "$src/tests/web/node_modules/gltf-validator" ]; then
  echo "FAILED: the web checks are not installed (scripts/dev.sh runs npm ci in tests/web)"
  exit 1
fi
node "$src/tests/web/validate_gltf.mjs" "$glb" | tee "$dir/validator.out"
grep -q ": 0 errors, 0 warnings," "$dir/validator.out" || {
  echo "FAILED: the validator reports errors or warnings"; exit 1; }
