"""Physical invariants of multibody systems: energy, angular momentum, loop constraints, quaternion norm.

The models used here (and by test_parts_joints) are defined at the top of this module.
"""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import vlvl
import vlvl as vl
from vlvl.multibody import (Body, BodyBox, BodyCylinder, CutJoint, FixedTranslation, FreeMotion, Prismatic,
                            Revolute, World)
from vlvl.multibody.parts import Body as _Body


def bodies(root):
    return [c for c in root.walk() if isinstance(c, _Body)]


def energy(res, root, g=9.80665, n=(0.0, -1.0, 0.0)):
    """Kinetic plus potential energy of every Body of ``root`` along the result."""
    g0 = g * np.asarray(n, float)
    E = np.zeros(len(res.t))
    for b in bodies(root):
        p = b.path
        P = res.params
        m = P[f"{p}.m"]
        rc = np.array([P[f"{p}.r_CM[{i}]"] for i in (1, 2, 3)])
        I = np.array([[P[f"{p}.I_11"], P[f"{p}.I_21"], P[f"{p}.I_31"]],
                      [P[f"{p}.I_21"], P[f"{p}.I_22"], P[f"{p}.I_32"]],
                      [P[f"{p}.I_31"], P[f"{p}.I_32"], P[f"{p}.I_33"]]])
        R = res[f"{p}.frame_a.R"]
        r0 = res[f"{p}.frame_a.r_0"]
        v0 = res[f"{p}.v_0"]
        w = res[f"{p}.w_a"]
        for k in range(len(res.t)):
            vcm = v0[k] + R[k].T @ np.cross(w[k], rc)
            rcm = r0[k] + R[k].T @ rc
            E[k] += 0.5 * m * vcm @ vcm + 0.5 * w[k] @ I @ w[k] - m * g0 @ rcm
    return E


