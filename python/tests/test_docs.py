"""The worked example of docs/PYTHON.md runs as written (the block after the marker
"<!-- worked example: python/tests/test_docs.py runs this block -->"), and the README's Python
snippet too."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

MARKER = "<!-- worked example: python/tests/test_docs.py runs this block -->"


def block_after(text: str, marker: str) -> str:
    start = text.index(marker)
    m = re.compile(r"```python\n(.*?)```", re.S).search(text, start)
    assert m, f"no python block after {marker!r}"
    return m.group(1)


def run_python(code: str, cwd) -> str:
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_worked_example_runs_and_writes_its_figure(tmp_path):
    code = block_after((SOURCE_DIR / "docs" / "PYTHON.md").read_text(), MARKER)
    out = run_python(code, tmp_path)
    assert (tmp_path / "attitude_error.png").stat().st_size > 10000
    # What the page says the example prints.
    for name in ("spl2", "spl6", "MEKF"):
        assert re.search(rf"^{name}: MADE\(100 s\) = \d+\.\d+ deg", out, re.M), out


def test_readme_python_snippet_runs(tmp_path):
    readme = (SOURCE_DIR / "README.md").read_text()
    code = block_after(readme, "<!-- python/tests/test_docs.py runs this block -->")
    out = run_python(code, tmp_path)
    assert "(1000000, 4)" in out
