"""The CLI on users' own models and scenarios: ``file.py:Name``, entry points of installed packages,
``--help`` listing the names, and the export-fmu options."""
import csv
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from vlvl.apps.cli import main
from vlvl.apps.scenarios import Registry

USER_FILE = '''
import vlvl as vl
from vlvl.apps.scenarios import Scenario
from helper_rate import RATE          # a neighbour module of the file


class Decay(vl.Component):
    """x' = -k x, x(0) = 1."""

    k = vl.Parameter(RATE, unit="1/s")
    x = vl.Variable(1.0, fixed=True, unit="m", description="decaying quantity")
    y = vl.RealOutput(unit="m", description="x as an output")

    def equations(self):
        self.eq(self.der(self.x), -self.k * self.x)
        self.eq(self.y, self.x)


def fast_decay():
    return Decay(k=2.0)


def decay_scenario():
    return Scenario("user-decay", "x' = -x from 1", Decay, t_end=1.5, dt_out=0.05, plots=[("x", ["x"])])
'''


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {h: np.array([float(r[k]) for r in rows[1:]]) for k, h in enumerate(rows[0])}


@pytest.fixture()
def user_file(tmp_path):
    (tmp_path / "helper_rate.py").write_text("RATE = 1.0\n")
    f = tmp_path / "my_models.py"
    f.write_text(USER_FILE)
    return f


def test_run_a_scenario_from_a_file(user_file, tmp_path):
    out = tmp_path / "out"
    assert main(["run", f"{user_file}:decay_scenario", "--out", str(out)]) == 0
    d = read_csv(out / "user-decay.csv")
    assert d["time"][-1] == pytest.approx(1.5)
    assert d["y"][-1] == pytest.approx(np.exp(-1.5), rel=1e-6)    # the CSV holds the declared output
    assert (out / "user-decay.mcap").stat().st_size > 0
    assert (out / "user-decay_1.png").is_file()


def test_run_a_model_class_or_factory_from_a_file(user_file, tmp_path):
    assert main(["run", f"{user_file}:Decay", "--t-end", "2", "--out", str(tmp_path / "a"), "--no-plots"]) == 0
    assert read_csv(tmp_path / "a" / "Decay.csv")["y"][-1] == pytest.approx(np.exp(-2.0), rel=1e-6)
    assert main(["run", f"{user_file}:fast_decay", "--t-end", "1", "--out", str(tmp_path / "b"), "--no-plots"]) == 0
    assert read_csv(tmp_path / "b" / "fast_decay.csv")["y"][-1] == pytest.approx(np.exp(-2.0), rel=1e-6)


def test_info_from_a_file(user_file, capsys):
    assert main(["info", f"{user_file}:Decay"]) == 0
    out = capsys.readouterr().out
    assert "Model Decay" in out and "x [m]" in out and "k = 1 1/s" in out


def test_unknown_name_or_file_is_a_usage_error_with_the_choices(user_file, capsys):
    assert main(["info", f"{user_file}:Nope"]) == 2
    err = capsys.readouterr().err
    assert "defines no 'Nope'" in err and "Decay" in err and "decay_scenario" in err
    assert main(["run", f"{user_file.parent / 'missing.py'}:Decay"]) == 2
    assert "no such file" in capsys.readouterr().err


def test_export_fmu_from_a_file_with_experiment_and_outputs(user_file, tmp_path, capsys):
    from vlvl.core.codegen import compiler_available
    if not compiler_available():
        pytest.skip("needs a C compiler")
    fmu = tmp_path / "decay.fmu"
    rc = main(["export-fmu", f"{user_file}:Decay", str(fmu), "--stop-time", "2", "--tolerance", "1e-7",
               "--step-size", "0.01", "--output", "x", "--parameter-input", "k"])
    assert rc == 0, capsys.readouterr().err
    assert "1 inputs, 1 outputs" in capsys.readouterr().out
    md = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    de = md.find("DefaultExperiment")
    assert (float(de.get("stopTime")), float(de.get("tolerance")), float(de.get("stepSize"))) == (2.0, 1e-7, 0.01)
    caus = {v.get("name"): v.get("causality") for v in md.iter("ScalarVariable")}
    assert caus["x"] == "output" and caus["y"] == "local" and caus["k"] == "input"
    # default outputs: the declared output y (the model has no bus)
    rc = main(["export-fmu", f"{user_file}:Decay", str(fmu)])
    md = ET.fromstring(zipfile.ZipFile(fmu).read("modelDescription.xml"))
    assert [v.get("name") for v in md.iter("ScalarVariable") if v.get("causality") == "output"] == ["y"]
    # the FMU runs: k made an input, set to 3
    import fmpy
    sig = np.array([(0.0, 3.0), (2.0, 3.0)], dtype=[("time", float), ("k", float)])
    main(["export-fmu", f"{user_file}:Decay", str(fmu), "--stop-time", "2", "--parameter-input", "k"])
    r = fmpy.simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.01, input=sig, output=["y"])
    assert r["y"][-1] == pytest.approx(np.exp(-3.0), rel=1e-4)


