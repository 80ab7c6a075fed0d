"""Models for the events-per-second figures of ``bench_core.py`` (``--models sampled,pwm``).

* ``sampled``: a first-order lag ``T x' = u - x`` whose input is a zero-order hold of
  ``sin(2 pi t)`` sampled every ``period`` (1 ms): 1,000 time events in 1 s, each a discrete
  update that changes the equations.
* ``pwm``: a buck converter leg: 24 V source, ideal closing switch driven by :class:`PWM`
  (10 kHz, duty 0.4), free-wheeling ideal diode, L = 1 mH, C = 100 uF, R = 5 Ohm load.
  Per carrier period one period-start time event, one switch-off time event, and the diode's
  two state events (it takes over the inductor current when the switch opens and hands it back
  when it closes).
"""
from __future__ import annotations

import math

import casadi as ca

import vlvl as vl
from vlvl.blocks.discrete import PWM
from vlvl.blocks.sources import Constant
from vlvl.electrical.analog.basic import Capacitor, Ground, Inductor, Resistor
from vlvl.electrical.analog.ideal import IdealClosingSwitch, IdealDiode
from vlvl.electrical.analog.sources import ConstantVoltage


class SampledLag(vl.Component):
    """T x' = y - x with y = sin(2 pi t) held at the samples k * period."""

    T = vl.Parameter(0.05, unit="s")
    period = vl.Parameter(1e-3, unit="s")
    x = vl.Variable(0.0, fixed=True)
    y = vl.Variable(0.0, discrete=True)
    count = vl.Integer(1, description="Index of the next sample")

    def equations(self):
        t_next = self.count * self.period
        self.when(self.time >= t_next,
                  self.assign(self.y, ca.sin(2 * math.pi * self.time)),
                  self.assign(self.count, self.pre(self.count) + 1))
        self.eq(self.T * self.der(self.x), self.y - self.x)


class BuckLeg(vl.Component):
    """PWM-driven buck converter leg (switch, free-wheeling diode, LC filter, resistive load)."""

    def __init__(self, f=10e3, duty=0.4, **kw):
        super().__init__(**kw)
        self.source = ConstantVoltage(V=24.0)
        self.switch = IdealClosingSwitch()
        self.diode = IdealDiode()
        self.inductor = Inductor(L=1e-3, i=vl.Start(0.0, fixed=True))
        self.capacitor = Capacitor(C=100e-6, v=vl.Start(0.0, fixed=True))
        self.load = Resistor(R=5.0)
        self.ground = Ground()
        self.pwm = PWM(f=f)
        self.duty = Constant(k=duty)
        self.connect(self.duty.y, self.pwm.u)
        self.connect(self.pwm.y, self.switch.control)
        self.connect(self.source.p, self.switch.p)
        self.connect(self.switch.n, self.diode.n, self.inductor.p)
        self.connect(self.inductor.n, self.capacitor.p, self.load.p)
        self.connect(self.source.n, self.diode.p, self.capacitor.n, self.load.n, self.ground.p)


def events_per_second(model_factory, t_end, dt_out, repeat=3, **sim):
    """Steady simulate of the model: wall, events, time and state events per wall second."""
    import time
    model = vl.compile(model_factory(), codegen=False)
    model.simulate(t_end=t_end, dt_out=dt_out, **sim)
    best = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = model.simulate(t_end=t_end, dt_out=dt_out, **sim)
        wall = time.perf_counter() - t0
        if best is None or wall < best[0]:
            best = (wall, res)
    wall, res = best
    st = res.stats
    return {"wall": wall, "events": st["events"], "time_events": st["time_events"],
            "state_events": st["state_events"], "events_per_s": st["events"] / wall,
            "time_events_per_s": st["time_events"] / wall, "steps": st["steps"],
            "integrator_calls": st["integrator_calls"], "time_in_idas": st.get("time_in_idas"),
            "rtf": t_end / wall, "result": res}
