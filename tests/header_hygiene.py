#!/usr/bin/env python3
"""ctest's header hygiene check: the installed headers' comments state contracts, nothing else.

    header_hygiene.py ROOT             checks every installed header under ROOT (core/include,
                                       cpu_reference/include, host/include, motion/include,
                                       io/include: **/*.h); exit 1 listing file:line of each
                                       comment that breaks a rule
    header_hygiene.py ROOT FILE...     checks these files instead (paths relative to ROOT)
    header_hygiene.py --self-test      checks that every rule fires on a sample line and that
                                       the contracts beside them pass

A header's comment says what a call needs, returns and refuses. What does not belong there:
- device timings and measurements (a time such as "12 ms" or "0.4-1 s", a speed-up such as
  "2.5x", "measured", "lavapipe:" followed by a figure, a throughput, a share of a frame, "VM",
  "2-core", "2-vCPU"): they change with the machine and the code, and live in the benchmark's
  output and docs/PERFORMANCE.md;
- work history ("was", "used to", "before" as in "than before", "earlier" as in "earlier
  versions", a session of work, "A -> B" between figures): a header describes what is;
- issue numbers ("issue 12", "#12"): the reason itself belongs in the comment;
- links to files that do not exist: a path named in a comment (docs/X.md, shaders/x.glsl,
  crowdik/x.h) must be a file of the tree.
Only comments are read (// and /* */), never code.
"""
import os
import re
import subprocess
import sys
import tempfile

INCLUDE_DIRS = ["core/include", "cpu_reference/include", "host/include", "motion/include",
                "io/include"]

# A number, possibly a range ("0.4-1", "11-13").
NUMBER = r"~?\d+(?:[.,]\d+)?(?:\s?-\s?\d+(?:\.\d+)?)?"

# (name, pattern, what is wrong). Case-insensitive unless the pattern says otherwise.
RULES = [
    # Measurements.
    ("timing", re.compile(r"(?<![\w.])" + NUMBER + r"\s?(?:ms|s|us|µs|ns)\b"),
     "a device timing: it belongs in the benchmark's output and docs/PERFORMANCE.md"),
    ("speed-up", re.compile(r"(?<![\w.])" + NUMBER + r"x\b"),
     "a speed-up figure: it belongs in docs/PERFORMANCE.md"),
    ("throughput", re.compile(r"(?<![\w.])" + NUMBER + r"\s?(?:[KMG]i?B|bytes)/s\b", re.I),
     "a throughput figure: it belongs in docs/PERFORMANCE.md"),
    ("share", re.compile(r"(?<![\w.])" + NUMBER + r"\s?%\s(?:faster|slower|of (?:a|an|the) "
                         r"(?:\w+ )?(?:frame|dispatch|solve|run|creation)\b)", re.I),
     "a measured share: it belongs in docs/PERFORMANCE.md"),
    ("measured", re.compile(r"\bmeasured\b", re.I),
     "a measurement: it belongs in docs/PERFORMANCE.md"),
    ("lavapipe-figure", re.compile(r"\blavapipe:\s*[~<>]?\s*\d", re.I),
     "a figure measured on lavapipe: it belongs in docs/PERFORMANCE.md"),
    ("machine", re.compile(r"\bVM\b|\b\d+-core\b|\b\d+-vCPU\b|\bvCPUs?\b"),
     "the machine a figure was measured on: it belongs in docs/PERFORMANCE.md"),
    # Work history.
    # "was" but in a call's passive contract ("nothing was solved", "when the terrain was set")
    # and "left as it was".
    ("was", re.compile(r"(?<!\bas it )(?<!\bas they )\bwas\b(?!\s+(?:\w+ly\s+)?(?:\w+ed|set|"
                       r"built|made|given|done|found|read|run|left|kept|cut|put|taken|written|"
                       r"shown|seen|sent|held|known|chosen|drawn|thrown)\b)", re.I),
     "work history ('was'): say what is"),
    ("used-to", re.compile(r"(?<!\bis )(?<!\bare )(?<!\bbe )(?<!\bbeing )(?<!\bbeen )"
                           r"\bused to\b", re.I),
     "work history ('used to'): say what is"),
    ("before", re.compile(r"\b(?:than|as|from|since) before\b|\bbefore\s*[:)]|\bbefore (?:it|this|"
                          r"that) (?:was|were|took|ran|came)\b|\bbefore (?:the|this|that) "
                          r"(?:change|fix|commit|rewrite|patch|refactoring)\b", re.I),
     "work history ('before' the change): say what is"),
    ("earlier", re.compile(r"\bearlier\b(?!\s+(?:joints?|dispatch(?:es)?|calls?|frames?|samples?|"
                           r"chains?|ones?|items?|records?|index|entry|entries|stages?|steps?|"
                           r"words?|texels?|humanoids?|chunks?|keys?|nodes?|passes?|iterations?|"
                           r"in (?:the|its|this) (?:array|batch|chain|rig|file|list|order)))",
                           re.I),
     "work history ('earlier'): say what is"),
    ("session", re.compile(r"\bsessions\b|\bsession's runs\b|\bsession \d+\b|\b(?:this|that|last|"
                           r"previous|earlier|later|another|first|second|third|fourth|fifth|"
                           r"sixth|seventh|eighth|ninth|tenth|eleventh|twelfth|\d+(?:st|nd|rd|th))"
                           r" session\b", re.I),
     "work history (a session of work): say what is"),
    ("arrow", re.compile(r"(?<![\w.])\d+(?:[.,]\d+)?\s?(?:ms|s|x|%|MB|GB)?\s*->\s*~?\d"),
     "a before -> after figure: say what is, the figures go to docs/PERFORMANCE.md"),
    # Issue numbers.
    ("issue", re.compile(r"\bissues?\s*#?\d+|(?<![\w&#])#\d+\b", re.I),
     "an issue number: say the reason itself"),
]

