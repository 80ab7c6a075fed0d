"""Continuous blocks against closed forms: step responses, equivalent realizations, filters, limits."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.blocks import (PI, PID, Add, Constant, CriticalDamping, Derivative, FirstOrder, Integrator,
                         LimIntegrator, LimPID, LowpassButterworth, Notch, Replicator, SecondOrder, StateSpace,
                         TransferFunction)

from . import PlainSine


class Driven(vl.Component):
    """A source driving each of the given blocks through its input ``u``."""

    def __init__(self, source, **blocks):
        super().__init__()
        self.src = source
        for name, blk in blocks.items():
            setattr(self, name, blk)
            self.connect(self.src.y, blk.u)


def simulate(model, t_end, dt_out=0.001, **kw):
    return vl.compile(model).simulate(t_end=t_end, dt_out=dt_out, rtol=1e-10, atol=1e-12, **kw)


def test_first_order_and_integrator_step():
    res = simulate(Driven(Constant(k=1.0), fo=FirstOrder(k=2.0, T=0.5, initType="InitialState"),
                          it=Integrator(k=3.0, y_start=1.0)), 2.0)
    t = res.t
    assert np.max(np.abs(res["fo.y"] - 2.0 * (1 - np.exp(-t / 0.5)))) < 1e-8
    assert np.max(np.abs(res["it.y"] - (1.0 + 3.0 * t))) < 1e-8


def test_first_order_steady_state_init():
    res = simulate(Driven(Constant(k=0.7), fo=FirstOrder(k=2.0, T=0.5, initType="SteadyState")), 1.0)
    assert np.max(np.abs(res["fo.y"] - 1.4)) < 1e-9


@pytest.mark.parametrize("D", [0.3, 1.0, 2.5])
def test_second_order_step(D):
    w = 2.0
    res = simulate(Driven(Constant(k=1.0), so=SecondOrder(k=1.5, w=w, D=D, initType="InitialState")), 6.0)
    t = res.t
    if D < 1:
        wd = w * math.sqrt(1 - D * D)
        y = 1 - np.exp(-D * w * t) * (np.cos(wd * t) + D / math.sqrt(1 - D * D) * np.sin(wd * t))
    elif D == 1:
        y = 1 - np.exp(-w * t) * (1 + w * t)
    else:
        r = math.sqrt(D * D - 1)
        s1, s2 = -w * (D - r), -w * (D + r)
        y = 1 + (s2 * np.exp(s1 * t) - s1 * np.exp(s2 * t)) / (s1 - s2)
    assert np.max(np.abs(res["so.y"] - 1.5 * y)) < 1e-8
    assert np.max(np.abs(res["so.yd"] - np.gradient(1.5 * y, t))[1:-1]) < 1e-5   # central differences


def test_transfer_function_equals_state_space():
    # (s + 3) / (s^2 + 2 s + 5) in controller canonical form
    model = Driven(PlainSine(f=0.7),
                   tf=TransferFunction(b=[1.0, 3.0], a=[1.0, 2.0, 5.0], initType="InitialState"),
                   tf2=TransferFunction(b=[2.0, 0.0], a=[4.0, 2.0], initType="SteadyState"),
                   rep=Replicator(nout=1))
    model.ss = StateSpace(A=[[-2.0, -5.0], [1.0, 0.0]], B=[[1.0], [0.0]], C=[[1.0, 3.0]], initType="InitialState")
    model.connect(model.rep.y, model.ss.u)
    res = simulate(model, 5.0)
    assert np.max(np.abs(res["tf.y"] - res["ss.y[1]"])) < 1e-8
    # x = x_scaled / a_end is the controller canonical state of the StateSpace realization
    assert np.max(np.abs(res["tf.x[1]"] - res["ss.x[1]"])) < 1e-8
    assert np.max(np.abs(res["tf.x[2]"] - res["ss.x[2]"])) < 1e-8
    assert np.max(np.abs(res["tf.x[2]"] - res["tf.x_scaled[2]"] / 5.0)) < 1e-12
    # 2 s / (4 s + 2): a scaled derivative; with u = sin, y -> analytic steady state + transient
    w = 2 * math.pi * 0.7
    t = res.t
    # y = (2 s/(4 s + 2)) sin(w t) starting at rest (x_scaled = 0 since u(0) = 0): closed form
    a = 0.5   # pole at -a
    amp = 0.5 * w / math.sqrt(w * w + a * a)
    phase = math.atan2(a, w)
    y = amp * np.sin(w * t + phase) - amp * math.sin(phase) * np.exp(-a * t)
    assert np.max(np.abs(res["tf2.y"] - y)) < 1e-7


def test_pi_and_pid_step():
    res = simulate(Driven(Constant(k=1.0), pi=PI(k=2.0, T=0.5, initType="InitialState"),
                          pid=PID(k=2.0, Ti=0.5, Td=0.1, Nd=10.0, initType="InitialState")), 1.0,
                   dt_out=1e-4)
    t = res.t
    assert np.max(np.abs(res["pi.y"] - 2.0 * (1.0 + t / 0.5))) < 1e-8
    # k (u + t/Ti + Td/T exp(-t/T) u), T = Td/Nd
    assert np.max(np.abs(res["pid.y"] - 2.0 * (1.0 + 2.0 * t + 10.0 * np.exp(-100.0 * t)))) < 1e-6
    assert res.final("pid.I.y") == pytest.approx(2.0, abs=1e-9)
    assert res.final("pid.D.x") == pytest.approx(1.0, abs=1e-9)


def test_derivative_block():
    res = simulate(Driven(PlainSine(f=0.2), d=Derivative(k=1.0, T=1e-3, initType="InitialState")), 2.0)
    w = 2 * math.pi * 0.2
    late = res.t > 0.05
    assert np.max(np.abs(res["d.y"][late] - w * np.cos(w * res.t[late]))) < 2e-3 * w


def _amplitude(res, name, t_from):
    mask = res.t >= t_from
    return 0.5 * (np.max(res[name][mask]) - np.min(res[name][mask]))


def test_butterworth_dc_gain_and_cutoff():
    dc = simulate(Driven(Constant(k=1.0), b2=LowpassButterworth(n=2, f=2.0, initType="SteadyState"),
                         b3=LowpassButterworth(n=3, f=2.0, gain=2.0, initType="InitialState")), 5.0)
    assert np.max(np.abs(dc["b2.y"] - 1.0)) < 1e-9
    assert dc.final("b3.y") == pytest.approx(2.0, abs=1e-6)
    f = 1.5
    res = simulate(Driven(PlainSine(f=f), b2=LowpassButterworth(n=2, f=f), b3=LowpassButterworth(n=3, f=f),
                          b4=LowpassButterworth(n=4, f=f), cd=CriticalDamping(n=3, f=f)), 12.0, dt_out=2e-4)
    for name in ("b2.y", "b3.y", "b4.y", "cd.y"):
        assert _amplitude(res, name, 8.0) == pytest.approx(1 / math.sqrt(2), abs=2e-4), name
    assert res["b4.x1[2]"].shape == res.t.shape and "b3.xr" in res
    # -40 dB per decade above the cut-off for n = 2: |H| = 1/sqrt(1 + 10^4) one decade up
    lo = simulate(Driven(PlainSine(f=f), lo=LowpassButterworth(n=2, f=f / 10)), 60.0, dt_out=1e-3)
    assert _amplitude(lo, "lo.y", 50.0) == pytest.approx(1 / math.sqrt(1 + 1e4), rel=2e-3)


def test_critical_damping_step_unnormalized():
    f = 1.0
    res = simulate(Driven(Constant(k=1.0), cd=CriticalDamping(n=2, f=f, normalized=False,
                                                               initType="InitialState")), 2.0)
    w, t = 2 * math.pi * f, res.t
    assert np.max(np.abs(res["cd.x[1]"] - (1 - np.exp(-w * t)))) < 1e-8
    assert np.max(np.abs(res["cd.y"] - (1 - np.exp(-w * t) * (1 + w * t)))) < 1e-8


def test_notch_blocks_its_frequency():
    f0 = 2.0
    res = simulate(Driven(PlainSine(f=f0), n=Notch(f0=f0, Q=2.0)), 10.0, dt_out=1e-3)
    assert _amplitude(res, "n.y", 7.0) < 2e-3
    res = simulate(Driven(PlainSine(f=f0 / 50), n=Notch(f0=f0, Q=2.0)), 60.0, dt_out=1e-2)
    assert _amplitude(res, "n.y", 30.0) == pytest.approx(1.0, abs=2e-3)


def test_lim_integrator_saturates_and_recovers_at_once():
    # u = sin(pi t / 2): the free integral (1 - cos(pi t/2)) 2/pi reaches outMax = 0.5 at t1; the
    # output holds until u turns negative at t = 2 and then decreases at once (no windup) to
    # outMin = -0.5, reached at t2, where it holds until u turns positive at t = 4
    res = simulate(Driven(PlainSine(f=0.25), li=LimIntegrator(outMax=0.5), it=Integrator()), 4.5)
    t, y = res.t, res["li.y"]
    c = np.cos(math.pi * t / 2)
    t1 = 2 / math.pi * math.acos(1 - math.pi / 4)
    t2 = 4 - 2 / math.pi * math.acos(math.pi / 2 - 1)
    expected = np.select([t < t1, t < 2.0, t < t2, t < 4.0],
                         [(1 - c) * 2 / math.pi, 0.5, 0.5 - (c + 1) * 2 / math.pi, -0.5],
                         -0.5 + (1 - c) * 2 / math.pi)
    assert np.max(np.abs(y - expected)) < 1e-7
    assert np.max(y) < 0.5 + 1e-9 and np.min(y) > -0.5 - 1e-9
    ev = [te for te, _ in res.events]
    for te in (t1, 2.0, t2, 4.0):
        assert any(abs(e - te) < 1e-8 for e in ev), te
    # the unlimited integrator returns to 0.5 only at t = 4 - t1: 4 - t1 - 2 s later than li
    k = np.searchsorted(t, 3.0)
    assert res["it.y"][k] > 0.5 > y[k]


class LimPIDLoop(vl.Component):
    """LimPID (PI) on an integrator plant x' = y - 0.4 with setpoint 1."""

    def __init__(self, **kw):
        super().__init__()
        self.setpoint = Constant(k=1.0)
        self.pid = LimPID(**kw)
        self.plant = Integrator(y_start=0.0)
        self.load = Constant(k=0.4)
        self.sub = Add(k1=1.0, k2=-1.0)
        self.connect(self.setpoint.y, self.pid.u_s)
        self.connect(self.plant.y, self.pid.u_m)
        self.connect(self.pid.y, self.sub.u1)
        self.connect(self.load.y, self.sub.u2)
        self.connect(self.sub.y, self.plant.u)


