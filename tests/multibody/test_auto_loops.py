"""Closed kinematic loops cut by the compiler (vlvl.core.loops): no CutJoint, no ``dependent`` marks.

References:
* the loaded planar four-bar of ``test_loop_assemblies`` built from four plain revolute joints, against
  the same independent Lagrangian solution (circle intersections, scipy DOP853 at rtol 1e-11) that checks
  the analytic JointRRR;
* the spatial four-bar (MSL Fourbar1 geometry) against the hand-cut version (CutJoint and six marks);
* invariants: the cut's position and orientation constraints, energy of an undamped loop.
"""
import math
import sys
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import vlvl
import vlvl as vl
from vlvl.mechanics import rotational as rot
from vlvl.multibody import (Body, BodyBox, BodyCylinder, Fixed, FixedTranslation, Prismatic, Revolute,
                            World)

sys.path.insert(0, str(Path(__file__).resolve().parent))
from test_invariants import Fourbar1Cut, energy  # noqa: E402
from test_loop_assemblies import (COUPLER, COUPLER_BODY, CRANK, C_TORSION, PHI_REL0, PIVOT, RC, ROCKER,  # noqa: E402
                                  ROCKER_BODY, TIP_MASS, _fourbar_lagrangian, _pendulum_like_reference)

TOL = dict(rtol=1e-9, atol=1e-11)


