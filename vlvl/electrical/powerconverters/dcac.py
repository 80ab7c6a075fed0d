"""Two-level DC/AC inverters (MSL ``Modelica.Electrical.PowerConverters.DCAC``).

One leg: transistor_p (an ideal GTO thyristor, the IGBT-like switch) from ``dc_p`` to ``ac`` with
the anti-parallel freewheeling diode_p (anode ``ac``, cathode ``dc_p``); transistor_n from ``ac``
to ``dc_n`` with diode_n (anode ``dc_n``, cathode ``ac``). The gate signals are Boolean inputs;
whenever the load current flows against the fired transistor, the diode of the other switch
takes it over (an exact state event of the diode's curve parameter). Every semiconductor is MSL's
ideal characteristic (``Ron``, ``Goff``, ``Vknee``; defaults 1e-5 Ohm, 1e-5 S, 0 V).
The enable logic of MSL (``useConstantEnable = true, constantEnable = true``) passes the fire
signals unchanged and is not modelled; heat ports are not modelled (``useHeatPort = false``).
"""
from __future__ import annotations

import casadi as ca

from ...core import BooleanInput, Component, Parameter, Port, Variable
from ...core.errors import ModelDefinitionError
from ..analog import IdealDiode, IdealGTOThyristor, Pin
from ..multiphase import Plug


class SinglePhase2Level(Component):
    """Single-phase two-level inverter leg (MSL ``DCAC.SinglePhase2Level``).

    Ports
    -----
    dc_p, dc_n : Pin
        Positive and negative DC input.
    ac : Pin
        AC output (leg midpoint).
    fire_p, fire_n : BooleanInput
        Gate signals of the positive and negative transistor.
    Parameters
    ----------
    RonTransistor, GoffTransistor, VkneeTransistor : Ohm, S, V
        Transistor characteristic.
    RonDiode, GoffDiode, VkneeDiode : Ohm, S, V
        Diode characteristic.
    Variables
    ---------
    vDC : V
        DC voltage ``dc_p.v - dc_n.v``. iDC : A DC current into ``dc_p``.
    vAC : V
        AC potential ``ac.v``. iAC : A AC current into ``ac``.
    LossPower : W
        Total loss power of the four semiconductors.
    Components: transistor_p, diode_p, transistor_n, diode_n.
    """

    RonTransistor = Parameter(1e-5, unit="Ohm", min=0.0, description="Transistor closed resistance")
    GoffTransistor = Parameter(1e-5, unit="S", min=0.0, description="Transistor opened conductance")
    VkneeTransistor = Parameter(0.0, unit="V", min=0.0, description="Transistor threshold voltage")
    RonDiode = Parameter(1e-5, unit="Ohm", min=0.0, description="Diode closed resistance")
    GoffDiode = Parameter(1e-5, unit="S", min=0.0, description="Diode opened conductance")
    VkneeDiode = Parameter(0.0, unit="V", min=0.0, description="Diode threshold voltage")
    dc_p = Port(Pin, "Positive DC input")
    dc_n = Port(Pin, "Negative DC input")
    ac = Port(Pin, "AC output")
    fire_p = BooleanInput(description="Firing signal of positive potential transistor")
    fire_n = BooleanInput(description="Firing signal of negative potential transistor")
    vDC = Variable(unit="V", description="DC voltage")
    iDC = Variable(unit="A", description="DC current")
    vAC = Variable(unit="V", description="AC potential")
    iAC = Variable(unit="A", description="AC current")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")

    def __init__(self, **kw):
        super().__init__(**kw)
        tr = dict(Ron=self.RonTransistor, Goff=self.GoffTransistor, Vknee=self.VkneeTransistor)
        di = dict(Ron=self.RonDiode, Goff=self.GoffDiode, Vknee=self.VkneeDiode)
        self.transistor_p = IdealGTOThyristor(**tr)
        self.diode_p = IdealDiode(**di)
        self.transistor_n = IdealGTOThyristor(**tr)
        self.diode_n = IdealDiode(**di)
        self.connect(self.transistor_p.p, self.dc_p)
        self.connect(self.transistor_p.n, self.ac)
        self.connect(self.diode_p.p, self.ac)
        self.connect(self.diode_p.n, self.dc_p)
        self.connect(self.transistor_n.p, self.ac)
        self.connect(self.transistor_n.n, self.dc_n)
        self.connect(self.diode_n.p, self.dc_n)
        self.connect(self.diode_n.n, self.ac)
        self.connect(self.fire_p, self.transistor_p.fire)
        self.connect(self.fire_n, self.transistor_n.fire)

    def equations(self):
        self.eq(self.vDC, self.dc_p.v - self.dc_n.v)
        self.eq(self.iDC, self.dc_p.i)
        self.eq(self.vAC, self.ac.v)
        self.eq(self.iAC, self.ac.i)
        self.eq(self.LossPower, self.transistor_p.LossPower + self.diode_p.LossPower
                + self.transistor_n.LossPower + self.diode_n.LossPower)