def test_lim_pid_limits_output_and_settles():
    res = simulate(LimPIDLoop(controllerType="PI", k=5.0, Ti=0.2, yMax=1.0, initType="InitialState"), 10.0,
                   dt_out=1e-3)
    assert np.max(res["pid.y"]) <= 1.0 + 1e-9 and res.at("pid.y", 0.01) == pytest.approx(1.0)
    assert res.final("plant.y") == pytest.approx(1.0, abs=1e-6)
    assert res.final("pid.y") == pytest.approx(0.4, abs=1e-6)     # integral action carries the load
    assert res.final("pid.I.y") == pytest.approx(0.4 / 5.0, abs=1e-6)
    pd = simulate(LimPIDLoop(controllerType="PD", k=5.0, Td=0.1, yMax=10.0, initType="InitialState"), 5.0)
    assert pd.final("plant.y") == pytest.approx(1.0 - 0.4 / 5.0, abs=1e-5)   # offset without I: k e = load
    assert "pid.D.x" in pd and "pid.I.y" not in pd


class ResetDriven(vl.Component):
    u = vl.BooleanInput()

    def __init__(self):
        super().__init__()
        self.one = Constant(k=1.0)
        self.it = Integrator(use_reset=True, y_start=0.25)
        self.connect(self.one.y, self.it.u)
        self.connect(self.u, self.it.reset)


