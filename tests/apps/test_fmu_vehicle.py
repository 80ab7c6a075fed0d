"""Callisto (sloshing LOX/LH2 tanks on a free 6-DOF body) as a Co-Simulation FMU: the output bus is the
FMU's outputs (units, descriptions, ModelStructure) and reproduces model.simulate in fmpy and, where it
is installed, in a second importer (the Rust ``fmi-sim``)."""
import csv
import shutil
import subprocess

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

import vlvl  # noqa: E402
from vlvl.apps.output_bus import output_bus_names  # noqa: E402
from vlvl.core.codegen import compiler_available  # noqa: E402
from vlvl.vehicles import Callisto  # noqa: E402

INPUTS = {"Thrust": [300.0, -200.0, 40000.0], "beta1": 0.0, "beta2": 0.0, "deployCmd": 0.0,
          "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}
M_DRY = 2700.0   # dryBody.m set through the FMU input made of the parameter (default 2600 kg)


@pytest.fixture(scope="module")
def callisto_fmu(tmp_path_factory):
    if not compiler_available():
        pytest.skip("needs a C compiler")
    model = vlvl.compile(Callisto())
    path = tmp_path_factory.mktemp("callisto_fmu") / "callisto.fmu"
    model.export_fmu(str(path), fmi_version="2.0", kind="cs", stop_time=1.0, step_size=0.01,
                     parameters_as_inputs=["dryBody.m"])
    return model, path


def _input_signals(md, t=(0.0, 1.0)):
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    sig = np.zeros(len(t), dtype=[("time", float)] + [(n, float) for n in names])
    sig["time"] = t
    for n in names:
        if n == "dryBody.m":
            sig[n] = M_DRY
            continue
        v = INPUTS[n.split("[")[0]]
        sig[n] = v[int(n.split("[")[1][:-1]) - 1] if isinstance(v, list) else v
    return names, sig


@pytest.fixture(scope="module")
def reference(callisto_fmu):
    model, _ = callisto_fmu
    return model.simulate(t_end=1.0, dt_out=0.01, inputs=INPUTS, params={"dryBody.m": M_DRY})


@pytest.mark.slow
def test_callisto_cs_fmu_matches_simulate(callisto_fmu, reference):
    from fmpy.validation import validate_fmu
    model, path = callisto_fmu
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    _, sig = _input_signals(md)
    res = reference
    outs = ["body.r_0[1]", "body.r_0[3]", "body.v_0[3]", "tanksAssembly.tank[2].pendulum1.theta[1]",
            "tanksAssembly.tank[1].tables.m_liq"]
    r = fmpy.simulate_fmu(str(path), stop_time=1.0, output_interval=0.01, input=sig, output=outs,
                          relative_tolerance=1e-8)
    for o in outs:
        ref = np.interp(r["time"], res.t, res[o])
        scale = max(np.ptp(ref), np.max(np.abs(ref)))
        assert np.max(np.abs(r[o] - ref)) <= 1e-4 * scale, o     # measured: 3e-10 .. 2e-7 of the scale


@pytest.mark.slow
def test_callisto_fmu_outputs_are_the_output_bus_with_units(callisto_fmu, reference):
    model, path = callisto_fmu
    md = fmpy.read_model_description(str(path))
    outs = [v for v in md.modelVariables if v.causality == "output"]
    names = [v.name for v in outs]
    bus = output_bus_names(model)
    assert names == bus and len(names) == 103       # kinematics, mass, tanks and the legs totals (NoLegs: zero)
    for group in ("bus.kinematics.", "bus.mass.", "bus.tanks.", "bus.legs."):
        assert any(n.startswith(group) for n in names), group
    assert {"bus.mass.I[1]", "bus.tanks.theta1_norm[2,1]", "bus.kinematics.euler[2]"} <= set(names)
    for v in outs:
        assert v.unit, v.name
        assert v.description and not v.description.startswith("bus signal"), v.name
    assert md.modelVariables[[v.name for v in md.modelVariables].index("bus.kinematics.a[3]")].unit == "m/s2"
    # ModelStructure/Outputs lists exactly these, in order
    assert [u.variable.name for u in md.outputs] == names
    # the parameter made an input
    dm = [v for v in md.modelVariables if v.name == "dryBody.m"][0]
    assert (dm.causality, dm.variability, dm.unit) == ("input", "discrete", "kg")
    # every output agrees with model.simulate under the same inputs (dry mass 2700 kg via the input)
    _, sig = _input_signals(md)
    r = fmpy.simulate_fmu(str(path), stop_time=1.0, output_interval=0.01, input=sig, output=names,
                          relative_tolerance=1e-8)
    res = reference
    assert res["bus.mass.m"][0] == pytest.approx(M_DRY + 1400.0)
    refs = {n: np.interp(r["time"], res.t, res[n]) for n in names}
    # the error of a vector's element is measured against the vector's magnitude (a roll torque of
    # the liquid is noise next to its pitch and yaw torques)
    mag = {}
    for n, ref in refs.items():
        base = n.split("[")[0]
        mag[base] = max(mag.get(base, 1e-9), np.ptp(ref), np.max(np.abs(ref)))
    for n in names:
        err = np.max(np.abs(r[n] - refs[n])) / mag[n.split("[")[0]]
        assert err <= 1e-4, (n, err)       # measured: at most 2.4e-6 (bus.tanks.t_slosh[2])
    assert r["bus.mass.m"][0] == pytest.approx(M_DRY + 1400.0, rel=1e-9)


@pytest.mark.slow
def test_callisto_fmu_in_a_second_importer(callisto_fmu, reference, tmp_path):
    """The Rust ``fmi-sim`` (``cargo install fmi-sim``), where installed, agrees with model.simulate."""
    exe = shutil.which("fmi-sim")
    if exe is None:
        pytest.skip("fmi-sim is not installed (cargo install fmi-sim)")
    model, path = callisto_fmu
    md = fmpy.read_model_description(str(path))
    names, sig = _input_signals(md)
    inp = tmp_path / "inputs.csv"
    with open(inp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + names)
        for row in sig:
            w.writerow([repr(float(x)) for x in row])
    out = tmp_path / "out.csv"
    proc = subprocess.run([exe, "--model", str(path), "-i", str(inp), "-o", str(out), "co-simulation"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header = [h.strip().strip('"') for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:] if r], dtype=float)
    t = data[:, header.index("time")]
    assert t[-1] == pytest.approx(1.0)
    res = reference
    checked = 0
    for n in ("bus.kinematics.r_0[3]", "bus.kinematics.v_0[1]", "bus.mass.m", "bus.mass.I[1]",
              "bus.tanks.theta1_norm[2,1]"):
        if n not in header:
            continue
        ref = np.interp(t, res.t, res[n])
        scale = max(np.ptp(ref), np.max(np.abs(ref)), 1e-9)
        assert np.max(np.abs(data[:, header.index(n)] - ref)) <= 1e-3 * scale, n
        checked += 1
    assert checked >= 3, header[:10]


@pytest.mark.slow
@pytest.mark.skipif(not compiler_available(), reason="needs a C compiler")
def test_multibody_pendulum_cs_fmu_matches_simulate(tmp_path):
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "msl"))
    import _runner
    mod = _runner.load_example(_runner.HERE / "Modelica.Mechanics.MultiBody.Examples.Elementary.Pendulum.py")
    model = vlvl.compile(mod.build())
    path = tmp_path / "pendulum.fmu"
    model.export_fmu(str(path), kind="cs")
    res = model.simulate(t_end=5.0, dt_out=0.01)
    r = fmpy.simulate_fmu(str(path), stop_time=5.0, output_interval=0.01, output=["rev.phi", "rev.w"],
                          relative_tolerance=1e-8)
    for o in ("rev.phi", "rev.w"):
        ref = np.interp(r["time"], res.t, res[o])
        assert np.max(np.abs(r[o] - ref)) <= 1e-4 * np.ptp(ref), o
