"""Modelica.Electrical.PowerConverters.Examples.DCAC.PolyphaseTwoLevel.ThreePhaseTwoLevel_PWM (MSL 4f119bb3).

Open-circuit three-phase two-level bridge (ideal GTO thyristors with anti-parallel diodes) on
+-uMax/2 = +-1.2247449 V (DC midpoint grounded), driven by space vector PWM (f = 100 Hz,
uMax = sqrt(6)) with the reference phasor sqrt(2)*(cos 4 pi t, sin 4 pi t). The leg potentials
(potentialSensor.phi) feed a Harmonic(f = 2 Hz, k = 1) on phase 1 and, through ToSpacePhasor and a
Rotator by the angle 4 pi t (integrator.y), two second-order critical damping low-pass filters
(f_cut = 1 Hz, InitialOutput y_start = {sqrt(2), 0}) and ToPolar.

Compared (tube 2e-3): every listed signal. The leg potentials are switched (two levels); they
pass because each switching instant of the SVPWM is an exact time event here. MSL's
``Blocks.Math.Harmonic`` and ``Blocks.Continuous.Filter`` (critical damping, alpha =
sqrt(10^(3/(10*order)) - 1) = 0.64229 for order 2) are written locally below (vlvl's
``CriticalDamping`` uses another normalization constant, see issue 11).

Span: the full 2 s take several minutes (about 1400 switching events at a few events per wall
second with the current event iteration), so the test compares the first ``COMPARE_UNTIL``
seconds (the filter transient and the first Harmonic sample at 0.5 s); the whole span runs with
``python <this file> --full``.
"""
import math
import sys

import casadi as ca

import vlvl as vl
from vlvl.blocks.continuous import Integrator
from vlvl.blocks.sources import Constant, Cosine, Sine
from vlvl.electrical.analog import ConstantVoltage, Ground
from vlvl.electrical.machines import Rotator, ToPolar, ToSpacePhasor
from vlvl.electrical.multiphase import PotentialSensor
from vlvl.electrical.powerconverters import PWM, Polyphase2Level

COMPARE_UNTIL = 0.6
SIMULATE = {"t_end": COMPARE_UNTIL, "rtol": 1e-6, "atol": 1e-9}

# compared by switching instants and levels (_switching.py), the others in the tube
SWITCHED = ["potentialSensor.phi[1]", "potentialSensor.phi[2]", "potentialSensor.phi[3]"]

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


class Filter(vl.Component):
    """MSL ``Blocks.Continuous.Filter`` (CriticalDamping, LowPass, order 2, normalized, InitialOutput)."""
    f_cut = vl.Parameter(1.0, unit="Hz")
    y_start = vl.Parameter(0.0)
    u = vl.RealInput()
    y = vl.RealOutput()
    x = vl.Variable([0.0, 0.0], description="Filter states")

    def equations(self):
        alpha = math.sqrt(10 ** (3 / (10 * 2)) - 1)
        r = -2 * math.pi * self.f_cut / alpha
        self.eq(self.der(self.x[0]), r * (self.x[0] - self.u))
        self.eq(self.der(self.x[1]), r * (self.x[1] - self.x[0]))
        self.eq(self.y, self.x[1])
        self.initial_eq(self.x[1], self.y_start)
        self.initial_eq(self.der(self.x[0]), 0.0)


class ThreePhaseTwoLevel_PWM(vl.Component):  # noqa: N801
    def __init__(self, **kw):
        super().__init__(**kw)
        rms, f = 1.0, 2.0
        u_max = math.sqrt(2 * 3) * rms
        self.cosine = Cosine(amplitude=rms * math.sqrt(2), f=f)
        self.sine = Sine(amplitude=rms * math.sqrt(2), f=f)
        self.pwm = PWM(uMax=u_max, f=100.0)
        self.multiPhase2Level = Polyphase2Level(m=3)
        self.dcPos = ConstantVoltage(V=u_max / 2)
        self.dcNeg = ConstantVoltage(V=u_max / 2)
        self.ground = Ground()
        self.potentialSensor = PotentialSensor(m=3)
        self.harmonic = Harmonic(f=f, k=1.0)
        self.toSpacePhasor = ToSpacePhasor(m=3)
        self.const = Constant(k=f)
        self.integrator = Integrator(k=2 * math.pi)
        self.rotator = Rotator()
        self.filter = [Filter(f_cut=0.5 * f, y_start=math.sqrt(2)), Filter(f_cut=0.5 * f, y_start=0.0)]
        self.toPolar = ToPolar()
        self.connect(self.cosine.y, self.pwm.u[0])
        self.connect(self.sine.y, self.pwm.u[1])
        self.connect(self.pwm.fire_p, self.multiPhase2Level.fire_p)
        self.connect(self.pwm.fire_n, self.multiPhase2Level.fire_n)
        self.connect(self.dcPos.p, self.multiPhase2Level.dc_p)
        self.connect(self.dcPos.n, self.dcNeg.p, self.ground.p)
        self.connect(self.dcNeg.n, self.multiPhase2Level.dc_n)
        self.connect(self.multiPhase2Level.ac, self.potentialSensor.plug_p)
        self.connect(self.potentialSensor.phi[0], self.harmonic.u)
        self.connect(self.potentialSensor.phi, self.toSpacePhasor.u)
        self.connect(self.const.y, self.integrator.u)
        self.connect(self.integrator.y, self.rotator.angle)
        self.connect(self.toSpacePhasor.y, self.rotator.u)
        for i in range(2):
            self.connect(self.rotator.y[i], self.filter[i].u)
            self.connect(self.filter[i].y, self.toPolar.u[i])


def build():
    return ThreePhaseTwoLevel_PWM()


if __name__ == "__main__":
    from _runner import main
    if "--full" in sys.argv:
        SIMULATE.pop("t_end")
    raise SystemExit(main(__file__))