def test_integrator_reset_to_y_start():
    res = vl.compile(ResetDriven()).simulate(t_end=1.0, dt_out=0.01, inputs={"u": lambda t: 0.4 < t < 0.5})
    assert res.at("it.y", 0.3) == pytest.approx(0.55, abs=1e-9)
    assert res.final("it.y") == pytest.approx(0.25 + 0.6, abs=1e-8)     # reset at t = 0.4


def test_math_and_nonlinear_blocks():
    from vlvl.blocks import (Abs, DeadZone, Division, Feedback, Limiter, Max, Min, Product, Sign,
                             SlewRateLimiter, Sqrt, Sum)

    class M(vl.Component):
        def __init__(self):
            super().__init__()
            self.s = PlainSine(amplitude=2.0, f=1.0)
            self.c = Constant(k=0.5)
            self.lim = Limiter(uMax=1.0)
            self.dz = DeadZone(uMax=1.0, uMin=-0.5)
            self.abs = Abs()
            self.sign = Sign()
            self.sqrt = Sqrt()
            self.slew = SlewRateLimiter(Rising=3.0, Td=1e-4)
            self.mx, self.mn, self.prod, self.div, self.fb = Max(), Min(), Product(), Division(), Feedback()
            self.sum = Sum(nin=2, k=[2.0, -1.0])
            self.mux = Replicator(nout=2)
            for blk in (self.lim, self.dz, self.abs, self.sign, self.slew):
                self.connect(self.s.y, blk.u)
            self.three = Constant(k=3.0)
            self.shift = Add()
            self.connect(self.s.y, self.shift.u1)
            self.connect(self.three.y, self.shift.u2)
            self.connect(self.shift.y, self.sqrt.u)
            for blk in (self.mx, self.mn, self.prod, self.div):
                self.connect(self.s.y, blk.u1)
                self.connect(self.c.y, blk.u2)
            self.connect(self.s.y, self.fb.u1)
            self.connect(self.c.y, self.fb.u2)
            self.connect(self.s.y, self.mux.u)
            self.connect(self.mux.y, self.sum.u)

    res = simulate(M(), 2.0)
    u = 2.0 * np.sin(2 * np.pi * res.t)
    # rows at events hold the left limit, located within 1e-10 s: deviations of |du/dt| 1e-10
    assert np.max(np.abs(res["lim.y"] - np.clip(u, -1, 1))) < 1e-8
    assert np.max(np.abs(res["dz.y"] - np.where(u > 1, u - 1, np.where(u < -0.5, u + 0.5, 0.0)))) < 1e-8
    assert np.max(np.abs(res["abs.y"] - np.abs(u))) < 1e-8
    away = np.abs(u) > 1e-6
    assert np.all(res["sign.y"][away] == np.sign(u[away]))
    assert np.max(np.abs(res["sqrt.y"] - np.sqrt(u + 3.0))) < 1e-8
    assert np.max(np.abs(res["mx.y"] - np.maximum(u, 0.5))) < 1e-8
    assert np.max(np.abs(res["mn.y"] - np.minimum(u, 0.5))) < 1e-8
    assert np.max(np.abs(res["prod.y"] - 0.5 * u)) < 1e-8
    assert np.max(np.abs(res["div.y"] - 2.0 * u)) < 1e-8
    assert np.max(np.abs(res["fb.y"] - (u - 0.5))) < 1e-8
    assert np.max(np.abs(res["sum.y"] - u)) < 1e-8
    # slew rate: |der(y)| <= 3 while |du/dt| reaches 4 pi; within the limits y follows u (Td = 0.1 ms)
    keep = np.diff(res.t) > 1e-6                      # skip the repeated rows at events
    dy = (np.diff(res["slew.y"]) / np.maximum(np.diff(res.t), 1e-6))[keep]
    assert np.max(np.abs(dy)) < 3.0 + 1e-6
    assert np.max(np.abs(dy)) > 3.0 - 1e-6
    # the kinks are events: |u| at zero, the limiter and dead-zone corners
    assert len(res.events) >= 8


def test_vector_parameters_are_tunable_without_rebuild():
    model = vl.compile(Driven(Constant(k=1.0), tf=TransferFunction(b=[2.0], a=[0.5, 1.0], initType="InitialState")))
    res = model.simulate(t_end=1.0, dt_out=0.01)
    assert np.max(np.abs(res["tf.y"] - 2.0 * (1 - np.exp(-res.t / 0.5)))) < 1e-7
    before = dict(model.build_counts)
    res = model.simulate(t_end=1.0, dt_out=0.01, params={"tf.a[1]": 0.25, "tf.b[1]": 3.0})
    assert np.max(np.abs(res["tf.y"] - 3.0 * (1 - np.exp(-res.t / 0.25)))) < 1e-7
    assert model.build_counts == before
