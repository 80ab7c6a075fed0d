"""Sources, sampled and logical blocks: values, exact switching instants, latches and delays."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.blocks import (PWM, BooleanPulse, BooleanStep, Constant, Element, Integrator, KinematicPTP, Latch,
                         OnDelay, Pulse, Ramp, RSFlipFlop, SampleTrigger, Sine, Step, TimeTable,
                         ZeroOrderHold)

from . import PlainSine


def simulate(model, t_end, dt_out=0.01, **kw):
    return vl.compile(model).simulate(t_end=t_end, dt_out=dt_out, rtol=1e-10, atol=1e-12, **kw)


class Sources(vl.Component):
    def __init__(self, **blocks):
        super().__init__()
        for name, blk in blocks.items():
            setattr(self, name, blk)


def rises(res, name):
    y = res[name]
    return res.t[1:][np.diff(y) > 0]


def falls(res, name):
    y = res[name]
    return res.t[1:][np.diff(y) < 0]


def test_sine_values():
    res = simulate(Sources(s=Sine(amplitude=2.0, f=1.5, phase=0.3, offset=0.5, startTime=0.2)), 1.0, 0.001)
    t = res.t
    expected = 0.5 + np.where(t < 0.2, 0.0, 2.0 * np.sin(2 * math.pi * 1.5 * (t - 0.2) + 0.3))
    ok = np.abs(t - 0.2) > 1e-9
    assert np.max(np.abs(res["s.y"] - expected)[ok]) < 1e-12


def test_ramp_step_and_table_values():
    res = simulate(Sources(r=Ramp(height=2.0, duration=0.4, offset=-1.0, startTime=0.3),
                           s=Step(height=3.0, offset=1.0, startTime=0.55),
                           tt=TimeTable(table=[[0.0, 0.0], [0.25, 1.0], [0.25, 3.0], [0.75, 2.0]])), 1.0,
                   0.001)
    t = res.t
    ramp = -1.0 + np.clip((t - 0.3) / 0.4, 0.0, 1.0) * 2.0
    step = 1.0 + np.where(t < 0.55, 0.0, 3.0)
    table = np.where(t < 0.25, 4.0 * t, 3.0 - 2.0 * (t - 0.25))      # last segment extrapolated
    away = lambda *ts: np.all([np.abs(t - x) > 1e-9 for x in ts], axis=0)   # noqa: E731
    assert np.max(np.abs(res["r.y"] - ramp)) < 1e-10
    assert np.max(np.abs(res["s.y"] - step)[away(0.55)]) < 1e-10
    assert np.max(np.abs(res["tt.y"] - table)[away(0.25)]) < 1e-10
    ev = [te for te, _ in res.events]
    for te in (0.3, 0.7, 0.55, 0.25):
        assert any(abs(e - te) < 1e-9 for e in ev), te


class PTP(vl.Component):
    """KinematicPTP acceleration integrated twice (speed and position), as in PID_Controller."""

    def __init__(self, **kw):
        super().__init__()
        self.ptp = KinematicPTP(**kw)
        self.sel = Element(nin=self.ptp.nout, index=1)
        self.speed = Integrator()
        self.position = Integrator()
        self.connect(self.ptp.y, self.sel.u)
        self.connect(self.sel.y, self.speed.u)
        self.connect(self.speed.y, self.position.u)


def test_kinematic_ptp_with_and_without_constant_speed_phase():
    # deltaq = pi/2, qd_max = qdd_max = 1 (PID_Controller): accelerate 1 s, cruise until pi/2 s, brake 1 s
    res = simulate(PTP(startTime=0.5, deltaq=[math.pi / 2], qd_max=[1.0], qdd_max=[1.0]), 4.0, 0.001)
    for t, acc in ((0.4, 0.0), (1.0, 1.0), (1.7, 0.0), (2.5, -1.0), (3.5, 0.0)):
        assert res.at("ptp.y[1]", t) == pytest.approx(acc, abs=1e-12)
    ev = [te for te, _ in res.events]
    for te in (0.5, 1.5, 0.5 + math.pi / 2, 1.5 + math.pi / 2):
        assert any(abs(e - te) < 1e-9 for e in ev), te
    assert res.at("speed.y", 1.8) == pytest.approx(1.0, abs=1e-9)
    assert res.final("speed.y") == pytest.approx(0.0, abs=1e-9)
    assert res.final("position.y") == pytest.approx(math.pi / 2, abs=1e-8)
    # no constant-speed phase: deltaq = 1, qd_max = 2, qdd_max = 1 -> triangle 1 s + 1 s
    res = simulate(PTP(startTime=0.0, deltaq=[1.0], qd_max=[2.0], qdd_max=[1.0]), 3.0, 0.001)
    assert res.at("speed.y", 1.0) == pytest.approx(1.0, abs=1e-9)
    assert res.final("position.y") == pytest.approx(1.0, abs=1e-8)


def test_pulse_and_boolean_pulse_edges():
    res = simulate(Sources(p=Pulse(amplitude=2.0, width=30.0, period=0.25, offset=0.5, startTime=0.1),
                           bp=BooleanPulse(width=20.0, period=0.2, startTime=0.05)), 1.0, 0.01)
    assert np.allclose(rises(res, "p.y"), [0.1, 0.35, 0.6, 0.85], atol=1e-9)
    assert np.allclose(falls(res, "p.y"), [0.175, 0.425, 0.675, 0.925], atol=1e-9)
    assert res.at("p.y", 0.05) == 0.5 and res.at("p.y", 0.15) == 2.5
    assert np.allclose(rises(res, "bp.y"), [0.05, 0.25, 0.45, 0.65, 0.85], atol=1e-9)
    assert np.allclose(falls(res, "bp.y"), [0.09, 0.29, 0.49, 0.69, 0.89], atol=1e-9)


class Counter(vl.Component):
    u = vl.BooleanInput()
    n = vl.Integer(0)
    t_last = vl.Variable(-1.0, discrete=True)

    def equations(self):
        self.when(self.u, self.assign(self.n, self.pre(self.n) + 1), self.assign(self.t_last, self.time))


def test_sample_trigger_fires_once_per_sample():
    m = Sources(st=SampleTrigger(period=0.1, startTime=0.05), c=Counter())
    m.connect(m.st.y, m.c.u)
    res = simulate(m, 1.0)
    assert res.final("c.n") == 10 and res.final("st.count") == 10
    assert res.final("c.t_last") == pytest.approx(0.95, abs=1e-9)
    assert np.all(res["st.y"] == 0.0)      # true only during the event iteration


def test_latch_stays_true():
    model = vl.compile(Latch())
    res = model.simulate(t_end=1.0, dt_out=0.05, inputs={"u": lambda t: 0.1 < t < 0.3 or 0.6 < t < 0.7})
    assert res.at("y", 0.05) == 0.0
    assert res.at("y", 0.2) == 1.0 and res.at("y", 0.5) == 1.0 and res.final("y") == 1.0
    assert res.final("t_set") == pytest.approx(0.1, abs=1e-9)   # not moved by the second pulse


def test_rs_flip_flop():
    model = vl.compile(RSFlipFlop())
    res = model.simulate(t_end=1.0, dt_out=0.01,
                         inputs={"S": lambda t: 0.1 < t < 0.2 or 0.7 < t < 0.8, "R": lambda t: 0.4 < t < 0.5})
    for t, q in ((0.05, 0), (0.15, 1), (0.3, 1), (0.45, 0), (0.6, 0), (0.75, 1), (0.95, 1)):
        assert res.at("Q", t) == q and res.at("QI", t) == 1 - q


def test_on_delay_switching_time_is_exact():
    model = vl.compile(OnDelay(delayTime=0.1))
    # the first pulse (0.2..0.25) is shorter than the delay: no output; the second one rises at 0.4
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": lambda t: 0.2 <= t < 0.25 or 0.4 <= t < 0.8})
    up, down = rises(res, "y"), falls(res, "y")
    assert len(up) == 1 and up[0] == pytest.approx(0.5, abs=1e-9)
    assert len(down) == 1 and down[0] == pytest.approx(0.8, abs=1e-9)
    odd = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": lambda t: t >= 0.237})
    assert rises(odd, "y")[0] == pytest.approx(0.337, abs=1e-9)


def test_on_delay_after_boolean_step():
    m = Sources(step=BooleanStep(startTime=0.3), od=OnDelay(delayTime=0.25))
    m.connect(m.step.y, m.od.u)
    res = simulate(m, 1.0, 0.1)
    assert rises(res, "step.y")[0] == pytest.approx(0.3, abs=1e-9)
    assert rises(res, "od.y")[0] == pytest.approx(0.55, abs=1e-9)


def test_zero_order_hold_values():
    f, T = 1.3, 0.1
    m = Sources(src=PlainSine(f=f), zoh=ZeroOrderHold(samplePeriod=T, startTime=0.0))
    m.connect(m.src.y, m.zoh.u)
    res = simulate(m, 1.0, 0.01)
    t = res.t
    k = np.floor(t / T + 1e-6)
    mid = np.abs(t / T - np.round(t / T)) > 1e-6          # away from the sample instants
    held = np.sin(2 * math.pi * f * k * T)
    assert np.max(np.abs(res["zoh.y"] - held)[mid]) < 1e-9
    assert res.final("zoh.count") == 10


def test_pwm_duty_cycle_and_switching_times():
    f, duty = 10.0, 0.3
    m = Sources(d=Constant(k=duty), pwm=PWM(f=f))
    m.connect(m.d.y, m.pwm.u)
    res = simulate(m, 1.0, 0.01)
    assert res.at("pwm.y", 0.0) == 1.0
    assert np.allclose(falls(res, "pwm.y"), np.arange(10) / f + duty / f, atol=1e-9)
    assert np.allclose(rises(res, "pwm.y"), np.arange(1, 10) / f, atol=1e-9)
    # a ramping duty: switch-off where u(t) meets the carrier (t - k/f) f, i.e. t = (k + a k/f)/(f - a)
    a = 0.5
    m = Sources(d=Ramp(height=a, duration=1.0), pwm=PWM(f=f))
    m.connect(m.d.y, m.pwm.u)
    res = simulate(m, 1.0, 0.01)
    ks = np.arange(1, 10)       # u(0) = 0: off from the start of the first period
    t_off = (ks / f) * f / (f - a)
    assert res.at("pwm.y", 0.0) == 0.0
    assert np.allclose(falls(res, "pwm.y"), t_off, atol=1e-9)
