#!/usr/bin/env bash
# A crowd .glb as assimp reads it (Debian's assimp-utils, `assimp dump`): one mesh and one skin
# per walker, each mesh on its walker's node ("h<h>/...") and its bones all that walker's joints,
# each walker under a root node of its own holding its root joint alone. The dump is written
# beside the file (.assxml). Called by assimp_crowd_glb.sh and run_scene.sh.
# Usage: assimp_walkers.sh crowd.glb walker-count
set -euo pipefail
glb=$1
walkers=$2
if ! command -v assimp >/dev/null; then
  echo "FAILED: assimp is not installed (Debian's assimp-utils)"
  exit 1
fi
dump=${glb%.*}.assxml
assimp dump "$glb" "$dump" >"${glb%.*}.assimp.out" 2>&1 || {
  cat "${glb%.*}.assimp.out"; exit 1; }
python3 - "$dump" "$walkers" <<'PY'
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
        if len(kids) != 1 or not kids[0].startswith(name + "/"):
            failed.append(f"walker node {name} holds {kids}, not its root joint alone")
    children = node.find("NodeList")
    for child in [] if children is None else children.findall("Node"):
        visit(child, depth + 1)
visit(scene.find("Node"), 0)
shown = sorted(skinned.values())
if shown != list(range(walkers)):
    missing = sorted(set(range(walkers)) - set(shown))
    extra = sorted({h for h in shown if h >= walkers or shown.count(h) > 1})
    failed.append(f"{len(shown)} skinned meshes, not one for each of {walkers} walkers: "
                  f"none for walkers {missing[:5]}, more than one or unexpected for {extra[:5]}")
for f in failed:
    print("FAILED:", f)
print(f"assimp: {len(meshes)} meshes, {len(skinned)} skinned, one per walker of {walkers}: {not failed}")
sys.exit(1 if failed else 0)
PY
