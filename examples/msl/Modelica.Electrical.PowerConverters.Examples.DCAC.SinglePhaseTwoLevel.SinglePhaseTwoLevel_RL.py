"""Modelica.Electrical.PowerConverters.Examples.DCAC.SinglePhaseTwoLevel.SinglePhaseTwoLevel_RL.

One two-level inverter leg (ideal GTO thyristors with anti-parallel diodes, Ron = Goff = 1e-5,
Vknee = 0) between +50 V and -50 V (two ConstantVoltage sources, midpoint grounded), driven by a
1 kHz SignalPWM whose duty cycle is the sine 0.5 + 0.5 sin(2 pi 50 t), sampled at every period
start. Load: R = 100 Ohm in series with L = 1 H (i(0) = 0) to ground. Two Harmonic blocks
(f = 1000 Hz, k = 1) give the cos/sin components of the 1 kHz harmonic of the AC voltage and the
load current in each 1 ms window (held, 0 before 1 ms).

Switching: one time event per period start (sample, turn-on) and one per turn-off; the
freewheeling diodes take the current over at each turn-off against the current (state events of
the diode curve parameters, located within the same event iteration).

Compared (tube 2e-3): all seven signals of the reference. ``inverter.ac.v`` and ``inverter.ac.i``
are switched signals: they pass because every switching instant is an exact event here (the tube
compare looks +-2 output intervals around the reference's event rows); the switching instants
themselves are checked separately in ``tests/electrical/test_powerconverters.py``.
"""
import math

import casadi as ca

import vlvl as vl
from vlvl.blocks.sources import Sine
from vlvl.electrical.analog import ConstantVoltage, CurrentSensor, Ground, Inductor, Resistor, VoltageSensor
from vlvl.electrical.powerconverters import SignalPWM, SinglePhase2Level

# compared by switching instants and levels (_switching.py), the others in the tube
SWITCHED = ["inverter.ac.v"]
SIMULATE = {"rtol": 1e-6, "atol": 1e-8}

class Mean(vl.Component):
    """MSL ``Blocks.Math.Mean`` core: ``der(x) = u``; at ``t = n/f`` (n >= 1) ``y := f*pre(x)``, ``reinit(x, 0)``."""
    f = vl.Parameter(50.0, unit="Hz")
    u = vl.Variable(description="Integrand (set by the owner)")
    x = vl.Variable(0.0, fixed=True, description="Integral of the input over the current window")
    y = vl.Variable(0.0, discrete=True, description="Mean of the last window (held)")
    n = vl.Integer(1, description="Index of the next sample")

    def equations(self):
        self.eq(self.der(self.x), self.u)
        self.when(self.time * self.f >= self.n,
                  self.assign(self.y, self.f * self.pre(self.x)),
                  self.reinit(self.x, 0.0),
                  self.assign(self.n, self.pre(self.n) + 1))


class Harmonic(vl.Component):
    """MSL ``Blocks.Math.Harmonic(f, k)``: mean1/mean2 of sqrt(2) cos/sin(2 pi k f t)*u; y_rms, y_arg (held)."""
    f = vl.Parameter(50.0, unit="Hz")
    k = vl.Parameter(1.0)
    u = vl.RealInput()
    y_rms = vl.Variable(0.0, discrete=True)
    y_arg = vl.Variable(0.0, discrete=True, unit="rad")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.mean1 = Mean(f=self.f)
        self.mean2 = Mean(f=self.f)

    def equations(self):
        w = 2 * math.pi * self.k * self.f * self.time
        self.eq(self.mean1.u, math.sqrt(2) * ca.cos(w) * self.u)
        self.eq(self.mean2.u, math.sqrt(2) * ca.sin(w) * self.u)
        self.eq(self.y_rms, ca.sqrt(self.mean1.y ** 2 + self.mean2.y ** 2))
        self.eq(self.y_arg, ca.atan2(self.mean2.y, self.mean1.y))


class SinglePhaseTwoLevel_RL(vl.Component):  # noqa: N801
    def __init__(self, **kw):
        super().__init__(**kw)
        f, f1 = 1000.0, 50.0
        self.constantVoltage_p = ConstantVoltage(V=50.0)
        self.constantVoltage_n = ConstantVoltage(V=50.0)
        self.ground = Ground()
        self.inverter = SinglePhase2Level()
        self.signalPWM = SignalPWM(useConstantDutyCycle=False, f=f)
        self.sine = Sine(amplitude=0.5, offset=0.5, f=f1)
        self.resistor = Resistor(R=100.0)
        self.inductor = Inductor(L=1.0, i=vl.Start(0.0, fixed=True))
        self.currentSensor = CurrentSensor()
        self.voltageSensor = VoltageSensor()
        self.fundamentalWaveVoltage = Harmonic(f=f, k=1.0)
        self.fundamentalWaveCurrent = Harmonic(f=f, k=1.0)
        self.connect(self.constantVoltage_p.p, self.inverter.dc_p)
        self.connect(self.constantVoltage_p.n, self.constantVoltage_n.p, self.ground.p)
        self.connect(self.constantVoltage_n.n, self.inverter.dc_n)
        self.connect(self.sine.y, self.signalPWM.dutyCycle)
        self.connect(self.signalPWM.fire, self.inverter.fire_p)
        self.connect(self.signalPWM.notFire, self.inverter.fire_n)
        self.connect(self.inverter.ac, self.resistor.p, self.voltageSensor.p)
        self.connect(self.resistor.n, self.inductor.p)
        self.connect(self.inductor.n, self.currentSensor.p)
        self.connect(self.currentSensor.n, self.ground.p, self.voltageSensor.n)
        self.connect(self.voltageSensor.v, self.fundamentalWaveVoltage.u)
        self.connect(self.currentSensor.i, self.fundamentalWaveCurrent.u)


def build():
    return SinglePhaseTwoLevel_RL()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
