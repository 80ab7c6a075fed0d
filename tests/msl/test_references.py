"""Every example in examples/msl reproduces the Modelica Association reference within the 2e-3 tube."""
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "msl"))
import _runner  # noqa: E402

from vlvl.apps.validation import reference_root  # noqa: E402

FILES = _runner.example_files()


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_msl_reference(path):
    if not _runner.has_reference(path):
        pytest.skip(f"no reference for {path.stem} (neither vendored nor in {reference_root()})")
    comps, res, _ = _runner.run(path)
    bad = [f"{c.name}: {c.max_deviation:.2e} at t={c.t_worst:.4g}" for c in comps if not c.passed]
    assert comps, "no compared signals"
    assert not bad, "outside the tube: " + "; ".join(bad)
