"""Shared pytest configuration.

* Makes the repository importable without installation.
* ``DATA``: the vendored reference data (``tests/data/refdata``, synced by ``scripts/sync_refdata.py``);
  no test reads anything outside the repository.
* ``VLVL_CODEGEN=0`` unless set: ``vl.compile`` builds C in the background by default where a
  compiler exists; the suite compiles hundreds of models on two cores, so it keeps the CasADi
  virtual machine unless a test asks for codegen (tests/core/test_codegen.py tests the default).
* The longest test modules are collected first (``LONG_MODULES``; with ``--dist loadscope
  --no-loadscope-reorder`` the workers take modules in collection order), so that they start at
  once instead of last, when the other worker has nothing left to run.
* Under ``CI=true`` (set by ``.ci/run``) or ``VLVL_STRICT_REFERENCES=1`` a skipped MSL reference test
  (``tests/msl/``) is reported as a failure: the validation must never silently disappear.
"""
import os
import sys
from pathlib import Path

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

os.environ.setdefault("VLVL_CODEGEN", "0")

DATA = Path(ROOT) / "tests" / "data" / "refdata"
MSL_TESTS = Path(ROOT) / "tests" / "msl"


#: Modules measured to take a minute or more (``--durations``, 2 workers), longest first.
LONG_MODULES = ("tests/vehicles/test_touchdown.py", "tests/tvc/test_combinations.py",
                "tests/vehicles/test_tipover.py", "tests/tvc/test_mpt.py",
                "tests/apps/test_fmu_vehicle.py", "tests/electrical/test_machine_losses.py",
                "tests/vehicles/test_touchdown_rest.py", "tests/msl/test_references.py",
                "tests/apps/test_fmu.py")


def pytest_collection_modifyitems(session, config, items):
    def rank(item):
        path = item.nodeid.split("::", 1)[0]
        return LONG_MODULES.index(path) if path in LONG_MODULES else len(LONG_MODULES)
    items.sort(key=rank)          # stable: the order inside a module and among the others is kept


def strict_references() -> bool:
    """True when a skipped MSL reference test must fail the run."""
    flags = (os.environ.get("CI", ""), os.environ.get("VLVL_STRICT_REFERENCES", ""))
    return any(f.strip().lower() in ("1", "true", "yes") for f in flags)


def _is_msl_reference(item) -> bool:
    try:
        return Path(str(item.path)).resolve().is_relative_to(MSL_TESTS)
    except (AttributeError, ValueError):
        return "tests/msl/" in item.nodeid


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    outcome = yield
    report = outcome.get_result()
    if report.skipped and strict_references() and _is_msl_reference(item):
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        report.outcome = "failed"
        report.longrepr = (f"MSL reference test skipped under CI ({reason}); the validation must run: "
                           f"vendor the reference with scripts/sync_refdata.py")
