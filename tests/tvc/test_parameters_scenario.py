"""Bench parameters against the vendored Vega P80 data; the ema-step scenario through the CLI."""
import csv
import math

import numpy as np
import pytest

from vlvl.apps.cli import main
from vlvl.apps.scenarios import Registry
from vlvl.tvc.parameters import PROVENANCE, EmaBenchParameters

from ..conftest import DATA

CSV = DATA / "ema" / "vega_p80_tvc_ema_parameters.csv"


def refdata():
    with open(CSV, newline="") as fh:
        return {row["quantity"]: row for row in csv.DictReader(fh)}


def test_public_values_match_the_vendored_refdata():
    ref, d = refdata(), EmaBenchParameters()
    deg = math.pi / 180
    expected = {
        "J_engine": float(ref["nozzle_inertia_J"]["value"]),
        "K_flexseal": float(ref["flexseal_stiffness_K"]["value"]) / deg,
        "D_flexseal": float(ref["flexseal_viscous_damping"]["value"]) / deg,
        "L_arm": float(ref["lever_arm_nominal"]["value"]),
        "J_rotor": float(ref["motor_inertia_J_mot"]["value"]),
        "p": float(ref["roller_screw_pitch"]["value"]) * 1e-3,
        "F_max": float(ref["max_actuator_force_F_load"]["value"]) * 1e3,
        "v_max": float(ref["max_actuator_speed"]["value"]),
        "zeta": 0.7, "omega_n": 2.9 / 0.072,        # "closed loop modelled as 2nd order xi=0.7 w0=2.9/0.072"
    }
    assert "xi=0.7 w0=2.9/0.072" in ref["dynamic_requirement_step"]["value"]
    for name, value in expected.items():
        assert PROVENANCE[name][0] == "public"
        assert getattr(d, name) == pytest.approx(value, rel=1e-12), name
    assert float(ref["flexseal_stiffness_K_SI"]["value"]) == pytest.approx(d.K_flexseal, rel=1e-3)
    public = {k for k, v in PROVENANCE.items() if v[0] == "public"}
    assert public == set(expected)
    assert all(v[0] in ("public", "paper", "assumed") and v[2] for v in PROVENANCE.values())


def test_bench_stays_within_the_public_actuator_limits():
    from .bench import run
    res = run(mpt="MptBasic", pde="PdeL2")
    d = EmaBenchParameters()
    assert np.max(np.abs(res["bus.F"])) < d.F_max
    assert np.max(np.abs(res["bus.v"])) < d.v_max


def test_ema_step_scenario_writes_its_outputs(tmp_path):
    assert "ema-step" in Registry().scenario_names()
    rc = main(["run", "ema-step", "--out", str(tmp_path), "--t-end", "0.1"])
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert "ema-step.mcap" in names and "ema-step.csv" in names
    assert sum(n.endswith(".png") for n in names) == 5
    with open(tmp_path / "ema-step.csv", newline="") as fh:
        header = next(csv.reader(fh))
    for sig in ("bus.x_ref", "bus.x", "bus.x_load", "bus.tau_em", "bus.i_q", "bus.F", "bus.w_m", "bus.tau_cmd"):
        assert sig in header
