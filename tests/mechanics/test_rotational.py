"""Closed-form checks of the rotational library: gear, backlash, friction, loss torques, sensors."""
import numpy as np
import pytest

import vlvl as vl
from vlvl.mechanics.rotational import (AngleSensor, BearingFriction, Brake, Clutch, ConstantTorque, ElastoBacklash,
                                       Fixed, IdealGear, Inertia, RelSpeedSensor, Torque, TorqueSensor,
                                       MultiSensor, QuadraticSpeedDependentTorque, RelAngleSensor,
                                       SpeedDependentFrictionLoss, SpeedSensor)


class Const(vl.Component):
    """y = k (local signal source)."""

    k = vl.Parameter(1.0)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k)


# ------------------------------------------------------------------ ideal gear
class GearTrain(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.motor = ConstantTorque(tau_constant=2.0)
        self.j1 = Inertia(J=0.5, phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.gear = IdealGear(ratio=4.0)
        self.j2 = Inertia(J=8.0)
        self.sensor = MultiSensor()
        self.connect(self.motor.flange, self.j1.flange_a)
        self.connect(self.j1.flange_b, self.gear.flange_a)
        self.connect(self.gear.flange_b, self.sensor.flange_a)
        self.connect(self.sensor.flange_b, self.j2.flange_a)


def test_ideal_gear_ratio_and_energy():
    res = vl.compile(GearTrain()).simulate(t_end=2.0, dt_out=0.01)
    i, J1, J2, tau = 4.0, 0.5, 8.0, 2.0
    alpha1 = tau / (J1 + J2 / i ** 2)                 # reflected inertia on the motor side
    assert res.final("j1.w") == pytest.approx(alpha1 * 2.0, rel=1e-10)
    assert np.max(np.abs(res["j1.phi"] - i * res["j2.phi"])) < 1e-12
    # lossless: power in at flange_a equals power out at flange_b; the multisensor sees it
    p_a = res["gear.flange_a.tau"] * res["j1.w"]
    p_b = res["gear.flange_b.tau"] * res["j2.w"]
    assert np.max(np.abs(p_a + p_b)) < 1e-9
    assert np.max(np.abs(res["sensor.power"] - res["sensor.tau"] * res["sensor.w"])) < 1e-12
    # work of the motor = kinetic energy of both inertias
    E = 0.5 * J1 * res.final("j1.w") ** 2 + 0.5 * J2 * res.final("j2.w") ** 2
    assert E == pytest.approx(tau * res.final("j1.phi"), rel=1e-9)
    assert res.final("sensor.power") == pytest.approx(J2 * res.final("j2.a") * res.final("j2.w"), rel=1e-9)


# ------------------------------------------------------------------ elasto-backlash
class FreeInGap(vl.Component):
    """Inertia starting in the middle of the backlash with speed w0 against a fixed housing."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.backlash = ElastoBacklash(c=1e4, d=20.0, b=0.2)
        self.j = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(2.0, fixed=True))
        self.angle = RelAngleSensor()
        self.connect(self.fixed.flange, self.backlash.flange_a, self.angle.flange_a)
        self.connect(self.backlash.flange_b, self.j.flange_a, self.angle.flange_b)


def test_backlash_dead_zone_and_no_pulling():
    res = vl.compile(FreeInGap()).simulate(t_end=1.0, dt_out=1e-3)
    phi, tau = res["angle.phi_rel"], res["backlash.tau"]
    inside = np.abs(phi) < 0.1 - 1e-9
    assert np.all(tau[inside] == 0.0)                                # no torque in the gap
    # free flight to the edge at b/2 = 0.1 rad: t = 0.05 s at 2 rad/s, speed unchanged
    assert res.at("j.w", 0.049) == pytest.approx(2.0, abs=1e-12)
    hit = [t for t, d in res.events if "backlash" in d]
    assert hit and hit[0] == pytest.approx(0.05, abs=1e-9)
    # contact torque pushes back only: tau has the sign of phi_rel - sign*b/2 and never pulls
    # (to 1e-5 N.m on the left-limit rows of the located events; peak torque ~ 90 N.m)
    assert np.all(tau[phi > 0.1] >= -1e-5) and np.all(tau[phi < -0.1] <= 1e-5)
    assert np.max(np.abs(tau)) > 10.0


# ------------------------------------------------------------------ brake and clutch
class BrakedWheel(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.wheel = Inertia(J=2.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(10.0, fixed=True))
        self.brake = Brake(fn_max=100.0)          # mu = 0.5, cgeo = 1: sliding torque 50 N.m
        self.cmd = Const(k=1.0)
        self.connect(self.wheel.flange_b, self.brake.flange_a)
        self.connect(self.cmd.y, self.brake.f_normalized)


def test_brake_decelerates_linearly_and_stays_stuck():
    res = vl.compile(BrakedWheel()).simulate(t_end=1.0, dt_out=1e-3)
    t_stop = 2.0 * 10.0 / 50.0                    # J w0 / (mu cgeo fn) = 0.4 s
    before = res.t < t_stop - 1e-6
    assert np.max(np.abs(res["wheel.w"][before] - (10.0 - 25.0 * res.t[before]))) < 1e-7
    stops = [t for t, d in res.events if "brake" in d]
    assert stops and stops[0] == pytest.approx(t_stop, abs=1e-8)
    after = res.t > t_stop + 1e-6
    assert np.max(np.abs(res["wheel.w"][after])) < 1e-8      # held at the located crossing value
    assert np.all(res["brake.mode"][after] == 0)
    assert res.final("wheel.phi") == pytest.approx(10.0 * t_stop / 2, abs=1e-7)


class TwoDiscs(vl.Component):
    """Two inertias with different speeds engaged by a clutch, optionally a torque on the first one."""

    def __init__(self, tau=0.0, J2=3.0, **kw):
        super().__init__(**kw)
        self.motor = ConstantTorque(tau_constant=tau)
        self.j1 = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(10.0, fixed=True))
        # the start guess of the (non-state) relative speed makes the initial relations right at once
        self.clutch = Clutch(fn_max=20.0, w_rel=vl.Guess(-8.0))      # sliding torque mu*cgeo*fn = 10 N.m
        self.j2 = Inertia(J=J2, phi=vl.Start(0.0, fixed=True), w=vl.Start(2.0, fixed=True))
        self.cmd = Const(k=1.0)
        self.connect(self.motor.flange, self.j1.flange_a)
        self.connect(self.j1.flange_b, self.clutch.flange_a)
        self.connect(self.clutch.flange_b, self.j2.flange_a)
        self.connect(self.cmd.y, self.clutch.f_normalized)


def test_clutch_locks_at_the_momentum_conserving_speed():
    res = vl.compile(TwoDiscs()).simulate(t_end=2.0, dt_out=1e-3, max_events=200)
    J1, J2, T = 1.0, 3.0, 10.0
    t_lock = (10.0 - 2.0) / (T * (1 / J1 + 1 / J2))       # w_rel closes at T*(1/J1 + 1/J2)
    w_end = (J1 * 10.0 + J2 * 2.0) / (J1 + J2)
    assert res.final("j1.w") == pytest.approx(w_end, abs=1e-6)
    assert res.final("j2.w") == pytest.approx(w_end, abs=1e-6)
    locks = [t for t, d in res.events if "clutch" in d]
    assert locks[0] == pytest.approx(t_lock, abs=1e-8)
    assert res.final("clutch.mode") == 0


# ------------------------------------------------------------------ speed-dependent losses
class CoastDown(vl.Component):
    """Inertia coasting down against a loss torque element (fixed housing)."""

    def __init__(self, loss, w0=100.0, **kw):
        super().__init__(**kw)
        self.j = Inertia(J=0.5, phi=vl.Start(0.0, fixed=True), w=vl.Start(w0, fixed=True))
        self.loss = loss
        self.speed = SpeedSensor()
        self.connect(self.j.flange_b, self.loss.flange, self.speed.flange)


def test_friction_loss_follows_eqs_20_21():
    # PRef = 200 W at wRef = 100 rad/s: tau_ref = 2 N.m; a = 2, w_lin = 0.1 rad/s
    loss = SpeedDependentFrictionLoss(PRef=200.0, wRef=100.0, power_w=2.0, linear=0.001)
    res = vl.compile(CoastDown(loss)).simulate(t_end=5.0, dt_out=1e-3, rtol=1e-10)   # closed form to 1e-6
    w, tau = res["speed.w"], res["loss.tau"]
    tau_ref, w_ref, a = 2.0, 100.0, 2.0
    fast = w > 0.1 + 1e-9
    assert np.max(np.abs(tau[fast] + tau_ref * (w[fast] / w_ref) ** a)) < 1e-10      # Eq. 20
    # J w' = -tau_ref (w/w_ref)^2  =>  w = w0 / (1 + k w0 t), k = tau_ref/(J w_ref^2)
    k = tau_ref / (0.5 * w_ref ** 2)
    assert np.max(np.abs(w - 100.0 / (1 + k * 100.0 * res.t))) < 1e-6
    assert np.min(res["loss.lossPower"]) >= 0.0
    # backward rotation: Eq. 21, the same magnitude with the opposite sign
    back = vl.compile(CoastDown(SpeedDependentFrictionLoss(PRef=200.0, wRef=100.0, power_w=2.0), w0=-100.0))
    rb = back.simulate(t_end=1.0, dt_out=1e-3, rtol=1e-10)
    assert np.max(np.abs(rb["speed.w"] + 100.0 / (1 + k * 100.0 * rb.t))) < 1e-6
    slow = rb["speed.w"] < -0.1
    assert np.max(np.abs(rb["loss.tau"][slow] - tau_ref * (-rb["speed.w"][slow] / w_ref) ** a)) < 1e-10


def test_friction_loss_is_linear_and_continuous_near_zero_speed():
    loss = SpeedDependentFrictionLoss(PRef=200.0, wRef=100.0, power_w=2.0, linear=0.01)   # w_lin = 1 rad/s
    res = vl.compile(CoastDown(loss, w0=0.8)).simulate(t_end=2.0, dt_out=1e-3)
    tau_lin = 2.0 * (1.0 / 100.0) ** 2
    # inside |w| <= w_lin: tau = -tau_lin*w/w_lin, so w decays exponentially with rate tau_lin/(J w_lin)
    rate = tau_lin / (0.5 * 1.0)
    assert np.max(np.abs(res["speed.w"] - 0.8 * np.exp(-rate * res.t))) < 1e-8
    assert np.max(np.abs(res["loss.tau"] + tau_lin * res["speed.w"])) < 1e-12


def test_quadratic_speed_dependent_torque_brakes_both_directions():
    fan = QuadraticSpeedDependentTorque(tau_nominal=-4.0, w_nominal=50.0, TorqueDirection=False)
    res = vl.compile(CoastDown(fan, w0=-60.0)).simulate(t_end=2.0, dt_out=1e-3)
    k = 4.0 / (0.5 * 50.0 ** 2)
    assert np.max(np.abs(res["speed.w"] + 60.0 / (1 + k * 60.0 * res.t))) < 1e-6
    assert np.max(np.abs(res["loss.tau"] - 4.0 * (res["speed.w"] / 50.0) ** 2)) < 1e-9   # braking w < 0


@pytest.mark.parametrize("J2", [3.0, 0.05])
def test_clutch_stays_locked_under_a_small_drive_torque(J2):
    # after the lock the pair accelerates together at tau/(J1 + J2); the clutch carries J2*tau/(J1 + J2) < 10 N.m.
    # With J2 = 0.05 the sliding-branch path parameter at the lock is far beyond the break-away torque: the
    # break-away test must see the relations at the re-solved (locked) point of the event iteration.
    res = vl.compile(TwoDiscs(tau=2.0, J2=J2)).simulate(t_end=2.0, dt_out=1e-3, max_events=200)
    J1, T, tau = 1.0, 10.0, 2.0
    # sliding: w1' = (tau - T)/J1, w2' = T/J2 until w1 = w2
    t_lock = (10.0 - 2.0) / ((T - tau) / J1 + T / J2)
    w_lock = 2.0 + T / J2 * t_lock
    assert res.final("clutch.mode") == 0
    assert res.final("j2.w") == pytest.approx(w_lock + tau / (J1 + J2) * (2.0 - t_lock), abs=1e-6)
    assert res.final("clutch.tau") == pytest.approx(-J2 * tau / (J1 + J2), abs=1e-9)


# ------------------------------------------------------------------ bearing friction, sensors, support
class DrivenBearing(vl.Component):
    """Signal torque (with its support on a housing) on an inertia in a Coulomb bearing, with sensors."""

    def __init__(self, tau, **kw):
        super().__init__(**kw)
        self.cmd = Const(k=tau)
        self.motor = Torque(use_support=True)
        self.housing = Fixed()
        self.j1 = Inertia(J=2.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.torque = TorqueSensor()
        self.j2 = Inertia(J=0.5)
        self.bearing = BearingFriction(tau_pos=[[0.0, 3.0], [10.0, 4.0]], peak=1.2)
        self.angle = AngleSensor()
        self.rel = RelSpeedSensor()
        self.connect(self.cmd.y, self.motor.tau)
        self.connect(self.motor.support, self.housing.flange)
        self.connect(self.motor.flange, self.j1.flange_a, self.angle.flange, self.rel.flange_b)
        self.connect(self.j1.flange_b, self.torque.flange_a)
        self.connect(self.torque.flange_b, self.j2.flange_a)
        self.connect(self.j2.flange_b, self.bearing.flange_a)
        self.connect(self.housing.flange, self.rel.flange_a)


def test_bearing_friction_sticks_below_peak_and_slides_on_its_table():
    # static limit peak*tau_pos(0) = 3.6 N.m: 3.5 N.m does not move it
    stuck = vl.compile(DrivenBearing(tau=3.5)).simulate(t_end=1.0, dt_out=0.01)
    assert np.max(np.abs(stuck["j1.w"])) < 1e-30
    assert np.max(np.abs(stuck["bearing.tau"] - 3.5)) < 1e-12
    assert np.all(stuck["bearing.mode"] == 0)
    # 5 N.m: slides with (J1 + J2) w' = 5 - (3 + 0.1 w)  =>  w = 20 (1 - exp(-0.1 t / 2.5))
    res = vl.compile(DrivenBearing(tau=5.0)).simulate(t_end=2.0, dt_out=0.01)
    w_exact = 20.0 * (1 - np.exp(-0.04 * res.t))
    assert np.max(np.abs(res["j1.w"] - w_exact)) < 1e-7
    # sensors: absolute angle, relative speed to the housing, cut torque = J2*a + bearing torque
    assert np.max(np.abs(res["angle.phi"] - res["j1.phi"])) < 1e-14
    assert np.max(np.abs(res["rel.w_rel"] - res["j1.w"])) < 1e-12
    assert np.max(np.abs(res["torque.tau"] - (0.5 * res["j2.a"] + res["bearing.tau"]))) < 1e-9
    # the reaction of the source acts on its support (housing): support.tau = tau
    assert np.max(np.abs(res["motor.support.tau"] - 5.0)) < 1e-12


class TwoDiscsNoGuess(vl.Component):
    """TwoDiscs without a start guess for the clutch's relative speed (a non-state: default start 0)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.j1 = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(10.0, fixed=True))
        self.clutch = Clutch(fn_max=20.0)
        self.j2 = Inertia(J=3.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(2.0, fixed=True))
        self.cmd = Const(k=1.0)
        self.connect(self.j1.flange_b, self.clutch.flange_a)
        self.connect(self.clutch.flange_b, self.j2.flange_a)
        self.connect(self.cmd.y, self.clutch.f_normalized)


def test_clutch_initial_mode_without_start_guess():
    # the initialization evaluates the discrete equations with the relations of the solved point
    res = vl.compile(TwoDiscsNoGuess()).simulate(t_end=1.0, dt_out=1e-3)
    assert res["clutch.mode"][0] == -1
    assert res.final("j1.w") == pytest.approx(4.0, abs=1e-6)
