#!/usr/bin/env python3
"""ctest's quaternion-order check: no identity written w-last to glm's w-first constructor.

    quat_order.py ROOT          checks the tree at ROOT; exit 1 listing each w-last identity
    quat_order.py --self-test   checks that a w-last identity is caught and the right forms pass

A glm::quat is constructed w first, glm::quat(w, x, y, z), and stored x, y, z, w
(crowdik/layout.h). `glm::quat(0, 0, 0, 1)` or `glm::quat q{0, 0, 0, 1}` is then the identity
written in storage order: a half turn about z, which no validation can refuse (it is a unit
quaternion). The check reads the C++ sources (code, not // comments) and the Markdown files
(whole: their code blocks are what users copy), and refuses such a literal unless its line says
"quat-order:" (a half turn about z meant as one); write crowdik::QuatXYZW(x, y, z, w) or
crowdik::kQuatIdentity instead.
"""
import os
import re
import sys
import tempfile

ZERO = r"[+-]?(?:0+(?:\.0*)?|\.0+)f?"
ONE = r"[+-]?(?:1(?:\.0*)?)f?"
W_LAST = re.compile(r"quat(?:\s+[A-Za-z_]\w*)?\s*[({]\s*" + r"\s*,\s*".join([ZERO] * 3) +
                    r"\s*,\s*" + ONE + r"\s*[)}]")
SOURCE = re.compile(r".*\.(cc|cpp|h|hpp)$")
SKIP_DIRS = {".git", "node_modules"}


def files(root):
    for dirpath, dirnames, filenames in os.walk(root):
        dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS and not d.startswith("build")]
        for name in filenames:
            if SOURCE.match(name) or name.endswith(".md"):
                yield os.path.join(dirpath, name)


def problems(root):
    found = []
    for path in sorted(files(root)):
        with open(path, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                if "quat-order:" in line:
                    continue
                text = line if path.endswith(".md") else line.split("//", 1)[0]
                if W_LAST.search(text):
                    found.append(f"{os.path.relpath(path, root)}:{number}: {line.strip()}")
    return found


def self_test():
    with tempfile.TemporaryDirectory() as root:
        cases = {
            "caught.cpp": "const glm::quat q(0.0f, 0.0f, 0.0f, 1.0f);\n",
            "caught_brace.h": "glm::quat identity{0, 0, 0, 1};\n",
            "caught.md": "```cpp\njoint.rotation_ws = glm::quat{0, 0, 0, 1};\n```\n",
            "fine.cpp": ("const glm::quat a(1.0f, 0.0f, 0.0f, 0.0f);\n"
                         "const glm::quat b = crowdik::QuatXYZW(0, 0, 0, 1);\n"
                         "// glm::quat{0, 0, 0, 1} is a half turn about z\n"
                         "const glm::quat c(0, 0, 0, 1);  // quat-order: a half turn meant\n"),
        }
        for name, text in cases.items():
            with open(os.path.join(root, name), "w") as f:
                f.write(text)
        found = problems(root)
        names = sorted({line.split(":", 1)[0] for line in found})
        ok = names == ["caught.cpp", "caught.md", "caught_brace.h"] and len(found) == 3
        print("self-test:", "w-last identities caught, right forms passed" if ok else found)
        return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    found = problems(sys.argv[1])
    for line in found:
        print(line)
    if found:
        print("the identity written w-last to glm::quat's w-first constructor is a half turn "
              "about z: write crowdik::kQuatIdentity or crowdik::QuatXYZW(x, y, z, w)")
        return 1
    print("no w-last quaternion literal")
    return 0


if __name__ == "__main__":
    sys.exit(main())
