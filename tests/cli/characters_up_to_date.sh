#!/usr/bin/env bash
# The committed test characters (scenes/characters/*.gltf) are what crowdik_make_characters
# writes: regenerated into a scratch folder and compared byte for byte.
# Usage: characters_up_to_date.sh path/to/crowdik_make_characters scratch-dir source-dir
set -euo pipefail
rm -rf "$2"
mkdir -p "$2"
"$1" "$2" >/dev/null
for f in "$2"/*.gltf; do
  cmp "$f" "$3/scenes/characters/$(basename "$f")" || {
    echo "FAILED: scenes/characters/$(basename "$f") is not what crowdik_make_characters writes:"
    echo "  build/tools/crowdik_make_characters scenes/characters"
    exit 1
  }
done