def test_export_fmu_bad_pattern_names_it(user_file, tmp_path, capsys):
    assert main(["export-fmu", f"{user_file}:Decay", str(tmp_path / "d.fmu"), "--output", "xx"]) == 1
    assert "FMU output pattern 'xx' matches nothing" in capsys.readouterr().err


def test_fmi_3_is_not_offered_and_the_message_names_the_flag(tmp_path, capsys):
    assert main(["export-fmu", "oscillator", str(tmp_path / "x.fmu"), "--fmi", "3.0"]) == 2
    err = capsys.readouterr().err
    assert "--fmi" in err and "FMI 3.0 export is not implemented" in err and "fmi_version" not in err


def test_help_lists_the_names(capsys):
    assert main(["export-fmu", "--help"]) == 0
    out = capsys.readouterr().out
    assert "callisto" in out and "generic-vehicle" in out and "--stop-time" in out and "--output" in out
    assert main(["run", "--help"]) == 0
    assert "callisto-slosh" in capsys.readouterr().out
    assert main(["models"]) == 0
    assert "callisto" in capsys.readouterr().out.split()


@pytest.fixture()
def installed_package(tmp_path, monkeypatch):
    """A package 'vlvl_ep_demo' installed on sys.path with vlvl entry points."""
    pkg = tmp_path / "site" / "vlvl_ep_demo"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text(textwrap.dedent('''
        import vlvl as vl
        from vlvl.apps.scenarios import Scenario

        class Growth(vl.Component):
            x = vl.Variable(1.0, fixed=True)
            def equations(self):
                self.eq(self.der(self.x), 0.5 * self.x)

        def growth_scenario():
            return Scenario("ep-growth", "x' = x/2", Growth, t_end=2.0, dt_out=0.1)

        SCENARIOS = {"ep-growth": growth_scenario}
    '''))
    dist = tmp_path / "site" / "vlvl_ep_demo-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: vlvl-ep-demo\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[vlvl.models]\nep-growth = vlvl_ep_demo:Growth\n\n"
                                           "[vlvl.scenarios]\nall = vlvl_ep_demo:SCENARIOS\n")
    monkeypatch.syspath_prepend(str(tmp_path / "site"))
    yield
    sys.modules.pop("vlvl_ep_demo", None)


def test_entry_points_register_models_and_scenarios(installed_package, tmp_path, capsys):
    reg = Registry()
    assert "ep-growth" in reg.model_names() and "ep-growth" in reg.scenario_names()
    assert "callisto" in reg.model_names()                      # the built-ins stay
    assert main(["scenarios"]) == 0
    assert "ep-growth" in capsys.readouterr().out
    assert main(["run", "ep-growth", "--out", str(tmp_path), "--no-plots"]) == 0
    assert read_csv(tmp_path / "ep-growth.csv")["x"][-1] == pytest.approx(np.e, rel=1e-6)
    assert main(["info", "ep-growth"]) == 0
    # the registry can be told to ignore installed packages
    assert "ep-growth" not in Registry(entry_points=False).model_names()


def test_a_broken_entry_point_is_named(tmp_path, monkeypatch, capsys):
    dist = tmp_path / "vlvl_broken-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: vlvl-broken\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[vlvl.models]\nbroken = no_such_module_xyz:Thing\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert main(["models"]) == 1
    assert "entry point 'broken = no_such_module_xyz:Thing'" in capsys.readouterr().err


RAMP_FILE = '''
import vlvl as vl


class Ramp(vl.Component):
    """x' = 1 from 0, declared valid for x <= 0.5."""

    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), 1.0)
        self.valid_range("x", hi=0.5, message="beyond the calibrated span")
'''


def test_run_reports_a_validity_excursion_on_one_line(tmp_path, capsys):
    path = tmp_path / "ramp_model.py"
    path.write_text(RAMP_FILE)
    rc = main(["run", f"{path}:Ramp", "--t-end", "1", "--out", str(tmp_path / "out"), "--no-plots"])
    assert rc == 0
    err = capsys.readouterr().err
    lines = [ln for ln in err.splitlines() if ln.startswith("vlvl: warning:")]
    assert len(lines) == 1
    assert "(root) outside its validity from t = 0.5" in lines[0] and "beyond the calibrated span" in lines[0]
    assert "ValidityWarning" not in err                   # the Python warning is folded into that line
