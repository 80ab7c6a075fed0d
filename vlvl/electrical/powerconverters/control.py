"""Modulators (MSL ``PowerConverters.DCDC.Control.SignalPWM`` and ``DCAC.Control``): switching as events.

All modulators are *regularly sampled*: the reference is sampled at the start of every carrier
period ``T0_k = startTime + k/f`` (k = 0, 1, ...) and held for the period, so every switching
instant of the period is known at ``T0_k`` and is an exact time event (the relations depend on
time and discrete values only). They are written in the normalized time ``tau = (time -
startTime)*f``, so an instant is located to ~1e-12 of a period.

Sampling convention: ``count`` is the number of samples taken; the sample at ``T0_k`` is taken
when ``tau > count`` (strict), i.e. an instant ~1e-14 s after ``T0_k`` (the next event after the
initial time for ``k = 0``). The period phase is ``x = tau - max(count - 1, 0)`` in [0, 1).
To have the right switches already at the initial instant (MSL samples at the initial time), the
reference used before the first sample is the input itself (``u_eff = u`` while ``count = 0``,
evaluated at the initial point), so the first output row is MSL's.
"""
from __future__ import annotations

import math

import casadi as ca

from ...core import BooleanOutput, Component, Integer, Parameter, RealInput, Variable
from ...core.errors import ModelDefinitionError
from ..machines.spacephasors import from_space_phasor


class _SampledModulator(Component):
    """Common sample clock of the modulators (see the module docstring)."""

    partial = True
    f = Parameter(1000.0, unit="Hz", min=0.0, description="Switching frequency")
    startTime = Parameter(0.0, unit="s", description="Start time")
    count = Integer(0, description="Number of samples taken")

    def _clock(self, samples: list):
        """Sample ``(discrete_var, continuous_expr)`` pairs at every period start; return the
        period phase ``x`` and the effective (held, or the input before the first sample) values."""
        tau = (self.time - self.startTime) * self.f
        self.when(tau > self.count, *[self.assign(v, e) for v, e in samples],
                  self.assign(self.count, self.pre(self.count) + 1), description="carrier period start")
        first = self.count == 0
        return tau - ca.fmax(self.count - 1, 0), [ca.if_else(first, e, v) for v, e in samples]


class SignalPWM(_SampledModulator):
    """PWM from a duty cycle, sawtooth carrier (MSL ``DCDC.Control.SignalPWM``).

    ``dutyCycle`` is limited to [0, 1], sampled at every period start (zero order hold) and
    compared with the rising sawtooth ``x`` in [0, 1): ``fire = x < d_k``, so in period k the
    switch is on on ``[T0_k, T0_k + d_k/f)``. ``d_k = 1`` gives no turn-off, ``d_k = 0`` no turn-on.

    Ports
    -----
    dutyCycle : RealInput
        Duty cycle (only if not ``useConstantDutyCycle``).
    fire, notFire : BooleanOutput
        Firing signal and its complement.
    Parameters
    ----------
    useConstantDutyCycle : bool
        Structural; if true, ``constantDutyCycle`` is used. constantDutyCycle : 1.
    f : Hz
        Switching frequency. startTime : s start of the carrier.
    Variables
    ---------
    dutySample : 1
        Sampled (unlimited) duty cycle, discrete. duty : 1 limited duty cycle of the period.
    count
        Samples taken.
    """

    partial = False
    useConstantDutyCycle = Parameter(True, structural=True, description="Enables constant duty cycle")
    constantDutyCycle = Parameter(0.0, unit="1", min=0.0, max=1.0, description="Constant duty cycle")
    fire = BooleanOutput(description="Firing PWM signal")
    notFire = BooleanOutput(description="Firing not PWM signal")
    dutySample = Variable(0.0, discrete=True, description="Sampled duty cycle")
    duty = Variable(0.0, discrete=True, description="Limited duty cycle of the current period")

    def __init__(self, **kw):
        super().__init__(**kw)
        if not self.useConstantDutyCycle:
            self.dutyCycle = RealInput(unit="1", description="Duty cycle")

    def equations(self):
        u = self.constantDutyCycle if self.useConstantDutyCycle else self.dutyCycle
        x, (d,) = self._clock([(self.dutySample, u)])
        self.eq(self.duty, ca.fmin(ca.fmax(d, 0.0), 1.0))
        # d_k = 1: on for the whole period, also at its last instant (x reaches 1 just before the next sample)
        self.eq(self.fire, ca.logic_or(x < self.duty, self.duty >= 1.0))
        self.eq(self.notFire, ca.logic_not(self.fire))


# switching patterns of the six active vectors, phases 1..3 (index 0..5: 100, 110, 010, 011, 001, 101)
def _pattern_bit(k, phase):
    """1 if phase ``phase`` (0-based) is connected to dc_p in active vector ``k`` (0..5)."""
    r = ca.fmod(k - 2 * phase + 7, 6)       # phase j is on for k in {2j-1, 2j, 2j+1} (mod 6)
    return ca.if_else(r < 3, 1.0, 0.0)


