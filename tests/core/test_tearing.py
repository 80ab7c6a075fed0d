"""Tearing of algebraic loops (``vl.compile(..., tearing=True)``): same solutions, fewer implicit unknowns."""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.core.causalize import causalize
from vlvl.multibody import BodyShape, Revolute, World


def test_linear_loop_is_torn_to_one_unknown():
    """z1 = 2 z2 + x, z2 = z3 - 1, 3 z3 + z1 = x: one loop of three; one tear variable solves it."""
    x = ca.SX.sym("x")
    z = [ca.SX.sym(f"z{i}") for i in (1, 2, 3)]
    res = [z[0] - 2 * z[1] - x, z[1] - z[2] + 1, 3 * z[2] + z[0] - x]
    plain = causalize(res, z, set())
    assert sorted(plain.remaining_z) == [0, 1, 2]
    torn = causalize(res, z, set(), tearing=True)
    assert len(torn.remaining_z) == 1 and len(torn.remaining_eq) == 1
    # the explicit solutions and the remaining residual in the tear variable reproduce the solution
    zt = z[torn.remaining_z[0]]
    expl = dict(torn.explicit)
    others = [k for k in range(3) if k != torn.remaining_z[0]]
    src = ca.vertcat(*[z[k] for k in others])
    dst = ca.vertcat(*[expl[k] for k in others])
    r = ca.substitute(res[torn.remaining_eq[0]], src, dst)
    assert not any(ca.depends_on(r, z[k]) for k in others)
    xv = 0.7
    sol = np.linalg.solve([[1, -2, 0], [0, 1, -1], [1, 0, 3]], [xv, -1, xv])
    f = ca.Function("r", [zt, x], [r, ca.jacobian(r, zt)])
    ztv = sol[torn.remaining_z[0]]
    rv, dr = f(ztv, xv)
    assert abs(float(rv)) < 1e-12 and abs(float(dr)) > 0.1     # a regular residual in the tear variable
    g = ca.Function("g", [zt, x], [dst])
    assert np.allclose(np.asarray(g(ztv, xv)).ravel(), sol[others], atol=1e-12)


def test_no_division_by_a_coefficient_that_is_zero_at_the_parameters():
    """a z1 + z2 = x, z1 - z2 = 0 with the parameter a = 0: z1 must not be solved from the first."""
    x, a = ca.SX.sym("x"), ca.SX.sym("a")
    z = [ca.SX.sym("z1"), ca.SX.sym("z2")]
    res = [a * z[0] + z[1] - x, z[0] - z[1]]
    torn = causalize(res, z, {"a"}, tearing=True, values={"a": 0.0})
    # whatever was torn, the reduced system must be finite and regular at a = 0
    expl = dict(torn.explicit)
    zr = [z[k] for k in torn.remaining_z]
    src = [z[k] for k in expl]
    rr = ca.vertcat(*[res[i] for i in torn.remaining_eq])
    if src:
        rr = ca.substitute(rr, ca.vertcat(*src), ca.vertcat(*[expl[k] for k in expl]))
    f = ca.Function("f", [ca.vertcat(*zr), x, a], [rr, ca.jacobian(rr, ca.vertcat(*zr))])
    r0, j0 = f(np.full(len(zr), 0.5), 1.0, 0.0)
    assert np.all(np.isfinite(np.asarray(r0))) and np.all(np.isfinite(np.asarray(j0)))
    assert abs(np.linalg.det(np.atleast_2d(np.asarray(j0)))) > 1e-9
    # with a = 2 the same structure may be torn through a (z1 = (x - z2) / a)
    assert len(causalize(res, z, {"a"}, tearing=True, values={"a": 2.0}).remaining_z) == 1


