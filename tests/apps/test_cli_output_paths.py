"""Unwritable output paths on the command line: one ``vlvl: error:`` line, exit status 1, no traceback."""
import pytest

from vlvl.apps.cli import main


def _one_line_error(capsys):
    err = capsys.readouterr().err.strip().splitlines()
    assert err and err[-1].startswith("vlvl: error: ")
    assert not any("Traceback" in ln for ln in err)
    return err[-1]


@pytest.mark.parametrize("where", ["is_a_file", "below_a_file"])
def test_run_out_not_writable(tmp_path, capsys, where):
    blocker = tmp_path / "taken"
    blocker.write_text("x")
    out = blocker if where == "is_a_file" else blocker / "sub"
    assert main(["run", "oscillator", "--out", str(out), "--no-plots"]) == 1
    line = _one_line_error(capsys)
    assert "output folder" in line and str(blocker) in line


def test_export_fmu_path_not_writable(tmp_path, capsys):
    target = tmp_path / "missing" / "model.fmu"
    assert main(["export-fmu", "oscillator", str(target)]) == 1
    line = _one_line_error(capsys)
    assert "cannot write the FMU" in line and str(target.parent) in line
    assert main(["export-fmu", "oscillator", str(tmp_path)]) == 1       # a directory
    assert "is a directory" in _one_line_error(capsys)