class RevoluteFourbar(vl.Component):
    """The loaded four-bar of test_loop_assemblies.LoadedFourbar, with the JointRRR replaced by three
    plain revolute joints and two rods: crank -> revA (coupler) -> revM (middle, tip mass) -> rocker
    -> revB (axis flange with the torsion spring) -> pivot fixed in the world. Nothing is marked."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.crank = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.5, fixed=True), w=vl.Start(3.0, fixed=True))
        self.crankBody = Body(**CRANK)
        self.tip = FixedTranslation(r=[RC, 0.0, 0.0])
        self.revA = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Guess(0.6))
        self.coupler = Body(**COUPLER_BODY)
        self.rod1 = FixedTranslation(r=COUPLER)
        self.revM = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Guess(-1.5))
        self.tipMass = Body(**TIP_MASS)
        self.rod2 = FixedTranslation(r=[-v for v in ROCKER])
        self.rocker = Body(**ROCKER_BODY)
        self.pivot = Fixed(r=PIVOT)
        self.revB = Revolute(n=[0.0, 0.0, 1.0], useAxisFlange=True, phi=vl.Guess(0.9))
        self.spring = rot.Spring(c=C_TORSION, phi_rel0=PHI_REL0)
        self.connect(self.world.frame_b, self.crank.frame_a)
        self.connect(self.crank.frame_b, self.crankBody.frame_a, self.tip.frame_a)
        self.connect(self.tip.frame_b, self.revA.frame_a)
        self.connect(self.revA.frame_b, self.coupler.frame_a, self.rod1.frame_a)
        self.connect(self.rod1.frame_b, self.revM.frame_a, self.tipMass.frame_a)
        self.connect(self.revM.frame_b, self.rod2.frame_a)
        self.connect(self.rod2.frame_b, self.rocker.frame_a, self.revB.frame_b)
        self.connect(self.pivot.frame_b, self.revB.frame_a)
        self.connect(self.revB.support, self.spring.flange_a)
        self.connect(self.revB.axis, self.spring.flange_b)


@pytest.fixture(scope="module")
def revolute_fourbar():
    root = RevoluteFourbar()
    model = vlvl.compile(root)
    res = model.simulate(t_end=2.0, dt_out=0.002, **TOL)
    return root, model, res


def test_fourbar_of_revolutes_is_cut_automatically(revolute_fourbar):
    _, model, _ = revolute_fourbar
    loops = model.flat.loops
    assert len(loops) == 1
    lp = loops[0]
    # the planar loop keeps the three in-plane constraints; the crank (fixed starts) stays the state
    assert lp["constraints"] == ["x", "y", "phi_z"]
    assert lp["redundant"] == ["z", "phi_x", "phi_y"]
    assert lp["independent"] == ["crank.phi"]
    assert sorted(lp["dependent"]) == ["revA.phi", "revB.phi", "revM.phi"]
    assert model.states() == ["crank.phi", "crank.w"]
    assert not model.reduced.index_reduced          # closed with exact derivatives: an index-1 DAE
    text = model.summary()
    assert "kinematic loops (1)" in text and "loopCut1" in text and "dependent: " in text


def test_fourbar_of_revolutes_matches_lagrangian(revolute_fourbar):
    _, _, res = revolute_fourbar
    q, points, V, phi = _fourbar_lagrangian(+1.0)
    th, thd, E = _pendulum_like_reference(q, points, V, 0.5, 3.0, res.t)
    assert np.ptp(res["crank.phi"]) > 1.0
    assert np.max(np.abs(res["crank.phi"] - th)) < 1e-6
    assert np.max(np.abs(res["crank.w"] - thd)) < 1e-5
    # the rocker angle is the revolute at the pivot (the spring's angle)
    phi_fun = ca.Function("phi", [q], [phi])
    phi_ref = np.array([float(phi_fun(v)) for v in th])
    assert np.max(np.abs(res["revB.phi"] - phi_ref)) < 1e-6
    assert np.max(np.abs(res["spring.tau"] - C_TORSION * (res["revB.phi"] - PHI_REL0))) < 1e-9
    Et = np.array([0.5 * float(E(a)[0]) * w ** 2 + float(E(a)[1]) for a, w in zip(res["crank.phi"], res["crank.w"])])
    assert np.ptp(Et) / np.max(np.abs(Et)) < 1e-7


def test_fourbar_of_revolutes_closes(revolute_fourbar):
    _, model, res = revolute_fourbar
    a, b = model.flat.loops[0]["cut"]
    assert np.max(np.abs(res[f"{a}.r_0"] - res[f"{b}.r_0"])) < 1e-10
    Ra, Rb = res[f"{a}.R"], res[f"{b}.R"]
    assert max(np.max(np.abs(Rb[k] @ Ra[k].T - np.eye(3))) for k in range(len(res.t))) < 1e-10
    # the out-of-plane reactions of the redundant rows are zero, the in-plane ones carry the loop
    f_c, t_c = res["loopCut1.f_c"], res["loopCut1.t_c"]
    assert np.max(np.abs(f_c[:, 2])) == 0.0 and np.max(np.abs(t_c[:, :2])) == 0.0
    assert np.max(np.abs(f_c[:, :2])) > 1.0


class Fourbar1Auto(vl.Component):
    """The spatial four-bar of test_invariants.Fourbar1Cut without the CutJoint and the six marks."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.j2 = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Guess(-0.2))
        self.b0 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.b3 = BodyCylinder(r=[-1.0, 0.3, 0.1], diameter=0.05)
        self.rev = Revolute(n=[0.0, 1.0, 0.0])
        self.rev1 = Revolute(n=[0.0, 0.0, 1.0])
        self.connect(self.world.frame_b, self.j1.frame_a, self.b0.frame_a)
        self.connect(self.b0.frame_b, self.j2.frame_a)
        self.connect(self.j2.frame_b, self.b2.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.b2.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.rev1.frame_a)
        self.connect(self.rev1.frame_b, self.b3.frame_a)
        self.close_b1_b3()

    def close_b1_b3(self):
        """Three torque-free revolutes (x, y, z) from b1 to b3."""
        self.j3 = Revolute(n=[1.0, 0.0, 0.0])
        self.j4 = Revolute(n=[0.0, 1.0, 0.0])
        self.j5 = Revolute(n=[0.0, 0.0, 1.0])
        self.connect(self.b1.frame_b, self.j3.frame_a)
        self.connect(self.j3.frame_b, self.j4.frame_a)
        self.connect(self.j4.frame_b, self.j5.frame_a)
        self.connect(self.j5.frame_b, self.b3.frame_b)


