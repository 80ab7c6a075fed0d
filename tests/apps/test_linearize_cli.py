"""`vlvl linearize`: trim preset, .mat export and plots; clear errors."""
import numpy as np
import scipy.io

from vlvl.apps.cli import main
from vlvl.apps.scenarios import Registry

from ..core.test_linearize import ForcedMSD


class PresetMSD(ForcedMSD):
    def trim_presets(self):
        return {"hold": {"free": ["mass.s", "f"], "targets": {"mass.s": 0.02}}}


def test_linearize_command_writes_mat_and_plots(tmp_path, capsys):
    reg = Registry(models={"msd": PresetMSD})
    out = tmp_path / "lin.mat"
    code = main(["linearize", "msd", "--trim", "hold", "--inputs", "f", "--outputs", "mass.s", "--out", str(out),
                 "--plots"], registry=reg)
    assert code == 0
    text = capsys.readouterr().out
    assert "f = 2" in text          # c * s = 100 N/m * 0.02 m
    data = scipy.io.loadmat(out)
    np.testing.assert_allclose(data["A"], [[0, 1], [-50, -1.5]], rtol=1e-12)
    assert abs(data["u0"].ravel()[0] - 2.0) < 1e-12
    assert (tmp_path / "lin_poles.png").stat().st_size > 1000
    assert (tmp_path / "lin_bode.png").stat().st_size > 1000


def test_linearize_command_errors(tmp_path, capsys):
    reg = Registry(models={"msd": PresetMSD})
    assert main(["linearize", "msd", "--trim", "nosuch", "--out", str(tmp_path / "a.mat")], registry=reg) == 1
    assert "nosuch" in capsys.readouterr().err
    assert main(["linearize", "msd", "--out", str(tmp_path / "no" / "a.mat")], registry=reg) == 1
    assert "does not exist" in capsys.readouterr().err
    assert main(["linearize", "msd", "--inputs", "zz", "--out", str(tmp_path / "a.mat")], registry=reg) == 1
    assert "zz" in capsys.readouterr().err
