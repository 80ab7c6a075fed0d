"""Sampled blocks (MSL Modelica.Blocks.Discrete) and a PWM generator.

A sample clock is a discrete next-sample time ``t_next``: a ``when`` clause on
``time >= t_next`` takes the sample and advances ``t_next`` by the period, so every sample
instant is an exact time event.
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanOutput, Integer, ModelDefinitionError, Parameter, RealInput, Variable
from .interfaces import Block, DiscreteSISO


class Sampler(DiscreteSISO):
    """Sample and hold: ``y = u(t_k)`` for ``t_k <= time < t_k + samplePeriod`` (MSL ``Discrete.Sampler``).

    As MSL's ``when {sampleTrigger, initial()}``, the input is sampled at the initial time (the
    first output row is ``u(t_start)``) and at ``t_k = startTime + k samplePeriod`` (k = 0, 1, ...).
    The discrete counter ``count`` gives the next sample time ``startTime + count samplePeriod``;
    the sample relation is strict (``time > t_next``), so a sample instant is an event at which the
    held value changes. Between the initial time and ``startTime`` the output holds ``u(t_start)``.

    Parameters
    ----------
    samplePeriod : s; startTime : s
    y_start
        Start (guess) value of the held sample; the initial sample overrides it.
    Variables
    ---------
    ySample
        Held sample (discrete). count : number of periodic samples taken (discrete).
    """

    y_start = Parameter(0.0, description="Start value of the held sample (replaced by the initial sample)")
    ySample = Variable(0.0, discrete=True, description="Held sample")
    count = Integer(0, description="Number of periodic samples taken")

    def __init__(self, **kw):
        super().__init__(**kw)
        y0 = self.parameter_value("y_start")
        if not isinstance(y0, (int, float)):
            raise ModelDefinitionError(f"{self._path_or_class('y_start')}: must be a number (it is the start "
                                       f"value of ySample), got {y0!r}")
        self.ySample = Variable(float(y0), discrete=True, description="Held sample")

    def equations(self):
        t_next = self.startTime + self.count * self.samplePeriod
        self.when(self.time > t_next, self.assign(self.count, self.pre(self.count) + 1))
        # sample at initialization (count = 0, MSL initial()) and whenever the counter advances
        sample_now = ca.logic_or(self.count == 0, self.count != self.pre(self.count))
        self.eq(self.ySample, ca.if_else(sample_now, self.u, self.pre(self.ySample)))
        self.eq(self.y, self.ySample)


class ZeroOrderHold(Sampler):
    """Zero order hold (MSL ``Discrete.ZeroOrderHold``): the same as :class:`Sampler`."""


class PWM(Block):
    """Pulse width modulation: ``y`` is true while ``u > (time - T_start) * f`` (sawtooth carrier).

    Carrier of frequency ``f`` starting at ``startTime``; in each period ``y`` is true from the
    period start until the (continuous) duty cycle ``u`` in [0, 1] meets the rising carrier.
    For a constant ``u`` the switch-off instant is ``T_start + u / f``. Both the period starts
    (time events on the discrete period count) and the switch-off (a relation) are exact events.

    Ports
    -----
    u : RealInput
        Duty cycle (0..1).
    y : BooleanOutput
        Switching signal.
    Parameters
    ----------
    f : Hz
        Carrier (switching) frequency. startTime : s.
    Variables
    ---------
    count
        Number of completed carrier periods (discrete); the period start is
        ``T_start = startTime + count / f``. The simulation must start at or before ``startTime``.
    """

    f = Parameter(1000.0, unit="Hz", min=0.0, min_exclusive=True, description="Switching frequency")
    startTime = Parameter(0.0, unit="s", description="Start time of the carrier")
    u = RealInput(description="Duty cycle (0..1)")
    y = BooleanOutput(description="Switching signal")
    count = Integer(0, description="Number of completed carrier periods")

    def equations(self):
        period = 1.0 / self.f
        t_start = self.startTime + self.count * period
        self.when(self.time >= t_start + period, self.assign(self.count, self.pre(self.count) + 1))
        carrier = (self.time - t_start) * self.f
        self.eq(self.y, ca.logic_and(self.time >= self.startTime, self.u > carrier))
