"""Machine utilities: DQToThreePhase, TerminalBox (MSL Electrical.Machines.Utilities)."""
from __future__ import annotations

import math

import casadi as ca

from ...core import Component, Parameter, Port, RealInput, RealOutput
from ..analog.interfaces import Pin
from ..multiphase import Delta, Plug, Star
from .spacephasors import from_space_phasor, rotate


class DQToThreePhase(Component):
    """Rotor-fixed (d, q) values -> m phase values at the rotor angle ``phi``.

    ``y = FromSpacePhasor(Rotator(k*(d, q), -p*phi), zero=0)`` with ``k = sqrt(2)`` if ``useRMS``
    (inputs are RMS values) else 1 (peak values). At ``phi = 0``, ``y[1] = k*d``.

    Ports
    -----
    d, q : RealInput
        d- and q-components (RMS if useRMS).
    phi : RealInput, rad
        Mechanical rotor angle.
    y[m] : RealOutput
        Phase values (peak).
    Parameters
    ----------
    p : 1
        Number of pole pairs.
    m : int
        Number of phases (structural, constructor argument).
    useRMS : bool
        If true (default), the inputs are multiplied by sqrt(2) (structural).
    """

    p = Parameter(2.0, unit="1", min=1.0, description="Number of pole pairs")
    useRMS = Parameter(True, structural=True, description="If true, inputs dq are multiplied by sqrt(2)")
    d = RealInput(description="d-component")
    q = RealInput(description="q-component")
    phi = RealInput(unit="rad", description="Rotor angle")

    def __init__(self, m: int = 3, **kw):
        super().__init__(**kw)
        self._m = int(m)
        self.y = RealOutput(shape=self._m, description="Phase values")

    def equations(self):
        k = math.sqrt(2.0) if self.useRMS else 1.0
        dq = ca.vertcat(k * self.d, k * self.q)
        self.eq(self.y, from_space_phasor(rotate(dq, -self.p * self.phi), 0.0, self._m))


class TerminalBox(Component):
    """Terminal box of a machine: star ("Y", default) or delta ("D") connection of the windings.

    Ports
    -----
    plug_sp, plug_sn : Plug
        To be connected with the machine's positive and negative stator plugs.
    plugSupply : Plug
        To be connected with the supply (same potentials as plug_sp).
    starpoint : Pin
        Star point (only for terminalConnection = "Y").
    Parameters
    ----------
    m : int
        Number of phases (structural). terminalConnection : str ``"Y"`` or ``"D"`` (structural).
    """

    m = Parameter(3, structural=True, description="Number of phases")
    terminalConnection = Parameter("Y", structural=True, description='"Y" for star or "D" for delta')

    def __init__(self, **kw):
        super().__init__(**kw)
        m = int(self.m)
        conn = self.terminalConnection
        if conn not in ("Y", "D"):
            raise ValueError(f"{self._path_or_class()}: terminalConnection must be 'Y' or 'D', got {conn!r}")
        self.plug_sp = Port(Plug.of(m), "To be connected with positive stator plug")
        self.plug_sn = Port(Plug.of(m), "To be connected with negative stator plug")
        self.plugSupply = Port(Plug.of(m), "To be connected with grid")
        self.connect(self.plug_sp, self.plugSupply)
        if conn == "Y":
            self.star = Star(m=m)
            self.starpoint = Port(Pin, "Star point")
            self.connect(self.plug_sn, self.star.plug_p)
            self.connect(self.star.pin_n, self.starpoint)
        else:
            self.delta = Delta(m=m)
            self.connect(self.delta.plug_p, self.plug_sp)
            self.connect(self.plug_sn, self.delta.plug_n)
