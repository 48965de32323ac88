"""The README's Python block, run as written from the repository's root."""

import os
import re
import subprocess
import sys

SOURCE = os.environ.get("CROWDIK_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def test_the_readme_python_block_runs_as_written():
    with open(os.path.join(SOURCE, "README.md"), encoding="utf-8") as f:
        readme = f.read()
    section = readme.split("\n## Python\n", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 1
    done = subprocess.run([sys.executable, "-c", blocks[0]], cwd=SOURCE, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip(), "the block prints what it solved"
