"""Physical invariants of multibody systems: energy, angular momentum, loop constraints, quaternion norm."""
import sys
from pathlib import Path

import numpy as np
import pytest

import vlvl
from ._models import (ROD_LENGTH, Fourbar1Cut, FreeBodyTwoPendula, TumblingBody, UndampedDoublePendulum,
                      energy)

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "examples" / "msl"))
import _runner  # noqa: E402

TOL = dict(rtol=1e-8, atol=1e-10)


def _run(cls, t_end, **kw):
    root = cls()
    model = vlvl.compile(root)
    res = model.simulate(t_end=t_end, dt_out=0.01, **{**TOL, **kw})
    return root, model, res


def _rel_drift(E):
    return float(np.max(np.abs(E - E[0])) / abs(E[0]))


def test_energy_double_pendulum_spatial():
    root, model, res = _run(UndampedDoublePendulum, 10.0)
    assert not model.reduced.index_reduced          # a tree is index 1: no differentiation
    assert _rel_drift(energy(res, root)) < 1e-6


def test_energy_free_body_with_two_pendula():
    root, model, res = _run(FreeBodyTwoPendula, 10.0)
    assert _rel_drift(energy(res, root)) < 1e-6
    Q = res["freeMotion.Q"]
    assert np.max(np.abs(np.sum(Q ** 2, axis=1) - 1.0)) < 1e-8


def test_energy_and_cut_constraint_of_spatial_loop():
    root, model, res = _run(Fourbar1Cut, 2.0)
    assert [model.reduced.unknowns[j].name for j in model.reduced.states()] == ["j1.phi", "j1.w"]
    assert _rel_drift(energy(res, root)) < 1e-6
    dr = res["cut.frame_b.r_0"] - res["cut.frame_a.r_0"]
    assert np.max(np.abs(dr)) < 1e-8
    Ra, Rb = res["cut.frame_a.R"], res["cut.frame_b.R"]
    assert max(np.max(np.abs(Rb[k] @ Ra[k].T - np.eye(3))) for k in range(len(res.t))) < 1e-8


def test_dzhanibekov_angular_momentum_and_quaternion_norm():
    root, model, res = _run(TumblingBody, 10.0)
    I = np.diag([1.0, 2.0, 3.0])
    R, w = res["body.frame_a.R"], res["body.w_a"]
    H = np.array([R[k].T @ I @ w[k] for k in range(len(res.t))])
    assert np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0]) < 1e-6
    assert np.min(w[:, 1]) < -1.5 and np.max(w[:, 1]) > 1.5     # it tumbles (flips about the intermediate axis)
    Q = res["body.Q"]
    assert np.max(np.abs(np.sum(Q ** 2, axis=1) - 1.0)) < 1e-8
    assert _rel_drift(energy(res, root, g=0.0)) < 1e-6


def test_fourbar2_rod_constraint_residual():
    mod = _runner.load_example(ROOT / "examples/msl/Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar2.py")
    model = vlvl.compile(mod.build())
    res = model.simulate(t_end=5.0, dt_out=0.01, **TOL)
    L = np.linalg.norm(res["universalSpherical.rRod_0"], axis=1)
    assert np.max(np.abs(L - ROD_LENGTH)) < 1e-8
    assert not model.reduced.index_reduced


@pytest.mark.parametrize("name", ["Fourbar2", "Fourbar_analytic"])
def test_fourbar_variants_agree(name):
    path = ROOT / f"examples/msl/Modelica.Mechanics.MultiBody.Examples.Loops.{name}.py"
    res = vlvl.compile(_runner.load_example(path).build()).simulate(t_end=2.0, dt_out=0.01, **TOL)
    ref = vlvl.compile(_runner.load_example(ROOT / "examples/msl/Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar2.py")
                       .build()).simulate(t_end=2.0, dt_out=0.01, **TOL) if name != "Fourbar2" else res
    assert np.max(np.abs(res["j1.phi"] - ref["j1.phi"])) < 1e-5
