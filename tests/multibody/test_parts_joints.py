"""Parts, joints, forces and sensors of vlvl.multibody against closed-form results."""
import math

import numpy as np
import pytest

import vlvl
import vlvl as vl
from vlvl.blocks import Constant, Ramp
from vlvl.multibody import (AbsolutePosition, AbsoluteVelocity, Body, BodyBox, BodyCylinder, CustomBody,
                            FixedRotation, FixedTranslation, Prismatic, RelativePosition, RelativeVelocity,
                            Revolute, Spherical, Universal, VectorConstant, World, WorldForce)
from vlvl.multibody.frames import axes_rotations, from_Q, to_Q_numeric

G = 9.80665
TOL = dict(rtol=1e-9, atol=1e-11)


def run(root, t_end=1.0, dt=0.01):
    model = vlvl.compile(root)
    return model, model.simulate(t_end=t_end, dt_out=dt, **TOL)


class OnJoint(vl.Component):
    def __init__(self, joint, body, **kw):
        super().__init__(**kw)
        self.world = World()
        self.joint = joint
        self.body = body
        self.connect(self.world.frame_b, self.joint.frame_a)
        self.connect(self.joint.frame_b, self.body.frame_a)


def test_box_and_cylinder_mass_properties():
    box = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
    assert box.mass == pytest.approx(7700 * 0.5 * 0.06 * 0.06)
    b = box.body
    assert b.parameter_value("I_22") == pytest.approx(box.mass * (0.5 ** 2 + 0.06 ** 2) / 12)
    assert b.parameter_value("r_CM")[0] == pytest.approx(0.25)
    cyl = BodyCylinder(r=[0.0, 0.5, 0.0], diameter=0.05)
    m = 7700 * math.pi * 0.025 ** 2 * 0.5
    assert cyl.mass == pytest.approx(m)
    # cylinder axis along y: I_22 is the polar moment
    assert cyl.body.parameter_value("I_22") == pytest.approx(m * 0.025 ** 2 / 2)
    assert cyl.body.parameter_value("I_11") == pytest.approx(m * (0.5 ** 2 + 3 * 0.025 ** 2) / 12)


def test_quaternion_helpers_roundtrip():
    R = np.array(vl.ca.DM(axes_rotations([1, 2, 3], [0.3, -1.2, 2.5])))
    Q = to_Q_numeric(R)
    assert np.allclose(np.array(vl.ca.DM(from_Q(Q))), R, atol=1e-14)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-14)


def test_prismatic_free_fall_along_inclined_axis():
    root = OnJoint(Prismatic(n=[1.0, 1.0, 0.0], s=vl.Start(0.3, fixed=True), v=vl.Start(0.0, fixed=True)),
                   Body(m=1.0, r_CM=[0.0, 0.0, 0.0]))
    model, res = run(root)
    assert not model.reduced.index_reduced
    assert np.max(np.abs(res["joint.s"] - (0.3 - 0.5 * G / math.sqrt(2) * res.t ** 2))) < 1e-9


def test_revolute_small_oscillation_period():
    # point mass on a massless rod: J = m l^2 + I_33, omega^2 = m g l / J
    root = OnJoint(Revolute(phi=vl.Start(-math.pi / 2 + 1e-3, fixed=True), w=vl.Start(0.0, fixed=True)),
                   Body(m=1.0, r_CM=[0.5, 0.0, 0.0]))
    model, res = run(root, t_end=2.0, dt=0.001)
    assert [model.reduced.unknowns[j].name for j in model.reduced.states()] == ["joint.phi", "joint.w"]
    omega = math.sqrt(G * 0.5 / (0.25 + 0.001))
    expected = -math.pi / 2 + 1e-3 * np.cos(omega * res.t)
    assert np.max(np.abs(res["joint.phi"] - expected)) < 1e-8


def test_universal_matches_two_revolutes():
    uni = OnJoint(Universal(n_a=[0.0, 0.0, 1.0], phi_a=vl.Start(0.3, fixed=True), phi_b=vl.Start(0.5, fixed=True),
                            w_a=vl.Start(1.0, fixed=True), w_b=vl.Start(0.0, fixed=True)),
                  Body(m=1.0, r_CM=[0.5, 0.1, 0.0]))

    class TwoRev(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.r1 = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.3, fixed=True), w=vl.Start(1.0, fixed=True))
            self.r2 = Revolute(n=[0.0, 1.0, 0.0], phi=vl.Start(0.5, fixed=True), w=vl.Start(0.0, fixed=True))
            self.body = Body(m=1.0, r_CM=[0.5, 0.1, 0.0])
            self.connect(self.world.frame_b, self.r1.frame_a)
            self.connect(self.r1.frame_b, self.r2.frame_a)
            self.connect(self.r2.frame_b, self.body.frame_a)

    _, r1 = run(uni)
    _, r2 = run(TwoRev())
    assert np.max(np.abs(r1["joint.phi_a"] - r2["r1.phi"])) < 1e-7
    assert np.max(np.abs(r1["joint.phi_b"] - r2["r2.phi"])) < 1e-7


