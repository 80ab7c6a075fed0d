"""Ideal electrical sensors."""
from __future__ import annotations

from ...core import Component, Port, RealOutput
from .interfaces import Pin


class VoltageSensor(Component):
    """Outputs the voltage between two pins: ``v = p.v - n.v``, ``p.i = n.i = 0``.

    Ports
    -----
    p, n : Pin
    v : RealOutput, V
        Voltage between pin p and n (= p.v - n.v).
    """

    p = Port(Pin, "Positive electrical pin")
    n = Port(Pin, "Negative electrical pin")
    v = RealOutput(unit="V", description="Voltage between pin p and n (= p.v - n.v) as output signal")

    def equations(self):
        self.eq(self.p.i, 0.0)
        self.eq(self.n.i, 0.0)
        self.eq(self.v, self.p.v - self.n.v)


class CurrentSensor(Component):
    """Outputs the current through it (short circuit): ``p.v = n.v``, ``i = p.i = -n.i``.

    Ports
    -----
    p, n : Pin
    i : RealOutput, A
        Current in the branch from p to n.
    """

    p = Port(Pin, "Positive electrical pin")
    n = Port(Pin, "Negative electrical pin")
    i = RealOutput(unit="A", description="Current in the branch from p to n as output signal")

    def equations(self):
        self.eq(self.p.v, self.n.v)
        self.eq(self.p.i, self.i)
        self.eq(self.n.i, -self.i)
