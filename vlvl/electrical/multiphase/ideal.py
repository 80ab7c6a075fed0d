"""Polyphase ideal elements and power converters: IdealDiode, IdealGTOThyristor (m phases), DiodeBridge2mPulse."""
from __future__ import annotations

import casadi as ca

from ...core import BooleanInput, Parameter, Port, Variable
from ..analog.interfaces import Pin
from .interfaces import MultiPhaseComponent, OnePort, Plug


def _diode(s, ron, goff, vknee):
    """(v, i) of MSL's ideal diode characteristic at curve parameter ``s`` (one relation ``s < 0``)."""
    off = s < 0
    return s * ca.if_else(off, 1.0, ron) + vknee, s * ca.if_else(off, goff, 1.0) + goff * vknee


class IdealDiode(OnePort):
    """m ideal diodes between plug_p (anodes) and plug_n (cathodes); see
    :class:`vlvl.electrical.analog.IdealDiode`. Each switching is an exact event.

    Parameters
    ----------
    m : int
        Number of phases.
    Ron[m] : Ohm
        Forward state-on differential resistances. Goff[m] : S backward state-off conductances.
    Vknee[m] : V
        Forward threshold voltages.
    Variables
    ---------
    s[m] : 1
        Positions on the characteristics. LossPower[m] : W dissipated power.
    """

    partial = False
    _per_phase = {**OnePort._per_phase,
                  "Ron": ("parameter", 1e-5, "Ohm", "Closed resistance"),
                  "Goff": ("parameter", 1e-5, "S", "Opened conductance"),
                  "Vknee": ("parameter", 0.0, "V", "Threshold voltage"),
                  "s": ("variable", -1.0, "1", "Auxiliary variables (start guess: blocking)"),
                  "LossPower": ("variable", None, "W", "Loss power leaving component via heat port")}

    def equations(self):
        super().equations()
        for k in range(int(self.m)):
            v, i = _diode(self.s[k], self.Ron[k], self.Goff[k], self.Vknee[k])
            self.eq(self.v[k], v)
            self.eq(self.i[k], i)
        self.eq(self.LossPower, self.v * self.i)


class IdealGTOThyristor(OnePort):
    """m ideal GTO thyristors between plug_p (anodes) and plug_n (cathodes), gates ``fire[m]``;
    see :class:`vlvl.electrical.analog.IdealGTOThyristor` (``off = s < 0 or not fire``).

    Ports
    -----
    plug_p, plug_n : Plug
    fire[m] : BooleanInput
        Gate signals.
    Parameters
    ----------
    m : int
        Number of phases.
    Ron[m] : Ohm
        Closed resistances. Goff[m] : S opened conductances. Vknee[m] : V threshold voltages.
    Variables
    ---------
    s[m] : 1
        Positions on the characteristics. LossPower[m] : W dissipated power.
    """

    partial = False
    _per_phase = {**OnePort._per_phase,
                  "Ron": ("parameter", 1e-5, "Ohm", "Closed resistance"),
                  "Goff": ("parameter", 1e-5, "S", "Opened conductance"),
                  "Vknee": ("parameter", 0.0, "V", "Threshold voltage"),
                  "s": ("variable", -1.0, "1", "Auxiliary variables (start guess: blocking)"),
                  "LossPower": ("variable", None, "W", "Loss power leaving component via heat port")}
    _per_phase_signals = {"fire": lambda m: BooleanInput(shape=m, description="Gate signals")}

    def equations(self):
        super().equations()
        for k in range(int(self.m)):
            s = self.s[k]
            off = ca.logic_or(s < 0, ca.logic_not(self.fire[k]))
            self.eq(self.v[k], s * ca.if_else(off, 1.0, self.Ron[k]) + self.Vknee[k])
            self.eq(self.i[k], s * ca.if_else(off, self.Goff[k], 1.0) + self.Goff[k] * self.Vknee[k])
        self.eq(self.LossPower, self.v * self.i)


class DiodeBridge2mPulse(MultiPhaseComponent):
    """m-phase full-wave (2m-pulse) diode rectifier (MSL PowerConverters.ACDC.DiodeBridge2mPulse).

    Phase k has a positive diode from ``ac`` pin k to ``dc_p`` and a negative diode from ``dc_n``
    to ``ac`` pin k. Every diode is MSL's ideal diode (curve parameter ``s``); every switching is an
    exact event.

    Ports
    -----
    ac : Plug
        AC input (m phases).
    dc_p, dc_n : Pin
        Positive and negative DC output.
    Parameters
    ----------
    m : int
        Number of phases (structural).
    RonDiode : Ohm
        Closed resistance of the diodes. GoffDiode : S opened conductance.
    VkneeDiode : V
        Threshold voltage.
    Variables
    ---------
    s_p[m], s_n[m] : 1
        Curve parameters of the positive and negative diodes.
    i_p[m], i_n[m] : A
        Currents of the positive diodes (ac -> dc_p) and negative diodes (dc_n -> ac).
    LossPower : W
        Total loss power of the diodes.
    vDC : V
        DC voltage ``dc_p.v - dc_n.v``. iDC : A DC current delivered at dc_p (``-dc_p.i``).
    """

    partial = False
    RonDiode = Parameter(1e-5, unit="Ohm", min=0.0, description="Closed diode resistance")
    GoffDiode = Parameter(1e-5, unit="S", min=0.0, description="Opened diode conductance")
    VkneeDiode = Parameter(0.0, unit="V", min=0.0, description="Diode threshold voltage")
    ac = Port(Plug, "AC input")
    dc_p = Port(Pin, "Positive DC output pin")
    dc_n = Port(Pin, "Negative DC output pin")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")
    vDC = Variable(unit="V", description="DC voltage")
    iDC = Variable(unit="A", description="DC current")
    _per_phase = {"s_p": ("variable", -1.0, "1", "Curve parameters of the positive diodes"),
                  "s_n": ("variable", -1.0, "1", "Curve parameters of the negative diodes"),
                  "i_p": ("variable", None, "A", "Currents of the positive diodes"),
                  "i_n": ("variable", None, "A", "Currents of the negative diodes")}

    def equations(self):
        ron, goff, vk = self.RonDiode, self.GoffDiode, self.VkneeDiode
        loss = 0
        for k in range(int(self.m)):
            vp, ip = _diode(self.s_p[k], ron, goff, vk)
            self.eq(self.ac.v[k] - self.dc_p.v, vp)
            self.eq(self.i_p[k], ip)
            vn, i_n = _diode(self.s_n[k], ron, goff, vk)
            self.eq(self.dc_n.v - self.ac.v[k], vn)
            self.eq(self.i_n[k], i_n)
            self.eq(self.ac.i[k], self.i_p[k] - self.i_n[k])
            loss = loss + vp * ip + vn * i_n
        self.eq(self.dc_p.i, -ca.sum1(self.i_p))
        self.eq(self.dc_n.i, ca.sum1(self.i_n))
        self.eq(self.LossPower, loss)
        self.eq(self.vDC, self.dc_p.v - self.dc_n.v)
        self.eq(self.iDC, -self.dc_p.i)
