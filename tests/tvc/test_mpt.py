"""Roller screw levels: Eq. 5 (ideal ratio), Eq. 6 (Stribeck friction, stick/slip through v = 0),
Eqs. 7-8 (backlash with preload)."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.mechanics.translational import Fixed, Mass
from vlvl.mechanics.translational.sources import Force
from vlvl.tvc.motor import MotorL1
from vlvl.tvc.mpt import MptAdvanced, MptBasic, MptFunctional, StribeckFriction, stribeck_force

from .bench import run

P = 0.01
K = P / (2 * math.pi)


class SineTorque(vl.Component):
    """tau = A sin(2 pi f t) (reverses the screw several times)."""

    A = vl.Parameter(20.0)
    f = vl.Parameter(5.0)
    y = vl.RealOutput(unit="N.m")

    def equations(self):
        self.eq(self.y, self.A * vl.ca.sin(2 * math.pi * self.f * self.time))


class SineForce(SineTorque):
    """f = A sin(2 pi f t) (N)."""

    y = vl.RealOutput(unit="N")


class ScrewRig(vl.Component):
    """Motor L1 driven by a sine torque through an MPT onto a load mass on a fixed housing."""

    def __init__(self, mpt, **kw):
        super().__init__(**kw)
        self.src = SineTorque()
        self.motor = MotorL1(J=2.75e-3)
        self.mpt = mpt
        self.housing = Fixed()
        self.load = Mass(m=200.0)
        self.connect(self.src.y, self.motor.tau_ref)
        self.connect(self.motor.flange, self.mpt.flange_a)
        self.connect(self.mpt.support, self.housing.flange)
        self.connect(self.mpt.flange_b, self.load.flange_a)


def test_functional_mpt_is_eq5():
    res = vl.compile(ScrewRig(MptFunctional(p=P))).simulate(t_end=0.4, dt_out=1e-3)
    phi, x, v, w = res["motor.phi"], res["mpt.x"], res["mpt.v"], res["motor.w"]
    C, F = res["mpt.flange_a.tau"], res["mpt.F"]
    assert np.max(np.abs(x - K * phi)) < 1e-12            # v_s = p/(2 pi) w, integrated
    assert np.max(np.abs(v - K * w)) < 1e-9
    assert np.max(np.abs(F - C / K)) < 1e-6               # F_s = (2 pi/p) C_m, N (F up to ~1e4 N)
    assert np.max(np.abs(C * w - F * v)) < 1e-6           # lossless
    assert np.max(np.abs(F)) > 1e3
    # reflected inertia: J_tot = J + m k^2, phi'' = tau / J_tot
    J_tot = 2.75e-3 + 200.0 * K ** 2
    w_exact = 20.0 / J_tot * (1 - np.cos(2 * math.pi * 5.0 * res.t)) / (2 * math.pi * 5.0)
    assert np.max(np.abs(w - w_exact)) < 1e-6 * np.max(np.abs(w_exact))


@pytest.mark.parametrize("mpt", [MptFunctional, MptBasic, MptAdvanced], ids=lambda c: c.__name__)
def test_screw_thread_kinematics_every_level(mpt):
    # Eq. 5 holds at the thread at every level: x_s = p/(2 pi) phi; the compliant levels add the
    # nut-screw deflection x_r = x - x_s, and their reversals (5 Hz) integrate through v_r = 0
    res = vl.compile(ScrewRig(mpt(p=P))).simulate(t_end=0.4, dt_out=1e-3)
    x_s = res["mpt.x"] if mpt is MptFunctional else res["mpt.x_s"]
    assert np.max(np.abs(x_s - K * res["motor.phi"])) < 1e-12
    w = res["motor.w"]
    assert np.sum(np.diff(np.sign(w[np.abs(w) > 1e-6])) != 0) >= 3      # it reversed
    if mpt is not MptFunctional:
        assert np.max(np.abs(res["mpt.x_r"] - (res["mpt.x"] - x_s))) < 1e-12


class FrictionRig(vl.Component):
    """A mass on a StribeckFriction to the ground, pushed by a sine force larger than static friction."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.ground = Fixed()
        self.friction = StribeckFriction(F_cl=200.0, F_p=1000.0, F_st=100.0, d_st=1.0, v_ref=0.005)
        self.mass = Mass(m=50.0)
        self.push = Force()
        self.src = SineForce(A=600.0, f=4.0)
        self.connect(self.ground.flange, self.friction.flange_a)
        self.connect(self.friction.flange_b, self.mass.flange_a)
        self.connect(self.mass.flange_b, self.push.flange)
        self.connect(self.src.y, self.push.f)