def test_spatial_fourbar_cut_automatically_matches_hand_cut():
    root = Fourbar1Auto()
    model = vlvl.compile(root)
    lp = model.flat.loops[0]
    assert lp["constraints"] == ["x", "y", "z", "phi_x", "phi_y", "phi_z"] and lp["redundant"] == []
    assert lp["independent"] == ["j1.phi"] and len(lp["dependent"]) == 6
    assert model.states() == ["j1.phi", "j1.w"] and not model.reduced.index_reduced
    kw = dict(t_end=2.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    res = model.simulate(**kw)
    ref = vlvl.compile(Fourbar1Cut()).simulate(**kw)
    assert np.max(np.abs(res["j1.phi"] - ref["j1.phi"])) < 1e-7
    assert np.max(np.abs(res["j2.s"] - ref["j2.s"])) < 1e-7
    E = energy(res, root)
    assert np.max(np.abs(E - E[0])) / abs(E[0]) < 1e-7


class PlanarFourbar(vl.Component):
    """Undamped crank-rocker of four revolutes and three boxes; ``ground_z`` lifts the pivot out of plane."""

    def __init__(self, ground=(0.5, 0.0, 0.0), marks=(), **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[0, 0, 1], phi=vl.Start(1.0, fixed=True), w=vl.Start(3.0, fixed=True),
                           dependent="j1" in marks)
        self.crank = BodyBox(r=[0.2, 0, 0], width=0.02)
        self.j2 = Revolute(n=[0, 0, 1], dependent="j2" in marks)
        self.coupler = BodyBox(r=[0.6, 0, 0], width=0.02)
        self.j3 = Revolute(n=[0, 0, 1], dependent="j3" in marks)
        self.rocker = BodyBox(r=[0.5, 0, 0], width=0.02)
        self.j4 = Revolute(n=[0, 0, 1], dependent="j4" in marks)
        self.ground = FixedTranslation(r=list(ground))
        self.connect(self.world.frame_b, self.j1.frame_a, self.ground.frame_a)
        self.connect(self.j1.frame_b, self.crank.frame_a)
        self.connect(self.crank.frame_b, self.j2.frame_a)
        self.connect(self.j2.frame_b, self.coupler.frame_a)
        self.connect(self.coupler.frame_b, self.j3.frame_a)
        self.connect(self.j3.frame_b, self.rocker.frame_a)
        self.connect(self.rocker.frame_b, self.j4.frame_a)
        self.connect(self.j4.frame_b, self.ground.frame_b)


def _closed_angles(phi1, a=0.2, b=0.6, c=0.5, d=0.5):
    """Absolute link angles of the crank-rocker (elbow chosen by the starting guesses 0, 0, 0)."""
    pa = np.array([a * math.cos(phi1), a * math.sin(phi1)])
    P = np.array([d, 0.0])
    dv = P - pa
    L = np.linalg.norm(dv)
    x = (b * b - c * c + L * L) / (2 * L)
    h = math.sqrt(b * b - x * x)
    ex = dv / L
    ey = np.array([-ex[1], ex[0]])
    return pa, P, x, h, ex, ey


def test_planar_fourbar_energy_and_closure():
    root = PlanarFourbar()
    model = vlvl.compile(root)
    res = model.simulate(t_end=3.0, dt_out=0.005, rtol=1e-10, atol=1e-12)
    E = energy(res, root)
    assert np.max(np.abs(E - E[0])) / abs(E[0]) < 1e-7
    # the coupler tip and the rocker tip meet, and the joint angles sum to a closed polygon (2 pi k)
    assert np.max(np.abs(res["j4.frame_b.r_0"] - res["ground.frame_b.r_0"])) < 1e-10
    total = res["j1.phi"] + res["j2.phi"] + res["j3.phi"] + res["j4.phi"]
    assert np.max(np.abs(total - total[0])) < 1e-9
    assert abs(math.remainder(total[0], 2 * math.pi)) < 1e-9
    # the coupler-rocker joint lies on both circles
    pm = res["j3.frame_a.r_0"][:, :2]
    pa = res["j2.frame_a.r_0"][:, :2]
    assert np.max(np.abs(np.linalg.norm(pm - pa, axis=1) - 0.6)) < 1e-10
    assert np.max(np.abs(np.linalg.norm(pm - [0.5, 0.0], axis=1) - 0.5)) < 1e-10


def test_user_marks_are_honoured():
    model = vlvl.compile(PlanarFourbar(marks=("j4",)))
    lp = model.flat.loops[0]
    assert "j4.phi" in lp["dependent"] and lp["independent"] == ["j1.phi"]


def test_too_many_marks_is_a_clear_error():
    with pytest.raises(vlvl.StructuralError, match=r"loopCut1 .*4 coordinates are marked dependent"):
        vlvl.compile(PlanarFourbar(marks=("j1", "j2", "j3", "j4")))


def test_loop_out_of_plane_is_a_clear_error():
    with pytest.raises(vlvl.StructuralError, match=r"cannot close: the constraint\(s\) loopCut1.z = "):
        vlvl.compile(PlanarFourbar(ground=(0.5, 0.0, 0.05)))


def test_loop_that_cannot_close_is_a_clear_error():
    with pytest.raises(vlvl.StructuralError, match=r"cannot be closed at the start.*fixed starts: j1.phi"):
        vlvl.compile(PlanarFourbar(ground=(2.0, 0.0, 0.0)))


class TwoFourbars(vl.Component):
    """Two independent loops in one model (each four-bar brings its own world)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.left = PlanarFourbar()
        self.right = PlanarFourbar(ground=(0.45, 0.0, 0.0))


def test_two_loops_are_cut_separately():
    model = vlvl.compile(TwoFourbars())
    loops = model.flat.loops
    assert [lp["name"] for lp in loops] == ["loopCut1", "loopCut2"]
    assert [lp["independent"] for lp in loops] == [["left.j1.phi"], ["right.j1.phi"]]
    assert sorted(model.states()) == ["left.j1.phi", "left.j1.w", "right.j1.phi", "right.j1.w"]
    res = model.simulate(t_end=0.5, dt_out=0.01, rtol=1e-9, atol=1e-11)
    for side in ("left", "right"):
        gap = res[f"{side}.j4.frame_b.r_0"] - res[f"{side}.ground.frame_b.r_0"]
        assert np.max(np.abs(gap)) < 1e-10


def test_loop_without_root_is_a_clear_error():
    class Floating(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()       # present, but the loop is not attached to it
            self.j1 = Revolute(n=[0, 0, 1])
            self.j2 = Revolute(n=[0, 0, 1])
            self.a = BodyBox(r=[0.2, 0, 0], width=0.02)
            self.connect(self.j1.frame_b, self.a.frame_a, self.j2.frame_a)
            self.connect(self.j2.frame_b, self.j1.frame_a)
    with pytest.raises(vlvl.ConnectError, match=r"kinematic loop without a root: .*j1.*j2"):
        vlvl.compile(Floating())


def test_tree_models_have_no_loops():
    from test_invariants import UndampedDoublePendulum
    model = vlvl.compile(UndampedDoublePendulum())
    assert model.flat.loops == [] and "kinematic loops" not in model.summary()


class SphericalLoop(Fourbar1Auto):
    """Fourbar1 with its three torque-free revolutes at b1 replaced by a Spherical joint (quaternion states)."""

    def close_b1_b3(self):
        from vlvl.multibody import Spherical
        self.sph = Spherical()
        self.connect(self.b1.frame_b, self.sph.frame_a)
        self.connect(self.sph.frame_b, self.b3.frame_b)


def test_loop_through_quaternion_joint_asks_for_a_hand_cut():
    with pytest.raises(vlvl.StructuralError, match=r"loopCut1 .*cannot be made dependent \(sph\.Q\[1\].*CutJoint"):
        vlvl.compile(SphericalLoop())
