"""TVC architecture on a fixed thrust frame: gimbal commands through the exact inverse kinematics and the EMAs,
closed kinematic loops (residual), thrust along the actual nozzle axis (reaction on the structure), static
compliance balance against the analytic value, construction errors."""
import math

import numpy as np
import pytest

import vlvl
import vlvl as vl
from vlvl.core.errors import ParameterError
from vlvl.multibody import Fixed, World
from vlvl.tvc.architecture import TvcArchitecture, TvcSystemIdeal
from vlvl.tvc.engine import EngineMultibody
from vlvl.tvc.geometry import TvcGeometry, gimbal_rotation
from vlvl.vehicles.generic_vehicle import FrameForce

DEG = math.pi / 180.0
G = 9.80665
B1, B2 = 3.0 * DEG, -2.0 * DEG
THRUST = 40.0e3
R_GIMBAL = [0.0, 0.0, 1.2]


class ThrustFrameRig(vl.Component):
    """The TVC on a thrust frame fixed in the world (gravity along -z), thrust along the engine axis."""

    def __init__(self, tvc=TvcSystemIdeal, **kw):
        super().__init__(**kw)
        self.world = World(n=[0.0, 0.0, -1.0])
        self.fixed = Fixed(r=R_GIMBAL)
        self.tvc = tvc() if isinstance(tvc, type) else tvc
        self.thrust = FrameForce()
        self.beta1 = vl.RealInput(unit="rad")
        self.beta2 = vl.RealInput(unit="rad")
        self.F = vl.RealInput(shape=(3,), unit="N")
        self.connect(self.fixed.frame_b, self.tvc.frame_mount)
        self.connect(self.beta1, self.tvc.beta1)
        self.connect(self.beta2, self.tvc.beta2)
        self.connect(self.F, self.thrust.force)
        self.connect(self.tvc.frame_engine, self.thrust.frame_b)


@pytest.fixture(scope="module")
def step_run():
    root = ThrustFrameRig()
    model = vlvl.compile(root)
    res = model.simulate(t_end=1.2, dt_out=0.005, inputs={"beta1": lambda t: B1 if t >= 0.1 else 0.0,
                                                          "beta2": lambda t: B2 if t >= 0.1 else 0.0,
                                                          "F": [0.0, 0.0, THRUST]})
    return root, model, res


def test_gimbal_follows_the_commands_through_the_inverse_kinematics(step_run):
    root, model, res = step_run
    g = root.tvc.geometry()
    x_ref = res["tvc.x_ref1"][-1], res["tvc.x_ref2"][-1]
    assert x_ref == pytest.approx(g.strokes(B1, B2), abs=1e-14)
    # actual strokes are the attachment distances of the actual engine orientation (the loops are closed);
    # the mount is parallel to the world here, so R_ME is the engine frame's R
    b1, b2 = res["tvc.beta1_act"], res["tvc.beta2_act"]
    R = res["tvc.frame_engine.R"]
    for k in range(0, len(res.t), 10):
        for i in (1, 2):
            L = np.linalg.norm(R[k].T @ g.attach(i) - g.anchor(i))
            assert abs(res[f"tvc.x{i}"][k] - (L - g.neutral_length(i))) < 1e-10
    # the flex-seal torsion holds the twist at zero: in the Cardan chain of the joint that is a roll of about
    # -beta1*beta2/2 (here 9e-4 rad), and the inverse kinematics uses that twist-free ("tilt") orientation
    roll = res["tvc.engine.gimbalZ.phi"]
    assert abs(roll[-1] + 0.5 * b1[-1] * b2[-1]) < 0.05 * abs(b1[-1] * b2[-1])
    assert g.twist == "tilt"
    for k in range(0, len(res.t), 10):
        xs = g.strokes(b1[k], b2[k])
        assert abs(res["tvc.x1"][k] - xs[0]) < 1e-7 and abs(res["tvc.x2"][k] - xs[1]) < 1e-7
    # the engine reaches the commands up to the static compliance deflection (next test: 2.6 % here)
    assert b1[-1] == pytest.approx(B1, rel=5e-2) and b2[-1] == pytest.approx(B2, rel=5e-2)
    assert abs(b1[0]) < 1e-12 and abs(b2[0]) < 1e-12


def test_loop_residual_is_below_1e_8(step_run):
    _, _, res = step_run
    for i in (1, 2):
        r = np.linalg.norm(res[f"tvc.loopResidual{i}"], axis=1)
        assert np.max(r) < 1e-8, (i, np.max(r))