class UndampedDoublePendulum(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.revolute1 = Revolute(phi=vl.Start(0.3, fixed=True), w=vl.Start(0.0, fixed=True))
        self.boxBody1 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.revolute2 = Revolute(n=[0.0, 1.0, 1.0], phi=vl.Start(0.5, fixed=True), w=vl.Start(1.0, fixed=True))
        self.boxBody2 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.connect(self.world.frame_b, self.revolute1.frame_a)
        self.connect(self.revolute1.frame_b, self.boxBody1.frame_a)
        self.connect(self.boxBody1.frame_b, self.revolute2.frame_a)
        self.connect(self.revolute2.frame_b, self.boxBody2.frame_a)


class TumblingBody(vl.Component):
    """Torque-free asymmetric body spinning near its intermediate axis (no gravity)."""

    def __init__(self, mode="ode", **kw):
        super().__init__(**kw)
        self.world = World(g=0.0)
        self.body = Body(m=2.0, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=2.0, I_33=3.0, free=True,
                         w_0_start=[1e-3, 2.0, 1e-3], angles_start=[0.1, 0.2, 0.3], quaternions=mode)


class FreeBodyTwoPendula(vl.Component):
    """A free body (FreeMotion from the world, quaternion states) carrying two pendula on revolute joints."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.freeMotion = FreeMotion(r_rel_a_start=[0.0, 1.0, 0.0], v_rel_a_start=[0.5, 3.0, 0.2],
                                     w_rel_a_start=[0.3, -0.2, 1.0])
        self.body = Body(m=5.0, r_CM=[0.0, 0.0, 0.0], I_11=0.2, I_22=0.3, I_33=0.4)
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.4, fixed=True), w=vl.Start(0.0, fixed=True))
        self.rev2 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(-0.3, fixed=True), w=vl.Start(0.5, fixed=True))
        self.arm1 = FixedTranslation(r=[0.2, 0.0, 0.0])
        self.arm2 = FixedTranslation(r=[-0.2, 0.0, 0.0])
        self.pend1 = BodyCylinder(r=[0.0, -0.5, 0.0], diameter=0.04)
        self.pend2 = BodyCylinder(r=[0.0, -0.4, 0.1], diameter=0.04)
        self.connect(self.world.frame_b, self.freeMotion.frame_a)
        self.connect(self.freeMotion.frame_b, self.body.frame_a, self.arm1.frame_a, self.arm2.frame_a)
        self.connect(self.arm1.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.pend1.frame_a)
        self.connect(self.arm2.frame_b, self.rev2.frame_a)
        self.connect(self.rev2.frame_b, self.pend2.frame_a)


class Fourbar1Cut(vl.Component):
    """Spatial four-bar loop (MSL Fourbar1 geometry, with a massive coupler b3) closed by a CutJoint.

    Six coordinates (j2, rev, rev1, j3, j4, j5) are dependent; j1 is the only state.
    """

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.j2 = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(-0.2, fixed=False), dependent=True)
        self.b0 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.b3 = BodyCylinder(r=[-1.0, 0.3, 0.1], diameter=0.05)
        self.rev = Revolute(n=[0.0, 1.0, 0.0], dependent=True)
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0], dependent=True)
        self.j3 = Revolute(n=[1.0, 0.0, 0.0], dependent=True)
        self.j4 = Revolute(n=[0.0, 1.0, 0.0], dependent=True)
        self.j5 = Revolute(n=[0.0, 0.0, 1.0], dependent=True)
        self.cut = CutJoint()
        self.connect(self.world.frame_b, self.j1.frame_a, self.b0.frame_a)
        self.connect(self.b0.frame_b, self.j2.frame_a)
        self.connect(self.j2.frame_b, self.b2.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.b2.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.b3.frame_a)
        self.connect(self.b1.frame_b, self.j3.frame_a)
        self.connect(self.j3.frame_b, self.j4.frame_a)
        self.connect(self.j4.frame_b, self.j5.frame_a)
        self.connect(self.j5.frame_b, self.cut.frame_a)
        self.connect(self.cut.frame_b, self.b3.frame_b)


ROD_LENGTH = math.sqrt(1.1)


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
    assert np.max(np.abs(np.sum(Q ** 2, axis=1) - 1.0)) < 1e-6


def test_energy_and_cut_constraint_of_spatial_loop():
    root, model, res = _run(Fourbar1Cut, 2.0)
    assert [model.reduced.unknowns[j].name for j in model.reduced.states()] == ["j1.phi", "j1.w"]
    assert _rel_drift(energy(res, root)) < 1e-6
    dr = res["cut.frame_b.r_0"] - res["cut.frame_a.r_0"]
    assert np.max(np.abs(dr)) < 1e-8
    Ra, Rb = res["cut.frame_a.R"], res["cut.frame_b.R"]
    assert max(np.max(np.abs(Rb[k] @ Ra[k].T - np.eye(3))) for k in range(len(res.t))) < 1e-8


@pytest.mark.parametrize("mode, qtol", [("ode", 1e-6), ("constraint", 1e-8)])
def test_dzhanibekov_angular_momentum_and_quaternion_norm(mode, qtol):
    root = TumblingBody(mode=mode)
    model = vlvl.compile(root)
    res = model.simulate(t_end=10.0, dt_out=0.01, **TOL)
    assert model.reduced.index_reduced == (mode == "constraint")
    I = np.diag([1.0, 2.0, 3.0])
    R, w = res["body.frame_a.R"], res["body.w_a"]
    H = np.array([R[k].T @ I @ w[k] for k in range(len(res.t))])
    assert np.max(np.linalg.norm(H - H[0], axis=1)) / np.linalg.norm(H[0]) < 1e-6
    assert np.min(w[:, 1]) < -1.5 and np.max(w[:, 1]) > 1.5     # it tumbles (flips about the intermediate axis)
    Q = res["body.Q"]
    # "ode": |Q| is an invariant up to the integration error (stabilized), R is orthogonal by construction
    assert np.max(np.abs(np.sum(Q ** 2, axis=1) - 1.0)) < qtol
    assert max(np.max(np.abs(R[k] @ R[k].T - np.eye(3))) for k in range(len(res.t))) < (1e-12 if mode == "ode" else 1e-7)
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


class CrankSlider(vl.Component):
    """Crank (revolute + box) driving a slider through a JointRRP assembly (analytic loop solution)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        from vlvl.multibody import Fixed, JointRRP
        self.world = World()
        self.crank = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.3, fixed=True), w=vl.Start(20.0, fixed=True))
        self.arm = BodyBox(r=[0.2, 0.0, 0.0], width=0.04)
        self.rail = Fixed(r=[1.2, 0.0, 0.0])
        self.jointRRP = JointRRP(rRod1_ia=[0.6, 0.0, 0.0], rRod2_ib=[0.0, 0.0, 0.0])
        self.slider = Body(m=1.0, r_CM=[0.0, 0.0, 0.0])
        self.pin = Body(m=0.5, r_CM=[0.0, 0.0, 0.0])
        self.connect(self.world.frame_b, self.crank.frame_a)
        self.connect(self.crank.frame_b, self.arm.frame_a)
        self.connect(self.arm.frame_b, self.jointRRP.frame_a)
        self.connect(self.rail.frame_b, self.jointRRP.frame_b)
        self.connect(self.jointRRP.frame_ib, self.slider.frame_a)
        self.connect(self.jointRRP.frame_im, self.pin.frame_a)


