"""Closed-form checks of the translational library: contact, friction, stops, backlash, screw."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vlvl as vl
from vlvl.mechanics import rotational as rot
from vlvl.mechanics.translational import (ConstantForce, ElastoGap, Fixed, IdealScrew, Mass,
                                          MassWithStopAndFriction, Position, PreloadedBacklash,
                                          interp_linear)


class Ramp(vl.Component):
    """y = y0 + rate*t (local signal source)."""

    y0 = vl.Parameter(0.0)
    rate = vl.Parameter(1.0)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.y0 + self.rate * self.time)


# ------------------------------------------------------------------ ElastoGap
class DroppedOnGap(vl.Component):
    """A mass moving at v0 onto a wall through a contact (ElastoGap or plain SpringDamper)."""

    def __init__(self, contact, **kw):
        super().__init__(**kw)
        self.wall = Fixed(s0=0.0)
        self.gap = contact
        self.mass = Mass(m=1.0, s=vl.Start(0.5, fixed=True), v=vl.Start(-2.0, fixed=True))
        self.connect(self.wall.flange, self.gap.flange_a)
        self.connect(self.gap.flange_b, self.mass.flange_a)


def test_elastogap_never_pulls_and_is_free_outside_the_gap():
    # heavily damped contact (damping ratio 2): an unlimited damper would pull the mass back at lift-off
    c, d = 100.0, 40.0
    res = vl.compile(DroppedOnGap(ElastoGap(c=c, d=d, s_rel0=0.2))).simulate(t_end=1.0, dt_out=1e-3)
    f, s_rel = res["gap.f"], res["gap.s_rel"]
    # left-limit rows at events carry the old relation values for the located 1e-10 s bracket, so
    # the bounds hold to 1e-6 N (peak contact force ~ 25 N)
    assert -np.min(f) > 10.0
    assert np.max(f) <= 1e-6                                          # contact force only pushes (f <= 0)
    assert np.all(np.abs(f[s_rel > 0.2 + 1e-9]) <= 1e-6)              # no force outside the gap
    assert np.all(np.abs(res["gap.f_d"]) <= np.abs(res["gap.f_c"]) + 1e-6)    # |f_d| <= |f_c|
    assert s_rel.min() < 0.2 - 1e-3 and res.final("mass.v") > 0.0     # it touched and bounced back
    # the limit was active: the unlimited law c*pen + d*v_rel would have pulled with more than 1 N
    contact = s_rel < 0.2
    assert np.max(res["gap.f_c"][contact] + d * res["gap.v_rel"][contact]) > 1.0


def test_elastogap_without_damping_is_a_one_sided_linear_spring():
    # s_rel0 - s_rel = penetration; undamped: f = -c*penetration, free flight at |v0| before and after
    c = 400.0
    res = vl.compile(DroppedOnGap(ElastoGap(c=c, d=0.0, s_rel0=0.2))).simulate(t_end=0.6, dt_out=1e-3)
    pen = np.maximum(0.2 - res["gap.s_rel"], 0.0)
    assert np.max(np.abs(res["gap.f"] + c * pen)) < 1e-6    # 1e-6 N: left-limit rows at events
    # half a period of sqrt(c/m) in contact, energy conserved: leaves at +2 m/s, touched at t = 0.15
    w = math.sqrt(c / 1.0)
    t_out = 0.15 + math.pi / w
    k = np.flatnonzero(res.t > t_out + 0.01)[0]
    assert res["mass.v"][k] == pytest.approx(2.0, abs=1e-6)
    assert np.min(res["gap.s_rel"]) == pytest.approx(0.2 - 2.0 / w, abs=1e-5)    # 1 ms output grid at the apex


# ------------------------------------------------------------------ friction
class PushedBlock(vl.Component):
    """MassWithStopAndFriction pushed by a constant force."""

    def __init__(self, F, smax=25.0, s0=0.0, **kw):
        super().__init__(**kw)
        self.push = ConstantForce(f_constant=F)
        self.block = MassWithStopAndFriction(m=2.0, L=0.0, F_prop=1.0, F_Coulomb=5.0, F_Stribeck=10.0, fexp=2.0,
                                             smax=smax, smin=-25.0, s=vl.Start(s0, fixed=True),
                                             v=vl.Start(0.0, fixed=True))
        self.connect(self.push.flange, self.block.flange_a)


def test_stick_holds_zero_velocity_below_static_friction():
    # |F| = 14.9 N < f0_max = 1.001*(5 + 10) = 15.015 N: the block stays stuck, friction = applied force
    res = vl.compile(PushedBlock(F=14.9)).simulate(t_end=2.0, dt_out=0.01)
    # stuck to round-off (IDAS interpolates between its steps: 4e-30 m/s, not an exact zero)
    assert np.max(np.abs(res["block.v"])) < 1e-20
    assert np.max(np.abs(res["block.s"])) < 1e-20
    assert np.all(res["block.mode"] == 0) and np.all(res["block.locked"] == 1)
    assert np.max(np.abs(res["block.f"] - 14.9)) < 1e-9


def test_break_away_follows_the_stribeck_curve():
    # F = 20 N > f0_max: slides forward from t = 0; m v' = F - (F_prop v + F_C + F_S exp(-fexp v))
    m, F = 2.0, 20.0
    res = vl.compile(PushedBlock(F=F)).simulate(t_end=2.0, dt_out=0.01)
    sol = solve_ivp(lambda t, y: [(F - (y[0] + 5.0 + 10.0 * math.exp(-2.0 * y[0]))) / m],
                    (0.0, 2.0), [0.0], rtol=1e-11, atol=1e-12, dense_output=True)
    k = res.t > 0.05
    assert np.max(np.abs(res["block.v"][k] - sol.sol(res.t[k])[0])) < 1e-6
    assert res.final("block.mode") == 1
    assert res.at("block.a", 0.0) == pytest.approx((F - 15.0) / m, abs=1e-9)   # starts with f = f0


def test_hard_stop_resets_velocity_and_holds_position():
    # pushed into the right stop at smax - L/2 = 0.3 m; it stays there (stuck), v = 0
    res = vl.compile(PushedBlock(F=30.0, smax=0.3)).simulate(t_end=3.0, dt_out=0.01)
    assert np.max(res["block.s"]) <= 0.3 + 1e-9        # overshoot bounded by the event localization
    after = res.t > 2.0
    assert np.all(res["block.s"][after] == pytest.approx(0.3, abs=1e-12))
    assert np.max(np.abs(res["block.v"][after])) < 1e-20      # round-off of IDAS's interpolation
    assert res.final("block.stopped") == 1
    assert any("when fired in block" in d for _, d in res.events)


def test_interp_linear_extrapolates_through_the_end_points():
    table = [[0.0, 1.0], [1.0, 3.0], [2.0, 4.0]]
    x = vl.ca.SX.sym("x")
    f = vl.ca.Function("f", [x], [interp_linear(x, table)])
    for xv, yv in [(-1.0, -1.0), (0.5, 2.0), (1.5, 3.5), (3.0, 5.0)]:
        assert float(f(xv)) == pytest.approx(yv, abs=1e-14)


# ------------------------------------------------------------------ preloaded backlash
class PulledBacklash(vl.Component):
    """Backlash with preload between a wall and a flange moved as s(t) = -0.01 + 0.01 t."""

    def __init__(self, d=0.0, **kw):
        super().__init__(**kw)
        self.wall = Fixed()
        self.backlash = PreloadedBacklash(c=1000.0, d=d, s0=0.002)
        self.mover = Position()
        self.ramp = Ramp(y0=-0.01, rate=0.01)
        self.connect(self.wall.flange, self.backlash.flange_a)
        self.connect(self.backlash.flange_b, self.mover.flange)
        self.connect(self.ramp.y, self.mover.s_ref)


def test_backlash_preload_characteristic():
    res = vl.compile(PulledBacklash()).simulate(t_end=2.0, dt_out=1e-3)
    x, f = res["backlash.s_rel"], res["backlash.f"]
    c, x0 = 1000.0, 0.002
    expected = np.where(x > x0, c * (x + x0), np.where(x < -x0, c * (x - x0), 2 * c * x))
    assert np.max(np.abs(f - expected)) < 1e-8          # N, force range 12 N (left-limit rows at events)
    # continuous: the force at the zone edges is the preload 2*c*x0 = 4 N
    assert np.interp(x0, x, f) == pytest.approx(2 * c * x0, abs=1e-9)


def test_backlash_damping_never_reverses_the_elastic_force():
    res = vl.compile(PulledBacklash(d=5e4)).simulate(t_end=2.0, dt_out=1e-3)
    f_e, f_d, f = res["backlash.f_e"], res["backlash.f_d"], res["backlash.f"]
    assert np.all(np.abs(f_d) <= np.abs(f_e) + 1e-12)
    assert np.all(f * f_e >= -1e-12)                       # total force has the sign of the elastic one
    inside = np.abs(res["backlash.s_rel"]) < 0.002 - 1e-9
    assert np.all(f_d[inside] == 0.0)


# ------------------------------------------------------------------ screw (paper Eq. 5)
class ScrewDrive(vl.Component):
    """Motor inertia J driven by tau through a screw of lead p pushing a nut mass m."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.motor = rot.ConstantTorque(tau_constant=0.2)
        self.rotor = rot.Inertia(J=1e-4, phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.screw = IdealScrew(p=0.004)
        self.nut = Mass(m=5.0)
        self.connect(self.motor.flange, self.rotor.flange_a)
        self.connect(self.rotor.flange_b, self.screw.flangeR)
        self.connect(self.screw.flangeT, self.nut.flange_a)


def test_screw_kinematics_force_and_power_balance():
    res = vl.compile(ScrewDrive()).simulate(t_end=1.0, dt_out=0.01)
    p, J, m, tau = 0.004, 1e-4, 5.0, 0.2
    k = p / (2 * math.pi)
    # v = p/(2 pi) w, F = (2 pi/p) C: reflected inertia J + m k^2
    alpha = tau / (J + m * k ** 2)
    assert res.final("rotor.w") == pytest.approx(alpha * 1.0, rel=1e-9)
    assert np.max(np.abs(res["nut.v"] - k * res["rotor.w"])) < 1e-12
    F = res["screw.flangeT.f"]
    C = res["screw.flangeR.tau"]
    assert np.max(np.abs(F + (2 * math.pi / p) * C)) < 1e-9        # 0 = ratio*tau + f
    power = C * res["rotor.w"] + F * res["nut.v"]
    assert np.max(np.abs(power)) < 1e-9                             # lossless
    assert res.final("nut.a") * m == pytest.approx(-res.final("screw.flangeT.f"), rel=1e-9)
