"""The README's Python quick start, run verbatim: it prints the tip of the S1 cantilever and
writes its plot."""

import contextlib
import io
import re

import numpy as np

from conftest import SOURCE


def quick_start():
    text = (SOURCE / "README.md").read_text()
    block = re.search(r"<!-- python quick start -->\s*```python\n(.*?)```", text, re.S)
    assert block, "README.md has no python quick start block"
    return block.group(1)


def test_readme_quick_start_runs_as_written(tmp_path, monkeypatch):
    code = quick_start()
    assert len(code.strip().splitlines()) <= 11  # "a cantilever in ten lines" (plus a blank one)
    monkeypatch.chdir(tmp_path)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    printed = out.getvalue().split(None, 1)
    assert printed[0] == "converged"
    tip = np.array([float(v) for v in printed[1].strip(" []\n").split()])
    # 16 elements against the inextensible elastica (alpha = 3): within 1e-3, as the README says.
    assert np.abs(tip - [-0.2544201846, -0.6032534411]).max() < 1e-3
    assert (tmp_path / "cantilever.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
