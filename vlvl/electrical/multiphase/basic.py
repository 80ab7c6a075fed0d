"""Basic polyphase components: Star, Delta, plug/pin adapters, Resistor, sensors."""
from __future__ import annotations

import casadi as ca

from ...core import Parameter, Port, RealOutput
from ..analog.interfaces import Pin
from .interfaces import MultiPhaseComponent, OnePort, Plug


class Star(MultiPhaseComponent):
    """Star connection: every pin of ``plug_p`` is connected to ``pin_n``.

    Ports
    -----
    plug_p : Plug
    pin_n : Pin
        Star point.
    Parameters
    ----------
    m : int
        Number of phases (structural).
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    pin_n = Port(Pin, "Star point")

    def equations(self):
        self.eq(self.plug_p.v, self.pin_n.v)
        self.eq(ca.sum1(self.plug_p.i) + self.pin_n.i, 0.0)


class Delta(MultiPhaseComponent):
    """Delta (polygon) connection: pin k of ``plug_n`` is connected to pin k+1 of ``plug_p``
    (pin m of ``plug_n`` to pin 1 of ``plug_p``).

    Ports
    -----
    plug_p, plug_n : Plug
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")

    def equations(self):
        m = self.m
        for k in range(m):
            j = (k + 1) % m
            self.eq(self.plug_n.v[k], self.plug_p.v[j])
            self.eq(self.plug_n.i[k] + self.plug_p.i[j], 0.0)


class _PlugToPin(MultiPhaseComponent):
    partial = True
    k = Parameter(1, structural=True, description="Phase index (1-based)")

    def _check(self):
        if not 1 <= int(self.k) <= int(self.m):
            raise ValueError(f"{self._path_or_class()}: phase index k={self.k} outside 1..{self.m}")


class PlugToPin_p(_PlugToPin):
    """Connects pin ``k`` of ``plug_p`` to the single pin ``pin_p``; the other phases carry no current.

    Ports
    -----
    plug_p : Plug
    pin_p : Pin
    Parameters
    ----------
    m : int
        Number of phases. k : int phase index (1-based, structural).
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    pin_p = Port(Pin, "Positive electrical pin")

    def equations(self):
        self._check()
        k = int(self.k) - 1
        self.eq(self.pin_p.v, self.plug_p.v[k])
        for j in range(int(self.m)):
            self.eq(self.plug_p.i[j], -self.pin_p.i if j == k else 0.0)


class PlugToPin_n(_PlugToPin):
    """Connects pin ``k`` of ``plug_n`` to the single pin ``pin_n``; the other phases carry no current.

    Ports
    -----
    plug_n : Plug
    pin_n : Pin
    """

    partial = False
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    pin_n = Port(Pin, "Negative electrical pin")

    def equations(self):
        self._check()
        k = int(self.k) - 1
        self.eq(self.pin_n.v, self.plug_n.v[k])
        for j in range(int(self.m)):
            self.eq(self.plug_n.i[j], -self.pin_n.i if j == k else 0.0)


class _PlugToPins(MultiPhaseComponent):
    partial = True
    _pin_name = "pin"

    def __init__(self, **kw):
        super().__init__(**kw)
        pins = []
        for j in range(int(self.m)):
            key = f"{self._pin_name}[{j + 1}]"
            conn = Port(Pin, f"Pin {j + 1}").make(self, key)
            self._ports[key] = conn
            pins.append(conn)
        object.__setattr__(self, self._pin_name, pins)


class PlugToPins_p(_PlugToPins):
    """Splits ``plug_p`` into m single pins ``pin_p[1] .. pin_p[m]`` (``self.pin_p`` is a list).

    Ports
    -----
    plug_p : Plug
    pin_p[m] : Pin
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    _pin_name = "pin_p"

    def equations(self):
        for j, pin in enumerate(self.pin_p):
            self.eq(pin.v, self.plug_p.v[j])
            self.eq(self.plug_p.i[j] + pin.i, 0.0)


class PlugToPins_n(_PlugToPins):
    """Splits ``plug_n`` into m single pins ``pin_n[1] .. pin_n[m]`` (``self.pin_n`` is a list).

    Ports
    -----
    plug_n : Plug
    pin_n[m] : Pin
    """

    partial = False
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _pin_name = "pin_n"

    def equations(self):
        for j, pin in enumerate(self.pin_n):
            self.eq(pin.v, self.plug_n.v[j])
            self.eq(self.plug_n.i[j] + pin.i, 0.0)


class Resistor(OnePort):
    """m ideal linear resistors: ``v = R .* i``.

    Parameters
    ----------
    m : int
        Number of phases.
    R[m] : Ohm
        Resistances (a scalar is used for every phase).
    Variables
    ---------
    v[m] : V
        Voltage drops. i[m] : A currents from plug_p to plug_n.
    LossPower[m] : W
        Dissipated power of each resistor.
    """

    partial = False
    _per_phase = {**OnePort._per_phase,
                  "R": ("parameter", 1.0, "Ohm", "Resistances"),
                  "LossPower": ("variable", None, "W", "Loss power leaving component via heat port")}

    def equations(self):
        super().equations()
        self.eq(self.v, self.R * self.i)
        self.eq(self.LossPower, self.v * self.i)


class PotentialSensor(MultiPhaseComponent):
    """Outputs the potentials of the m pins: ``phi = plug_p.v``, no current.

    Ports
    -----
    plug_p : Plug
    phi[m] : RealOutput, V
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    _per_phase_signals = {"phi": lambda m: RealOutput(shape=m, unit="V", description="Absolute voltages")}

    def equations(self):
        self.eq(self.plug_p.i, 0.0)
        self.eq(self.phi, self.plug_p.v)


class VoltageSensor(MultiPhaseComponent):
    """Outputs the m voltages ``v = plug_p.v - plug_n.v``, no current.

    Ports
    -----
    plug_p, plug_n : Plug
    v[m] : RealOutput, V
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _per_phase_signals = {"v": lambda m: RealOutput(shape=m, unit="V", description="Voltages")}

    def equations(self):
        self.eq(self.plug_p.i, 0.0)
        self.eq(self.plug_n.i, 0.0)
        self.eq(self.v, self.plug_p.v - self.plug_n.v)


class CurrentSensor(MultiPhaseComponent):
    """Outputs the m currents from ``plug_p`` to ``plug_n`` (a short circuit per phase).

    Ports
    -----
    plug_p, plug_n : Plug
    i[m] : RealOutput, A
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _per_phase_signals = {"i": lambda m: RealOutput(shape=m, unit="A", description="Currents")}

    def equations(self):
        self.eq(self.plug_p.v, self.plug_n.v)
        self.eq(self.plug_p.i, self.i)
        self.eq(self.plug_n.i, -self.i)
