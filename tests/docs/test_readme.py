"""The README's example runs and gives the physics it claims."""
import os
import re

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_readme_example_runs():
    text = open(os.path.join(ROOT, "README.md")).read()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no python example"
    ns = {}
    exec(compile(blocks[0], "README.md", "exec"), ns)   # noqa: S102 - our own documentation
    res = ns["res"]
    # underdamped oscillator with c = 200 N/m, m = 2 kg, d = 1 N.s/m released from 0.1 m
    wn, z = np.sqrt(100.0), 1.0 / (2 * np.sqrt(200.0 * 2.0))
    wd = wn * np.sqrt(1 - z * z)
    ref = 0.1 * np.exp(-z * wn * res.t) * (np.cos(wd * res.t) + z * wn / wd * np.sin(wd * res.t))
    assert np.max(np.abs(res["mass.s"] - ref)) < 1e-6


def test_quick_start_has_exactly_two_commands():
    text = open(os.path.join(ROOT, "README.md")).read()
    quick = text.split("## Quick start", 1)[1].split("##", 1)[0]
    block = re.findall(r"```bash\n(.*?)```", quick, flags=re.S)[0]
    lines = [ln for ln in block.strip().splitlines() if ln.strip()]
    assert len(lines) == 2 and "pip install" in lines[0] and "pytest" in lines[1]
