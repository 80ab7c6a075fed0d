"""Pendulum slosh mode: frequency sqrt(a/l), damping formula, suppressSloshing, conical motion."""
import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl import multibody as mb
from vlvl.multibody.frames import Frame_b, set_kinematics
from vlvl.tanks import Pendulum


class CircularBase(vl.Component):
    """Frame moving on a circle of radius A in the x-y plane at the rate W (no rotation)."""

    frame_b = vl.Port(Frame_b)
    A = vl.Parameter(0.0, unit="m")
    W = vl.Parameter(1.0, unit="rad/s")

    def equations(self):
        t = self.time
        A, W = self.A, self.W
        c, s = ca.cos(W * t), ca.sin(W * t)
        Z = ca.SX.zeros(3)
        set_kinematics(self, self.frame_b, {"r_0": A * ca.vertcat(c, s, 0), "v_0": A * W * ca.vertcat(-s, c, 0),
                                            "a_0": -A * W ** 2 * ca.vertcat(c, s, 0), "R": ca.SX.eye(3),
                                            "w": Z, "z": Z})


class PendulumRig(vl.Component):
    """Pendulum hinged on a base frame, tank axis z, gravity g along -z; h, l, m, zeta as inputs."""

    h = vl.RealInput(unit="m")
    l = vl.RealInput(unit="m")  # noqa: E741
    m = vl.RealInput(unit="kg")
    zeta = vl.RealInput()
    rate = vl.RealInput(unit="m/s")
    suppress = vl.BooleanInput()

    def __init__(self, g=3.0, theta_start=(0.0, 0.0), w_start=(0.0, 0.0), tSuppress=1.0, **kw):  # noqa: N803
        super().__init__(**kw)
        self.world = mb.World(g=g, n=[0.0, 0.0, -1.0])
        self.base = CircularBase()
        self.p = Pendulum(n=[0.0, 0.0, 1.0], theta_start=list(theta_start), w_start=list(w_start),
                          tSuppress=tSuppress)
        self.connect(self.base.frame_b, self.p.frame_a)
        for a, b in (("h", "h"), ("l", "l"), ("m", "m"), ("zeta", "zeta"), ("suppress", "suppressSloshing")):
            self.connect(getattr(self, a), getattr(self.p, b))
        self.connect(self.rate, self.p.h_d, self.p.l_d)


def zero_crossing_period(t, y):
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return float(np.mean(np.diff(tc))), tc.size


@pytest.fixture(scope="module")
def rig():
    return vl.compile(PendulumRig(g=3.0, theta_start=(0.01, 0.0)))


BASE_INPUTS = dict(h=2.0, l=0.5, m=10.0, zeta=0.0, rate=0.0, suppress=False)


@pytest.mark.parametrize("g, l", [(3.0, 0.5), (12.0, 1.7)])
def test_frequency_is_sqrt_a_over_l(rig, g, l):
    res = rig.simulate(t_end=12.0, dt_out=0.005, inputs=dict(BASE_INPUTS, l=l), params={"world.g": g})
    T, n = zero_crossing_period(res.t, res["p.theta[1]"])
    omega = 2 * np.pi / T
    assert n >= 4
    assert abs(omega / np.sqrt(g / l) - 1) < 5e-3          # measured: < 1e-5
    # the damper's omega uses the smoothed positive part of a (a_eps = 1e-3: relative error a_eps^2 / 8 a^2)
    assert abs(res["p.omega"][-1] / np.sqrt(g / l) - 1) < 1e-7
    assert np.max(np.abs(res["p.theta[2]"])) < 1e-12          # planar start stays planar


def test_damping_coefficient_and_decay(rig):
    zeta, m, l, g = 0.02, 10.0, 0.5, 3.0
    res = rig.simulate(t_end=20.0, dt_out=0.005, inputs=dict(BASE_INPUTS, zeta=zeta))
    w = np.sqrt(g / l)
    # C_theta = 2 zeta m l^2 omega with omega = sqrt(a / l)
    assert abs(res["p.C_theta"][-1] - 2 * zeta * m * l ** 2 * w) < 1e-8
    th = res["p.theta[1]"]
    # envelope decays as exp(-zeta omega t): first and last peak (7 periods)
    peaks = np.flatnonzero((th[1:-1] > th[:-2]) & (th[1:-1] >= th[2:])) + 1
    assert peaks.size >= 7
    rate = np.log(th[peaks[0]] / th[peaks[-1]]) / (res.t[peaks[-1]] - res.t[peaks[0]])
    assert abs(rate / (zeta * w) - 1) < 0.01


def test_suppress_sloshing_returns_to_neutral_and_releases():
    model = vl.compile(PendulumRig(g=9.80665, theta_start=(0.2, -0.1), w_start=(0.0, 0.3), tSuppress=0.8))
    on, off = 1.3, 4.0
    res = model.simulate(t_end=6.0, dt_out=0.005, inputs=dict(BASE_INPUTS, zeta=0.001,
                                                              suppress=lambda t: on <= t < off))
    t = res.t
    amp = np.hypot(res["p.theta[1]"], res["p.theta[2]"])
    before = amp[t < on]
    assert before.min() > 0.05                                   # it was sloshing
    settled = (t >= on + 0.8) & (t < off)
    assert amp[settled].max() < 2e-3 * before.max()              # neutral within tSuppress, and held
    assert amp[(t >= off)].max() < 2e-3 * before.max()           # nothing excites it after release
    i_on = np.flatnonzero((t > on + 0.1) & (t < off))[0]
    i_off = np.flatnonzero(t > off + 0.1)[0]
    assert res["p.K_theta"][i_on] > 0 and res["p.K_theta"][i_off] == 0.0
    w = np.sqrt(9.80665 / 0.5)
    assert abs(res["p.C_theta"][i_off] - 2 * 0.001 * 10.0 * 0.25 * w) < 1e-9


def test_circular_excitation_gives_conical_motion():
    W = 2.0                                                       # below resonance sqrt(3/0.5) = 2.449
    model = vl.compile(PendulumRig(g=3.0))
    res = model.simulate(t_end=70.0, dt_out=0.01, inputs=dict(BASE_INPUTS, zeta=0.05),
                         params={"base.A": 0.02, "base.W": W})
    t = res.t
    sel = t > 50.0
    M = np.column_stack([np.cos(W * t[sel]), np.sin(W * t[sel])])
    phases, amps = [], []
    for k in (1, 2):
        y = res[f"p.theta[{k}]"][sel]
        (a, b), *_ = np.linalg.lstsq(M, y, rcond=None)
        fit = M @ [a, b]
        assert np.max(np.abs(y - fit)) < 0.02 * np.max(np.abs(y))   # steady sinusoid at the excitation
        phases.append(np.arctan2(b, a))
        amps.append(np.hypot(a, b))
    dphi = np.degrees((phases[0] - phases[1] + np.pi) % (2 * np.pi) - np.pi)
    assert amps[0] > 1e-3 and abs(amps[0] / amps[1] - 1) < 0.01
    assert abs(abs(dphi) - 90.0) < 2.0
    # forced linear response amplitude (A W^2 / l) / (omega^2 - W^2) for small damping
    w2 = 3.0 / 0.5
    expect = 0.02 * W ** 2 / 0.5 / np.hypot(w2 - W ** 2, 2 * 0.05 * np.sqrt(w2) * W)
    assert abs(amps[0] / expect - 1) < 0.02