class SVPWM(_SampledModulator):
    """Space vector PWM for a three-phase two-level inverter (MSL ``DCAC.Control.SVPWM``, MSL
    4.1 algorithm).

    At each period start the reference space phasor ``u`` (V, amplitude-invariant) gives
    ``uRef = min(|u|/(2/3*uMax), cos(pi/6))``, its angle ``phiPos`` in [0, 2 pi), the sector
    ``ka = min(floor(phiPos/(pi/3)), 5)``, ``kb = mod(ka + 1, 6)``, ``phiSec = phiPos - ka*pi/3`` and
    the relative on-times ``tb = min(uRef*sin(phiSec)/sin(pi/3), 1)``,
    ``ta = min(uRef*cos(phiSec) - tb*cos(pi/3), 1)``, ``t0 = max(1 - ta - tb, 0)``. Within the period
    the switches follow ``000`` for t0/4, vector ka for ta/2, kb for tb/2, ``111`` for t0/2, kb
    for tb/2, ka for ta/2, ``000`` for t0/4 (vectors 0..5: 100, 110, 010, 011, 001, 101).
    The mean leg potentials over a period (against the DC midpoint) have the space phasor ``u``.

    Ports
    -----
    u[2] : RealInput, V
        Reference voltage space phasor (stator frame).
    fire_p[3], fire_n[3] : BooleanOutput
        Gate signals of the positive / negative transistors (``fire_n = not fire_p``).
    Parameters
    ----------
    f : Hz
        Switching frequency (sample frequency). startTime : s.
    uMax : V
        DC voltage (``2/3*uMax`` is the length of an active vector).
    Variables
    ---------
    uSample[2] : V
        Sampled reference. uRef : 1, ka, kb, ta, tb, t0 : 1 as above (discrete).
    """

    partial = False
    uMax = Parameter(100.0, unit="V", min=0.0, description="Maximum voltage amplitude (DC voltage)")
    u = RealInput(shape=2, unit="V", description="Reference space phasor")
    fire_p = BooleanOutput(shape=3, description="Positive firing signals")
    fire_n = BooleanOutput(shape=3, description="Negative firing signals")
    uSample = Variable([0.0, 0.0], discrete=True, unit="V", description="Sampled reference space phasor")
    uRef = Variable(0.0, discrete=True, unit="1", description="Reference length relative to 2/3 uMax")
    ka = Variable(0.0, discrete=True, description="Sector index (first active vector)")
    kb = Variable(0.0, discrete=True, description="Second active vector")
    ta = Variable(0.0, discrete=True, unit="1", description="Relative on-time of vector ka")
    tb = Variable(0.0, discrete=True, unit="1", description="Relative on-time of vector kb")
    t0 = Variable(1.0, discrete=True, unit="1", description="Relative time of the zero vectors")

    def equations(self):
        x, ue = self._clock([(self.uSample[0], self.u[0]), (self.uSample[1], self.u[1])])
        eps = 2.220446049250313e-16
        mag = ca.sqrt(ue[0] ** 2 + ue[1] ** 2)
        uref = ca.fmin(mag / (2 / 3 * self.uMax), math.cos(math.pi / 6))
        self.eq(self.uRef, uref)
        phi_ref = ca.if_else(self.uRef < 1e-60, 0.0, ca.atan2(ue[1], ue[0]))
        phi_pos = ca.fmax(0.0, phi_ref + ca.if_else(phi_ref < -2 * math.pi * eps, 2 * math.pi, 0.0))
        self.eq(self.ka, ca.fmin(ca.floor(phi_pos / (math.pi / 3)), 5.0))
        self.eq(self.kb, ca.fmod(self.ka + 1, 6))
        phi_sec = phi_pos - self.ka * math.pi / 3
        self.eq(self.tb, ca.fmin(self.uRef * ca.sin(phi_sec) / math.sin(math.pi / 3), 1.0))
        self.eq(self.ta, ca.fmin(self.uRef * ca.cos(phi_sec) - self.tb * math.cos(math.pi / 3), 1.0))
        self.eq(self.t0, ca.fmax(1.0 - self.ta - self.tb, 0.0))
        s1 = self.t0 / 4
        s2 = s1 + self.ta / 2
        s3 = s2 + self.tb / 2
        s4 = s3 + self.t0 / 2
        s5 = s4 + self.tb / 2
        s6 = s5 + self.ta / 2
        seg = [ca.logic_and(x >= a, x < b) for a, b in ((s1, s2), (s2, s3), (s3, s4), (s4, s5), (s5, s6))]
        for j in range(3):
            pa, pb = _pattern_bit(self.ka, j), _pattern_bit(self.kb, j)
            on = ca.logic_or(ca.logic_or(ca.logic_and(seg[0], pa), ca.logic_and(seg[1], pb)),
                             ca.logic_or(seg[2], ca.logic_or(ca.logic_and(seg[3], pb), ca.logic_and(seg[4], pa))))
            self.eq(self.fire_p[j], on)
            self.eq(self.fire_n[j], ca.logic_not(self.fire_p[j]))


