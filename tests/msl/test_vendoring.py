"""The vendoring mechanism: sync script drift detection, and a skipped MSL reference failing under CI."""
import importlib.util
import shutil
from pathlib import Path

import pytest

pytest_plugins = ["pytester"]

ROOT = Path(__file__).resolve().parents[2]


def _sync_module():
    spec = importlib.util.spec_from_file_location("sync_refdata", ROOT / "scripts" / "sync_refdata.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_sync_copies_any_folder_and_check_reports_drift(tmp_path, capsys):
    sync = _sync_module()
    src, dst = tmp_path / "shared", tmp_path / "vendored"
    (src / "msl" / "Some.New.Model").mkdir(parents=True)
    (src / "msl" / "Some.New.Model" / "Model.csv").write_text('"time","x"\n0,1\n')
    (src / "slosh").mkdir()
    (src / "slosh" / "table.csv").write_text("a,b\n1,2\n")
    (src / "README.md").write_text("licence notes\n")
    assert sync.main(["--source", str(src), "--dest", str(dst), "--check"]) == 1
    assert sync.main(["--source", str(src), "--dest", str(dst)]) == 0
    assert (dst / "msl" / "Some.New.Model" / "Model.csv").read_text() == '"time","x"\n0,1\n'
    assert (dst / "SOURCE_README.md").read_text() == "licence notes\n"
    assert "BSD-3-Clause" in (dst / "README.md").read_text()
    capsys.readouterr()
    assert sync.main(["--source", str(src), "--dest", str(dst), "--check"]) == 0
    (src / "slosh" / "table.csv").write_text("a,b\n1,3\n")          # upstream change
    (dst / "msl" / "local_only.txt").write_text("x")                # vendored-only file
    assert sync.main(["--source", str(src), "--dest", str(dst), "--check"]) == 1
    out = capsys.readouterr().out
    assert "changed: slosh/table.csv" in out and "only in vendored copy: msl/local_only.txt" in out
    assert sync.main(["--source", str(src), "--dest", str(dst), "--prune"]) == 0
    assert sync.main(["--source", str(src), "--dest", str(dst), "--check"]) == 0


def test_vendored_copy_has_the_licence_notes():
    readme = (ROOT / "tests" / "data" / "refdata" / "README.md").read_text()
    assert "BSD-3-Clause" in readme and "BSD-2-Clause" in readme and "MAP-LIB_ReferenceResults" in readme
    assert (ROOT / "tests" / "data" / "refdata" / "SOURCE_README.md").is_file()


@pytest.mark.parametrize("ci, expect_failed", [("true", 1), ("", 0)])
def test_skipped_msl_reference_fails_under_ci(pytester, monkeypatch, ci, expect_failed):
    monkeypatch.setenv("CI", ci)
    monkeypatch.delenv("VLVL_STRICT_REFERENCES", raising=False)
    tests = pytester.path / "tests"
    (tests / "msl").mkdir(parents=True)
    shutil.copyfile(ROOT / "tests" / "conftest.py", tests / "conftest.py")
    (tests / "msl" / "test_ref.py").write_text(
        "import pytest\n\n@pytest.mark.skip(reason='reference missing')\ndef test_ref():\n    pass\n")
    (tests / "test_other.py").write_text(
        "import pytest\n\n@pytest.mark.skip(reason='optional tool')\ndef test_tool():\n    pass\n")
    res = pytester.runpytest_subprocess("-p", "no:cacheprovider", str(tests))
    outcomes = res.parseoutcomes()
    assert outcomes.get("failed", 0) + outcomes.get("errors", 0) == expect_failed
    assert outcomes.get("skipped", 0) == 2 - expect_failed     # other skips stay skips
