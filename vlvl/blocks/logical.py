"""Boolean logic blocks (MSL Modelica.Blocks.Logical): latches, on-delay, comparisons, switches.

Boolean signals are discrete (0/1); ``when`` clauses react to their rising edges.
"""
from __future__ import annotations

import casadi as ca

from ..core import Boolean, BooleanInput, BooleanOutput, Parameter, RealInput, RealOutput, Variable
from .interfaces import Block, BooleanSISO


class Not(BooleanSISO):
    """Logical negation: ``y = not u``."""

    def equations(self):
        self.eq(self.y, ca.logic_not(self.u))


class _Boolean2(Block):
    partial = True
    u1 = BooleanInput(description="Connector of first Boolean input signal")
    u2 = BooleanInput(description="Connector of second Boolean input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")


class And(_Boolean2):
    """Logical and: ``y = u1 and u2``."""

    def equations(self):
        self.eq(self.y, ca.logic_and(self.u1, self.u2))


class Or(_Boolean2):
    """Logical or: ``y = u1 or u2``."""

    def equations(self):
        self.eq(self.y, ca.logic_or(self.u1, self.u2))


class Latch(BooleanSISO):
    """Latch: ``y`` becomes true at the first rising edge of ``u`` and stays true.

    Variables
    ---------
    t_set : s
        Time at which the latch was set (-1 while not set); later rising edges of ``u`` keep it.
    """

    t_set = Variable(-1.0, discrete=True, unit="s", description="Time at which y was set")

    def equations(self):
        self.when(self.u, self.assign(self.y, 1.0),
                  self.assign(self.t_set, ca.if_else(self.pre(self.y), self.pre(self.t_set), self.time)))


class RSFlipFlop(Block):
    """Set-reset flip-flop: a rising edge of ``S`` sets ``Q``, a rising edge of ``R`` resets it.

    ``QI`` is the inverse of ``Q``. Reset wins when both rise at the same instant.

    Ports
    -----
    S, R : BooleanInput
    Q, QI : BooleanOutput
    Parameters
    ----------
    Qini : structural bool, start value of Q.
    """

    Qini = Parameter(False, structural=True, description="Start value of Q at initial time")
    S = BooleanInput(description="Set input")
    R = BooleanInput(description="Reset input")
    Q = BooleanOutput(description="Output")
    QI = BooleanOutput(description="Inverted output")
    state = Boolean(False, description="Stored value")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.parameter_value("Qini"):
            self.state = Boolean(True, description="Stored value")

    def equations(self):
        self.when(self.S, self.assign(self.state, ca.logic_not(self.R)))
        self.when(self.R, self.assign(self.state, 0.0))
        self.eq(self.Q, self.state)
        self.eq(self.QI, ca.logic_not(self.state))


class OnDelay(BooleanSISO):
    """On-delay: ``y`` rises ``delayTime`` after ``u`` rose, if ``u`` is still true; falls with ``u``.

    The switching instant ``t_on + delayTime`` is a relation on time (an exact time event).

    Parameters
    ----------
    delayTime : s
        Delay time (>= 0).
    Variables
    ---------
    t_on : s
        Time of the last rising edge of ``u`` (discrete).
    """

    delayTime = Parameter(0.0, unit="s", min=0.0, description="Delay time")
    t_on = Variable(1e30, discrete=True, unit="s", description="Time of the last rising edge of u")

    def equations(self):
        self.when(self.u, self.assign(self.t_on, self.time))
        self.eq(self.y, ca.logic_and(self.u, self.time >= self.t_on + self.delayTime))


class GreaterThreshold(Block):
    """``y = u > threshold`` (an exact event)."""

    threshold = Parameter(0.0, description="Comparison with respect to threshold")
    u = RealInput(description="Connector of Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")

    def equations(self):
        self.eq(self.y, self.u > self.threshold)


class LessThreshold(Block):
    """``y = u < threshold`` (an exact event)."""

    threshold = Parameter(0.0, description="Comparison with respect to threshold")
    u = RealInput(description="Connector of Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")

    def equations(self):
        self.eq(self.y, self.u < self.threshold)


class Hysteresis(Block):
    """Hysteresis: ``y`` becomes true when ``u > uHigh`` and false when ``u < uLow``.

    Parameters
    ----------
    uLow, uHigh
        Switching thresholds (uLow < uHigh). pre_y_start : structural bool, initial output.
    """

    uLow = Parameter(0.0, description="If y=true and u<uLow, switch to y=false")
    uHigh = Parameter(1.0, description="If y=false and u>uHigh, switch to y=true")
    pre_y_start = Parameter(False, structural=True, description="Value of pre(y) at initial time")
    u = RealInput(description="Connector of Real input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")
    state = Boolean(False, description="Stored output")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.parameter_value("pre_y_start"):
            self.state = Boolean(True, description="Stored output")

    def equations(self):
        self.when(self.u > self.uHigh, self.assign(self.state, 1.0))
        self.when(self.u < self.uLow, self.assign(self.state, 0.0))
        self.eq(self.y, self.state)


class Switch(Block):
    """Real switch: ``y = u1 if u2 else u3``.

    Ports
    -----
    u1, u3 : RealInput
    u2 : BooleanInput
    y : RealOutput
    """

    u1 = RealInput(description="Connector of first Real input signal")
    u2 = BooleanInput(description="Connector of Boolean input signal")
    u3 = RealInput(description="Connector of second Real input signal")
    y = RealOutput(description="Connector of Real output signal")

    def equations(self):
        self.eq(self.y, ca.if_else(self.u2, self.u1, self.u3))
