"""Basic analog components: Ground, Resistor, Capacitor, Inductor."""
from __future__ import annotations

from ...core import Component, Parameter, Port, Variable
from .interfaces import OnePort, Pin


class Ground(Component):
    """Ground node: ``p.v = 0``.

    Every circuit needs at least one; it fixes the potential reference and
    absorbs whatever current the rest of the circuit sends into it.

    Ports
    -----
    p : Pin
    """

    p = Port(Pin, "Ground pin")

    def equations(self):
        self.eq(self.p.v, 0.0)


class Resistor(OnePort):
    """Ideal linear resistor: ``v = R * i``.

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    R : Ohm
        Resistance.
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v). i : A current from p to n.
    LossPower : W
        Dissipated power (= v * i), always >= 0 for R >= 0.
    """

    partial = False
    R = Parameter(1.0, unit="Ohm", description="Resistance")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")

    def equations(self):
        super().equations()
        self.eq(self.v, self.R * self.i)
        self.eq(self.LossPower, self.v * self.i)


class Capacitor(OnePort):
    """Ideal linear capacitor: ``i = C * der(v)``.

    The voltage ``v`` is the state; give it a start value, e.g.
    ``Capacitor(C=1e-3, v=Start(0.0, fixed=True))``.

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    C : F
        Capacitance.
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v), state, start 0. i : A current from p to n.
    """

    partial = False
    C = Parameter(1.0, unit="F", min=0.0, min_exclusive=True, description="Capacitance")
    v = Variable(0.0, unit="V", description="Voltage drop of the two pins (= p.v - n.v)")

    def equations(self):
        super().equations()
        self.eq(self.i, self.C * self.der(self.v))


class Inductor(OnePort):
    """Ideal linear inductor: ``L * der(i) = v``.

    The current ``i`` is the state; give it a start value, e.g.
    ``Inductor(L=0.1, i=Start(0.0, fixed=True))``.

    Ports
    -----
    p, n : Pin
    Parameters
    ----------
    L : H
        Inductance.
    Variables
    ---------
    v : V
        Voltage drop (= p.v - n.v). i : A current from p to n, state, start 0.
    """

    partial = False
    L = Parameter(1.0, unit="H", min=0.0, min_exclusive=True, description="Inductance")
    i = Variable(0.0, unit="A", description="Current flowing from pin p to pin n")

    def equations(self):
        super().equations()
        self.eq(self.L * self.der(self.i), self.v)