def test_static_balance_flex_seal_against_actuators_and_compliance(step_run):
    """At rest the actuators hold the flex-seal torque (thrust acts at the gimbal point: no moment), so
    F_i = -(K_bend beta_i + engine weight moment) / lever arm and the rod end lags the nut by F_i / k_s."""
    root, model, res = step_run
    p = model.parameters()
    K = p["tvc.engine.K_bend"]
    k_s = p["tvc.ema1.ema.k_s"]
    g = root.tvc.geometry()
    b1, b2 = res["tvc.beta1_act"][-1], res["tvc.beta2_act"][-1]
    J = g.jacobian(b1, b2)                      # dx/dbeta; virtual work: generalized torque = J' F
    m_e = p["tvc.engine.m"]
    rc = np.array([p[f"tvc.engine.r_CM[{i}]"] for i in (1, 2, 3)])

    def V(a, b):
        """Potential of the flex seal (bending, rotation vector ~ (a, b)) and of gravity on the engine CoM."""
        R = gimbal_rotation(a, b)
        return 0.5 * K * (a * a + b * b) + m_e * G * (R.T @ rc)[2]

    h = 1e-6
    dV = np.array([(V(b1 + h, b2) - V(b1 - h, b2)) / (2 * h), (V(b1, b2 + h) - V(b1, b2 - h)) / (2 * h)])
    F = np.linalg.solve(J.T, dV)                # J' F = dV/dbeta at rest
    F_sim = np.array([res["tvc.F1"][-1], res["tvc.F2"][-1]])
    assert F_sim == pytest.approx(F, rel=1e-2)
    x_n = np.array([res["tvc.ema1.ema.x_n"][-1], res["tvc.ema2.ema.x_n"][-1]])
    x = np.array([res["tvc.x1"][-1], res["tvc.x2"][-1]])
    assert x_n == pytest.approx(x + F_sim / k_s, abs=1e-9)
    # and the nut is at the stroke command (ideal servo, no integral error)
    assert x_n == pytest.approx(g.strokes(B1, B2), abs=1e-9)


def test_thrust_acts_along_the_actual_engine_axis(step_run):
    """The structure carries thrust + engine weight at rest: the reaction at the fixed thrust frame minus the
    engine weight is the thrust vector, along the engine axis of the actual (not commanded) angles."""
    _, model, res = step_run
    m_e = model.parameters()["tvc.engine.m"]
    f = res["fixed.frame_b.f"][-1]         # cut force from the TVC onto the fixed thrust frame (world axes)
    R_e = res["tvc.frame_engine.R"][-1]
    axis = R_e[2, :]                       # engine z axis resolved in world
    thrust_on_structure = f - np.array([0.0, 0.0, -m_e * G])
    assert np.linalg.norm(thrust_on_structure - THRUST * axis) < 1e-6 * THRUST
    b1, b2 = res["tvc.beta1_act"][-1], res["tvc.beta2_act"][-1]
    z = np.array([math.sin(b2), -math.sin(b1) * math.cos(b2), math.cos(b1) * math.cos(b2)])
    assert np.max(np.abs(axis - z)) < 1e-12
    # the commanded axis differs by the compliance lag (not zero): the thrust follows the real nozzle
    zc = np.array([math.sin(B2), -math.sin(B1) * math.cos(B2), math.cos(B1) * math.cos(B2)])
    assert np.linalg.norm(axis - zc) > 1e-6


def test_construction_errors_name_the_part():
    with pytest.raises(ParameterError, match="anchor1"):
        TvcArchitecture(anchor1=[0.0, 0.0])
    with pytest.raises(ParameterError, match="zero length"):
        TvcArchitecture(anchor1=[0.0, 0.35, -0.25])
    leg = EngineMultibody()
    with pytest.raises(ParameterError, match="no geometry"):
        vlvl.compile(leg)
    with pytest.raises(ParameterError, match="non-zero 3-vector"):
        EngineMultibody(r_rod=[0.0, 0.0, 0.0])
    assert isinstance(TvcArchitecture().geometry(), TvcGeometry)


def test_rod_legs_equal_prismatic_legs_closed_by_spherical_cuts(step_run):
    """The two leg formulations (ActuatorRod: one constraint per leg; universal + Prismatic + spherical
    CutJoint: three) are the same mechanism: same motion and forces."""
    _, model, res = step_run
    legs = {i: (lambda: EngineMultibody(joints="rod")) for i in (1, 2)}
    root = ThrustFrameRig(tvc=TvcSystemIdeal(ema1=legs[1], ema2=legs[2]))
    m2 = vlvl.compile(root)
    r2 = m2.simulate(t_end=1.2, dt_out=0.005, inputs={"beta1": lambda t: B1 if t >= 0.1 else 0.0,
                                                      "beta2": lambda t: B2 if t >= 0.1 else 0.0,
                                                      "F": [0.0, 0.0, THRUST]})
    assert len(m2.reduced.equations) < len(model.reduced.equations)
    for n, scale in (("tvc.beta1_act", B1), ("tvc.beta2_act", B2), ("tvc.x1", 0.02), ("tvc.F1", 5e3), ("tvc.F2", 5e3)):
        assert np.max(np.abs(res[n] - r2[n])) < 1e-6 * abs(scale), n
    for i in (1, 2):
        assert np.max(np.linalg.norm(r2[f"tvc.loopResidual{i}"], axis=1)) < 1e-8
