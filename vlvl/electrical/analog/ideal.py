"""Ideal switching elements (MSL Modelica.Electrical.Analog.Ideal) and a variable resistor.

Every switching element is written with MSL's curve parameter ``s`` so that its conducting and
blocking branches are one set of equations selected by a relation::

    v = s * (off ? 1 : Ron) + Vknee
    i = s * (off ? Goff : 1) + Goff * Vknee

For the diode ``off = s < 0`` is a relation on a continuous quantity, so vlvl turns every change
of state into an exact event (IDAS stops at the crossing of ``s = 0``, which is ``v = Vknee`` and
``i = Goff * Vknee``). For the switches ``off`` follows the Boolean control input, a time event.
The characteristic is continuous (both branches meet at ``s = 0``), so no state jumps.
"""
from __future__ import annotations

import casadi as ca

from ...core import Boolean, BooleanInput, Parameter, RealInput, Variable
from .interfaces import OnePort


class _IdealSwitching(OnePort):
    partial = True
    Ron = Parameter(1e-5, unit="Ohm", min=0.0, description="Closed (forward) state resistance")
    Goff = Parameter(1e-5, unit="S", min=0.0, description="Opened (blocking) state conductance")
    s = Variable(0.0, unit="1", description="Auxiliary variable for actual position on the ideal characteristic")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")

    def _characteristic(self, off, vknee=0.0):
        self.eq(self.v, self.s * ca.if_else(off, 1.0, self.Ron) + vknee)
        self.eq(self.i, self.s * ca.if_else(off, self.Goff, 1.0) + self.Goff * vknee)
        self.eq(self.LossPower, self.v * self.i)


class IdealDiode(_IdealSwitching):
    """Ideal diode: conducting with ``Ron`` for ``s >= 0``, blocking with ``Goff`` for ``s < 0``.

    ``v > Vknee`` (forward) gives ``i = (v - Vknee)/Ron + Goff*Vknee``; ``v < Vknee`` (reverse)
    gives ``i = Goff*v``. Switching is an exact event at ``s = 0``.

    Ports
    -----
    p, n : Pin
        Anode and cathode.
    Parameters
    ----------
    Ron : Ohm
        Forward state-on differential resistance (closed resistance).
    Goff : S
        Backward state-off conductance (opened conductance).
    Vknee : V
        Forward threshold voltage.
    Variables
    ---------
    v : V
        Voltage drop p.v - n.v. i : A current from p to n.
    s : 1
        Position on the characteristic (current in A when conducting, voltage in V when blocking).
    off : Boolean
        True while blocking (``s < 0``), updated at events.
    LossPower : W
        Dissipated power ``v * i``.
    """

    partial = False
    Vknee = Parameter(0.0, unit="V", min=0.0, description="Forward threshold voltage")
    off = Boolean(True, description="Switching state (true: blocking)")

    s = Variable(-1.0, unit="1", description="Auxiliary variable for actual position on the ideal "
                 "characteristic (start guess: blocking)")

    def equations(self):
        super().equations()
        blocking = self.s < 0
        self.eq(self.off, blocking)
        self._characteristic(blocking, self.Vknee)


class IdealSwitch(_IdealSwitching):
    """Ideal electrical switch: closed (``Ron``) while ``control`` is true, open (``Goff``) otherwise.

    Ports
    -----
    p, n : Pin
    control : BooleanInput
        true => p--n connected, false => switch open.
    Parameters
    ----------
    Ron : Ohm
        Closed switch resistance. Goff : S opened switch conductance.
    Variables
    ---------
    s : 1
        Position on the characteristic. LossPower : W dissipated power.
    """

    partial = False
    control = BooleanInput(description="true => p--n connected, false => switch open")

    def equations(self):
        super().equations()
        self._characteristic(ca.logic_not(self.control))


class IdealOpeningSwitch(_IdealSwitching):
    """Ideal opening switch (MSL): open while ``control`` is true, closed (``Ron``) otherwise.

    Ports
    -----
    p, n : Pin
    control : BooleanInput
        true => switch open, false => p--n connected.
    Parameters
    ----------
    Ron : Ohm
        Closed switch resistance. Goff : S opened switch conductance.
    """

    partial = False
    control = BooleanInput(description="true => switch open, false => p--n connected")

    def equations(self):
        super().equations()
        self._characteristic(self.control)


class IdealClosingSwitch(_IdealSwitching):
    """Ideal closing switch (MSL): closed (``Ron``) while ``control`` is true, open otherwise.

    Ports
    -----
    p, n : Pin
    control : BooleanInput
        true => p--n connected, false => switch open.
    """

    partial = False
    control = BooleanInput(description="true => p--n connected, false => switch open")

    def equations(self):
        super().equations()
        self._characteristic(ca.logic_not(self.control))


class IdealGTOThyristor(_IdealSwitching):
    """Ideal GTO thyristor (MSL ``Analog.Ideal.IdealGTOThyristor``), the IGBT-like switch of the
    power converters: conducting (``Ron``) while ``fire`` is true and ``s >= 0``, blocking
    (``Goff``) otherwise: ``off = s < 0 or not fire``.

    A turn-on or turn-off by ``fire`` is an event of the control signal; the natural turn-off when
    the current reverses (``s`` crossing 0) is an exact state event. It conducts only from p to n:
    combined with an anti-parallel :class:`IdealDiode` it forms a transistor with freewheeling
    diode.

    Ports
    -----
    p, n : Pin
        Anode (collector) and cathode (emitter).
    fire : BooleanInput
        Gate signal (true: turn on).
    Parameters
    ----------
    Ron : Ohm
        Closed thyristor resistance. Goff : S opened thyristor conductance.
    Vknee : V
        Forward threshold voltage.
    Variables
    ---------
    v : V
        Voltage drop p.v - n.v. i : A current from p to n.
    s : 1
        Position on the characteristic. off : Boolean blocking state.
    LossPower : W
        Dissipated power ``v * i``.
    """

    partial = False
    Vknee = Parameter(0.0, unit="V", min=0.0, description="Forward threshold voltage")
    fire = BooleanInput(description="Gate: true => thyristor may conduct")
    off = Boolean(True, description="Switching state (true: blocking)")

    def equations(self):
        super().equations()
        blocking = ca.logic_or(self.s < 0, ca.logic_not(self.fire))
        self.eq(self.off, blocking)
        self._characteristic(blocking, self.Vknee)


class VariableResistor(OnePort):
    """Ideal linear resistor with the resistance as input signal: ``v = R * i``.

    Ports
    -----
    p, n : Pin
    R : RealInput, Ohm
        Resistance as input signal (must stay > 0 for the current to be defined by v).
    Variables
    ---------
    v : V
        Voltage drop. i : A current from p to n.
    LossPower : W
        Dissipated power ``v * i``.
    """

    partial = False
    R = RealInput(unit="Ohm", description="Resistance as input signal")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")

    def equations(self):
        super().equations()
        self.eq(self.v, self.R * self.i)
        self.eq(self.LossPower, self.v * self.i)