def _semiconductor(s, off, ron, goff, vknee):
    """(v, i) of MSL's ideal semiconductor at curve parameter ``s``."""
    return s * ca.if_else(off, 1.0, ron) + vknee, s * ca.if_else(off, goff, 1.0) + goff * vknee


class Polyphase2Level(Component):
    """m-phase two-level inverter (MSL ``DCAC.Polyphase2Level``): m legs on one DC link.

    Each leg is the circuit of :class:`SinglePhase2Level`, written inline (four curve parameters
    per leg, no internal pins) because the inverter of a 10 kHz drive is evaluated at every
    switching event.

    Ports
    -----
    dc_p, dc_n : Pin
        Positive and negative DC input.
    ac : Plug
        AC output (m leg midpoints).
    fire_p[m], fire_n[m] : BooleanInput
        Gate signals of the positive and negative transistors.
    Parameters
    ----------
    m : int
        Number of phases (structural, default 3).
    RonTransistor, GoffTransistor, VkneeTransistor, RonDiode, GoffDiode, VkneeDiode
        As :class:`SinglePhase2Level`, the same for every leg.
    Variables
    ---------
    s_tp[m], s_dp[m], s_tn[m], s_dn[m] : 1
        Curve parameters of transistor_p, diode_p, transistor_n, diode_n of each leg.
    i_tp[m], i_dp[m], i_tn[m], i_dn[m] : A
        Their currents (transistors: collector -> emitter; diodes: anode -> cathode).
    vDC : V
        DC voltage. iDC : A DC current into ``dc_p``. LossPower : W total loss power.
    """

    m = Parameter(3, structural=True, description="Number of phases")
    RonTransistor = Parameter(1e-5, unit="Ohm", min=0.0, description="Transistor closed resistance")
    GoffTransistor = Parameter(1e-5, unit="S", min=0.0, description="Transistor opened conductance")
    VkneeTransistor = Parameter(0.0, unit="V", min=0.0, description="Transistor threshold voltage")
    RonDiode = Parameter(1e-5, unit="Ohm", min=0.0, description="Diode closed resistance")
    GoffDiode = Parameter(1e-5, unit="S", min=0.0, description="Diode opened conductance")
    VkneeDiode = Parameter(0.0, unit="V", min=0.0, description="Diode threshold voltage")
    dc_p = Port(Pin, "Positive DC input")
    dc_n = Port(Pin, "Negative DC input")
    vDC = Variable(unit="V", description="DC voltage")
    iDC = Variable(unit="A", description="DC current")
    LossPower = Variable(unit="W", description="Loss power leaving component via heat port")

    def __init__(self, **kw):
        super().__init__(**kw)
        m = int(self.m)
        if m < 1:
            raise ModelDefinitionError(f"{self._path_or_class('m')}: the number of phases must be >= 1, got {m}")
        self.ac = Port(Plug.of(m), "AC output")
        self.fire_p = BooleanInput(shape=m, description="Firing signals of positive potential transistors")
        self.fire_n = BooleanInput(shape=m, description="Firing signals of negative potential transistors")
        for name, what in (("tp", "transistor_p"), ("dp", "diode_p"), ("tn", "transistor_n"), ("dn", "diode_n")):
            setattr(self, f"s_{name}", Variable([-1.0] * m, description=f"Curve parameters of {what} "
                                                "(start guess: blocking)"))
            setattr(self, f"i_{name}", Variable(unit="A", shape=m, description=f"Currents of {what}"))

    def equations(self):
        m = int(self.m)
        rt, gt, vt = self.RonTransistor, self.GoffTransistor, self.VkneeTransistor
        rd, gd, vd = self.RonDiode, self.GoffDiode, self.VkneeDiode
        vp, vn = self.dc_p.v, self.dc_n.v
        loss = 0
        for k in range(m):
            va = self.ac.v[k]
            off_tp = ca.logic_or(self.s_tp[k] < 0, ca.logic_not(self.fire_p[k]))
            off_tn = ca.logic_or(self.s_tn[k] < 0, ca.logic_not(self.fire_n[k]))
            parts = ((self.s_tp[k], off_tp, rt, gt, vt, vp - va, self.i_tp[k]),
                     (self.s_dp[k], self.s_dp[k] < 0, rd, gd, vd, va - vp, self.i_dp[k]),
                     (self.s_tn[k], off_tn, rt, gt, vt, va - vn, self.i_tn[k]),
                     (self.s_dn[k], self.s_dn[k] < 0, rd, gd, vd, vn - va, self.i_dn[k]))
            for s_, off, ron, goff, vk, v_, i_ in parts:
                v_law, i_law = _semiconductor(s_, off, ron, goff, vk)
                self.eq(v_, v_law)
                self.eq(i_, i_law)
                loss = loss + v_ * i_
            self.eq(self.ac.i[k], -self.i_tp[k] + self.i_dp[k] + self.i_tn[k] - self.i_dn[k])
        self.eq(self.dc_p.i, ca.sum1(self.i_tp - self.i_dp))
        self.eq(self.dc_n.i, ca.sum1(self.i_dn - self.i_tn))
        self.eq(self.vDC, vp - vn)
        self.eq(self.iDC, self.dc_p.i)
        self.eq(self.LossPower, loss)
