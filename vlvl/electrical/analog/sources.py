"""Ideal voltage and current sources.

Sign convention (MSL): a source is a OnePort like any other, so ``v = p.v - n.v``
and ``i = p.i`` is the current from p to n *through the source*. A voltage
source delivering power to the circuit therefore has ``i < 0`` (delivered
power ``-v * i``); a current source with ``I > 0`` pushes current out of ``n``
into the circuit and draws it back in at ``p``.
"""
from __future__ import annotations

import math

import casadi as ca

from ...core import Component, Parameter, Port, RealInput, Variable
from .interfaces import OnePort, Pin


class ConstantVoltage(OnePort):
    """Source for constant voltage: ``v = V``.

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    V : V
        Value of constant voltage (p.v - n.v).
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v). i : A current from p to n through the source.
    """

    partial = False
    V = Parameter(1.0, unit="V", description="Value of constant voltage")

    def equations(self):
        super().equations()
        self.eq(self.v, self.V)


class SignalVoltage(Component):
    """Generic voltage source driven by a signal: ``p.v - n.v = v``.

    Ports
    -----
    p, n : Pin
    v : RealInput, V
        Voltage between pin p and n (= p.v - n.v) as input signal.
    Variables
    ---------
    i : A
        Current flowing from pin p to pin n through the source.
    """

    p = Port(Pin, "Positive electrical pin")
    n = Port(Pin, "Negative electrical pin")
    v = RealInput(unit="V", description="Voltage between pin p and n (= p.v - n.v) as input signal")
    i = Variable(unit="A", description="Current flowing from pin p to pin n")

    def equations(self):
        self.eq(self.v, self.p.v - self.n.v)
        self.eq(0.0, self.p.i + self.n.i)
        self.eq(self.i, self.p.i)


class ConstantCurrent(OnePort):
    """Source for constant current: ``i = I`` (from p to n through the source).

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    I : A
        Value of constant current.
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v). i : A current from p to n through the source.
    """

    partial = False
    I = Parameter(1.0, unit="A", description="Value of constant current")  # noqa: E741 - MSL name

    def equations(self):
        super().equations()
        self.eq(self.i, self.I)


class SignalCurrent(Component):
    """Generic current source driven by a signal: ``p.i = i`` (from p to n through the source).

    Ports
    -----
    p, n : Pin
    i : RealInput, A
        Current flowing from pin p to pin n as input signal.
    Variables
    ---------
    v : V
        Voltage drop between the two pins (= p.v - n.v).
    """

    p = Port(Pin, "Positive electrical pin")
    n = Port(Pin, "Negative electrical pin")
    i = RealInput(unit="A", description="Current flowing from pin p to pin n as input signal")
    v = Variable(unit="V", description="Voltage drop between the two pins (= p.v - n.v)")

    def equations(self):
        self.eq(self.v, self.p.v - self.n.v)
        self.eq(0.0, self.p.i + self.n.i)
        self.eq(self.i, self.p.i)


class SineVoltage(OnePort):
    """Sine voltage source: ``v = offset + (time < startTime ? 0 : V*sin(2*pi*f*(time - startTime) + phase))``.

    The switch-on at ``startTime`` is a time event.

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    V : V
        Amplitude of sine wave.
    f : Hz
        Frequency of sine wave.
    phase : rad
        Phase of sine wave.
    offset : V
        Voltage offset.
    startTime : s
        Time offset.
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v). i : A current from p to n through the source.
    """

    partial = False
    V = Parameter(1.0, unit="V", description="Amplitude of sine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")
    offset = Parameter(0.0, unit="V", description="Voltage offset")
    startTime = Parameter(0.0, unit="s", description="Time offset")

    def equations(self):
        super().equations()
        t = self.time
        wave = self.V * ca.sin(2 * math.pi * self.f * (t - self.startTime) + self.phase)
        self.eq(self.v, self.offset + ca.if_else(t < self.startTime, 0.0, wave))
