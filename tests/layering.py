#!/usr/bin/env python3
"""ctest's layering check: every include points down the rooms of docs/ARCHITECTURE.md.

    layering.py ROOT          checks the tree at ROOT; exit 1 listing each include that breaks a rule
    layering.py --self-test   checks that a climbing include and an upward one are caught

Rules, from the include graph of every C++ and GLSL source:
1. No include climbs: a quoted include never starts with or holds "../" (an include names a
   file of the same folder, or a header of a target it links, through that target's include
   directory).
2. Arrows point down: a file of one room includes only headers of its own room or of a room
   below it (ROOMS). A header is found where the compiler would find it: beside the file that
   includes it, then in the rooms' include and src folders.
"""
import os
import re
import subprocess
import sys
import tempfile

# Each room and the rooms below it that it may include. tests/ may include anything.
ROOMS = {
    "core": set(),
    "cpu_reference": {"core"},
    "shaders": {"core"},
    "host": {"core"},
    "motion": {"core"},
    "io": {"core", "motion"},
    "draw": {"core", "io"},
    "tests/support": {"core"},
    "tools": {"core", "cpu_reference", "host", "motion", "io", "draw"},
    "python": {"core", "cpu_reference", "host", "motion", "io"},
    "bench": {"core", "cpu_reference", "host", "motion", "io", "draw", "tests/support"},
}
SOURCE = re.compile(r".*\.(c|cc|cpp|h|hpp|glsl|comp)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def room_of(path):
    """The room a repository-relative path belongs to: the longest matching prefix."""
    best = None
    for room in ROOMS:
        if path == room or path.startswith(room + "/"):
            if best is None or len(room) > len(best):
                best = room
    if best is None and path.startswith("tests/"):
        return "tests"
    return best


def sources(root):
    for top in list(ROOMS) + ["tests"]:
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d != "node_modules"]
            for name in filenames:
                if SOURCE.match(name):
                    yield os.path.relpath(os.path.join(dirpath, name), root)


def search_dirs(root):
    """The folders a header may be found in, as the targets' include directories give them."""
    dirs = []
    for room in ROOMS:
        for sub in ("include", "src", ""):
            d = os.path.join(root, room, sub)
            if os.path.isdir(d):
                dirs.append(d)
    return dirs


def check(root):
    problems = []
    dirs = search_dirs(root)
    for path in sorted(set(sources(root))):
        room = room_of(path)
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
        for number, line in enumerate(lines, 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            quoted, name = m.group(1) == '"', m.group(2)
            close = '"' if quoted else ">"
            where = f"{path}:{number}: #include {m.group(1)}{name}{close}"
            if quoted and (name.startswith("../") or "/../" in name):
                problems.append(f"{where}: climbs out of its folder; include it through its target")
                continue
            candidates = []
            if quoted:
                candidates.append(os.path.join(root, os.path.dirname(path), name))
            candidates += [os.path.join(d, name) for d in dirs]
            found = next((c for c in candidates if os.path.isfile(c)), None)
            if found is None:
                continue  # a system or generated header
            target = room_of(os.path.relpath(os.path.realpath(found), os.path.realpath(root)))
            if room in (None, "tests") or target in (None, room) or target in ROOMS.get(room, ()):
                continue
            problems.append(f"{where}: {room}/ includes a header of {target}/, which is not below it")
    return problems


def self_test():
    """A tree with one climbing and one upward include must fail with both named."""
    with tempfile.TemporaryDirectory() as root:
        for path, text in {
            "core/src/model.cpp": '#include "../../tools/cli.h"\n',
            "core/include/crowdik/model.h": '#include <crowdik/walk.h>\n',
            "motion/include/crowdik/walk.h": "\n",
            "tools/cli.h": "\n",
        }.items():
            os.makedirs(os.path.dirname(os.path.join(root, path)), exist_ok=True)
            with open(os.path.join(root, path), "w") as f:
                f.write(text)
        run = subprocess.run([sys.executable, __file__, root], capture_output=True, text=True)
        caught = run.returncode == 1 and "climbs" in run.stdout and "not below it" in run.stdout
        print(run.stdout, end="")
        print("self-test:", "both caught" if caught else "NOT caught")
        return 0 if caught else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = sys.argv[1]
    problems = check(root)
    for p in problems:
        print(p)
    if not problems:
        print(f"layering: every include of {len(set(sources(root)))} sources points down")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