class Chain(vl.Component):
    """Three planar links (Revolute + BodyShape), rods along x: the zero r and r_CM components are
    parameters whose value 0 must not become a pivot of the tearing."""

    def __init__(self, n=3, **kw):
        super().__init__(**kw)
        self.world = World()
        prev = self.world.frame_b
        for i in range(n):
            j = Revolute(phi=vl.Start(-np.pi / 2 + (0.3 if i == 0 else 0.1), fixed=True),
                         w=vl.Start(0.0, fixed=True))
            b = BodyShape(r=[0.5, 0.0, 0.0], r_CM=[0.5, 0.0, 0.0], m=1.0, I_11=0.01, I_22=0.01, I_33=0.01)
            setattr(self, f"joint{i + 1}", j)
            setattr(self, f"link{i + 1}", b)
            self.connect(prev, j.frame_a)
            self.connect(j.frame_b, b.frame_a)
            prev = b.frame_b


@pytest.fixture(scope="module")
def chains():
    return vl.compile(Chain()), vl.compile(Chain(), tearing=True)


def test_torn_chain_matches_and_is_smaller(chains):
    plain, torn = chains
    zp = len(plain.partition_info(plain.default_dummies)["zrem"])
    zt = len(torn.partition_info(torn.default_dummies)["zrem"])
    assert zt <= zp // 3, (zp, zt)
    # the same solution: both at a tight tolerance
    tight = dict(rtol=1e-12, atol=1e-14)
    rp, rt = plain.simulate(2.0, 0.01, **tight), torn.simulate(2.0, 0.01, **tight)
    for i in (1, 2, 3):
        assert np.max(np.abs(rp[f"joint{i}.phi"] - rt[f"joint{i}.phi"])) < 1e-8
        # the eliminated unknowns (cut forces) are reconstructed alike
        assert np.max(np.abs(rp[f"link{i}.frame_a.f[1]"] - rt[f"link{i}.frame_a.f[1]"])) < 1e-6
    # at the default tolerance the torn model's error control is on the states only (its tear
    # variables are out of the error test): fewer steps, a global error still far below 1e-4
    r = torn.simulate(2.0, 0.01)
    assert r.stats["steps"] < plain.simulate(2.0, 0.01).stats["steps"]
    assert max(np.max(np.abs(r[f"joint{i}.phi"] - rp[f"joint{i}.phi"])) for i in (1, 2, 3)) < 2e-5


def test_torn_callisto_slosh_matches():
    from vlvl.apps.scenarios import get_scenario
    sc = get_scenario("callisto-slosh")
    kw = dict(t_end=2.0, dt_out=0.05, inputs=sc.inputs, params=dict(sc.params) or None)
    plain = vl.compile(sc.build())
    torn = vl.compile(sc.build(), tearing=True)
    assert len(torn.partition_info(torn.default_dummies)["zrem"]) < \
        len(plain.partition_info(plain.default_dummies)["zrem"]) / 3
    rp, rt = plain.simulate(**kw), torn.simulate(**kw)
    for n in ("vehicle.body.r_0[3]", "vehicle.body.v_0[1]", "vehicle.tanksAssembly.tank[2].pendulum1.theta[1]"):
        scale = max(1.0, float(np.max(np.abs(rp[n]))))
        assert np.max(np.abs(rp[n] - rt[n])) < 1e-6 * scale, n


def test_fmu_of_a_torn_model(chains, tmp_path):
    """The FMU's implicit algebraic system is the torn one; its CS run reproduces simulate."""
    import shutil
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.skip("needs a C compiler")
    fmpy = pytest.importorskip("fmpy")
    from vlvl.apps.fmu import export_fmu
    _plain, torn = chains
    path = export_fmu(torn, tmp_path / "chain_torn.fmu", kind="cs", stop_time=2.0)
    r = fmpy.simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["joint1.phi", "joint3.phi"],
                          relative_tolerance=1e-10)
    ref = torn.simulate(2.0, 0.01, rtol=1e-12, atol=1e-14)
    for n in ("joint1.phi", "joint3.phi"):
        assert np.max(np.abs(np.interp(ref.t, r["time"], r[n]) - ref[n])) < 1e-6