def test_energy_and_geometry_of_analytic_crank_slider():
    root, model, res = _run(CrankSlider, 5.0)
    assert [model.reduced.unknowns[j].name for j in model.reduced.states()] == ["crank.phi", "crank.w"]
    assert _rel_drift(energy(res, root)) < 1e-6
    assert np.max(res["crank.phi"]) > 2 * np.pi          # the crank turns round
    rod = res["jointRRP.frame_im.r_0"] - res["jointRRP.frame_a.r_0"]
    assert np.max(np.abs(np.linalg.norm(rod, axis=1) - 0.6)) < 1e-12
    assert np.max(np.abs(res["jointRRP.frame_ib.r_0"][:, 1])) < 1e-12      # the slider stays on its rail


def test_energy_of_fourbar2():
    mod = _runner.load_example(ROOT / "examples/msl/Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar2.py")
    root = mod.build()
    res = vlvl.compile(root).simulate(t_end=5.0, dt_out=0.01, **TOL)
    assert _rel_drift(energy(res, root)) < 1e-6


class Fourbar1SphericalCut(vl.Component):
    """The mechanism of Fourbar1Cut with the three torque-free revolutes at b1 replaced by a spherical cut."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.j2 = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(-0.2, fixed=False), dependent=True)
        self.b0 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.b3 = BodyCylinder(r=[-1.0, 0.3, 0.1], diameter=0.05)
        self.rev = Revolute(n=[0.0, 1.0, 0.0], dependent=True)
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0], dependent=True)
        self.cut = CutJoint(orientation=False)
        self.connect(self.world.frame_b, self.j1.frame_a, self.b0.frame_a)
        self.connect(self.b0.frame_b, self.j2.frame_a)
        self.connect(self.j2.frame_b, self.b2.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.b2.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.b3.frame_a)
        self.connect(self.b1.frame_b, self.cut.frame_a)
        self.connect(self.cut.frame_b, self.b3.frame_b)


def test_spherical_cut_equals_three_revolutes_and_full_cut():
    _, m1, r1 = _run(Fourbar1Cut, 2.0)
    root, m2, r2 = _run(Fourbar1SphericalCut, 2.0)
    assert len(m2.reduced.equations) < len(m1.reduced.equations)
    assert np.max(np.abs(r1["j1.phi"] - r2["j1.phi"])) < 1e-6
    assert np.max(np.abs(r2["cut.frame_b.r_0"] - r2["cut.frame_a.r_0"])) < 1e-8
    assert _rel_drift(energy(r2, root)) < 1e-6