class IntersectivePWM(_SampledModulator):
    """Carrier-based (intersective) PWM, regularly sampled, symmetric triangle carrier.

    At each period start the reference space phasor ``u`` is turned into m phase references
    ``u_k`` (zero sequence 0) and duty cycles ``d_k = min(max(1/2 + u_k/uMax, 0), 1)``; the
    triangle carrier (0 at the period start and end, 1 in the middle) against ``d_k`` turns phase
    k on in the centred window ``[(1 - d_k)/2, (1 + d_k)/2)`` of the period. The mean leg
    potential against the DC midpoint is ``uMax*(d_k - 1/2) = u_k`` while no duty saturates
    (linear up to ``|u| = uMax/2``, against ``uMax/sqrt(3)`` for :class:`SVPWM`).

    Ports
    -----
    u[2] : RealInput, V
        Reference voltage space phasor. fire_p[m], fire_n[m] : BooleanOutput gate signals.
    Parameters
    ----------
    m : int
        Number of phases (structural). f : Hz switching frequency. startTime : s.
    uMax : V
        DC voltage.
    Variables
    ---------
    uSample[2] : V
        Sampled reference. duty[m] : 1 duty cycles of the period (discrete).
    """

    partial = False
    m = Parameter(3, structural=True, description="Number of phases")
    uMax = Parameter(100.0, unit="V", min=0.0, description="Maximum voltage amplitude (DC voltage)")
    u = RealInput(shape=2, unit="V", description="Reference space phasor")
    uSample = Variable([0.0, 0.0], discrete=True, unit="V", description="Sampled reference space phasor")

    def __init__(self, **kw):
        super().__init__(**kw)
        m = int(self.m)
        if m < 1:
            raise ModelDefinitionError(f"{self._path_or_class('m')}: the number of phases must be >= 1, got {m}")
        self.fire_p = BooleanOutput(shape=m, description="Positive firing signals")
        self.fire_n = BooleanOutput(shape=m, description="Negative firing signals")
        self.duty = Variable([0.5] * m, discrete=True, unit="1", description="Duty cycles of the period")

    def equations(self):
        m = int(self.m)
        x, ue = self._clock([(self.uSample[0], self.u[0]), (self.uSample[1], self.u[1])])
        uk = from_space_phasor(ca.vertcat(*ue), 0.0, m)
        for k in range(m):
            self.eq(self.duty[k], ca.fmin(ca.fmax(0.5 + uk[k] / self.uMax, 0.0), 1.0))
            self.eq(self.fire_p[k], ca.logic_and(x >= (1 - self.duty[k]) / 2, x < (1 + self.duty[k]) / 2))
            self.eq(self.fire_n[k], ca.logic_not(self.fire_p[k]))


class PWM(Component):
    """Three-phase PWM (MSL ``DCAC.Control.PWM``): :class:`SVPWM` (default) or :class:`IntersectivePWM`.

    Ports
    -----
    u[2] : RealInput, V
        Reference space phasor. fire_p[3], fire_n[3] : BooleanOutput.
    Parameters
    ----------
    pwmType : str
        ``"SVPWM"`` or ``"Intersective"`` (structural).
    f : Hz
        Switching frequency. uMax : V DC voltage. startTime : s.
    Components: ``svPWM`` or ``intersectivePWM``.
    """

    pwmType = Parameter("SVPWM", structural=True, description='"SVPWM" or "Intersective"')
    f = Parameter(1000.0, unit="Hz", min=0.0, description="Switching frequency")
    uMax = Parameter(100.0, unit="V", min=0.0, description="Maximum voltage amplitude (DC voltage)")
    startTime = Parameter(0.0, unit="s", description="Start time")
    u = RealInput(shape=2, unit="V", description="Reference space phasor")
    fire_p = BooleanOutput(shape=3, description="Positive firing signals")
    fire_n = BooleanOutput(shape=3, description="Negative firing signals")

    def __init__(self, **kw):
        super().__init__(**kw)
        kind = self.pwmType
        args = dict(f=self.f, uMax=self.uMax, startTime=self.startTime)
        if kind == "SVPWM":
            mod = self.svPWM = SVPWM(**args)
        elif kind == "Intersective":
            mod = self.intersectivePWM = IntersectivePWM(m=3, **args)
        else:
            raise ModelDefinitionError(f"{self._path_or_class('pwmType')}: expected 'SVPWM' or 'Intersective', "
                                       f"got {kind!r}")
        self.connect(self.u, mod.u)
        self.connect(mod.fire_p, self.fire_p)
        self.connect(mod.fire_n, self.fire_n)