# A path named in a comment: folders and a file with a known extension, or a bare file name of
# the docs' and the kernels' kinds.
PATH = re.compile(r"(?<![\w./-])((?:[\w.-]+/)+[\w.-]+\.(?:md|h|hpp|cpp|glsl|comp|json|png|cmake|"
                  r"py|sh|txt|gltf|glb|html|js|supp)|[\w-]+\.(?:md|glsl|comp))(?![\w/-])")
SKIP_DIRS = {".git", "node_modules"}


def comments(lines):
    """(line number, comment text) of every // and /* */ comment, string literals skipped."""
    in_block = False
    for number, line in enumerate(lines, 1):
        text, i, out = line.rstrip("\n"), 0, []
        in_string = False
        while i < len(text):
            if in_block:
                end = text.find("*/", i)
                if end < 0:
                    out.append(text[i:])
                    break
                out.append(text[i:end])
                in_block, i = False, end + 2
            elif in_string:
                if text[i] == "\\":
                    i += 2
                    continue
                if text[i] == '"':
                    in_string = False
                i += 1
            elif text.startswith("//", i):
                out.append(text[i + 2:])
                break
            elif text.startswith("/*", i):
                in_block, i = True, i + 2
            elif text[i] == '"':
                in_string, i = True, i + 1
            else:
                i += 1
        comment = " ".join(out).strip()
        if comment:
            yield number, comment


def tree_files(root):
    """Every file's path relative to root, and every file name, outside build trees."""
    paths, names = set(), set()
    for dirpath, dirnames, filenames in os.walk(root):
        rel = os.path.relpath(dirpath, root)
        dirnames[:] = [d for d in dirnames if d not in SKIP_DIRS and
                       not (rel == "." and (d.startswith("build") or d.startswith(".")))]
        for name in filenames:
            paths.add(os.path.normpath(os.path.join(rel, name)))
            names.add(name)
    return paths, names


def path_exists(root, header, path, tree):
    paths, names = tree
    if "/" not in path:
        return path in names
    candidates = [path, os.path.join(os.path.dirname(header), path)]
    candidates += [os.path.join(d, path) for d in INCLUDE_DIRS + ["tests/support/include"]]
    return any(os.path.normpath(c) in paths for c in candidates)


def check_file(root, path, tree):
    problems = []
    with open(os.path.join(root, path), encoding="utf-8", errors="replace") as f:
        lines = f.readlines()
    for number, comment in comments(lines):
        for name, pattern, why in RULES:
            m = pattern.search(comment)
            if m:
                problems.append(f"{path}:{number}: {why} ({name}: \"{m.group(0)}\"): {comment}")
        for m in PATH.finditer(comment):
            if not path_exists(root, path, m.group(1), tree):
                problems.append(f"{path}:{number}: names {m.group(1)}, which is no file of the "
                                f"tree: {comment}")
    return problems


def installed_headers(root):
    headers = []
    for top in INCLUDE_DIRS:
        for dirpath, _, filenames in os.walk(os.path.join(root, top)):
            headers += [os.path.relpath(os.path.join(dirpath, n), root)
                        for n in filenames if n.endswith(".h")]
    return sorted(headers)


