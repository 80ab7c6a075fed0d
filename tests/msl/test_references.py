"""Every example in examples/msl reproduces the Modelica Association reference within the 2e-3 tube.

The references are read from the vendored copy ``tests/data/refdata/msl/`` (see
``scripts/sync_refdata.py``): every example ``examples/msl/<Model>.py`` is compared with the folder
``<Model>/`` there, so a new reference needs only its folder and its example. A missing folder is a
failure, never a skip; under ``CI=true`` any skipped test of this package fails the run
(``tests/conftest.py``).
"""
import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "msl"))
import _runner  # noqa: E402

from vlvl.apps.validation import load_reference, reference_root  # noqa: E402

FILES = _runner.example_files()
VENDORED = ROOT / "tests" / "data" / "refdata" / "msl"


def test_references_are_vendored():
    """The references come from the repository, and every example has its reference folder there."""
    assert reference_root().resolve() == VENDORED.resolve() or "VLVL_REFDATA" in os.environ
    missing = [p.stem for p in FILES if not (VENDORED / p.stem).is_dir()]
    assert not missing, f"examples without a vendored reference: {missing} (run scripts/sync_refdata.py)"
    for folder in sorted(p for p in VENDORED.iterdir() if p.is_dir()):
        ref = load_reference(folder.name, VENDORED)      # every folder there is a readable reference
        assert ref.t.size > 10 and ref.compared, folder.name
        assert set(ref.compared) <= set(ref.signals), folder.name


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_msl_reference(path):
    comps, res, _ = _runner.run(path)
    bad = [f"{c.name}: {c.max_deviation:.2e} at t={c.t_worst:.4g}" for c in comps if not c.passed]
    assert comps, "no compared signals"
    assert not bad, "outside the tube: " + "; ".join(bad)
