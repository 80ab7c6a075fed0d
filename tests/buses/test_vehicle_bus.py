"""Vehicle output bus: frames, Euler angles vs quaternion, body-frame velocity, mass properties."""
import numpy as np
import pytest

import vlvl
from vlvl.buses import KINEMATICS_SIGNALS, MASS_SIGNALS, VehicleBus, euler321
from vlvl.multibody.frames import axes_rotations, from_Q
from vlvl.vehicles import GenericVehicle


def _inputs(**kw):
    d = {"Thrust": [0.0, 0.0, 0.0], "beta1": 0.0, "beta2": 0.0, "deployCmd": False,
         "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}
    d.update(kw)
    return d


@pytest.fixture(scope="module")
def tumbling():
    angles = [0.4, -0.3, 0.2]
    model = vlvl.compile(GenericVehicle(angles_start=angles, v_0_start=[2.0, -1.0, 5.0],
                                        w_0_start=[0.3, -0.2, 0.5]))
    res = model.simulate(t_end=4.0, dt_out=0.05, inputs=_inputs(Thrust=[200.0, 100.0, 12000.0],
                                                                T_rcs=[5.0, -3.0, 2.0]))
    return angles, model, res


def test_every_signal_is_recorded(tumbling):
    _, _, res = tumbling
    for name, (shape, _, _) in KINEMATICS_SIGNALS.items():
        assert res[f"bus.kinematics.{name}"].shape == (len(res.t),) + shape
    for name, (shape, _, _) in MASS_SIGNALS.items():
        assert res[f"bus.mass.{name}"].shape == (len(res.t),) + shape
    assert "bus.tanks.m_liq_total" in res


def test_euler_angles_match_the_quaternion(tumbling):
    angles, _, res = tumbling
    Q = res["bus.kinematics.Q"]
    E = res["bus.kinematics.euler"]
    assert np.max(np.abs(np.linalg.norm(Q, axis=1) - 1.0)) < 1e-12
    assert np.max(np.abs(Q - res["body.Q"] / np.linalg.norm(res["body.Q"], axis=1)[:, None])) < 1e-12
    errs = []
    for q, e in zip(Q, E):
        R_q = np.array(vlvl.ca.DM(from_Q(q)))
        R_e = np.array(vlvl.ca.DM(axes_rotations((3, 2, 1), e)))
        errs.append(np.max(np.abs(R_q - R_e)))
    assert max(errs) < 1e-9
    assert np.max(np.abs(E[0] - angles)) < 1e-10          # start angles use the bus convention
    assert np.ptp(E[:, 0]) > 0.5                            # it really tumbles


def test_body_frame_velocity_and_rate(tumbling):
    _, _, res = tumbling
    v_b = res["bus.kinematics.v"]
    v_0 = res["body.v_0"]
    w = res["bus.kinematics.w"]
    errs = []
    for q, vb, v0 in zip(res["bus.kinematics.Q"], v_b, v_0):
        R = np.array(vlvl.ca.DM(from_Q(q)))
        errs.append(np.max(np.abs(vb - R @ v0)))
    assert max(errs) < 1e-9
    assert np.max(np.abs(w - res["body.w_a"])) < 1e-12
    assert np.max(np.abs(res["bus.kinematics.r_0"] - res["body.r_0"])) < 1e-12
    assert np.max(np.abs(res["bus.kinematics.v_0"] - v_0)) < 1e-12


def test_sensed_acceleration_is_thrust_over_mass_in_body_frame(tumbling):
    _, model, res = tumbling
    # with w != 0 the F_S origin is not the CoM: compare the CoM's sensed acceleration
    m = model.parameters()["dryBody.m"]
    r_cm = res["bus.mass.r_CM"][0]
    a, w, z = res["bus.kinematics.a"], res["bus.kinematics.w"], res["bus.kinematics.z"]
    a_cm = a + np.cross(z, r_cm) + np.cross(w, np.cross(w, r_cm))
    assert np.max(np.abs(a_cm - np.array([200.0, 100.0, 12000.0]) / m)) < 1e-7


def test_mass_properties_of_the_dry_vehicle(tumbling):
    _, model, res = tumbling
    p = model.parameters()
    assert np.all(res["bus.mass.m"] == p["dryBody.m"])
    assert np.allclose(res["bus.mass.r_CM"][-1], [p[f"dryBody.r_CM[{i}]"] for i in (1, 2, 3)])
    assert np.allclose(res["bus.mass.I"][-1], [p["dryBody.I_11"], p["dryBody.I_22"], p["dryBody.I_33"], 0, 0, 0])


class TwoMasses(vlvl.Component):
    """Aggregator check: two point-like parts with their own inertia."""

    bus = vlvl.Port(VehicleBus)

    def __init__(self, **kw):
        super().__init__(**kw)
        from vlvl.buses import MassPropertiesAggregator
        from vlvl.blocks.sources import Constant
        from vlvl.multibody import VectorConstant
        self.agg = MassPropertiesAggregator(nParts=2)
        self.m1, self.r1, self.i1 = Constant(k=2.0), VectorConstant(k=[1.0, 0.0, 0.0]), \
            VectorConstant(k=[1.0, 2.0, 3.0, 0.0, 0.0, 0.0])
        self.m2, self.r2, self.i2 = Constant(k=6.0), VectorConstant(k=[-1.0, 2.0, 0.0]), \
            VectorConstant(k=[0.0] * 6)
        self.connect(self.m1.y, self.agg.m_1)
        self.connect(self.m2.y, self.agg.m_2)
        self.connect(self.r1.y, self.agg.r_CM_1)
        self.connect(self.i1.y, self.agg.I_1)
        self.connect(self.r2.y, self.agg.r_CM_2)
        self.connect(self.i2.y, self.agg.I_2)
        self.agg.connect_to(self, self.bus)


def test_mass_aggregator_parallel_axes():
    res = vlvl.compile(TwoMasses()).simulate(t_end=0.1, dt_out=0.1)
    rc = (2 * np.array([1.0, 0, 0]) + 6 * np.array([-1.0, 2, 0])) / 8
    It = np.diag([1.0, 2.0, 3.0])
    for mk, rk in ((2.0, np.array([1.0, 0, 0])), (6.0, np.array([-1.0, 2, 0]))):
        d = rk - rc
        It = It + mk * (d @ d * np.eye(3) - np.outer(d, d))
    assert res["bus.mass.m"][0] == pytest.approx(8.0)
    assert np.allclose(res["bus.mass.r_CM"][0], rc)
    assert np.allclose(res["bus.mass.I"][0], [It[0, 0], It[1, 1], It[2, 2], It[1, 0], It[2, 0], It[2, 1]])


def test_euler321_numeric_round_trip():
    a = np.array([2.5, -1.2, 0.7])
    R = np.array(vlvl.ca.DM(axes_rotations((3, 2, 1), a)))
    assert np.allclose(euler321(R), a)