def test_spherical_body_below_joint_swings_like_pendulum():
    # spherical joint with a body hanging off-centre in the x-y plane moves as a planar pendulum
    root = OnJoint(Spherical(), Body(m=1.0, r_CM=[0.5, 0.0, 0.0]))
    pend = OnJoint(Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True)), Body(m=1.0, r_CM=[0.5, 0.0, 0.0]))
    _, rs = run(root)
    _, rp = run(pend)
    assert np.max(np.abs(rs["body.frame_a.r_0"] - rp["body.frame_a.r_0"])) < 1e-7
    assert np.max(np.abs(np.sum(rs["joint.Q"] ** 2, axis=1) - 1)) < 1e-6


def test_free_body_with_world_force_balancing_gravity_stays_and_sensors():
    class Hover(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.body = Body(m=2.0, r_CM=[0.1, 0.0, 0.0], free=True, r_0_start=[1.0, 2.0, 3.0],
                             v_0_start=[0.5, 0.0, 0.0])
            self.thrust = WorldForce()
            self.k = VectorConstant(k=[0.0, 2.0 * G, 0.0])
            self.pos = AbsolutePosition()
            self.vel = AbsoluteVelocity()
            self.ref = FixedTranslation(r=[1.0, 0.0, 0.0])
            self.rel = RelativePosition(resolveInFrame="world")
            self.relv = RelativeVelocity(resolveInFrame="world")
            self.connect(self.k.y, self.thrust.force)
            self.connect(self.body.frame_a, self.pos.frame_a, self.vel.frame_a, self.rel.frame_b, self.relv.frame_b)
            # the force acts at the centre of mass: apply through a fixed translation to the CM
            self.cm = FixedTranslation(r=[0.1, 0.0, 0.0])
            self.connect(self.body.frame_a, self.cm.frame_a)
            self.connect(self.cm.frame_b, self.thrust.frame_b)
            self.connect(self.world.frame_b, self.ref.frame_a)
            self.connect(self.ref.frame_b, self.rel.frame_a, self.relv.frame_a)

    _, res = run(Hover())
    assert np.max(np.abs(res["body.v_0"] - [0.5, 0.0, 0.0])) < 1e-9
    assert np.max(np.abs(res["pos.r"][:, 0] - (1.0 + 0.5 * res.t))) < 1e-9
    assert np.max(np.abs(res["vel.v"] - res["body.v_0"])) < 1e-12
    assert np.max(np.abs(res["rel.r_rel"] - (res["body.frame_a.r_0"] - [1.0, 0.0, 0.0]))) < 1e-12
    assert np.max(np.abs(res["relv.v_rel"] - res["body.v_0"])) < 1e-12
    assert np.max(np.abs(res["body.w_a"])) < 1e-9


def test_custom_body_draining_mass_falls_with_g():
    """Mass leaving without relative velocity does not change the acceleration of the body."""
    class Drain(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.slide = Prismatic(n=[0.0, 1.0, 0.0], s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
            self.tank = CustomBody()
            self.mass = Ramp(offset=2.0, height=-1.5, duration=1.0)
            self.cm = VectorConstant(k=[0.0, 0.0, 0.0])
            self.inertia = VectorConstant(k=[0.1, 0.1, 0.1, 0.0, 0.0, 0.0])
            self.connect(self.world.frame_b, self.slide.frame_a)
            self.connect(self.slide.frame_b, self.tank.frame_a)
            self.connect(self.mass.y, self.tank.m)
            self.connect(self.cm.y, self.tank.r_CM)
            self.connect(self.inertia.y, self.tank.I)

    _, res = run(Drain(), t_end=0.9)
    assert np.max(np.abs(res["slide.s"] + 0.5 * G * res.t ** 2)) < 1e-8
    assert np.max(np.abs(res["slide.f"])) < 1e-9


def test_custom_body_constant_inputs_equal_body():
    class CustomPendulum(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.joint = Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
            self.body = CustomBody()
            self.m = Constant(k=1.0)
            self.cm = VectorConstant(k=[0.5, 0.0, 0.0])
            self.inertia = VectorConstant(k=[0.001, 0.001, 0.001, 0.0, 0.0, 0.0])
            self.connect(self.world.frame_b, self.joint.frame_a)
            self.connect(self.joint.frame_b, self.body.frame_a)
            self.connect(self.m.y, self.body.m)
            self.connect(self.cm.y, self.body.r_CM)
            self.connect(self.inertia.y, self.body.I)

    _, rc = run(CustomPendulum())
    _, rb = run(OnJoint(Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True)),
                        Body(m=1.0, r_CM=[0.5, 0.0, 0.0])))
    assert np.max(np.abs(rc["joint.phi"] - rb["joint.phi"])) < 1e-8


def test_fixed_rotation_frame():
    class Rot(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.rot = FixedRotation(r=[1.0, 0.0, 0.0], n=[0.0, 0.0, 1.0], angle=90.0)
            self.joint = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
            self.body = Body(m=1.0, r_CM=[0.0, 0.0, 0.0])
            self.connect(self.world.frame_b, self.rot.frame_a)
            self.connect(self.rot.frame_b, self.joint.frame_a)
            self.connect(self.joint.frame_b, self.body.frame_a)

    _, res = run(Rot())
    # the prismatic axis x of the rotated frame is world y: free fall along it
    assert np.max(np.abs(res["joint.s"] + 0.5 * G * res.t ** 2)) < 1e-9
    assert np.allclose(res["body.frame_a.r_0"][:, 0], 1.0, atol=1e-12)


def test_prismatic_axis_flange_with_translational_spring():
    from vlvl.mechanics.translational import Spring as TSpring

    class SpringMass(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.slide = Prismatic(n=[0.0, 1.0, 0.0], useAxisFlange=True, s=vl.Start(0.0, fixed=True),
                                   v=vl.Start(0.0, fixed=True))
            self.body = Body(m=2.0, r_CM=[0.0, 0.0, 0.0])
            self.spring = TSpring(c=50.0)
            self.connect(self.world.frame_b, self.slide.frame_a)
            self.connect(self.slide.frame_b, self.body.frame_a)
            self.connect(self.slide.support, self.spring.flange_a)
            self.connect(self.spring.flange_b, self.slide.axis)

    _, res = run(SpringMass(), t_end=2.0)
    omega = math.sqrt(50.0 / 2.0)
    s_eq = -2.0 * G / 50.0
    assert np.max(np.abs(res["slide.s"] - s_eq * (1 - np.cos(omega * res.t)))) < 1e-7


def test_free_motion_joint_equals_free_body():
    from vlvl.multibody import FreeMotion
    start = dict(r=[0.1, 0.2, 0.3], v=[1.0, 2.0, 0.0], ang=[0.2, -0.1, 0.4], w=[0.5, 1.5, -0.3])
    inertia = dict(I_11=0.1, I_22=0.2, I_33=0.3, I_21=0.01)

    class ViaJoint(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.fm = FreeMotion(r_rel_a_start=start["r"], v_rel_a_start=start["v"], angles_start=start["ang"],
                                 w_rel_a_start=start["w"])
            self.body = Body(m=2.0, r_CM=[0.1, 0.0, 0.0], **inertia)
            self.connect(self.world.frame_b, self.fm.frame_a)
            self.connect(self.fm.frame_b, self.body.frame_a)

    class Free(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World()
            self.body = Body(m=2.0, r_CM=[0.1, 0.0, 0.0], free=True, r_0_start=start["r"], v_0_start=start["v"],
                             angles_start=start["ang"], w_0_start=start["w"], **inertia)

    _, a = run(ViaJoint())
    _, b = run(Free())
    assert np.max(np.abs(a["body.frame_a.r_0"] - b["body.frame_a.r_0"])) < 1e-8
    assert np.max(np.abs(a["body.frame_a.R"] - b["body.frame_a.R"])) < 1e-8
    assert np.max(np.abs(a["fm.w_rel_a"] - np.einsum("kji,kj->ki", a["body.frame_a.R"], a["body.w_a"]))) < 1e-10


def test_rod_frame_of_universal_spherical_is_consistent():
    import sys
    from pathlib import Path
    root_dir = Path(__file__).resolve().parents[2]
    sys.path.insert(0, str(root_dir / "examples" / "msl"))
    import _runner
    mod = _runner.load_example(root_dir / "examples/msl/Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar2.py")
    res = vlvl.compile(mod.build()).simulate(t_end=0.5, dt_out=1e-4, **TOL)
    R = res["universalSpherical.frame_ia.R"]
    w = res["universalSpherical.frame_ia.w"]
    Ra = res["universalSpherical.frame_a.R"]
    assert np.allclose(R[0], np.eye(3), atol=1e-12)            # reference configuration: frames parallel
    assert max(np.max(np.abs(R[k] @ R[k].T - np.eye(3))) for k in range(len(res.t))) < 1e-9
    # rRod_ia points along the rod; the second universal axis (fixed in frame_ia) stays normal to n1_a
    e_rod_ia = np.array([-1.0, 0.3, 0.1]) / np.linalg.norm([-1.0, 0.3, 0.1])
    rod = res["universalSpherical.rRod_0"]
    assert np.max(np.abs(np.einsum("kji,j->ki", R, e_rod_ia) - rod / np.linalg.norm(rod, axis=1)[:, None])) < 1e-9
    e2_ia = np.cross([0.0, 1.0, 0.0], e_rod_ia)
    e2_ia /= np.linalg.norm(e2_ia)
    n1_0 = np.einsum("kji,j->ki", Ra, [0.0, 1.0, 0.0])
    e2_0 = np.einsum("kji,j->ki", R, e2_ia)
    assert np.max(np.abs(np.sum(n1_0 * e2_0, axis=1))) < 1e-9
    # angular velocity of the rod frame matches -dR/dt R' (central differences)
    k = len(res.t) // 2
    dR = (R[k + 1] - R[k - 1]) / (res.t[k + 1] - res.t[k - 1])
    W = -dR @ R[k].T
    assert np.allclose([W[2, 1], W[0, 2], W[1, 0]], w[k], atol=1e-5)
