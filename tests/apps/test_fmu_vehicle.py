"""Callisto (sloshing LOX/LH2 tanks on a free 6-DOF body) as a Co-Simulation FMU reproduces model.simulate."""
import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")

import vlvl  # noqa: E402
from vlvl.core.codegen import compiler_available  # noqa: E402
from vlvl.vehicles import Callisto  # noqa: E402

INPUTS = {"Thrust": [300.0, -200.0, 40000.0], "beta1": 0.0, "beta2": 0.0, "deployCmd": 0.0,
          "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}


@pytest.mark.slow
@pytest.mark.skipif(not compiler_available(), reason="needs a C compiler")
def test_callisto_cs_fmu_matches_simulate(tmp_path):
    from fmpy.validation import validate_fmu
    model = vlvl.compile(Callisto())
    path = tmp_path / "callisto.fmu"
    model.export_fmu(str(path), fmi_version="2.0", kind="cs")
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    sig = np.zeros(2, dtype=[("time", float)] + [(n, float) for n in names])
    sig["time"] = [0.0, 1.0]
    for n in names:
        v = INPUTS[n.split("[")[0]]
        sig[n] = v[int(n.split("[")[1][:-1]) - 1] if isinstance(v, list) else v
    res = model.simulate(t_end=1.0, dt_out=0.01, inputs={k: v for k, v in INPUTS.items()
                                                         if any(n.split("[")[0] == k for n in names)})
    outs = ["body.r_0[1]", "body.r_0[3]", "body.v_0[3]", "tanksAssembly.tank[2].pendulum1.theta[1]",
            "tanksAssembly.tank[1].tables.m_liq"]
    r = fmpy.simulate_fmu(str(path), stop_time=1.0, output_interval=0.01, input=sig, output=outs,
                          relative_tolerance=1e-8)
    for o in outs:
        ref = np.interp(r["time"], res.t, res[o])
        scale = max(np.ptp(ref), np.max(np.abs(ref)))
        assert np.max(np.abs(r[o] - ref)) <= 1e-4 * scale, o     # measured: 3e-10 .. 2e-7 of the scale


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