@pytest.fixture(scope="module")
def friction_run():
    return vl.compile(FrictionRig()).simulate(t_end=0.3, dt_out=5e-4)


def test_stribeck_friction_follows_eq6_while_sliding(friction_run):
    res = friction_run
    v, f, mode = res["friction.v_rel"], res["friction.f"], res["friction.mode"]
    sliding = (mode != 0) & (np.abs(v) > 1e-9)
    expected = stribeck_force(v[sliding], 200.0, 1000.0, 100.0, 1.0, 0.005)
    assert np.max(np.abs(f[sliding] - expected)) < 1e-5        # N (300 N range; break-away rows use f0 + F_p v)
    # the curve has its Stribeck dip: 300 N at v -> 0+, minimum F_cl + ... then the viscous rise
    assert stribeck_force(1e-9, 200, 1000, 100, 1, 0.005) == pytest.approx(300.0, abs=1e-3)
    assert stribeck_force(0.05, 200, 1000, 100, 1, 0.005) == pytest.approx(50 + 200 + 100 * math.exp(-10), rel=1e-12)
    assert stribeck_force(-0.05, 200, 1000, 100, 1, 0.005) == pytest.approx(-(50 + 200 + 100 * math.exp(-10)), rel=1e-12)
    assert np.sum(sliding & (v > 0)) > 10 and np.sum(sliding & (v < 0)) > 10


def test_stribeck_friction_sticks_and_breaks_away(friction_run):
    res = friction_run
    v, f, mode = res["friction.v_rel"], res["friction.f"], res["friction.mode"]
    stuck = mode == 0
    assert np.sum(stuck) > 10                                  # it sticks at each reversal of the force
    assert np.max(np.abs(v[stuck])) < 1e-8                     # m/s: frozen at the located crossing
    assert np.max(np.abs(res["mass.a"][stuck])) < 1e-9         # no acceleration while stuck
    assert np.max(np.abs(f[stuck])) <= 300.0 + 1e-6            # holding force within f0_max = F_cl + F_st
    # stuck: friction equals the applied force (the mass does not accelerate)
    assert np.max(np.abs(f[stuck] - res["src.y"][stuck])) < 1e-6
    # break-away happens when the applied force reaches the static friction
    starts = np.flatnonzero((mode[:-1] == 0) & (mode[1:] != 0))
    assert starts.size >= 2
    assert np.all(np.abs(res["src.y"][starts + 1]) == pytest.approx(300.0, abs=2.0))


@pytest.fixture(scope="module")
def advanced_step():
    return run(mpt="MptAdvanced", t_end=0.25)


def test_backlash_with_preload_is_eqs_7_8(advanced_step):
    res = advanced_step
    p = "drive.ema.emaBody.mpt.nutScrew"
    x, fe, fd = res[f"{p}.s_rel"], res[f"{p}.f_e"], res[f"{p}.f_d"]
    c, x0 = 0.5e8, 1.0e-4                                      # bench: k_e = c_ns / 2
    expected = np.where(x > x0, c * (x - x0), np.where(x < -x0, c * (x + x0), 2 * c * x))   # Eq. 7
    off_edge = np.abs(np.abs(x) - x0) > 1e-9                   # event rows at the edge carry both limits
    assert np.max(np.abs(fe - expected)[off_edge]) < 1e-3      # N (forces up to ~2e4 N)
    # the force drops by 2 k_e x0 across the edge (the lost grip of Eq. 7)
    assert 2 * c * x0 == pytest.approx(1.0e4)
    inside = np.abs(x) < x0 - 1e-9
    assert np.all(fd[inside] == 0.0)                          # Eq. 8: no damping in the lost-motion zone
    excess = (np.abs(fd) - np.abs(fe))[off_edge]
    assert np.max(excess) < 1e-3                              # N: never reverses the elastic force
    # the step drives the nut through the zone and out of it (compression side)
    assert np.any(inside) and np.any(x < -x0 - 1e-6)          # the push drives the nut out of the zone