# Each rule's sample, which must fire, and contracts written like the headers', which must pass.
FIRES = {
    "timing": "// Creation compiles both pipelines (lavapipe, 11-13 s cold).",
    "speed-up": "// read as texels (~5x the generic kernel)",
    "throughput": "// one thread copied 6.5 GB/s, two 9 GB/s",
    "share": "// the copies are 15 % of the dispatch",
    "measured": "// Measured on the bench's course walk.",
    "lavapipe-figure": "// the shaped kernel (lavapipe: 0.4-1 for 4 joints)",
    "machine": "// on the 2-core VM",
    "was": "// The order was by cap, and it was 2x faster.",
    "used-to": "// This used to copy the records one by one.",
    "before": "// twice as fast as before: the records are stored whole",
    "earlier": "// Earlier, the arms were solved for every humanoid.",
    "session": "// tuned over the twelfth session",
    "arrow": "// the dispatch 75.6 -> 66.9 ms",
    "issue": "// see issue 33 (and #12)",
}
PASSES = [
    "// Fill the output buffers with 0xff bytes (NaN) before each chunk.",
    "// The session's next frame: SolveHumanoids(session.Batch(frame), output), then",
    "// session.Advance(output.statuses). On an error the session is as it was.",
    "// One crowd on one rig and one terrain, frame after frame (HumanoidSession).",
    "// index of an earlier joint, or CROWDIK_NO_PARENT for the root",
    "// at most 257 x 257 vertices; speed in [0, 20] m/s; bone lengths within 2 %",
    "// a span shorter than a tenth of a second, `dt` in seconds, Joint::limit 0xFFFFFFFFu",
    "// the buffer is used to sort the humanoids; parents before children",
    "// kInvalidInput, `clip` left as it was, nothing was solved, when the terrain was set",
    "// Every SIMD group of a workgroup runs the whole solve on llvmpipe (docs/PERFORMANCE.md).",
]


def self_test():
    failed = []
    for name, pattern, _ in RULES:
        sample = FIRES.get(name)
        if sample is None or not pattern.search(sample):
            failed.append(f"rule {name} does not fire on its sample: {sample}")
    for line in PASSES:
        for name, pattern, _ in RULES:
            m = pattern.search(line)
            if m:
                failed.append(f"rule {name} fires on a contract (\"{m.group(0)}\"): {line}")
    # Comments only: a string literal's or code's text is not read; a block comment is.
    found = [c for _, c in comments(['x = "measured 5 ms"; y = a->b;  // fine\n',
                                     "/* a block\n", "   comment */ int z;\n"])]
    if found != ["fine", "a block", "comment"]:
        failed.append(f"comments() read {found}")
    # The whole run on a tree: a header with each sample, a link that exists and one that does not.
    with tempfile.TemporaryDirectory() as root:
        files = {
            "docs/PERFORMANCE.md": "",
            "core/include/crowdik/clean.h": "// Contract (docs/PERFORMANCE.md, crowdik/clean.h).\n"
                                            + "".join(p + "\n" for p in PASSES),
            "core/include/crowdik/dirty.h": "".join(s + "\n" for s in FIRES.values())
                                            + "// see docs/GONE.md and shaders/gone.glsl\n",
        }
        for path, text in files.items():
            os.makedirs(os.path.dirname(os.path.join(root, path)), exist_ok=True)
            with open(os.path.join(root, path), "w") as f:
                f.write(text)
        run = subprocess.run([sys.executable, __file__, root], capture_output=True, text=True)
        print(run.stdout, end="")
        lines = run.stdout.splitlines()
        if run.returncode != 1 or any("clean.h" in line for line in lines):
            failed.append(f"the tree's run: exit {run.returncode}, clean.h must pass")
        for name in FIRES:
            if not any(f"({name}:" in line and "dirty.h" in line for line in lines):
                failed.append(f"the tree's run did not name rule {name} in dirty.h")
        for gone in ("docs/GONE.md", "shaders/gone.glsl"):
            if not any(f"names {gone}," in line for line in lines):
                failed.append(f"the tree's run did not name the missing {gone}")
    for f in failed:
        print("self-test:", f)
    print("self-test:", "every rule fires on its sample, the contracts pass" if not failed
          else "FAILED")
    return 1 if failed else 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    files = sys.argv[2:] or installed_headers(root)
    tree = tree_files(root)
    problems = [p for path in files for p in check_file(root, path, tree)]
    for p in problems:
        print(p)
    if not problems:
        print(f"header_hygiene: the comments of {len(files)} headers state contracts only")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
