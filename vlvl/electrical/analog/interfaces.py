"""Connector and partial models of the analog electrical domain."""
from __future__ import annotations

from ...core import Component, Connector, Flow, Port, Potential, Variable


class Pin(Connector):
    """Electrical pin.

    Variables
    ---------
    v : V
        Potential at the pin.
    i : A
        Current flowing into the pin (into the component).
    """

    domain = "Electrical"
    v = Potential(unit="V", description="Potential at the pin")
    i = Flow(unit="A", description="Current flowing into the pin")


class OnePort(Component):
    """Two pins with one current: ``v = p.v - n.v``, ``0 = p.i + n.i``, ``i = p.i``.

    Ports
    -----
    p : Pin
        Positive pin (potential p.v > n.v for positive voltage drop v).
    n : Pin
        Negative pin.
    Variables
    ---------
    v : V
        Voltage drop of the two pins (= p.v - n.v).
    i : A
        Current flowing from pin p to pin n through the component.
    """

    partial = True
    p = Port(Pin, "Positive electrical pin")
    n = Port(Pin, "Negative electrical pin")
    v = Variable(unit="V", description="Voltage drop of the two pins (= p.v - n.v)")
    i = Variable(unit="A", description="Current flowing from pin p to pin n")

    def equations(self):
        self.eq(self.v, self.p.v - self.n.v)
        self.eq(0.0, self.p.i + self.n.i)
        self.eq(self.i, self.p.i)
