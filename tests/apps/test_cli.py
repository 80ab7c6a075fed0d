"""The ``vlvl`` command line, run in-process through ``main([...])``."""
import csv
import os
import subprocess
import sys

import numpy as np
import pytest
from mcap.reader import make_reader

import vlvl as vl
from vlvl.apps.cli import main
from vlvl.apps.scenarios import Registry, Scenario

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def read_csv(path):
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    header, data = rows[0], np.array(rows[1:], dtype=float)
    return {name: data[:, k] for k, name in enumerate(header)}


@pytest.fixture(scope="module")
def bouncing_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("bouncing")
    rc = main(["run", "bouncing-mass", "--out", str(out)])
    return rc, out


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"vlvl {vl.__version__}"


def test_help_in_process(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    for cmd in ("scenarios", "run", "info", "export-fmu"):
        assert cmd in out


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2


def test_scenarios_lists_name_and_description(capsys):
    assert main(["scenarios"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    names = [ln.split()[0] for ln in lines]
    assert "bouncing-mass" in names and "oscillator" in names
    assert all(len(ln.split(None, 1)) == 2 for ln in lines)   # every name has a description


def test_run_bouncing_mass_writes_everything(bouncing_run, capsys):
    rc, out = bouncing_run
    assert rc == 0
    csv_path, mcap_path = out / "bouncing-mass.csv", out / "bouncing-mass.mcap"
    assert csv_path.is_file() and mcap_path.is_file()
    data = read_csv(csv_path)
    assert "time" in data and "h" in data
    assert data["time"][0] == 0.0 and data["time"][-1] == pytest.approx(3.0)
    n_rows = len(data["time"])
    with open(mcap_path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None and summary.chunk_indexes
        n_channels = len(summary.channels)
        assert n_channels >= 1
        msgs = list(reader.iter_messages())
        assert len(msgs) == n_rows * n_channels
        assert summary.statistics.message_count == len(msgs)
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert meta["run"]["vlvl_version"] == vl.__version__
    assert meta["run"]["model"] == "BouncingMass"
    assert meta["run"]["scenario"] == "bouncing-mass"
    assert "steps" in meta["solver_stats"] and meta["parameters"]["e"] == "0.8"
    pngs = sorted(out.glob("bouncing-mass_*.png"))
    assert pngs and all(p.stat().st_size > 1000 for p in pngs)
    assert pngs[0].read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_run_prints_folder_and_summary(tmp_path, capsys):
    assert main(["run", "oscillator", "--out", str(tmp_path), "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert str(tmp_path.resolve()) in out
    assert "real-time factor" in out and "events" in out and "wall" in out
    assert not list(tmp_path.glob("*.png"))


def test_set_changes_the_result(tmp_path):
    # with e = 0.5 the impacts accumulate at t = 3 sqrt(2/g) = 1.3546 s (Zeno): stop before
    args = ["run", "bouncing-mass", "--no-plots", "--t-end", "1.2"]
    assert main(args + ["--out", str(tmp_path / "a")]) == 0
    assert main(args + ["--out", str(tmp_path / "b"), "--set", "e=0.5"]) == 0
    t_impact = np.sqrt(2 * 1.0 / 9.81)
    for sub, e in (("a", 0.8), ("b", 0.5)):
        d = read_csv(tmp_path / sub / "bouncing-mass.csv")
        after = d["time"] > t_impact + 1e-6
        assert d["h"][after].max() == pytest.approx(e ** 2, abs=1e-3)   # first bounce height e^2 h0


def test_t_end_and_dt(tmp_path):
    assert main(["run", "oscillator", "--out", str(tmp_path), "--t-end", "1", "--dt", "0.1", "--no-plots"]) == 0
    d = read_csv(tmp_path / "oscillator.csv")
    np.testing.assert_allclose(d["time"], np.linspace(0, 1, 11), atol=1e-12)
    assert d["mass.s"][0] == pytest.approx(0.1)


def test_default_output_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "oscillator", "--no-plots", "--t-end", "0.5"]) == 0
    assert (tmp_path / "out" / "oscillator" / "oscillator.csv").is_file()
    assert (tmp_path / "out" / "oscillator" / "oscillator.mcap").is_file()


def test_unknown_scenario_exits_2_with_known_names(tmp_path, capsys):
    assert main(["run", "no-such-scenario", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "no-such-scenario" in err and "bouncing-mass" in err and "oscillator" in err


def test_bad_set_path_names_the_path(tmp_path, capsys):
    rc = main(["run", "oscillator", "--out", str(tmp_path), "--set", "spring.k=3"])
    assert rc != 0
    err = capsys.readouterr().err
    assert "spring.k" in err and "spring.c" in err
    assert len(err.strip().splitlines()) == 1


def test_bad_set_value_is_a_usage_error(tmp_path, capsys):
    assert main(["run", "oscillator", "--out", str(tmp_path), "--set", "spring.c=stiff"]) == 2
    assert "spring.c" in capsys.readouterr().err


def test_parameter_out_of_bounds_is_an_error(tmp_path, capsys):
    assert main(["run", "bouncing-mass", "--out", str(tmp_path), "--set", "e=1.5"]) == 1
    assert "'e'" in capsys.readouterr().err


def test_info_oscillator(capsys):
    assert main(["info", "oscillator"]) == 0
    out = capsys.readouterr().out
    assert "Model Oscillator" in out
    assert "states (2):" in out and "mass.s [m]" in out
    assert "spring.c = 40 N/m" in out
    for section in ("events (0):", "inputs (0):", "outputs (0):", "parameters (6):"):
        assert section in out


def test_info_lists_events(capsys):
    assert main(["info", "bouncing-mass"]) == 0
    out = capsys.readouterr().out
    assert "events (2):" in out and "h < 0" in out


def test_unknown_model_exits_2(capsys):
    assert main(["info", "nope"]) == 2
    assert "oscillator" in capsys.readouterr().err
    assert main(["export-fmu", "nope", "x.fmu"]) == 2


def test_export_fmu(tmp_path, capsys):
    target = tmp_path / "osc.fmu"
    rc = main(["export-fmu", "oscillator", str(target), "--fmi", "2.0", "--kind", "cs"])
    if rc == 0:                      # once FMU export exists
        assert target.is_file()
    else:
        assert "not implemented" in capsys.readouterr().err


def test_export_fmu_rejects_bad_options(tmp_path):
    assert main(["export-fmu", "oscillator", str(tmp_path / "x.fmu"), "--fmi", "1.0"]) == 2
    assert main(["export-fmu", "oscillator", str(tmp_path / "x.fmu"), "--kind", "xx"]) == 2


def test_simulation_failure_writes_partial_result(tmp_path, capsys):
    # e = 0.5: impacts accumulate at t = 1.3546 s, before t_end = 3 s -> ZenoError
    rc = main(["run", "bouncing-mass", "--out", str(tmp_path), "--set", "e=0.5"])
    assert rc == 1
    err = capsys.readouterr().err
    assert "partial result" in err and "Zeno" in err
    err_lines = [ln for ln in err.splitlines() if ln.startswith("vlvl: error:")]
    assert len(err_lines) == 1
    d = read_csv(tmp_path / "bouncing-mass.csv")
    assert d["time"][-1] == pytest.approx(3 * np.sqrt(2 / 9.81), abs=1e-3)
    with open(tmp_path / "bouncing-mass.mcap", "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        assert len(list(reader.iter_messages())) == len(d["time"])
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert meta["run"]["partial"] == "True"
    assert not list(tmp_path.glob("*.png"))


class _Decay(vl.Component):
    """x' = -x, x(0) = 1."""

    x = vl.Variable(1.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), -self.x)


def test_custom_registry_and_missing_plot_signal(tmp_path, capsys):
    reg = Registry(scenarios={"decay": lambda: Scenario("decay", "exponential decay", _Decay, t_end=1.0,
                                                        dt_out=0.1, plots=[("x", ["x", "nope"])])},
                   models={"decay": _Decay})
    assert main(["run", "decay", "--out", str(tmp_path)], registry=reg) == 0
    assert "'nope' is not recorded" in capsys.readouterr().err
    d = read_csv(tmp_path / "decay.csv")
    assert d["x"][-1] == pytest.approx(np.exp(-1.0), rel=1e-6)
    assert (tmp_path / "decay_1.png").stat().st_size > 1000
    assert main(["scenarios"], registry=reg) == 0
    assert "decay" in capsys.readouterr().out
    assert main(["info", "decay"], registry=reg) == 0


def test_module_help_in_subprocess(tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = ROOT + os.pathsep + env.get("PYTHONPATH", "")
    proc = subprocess.run([sys.executable, "-m", "vlvl.apps.cli", "--help"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "usage: vlvl" in proc.stdout
    assert "RuntimeWarning" not in proc.stderr


def test_true_intervals_for_shading():
    import numpy as np
    from vlvl.apps.cli import _true_intervals
    t = np.linspace(0.0, 10.0, 11)
    flag = (t >= 3) & (t < 6) | (t >= 9)
    assert _true_intervals(t, flag) == [(3.0, 6.0), (9.0, 10.0)]
