"""Permanent magnet synchronous machine in dq form (MSL SM_PermanentMagnet, no damper cage).

Model (amplitude-invariant space phasors, peak values; ``gamma = p*phiMechanical``):

* stator phases: ``vs = plug_sp.v - plug_sn.v``, ``is = plug_sp.i = -plug_sn.i``; resistor ``Rs``
  per phase; the remaining voltage ``vs - Rs*is`` is split into the space phasor ``v_`` and the
  zero sequence ``v0`` (``v0 = Lszero * der(i_0_s)``, ``i_0_s = sum(is)/m``);
* optional core loss conductance ``Gc = PRef/VRef^2/m`` on ``v_`` (current ``Gc*v_`` bypasses
  the air gap), then the stray inductance and the air gap, written in the rotor frame::

      v_r = Lssigma*(der(idq_sr) + w_el*J*idq_sr) + der(psi_mr) + w_el*J*psi_mr
      psi_mr = (Lmd*(idq_sr[1] + Ie), Lmq*idq_sr[2]),   Ie = sqrt(2)*VsOpenCircuit/(Lmd*2*pi*fsNominal)

  with ``v_r`` = ``v_`` in the rotor frame, ``w_el = p*wMechanical``, ``J`` the 90 degree rotation;
  the permanent magnet is MSL's equivalent excitation current ``Ie`` on the d axis, so the PM
  flux is ``psi_pm = Lmd*Ie = sqrt(2)*VsOpenCircuit/(2*pi*fsNominal)`` (peak);
* torque ``tauElectrical = m/2*p*(idq_sr[2]*psi_mr[1] - idq_sr[1]*psi_mr[2])``
  (= 3/2 p psi_pm iq for Lmd = Lmq); rotor ``Jr*der(wMechanical) = tauElectrical + flange.tau +``
  loss torques.

Losses (each switched on by a structural flag, MSL laws; all are off by default like the MSL
examples with PRef = 0): friction (``useFriction``), stator core (``useStatorCore``), stray load
(``useStrayLoad``), permanent magnet (``usePermanentMagnetLosses``). Their loss powers appear as
variables; the stator copper loss is ``lossPowerStatorWinding``.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import casadi as ca

from ...core import Component, Parameter, Port, Variable
from ...mechanics.rotational import Flange
from ..multiphase import Plug
from .losses import friction_torque, permanent_magnet_torque, stray_load_torque
from .spacephasors import from_space_phasor, rotate, to_space_phasor


@dataclass
class SM_PermanentMagnetData:  # noqa: N801 - MSL name
    """Default data of MSL's ``SM_PermanentMagnetData(useDamperCage=false)`` (see MODELS.md).

    ``SM_PermanentMagnet(**SM_PermanentMagnetData().parameters())`` gives the MSL machine.
    Loss parameters (``*_PRef``) are 0 as in the MSL record.
    """

    p: float = 2
    fsNominal: float = 50.0
    Rs: float = 0.03
    TsRef: float = 293.15
    alpha20s: float = 0.0
    Lssigma: float = 0.1 / (2 * math.pi * 50.0)
    Lszero: float = 0.1 / (2 * math.pi * 50.0)
    Lmd: float = 0.3 / (2 * math.pi * 50.0)
    Lmq: float = 0.3 / (2 * math.pi * 50.0)
    VsOpenCircuit: float = 112.3
    Jr: float = 0.29
    Js: float = 0.29
    TsOperational: float = 293.15
    friction_PRef: float = 0.0
    friction_wRef: float = 2 * math.pi * 50.0 / 2
    friction_power_w: float = 2.0
    statorCore_PRef: float = 0.0
    statorCore_VRef: float = 100.0
    statorCore_wRef: float = 2 * math.pi * 50.0
    strayLoad_PRef: float = 0.0
    strayLoad_IRef: float = 100.0
    strayLoad_wRef: float = 2 * math.pi * 50.0 / 2
    strayLoad_power_w: float = 1.0
    pm_PRef: float = 0.0
    pm_c: float = 0.0
    pm_IRef: float = 100.0
    pm_power_I: float = 2.0
    pm_wRef: float = 2 * math.pi * 50.0 / 2
    pm_power_w: float = 1.0

    def parameters(self) -> dict:
        """Keyword arguments for :class:`SM_PermanentMagnet`."""
        return asdict(self)

    @property
    def psi_pm(self) -> float:
        """Permanent magnet flux linkage (peak, Wb): sqrt(2)*VsOpenCircuit/(2 pi fsNominal)."""
        return math.sqrt(2) * self.VsOpenCircuit / (2 * math.pi * self.fsNominal)


_D = SM_PermanentMagnetData()


class SM_PermanentMagnet(Component):  # noqa: N801 - MSL name
    """Permanent magnet synchronous machine, m = 3 phases, dq model without damper cage.

    Ports
    -----
    plug_sp, plug_sn : Plug
        Positive and negative stator plugs (m = 3).
    flange : Flange
        Shaft.
    support : Flange
        Housing, present only if ``useSupport`` (then the stator inertia Js acts on it);
        otherwise the stator is fixed.
    Parameters
    ----------
    p : 1
        Number of pole pairs. fsNominal : Hz nominal frequency.
    Rs : Ohm
        Stator resistance per phase at TsRef. TsRef, TsOperational : K; alpha20s : 1/K
        temperature coefficient at 20 degC (``Rs_actual = Rs*(1 + alpha*(TsOperational - TsRef))``).
    Lssigma, Lszero : H
        Stator stray and zero sequence inductance per phase.
    Lmd, Lmq : H
        Main field inductances in d and q axis.
    VsOpenCircuit : V
        Open circuit RMS voltage per phase at fsNominal.
    Jr, Js : kg.m2
        Rotor and stator moments of inertia.
    friction_PRef, friction_wRef, friction_power_w
        Friction losses (W at rad/s, exponent), linear below 0.001*wRef.
    statorCore_PRef, statorCore_VRef, statorCore_wRef
        Core losses PRef at the RMS voltage VRef: ``P = PRef*(V/VRef)^2`` (eddy currents only).
    strayLoad_PRef, strayLoad_IRef, strayLoad_wRef, strayLoad_power_w
        Stray load torque ``-PRef/wRef*(iRMS/IRef)^2*sign(w)*(|w|/wRef)^power_w``.
    pm_PRef, pm_c, pm_IRef, pm_power_I, pm_wRef, pm_power_w
        Permanent magnet loss torque ``-PRef/wRef*(c + (1-c)*(iRMS/IRef)^power_I)*sign(w)*(|w|/wRef)^power_w``.
        The stray load and PM speed laws (and the PM current law) are C1-regularized inside
        ``|w| < 1e-3*friction_wRef`` (``iRMS < 1e-3*IRef``) so that any exponent integrates through a speed
        reversal and zero current; MSL's law holds unchanged outside (see :mod:`.losses`).
    useSupport, useFriction, useStatorCore, useStrayLoad, usePermanentMagnetLosses : bool
        Structural switches (all false by default).
    Variables
    ---------
    vs[3] : V
        Stator instantaneous voltages. is[3] : A stator instantaneous currents (into plug_sp).
    i_0_s : A
        Stator zero-sequence current.
    idq_ss[2], idq_sr[2] : A
        Stator current space phasor (air gap branch) in the stator and the rotor frame (peak).
    phiMechanical : rad
        Rotor angle against the stator. wMechanical : rad/s its rate.
    tauElectrical : N.m
        Electromagnetic torque. tauShaft : N.m shaft torque (= -flange.tau).
    powerStator : W
        Electrical input ``sum(vs*is)``. powerMechanical : W ``wMechanical*tauShaft``.
    lossPowerStatorWinding : W
        Copper losses ``Rs*sum(is^2)``; further ``lossPower*`` variables for the enabled losses.
    """

    plug_sp = Port(Plug, "Positive stator plug")
    plug_sn = Port(Plug, "Negative stator plug")
    flange = Port(Flange, "Shaft")

    p = Parameter(_D.p, unit="1", min=1.0, description="Number of pole pairs")
    fsNominal = Parameter(_D.fsNominal, unit="Hz", description="Nominal frequency")
    Rs = Parameter(_D.Rs, unit="Ohm", min=0.0, description="Stator resistance per phase at TRef")
    TsRef = Parameter(_D.TsRef, unit="K", description="Reference temperature of stator resistance")
    alpha20s = Parameter(_D.alpha20s, unit="1/K", description="Temperature coefficient of stator resistance at 20 degC")
    TsOperational = Parameter(_D.TsOperational, unit="K", description="Operational temperature of stator resistance")
    Lssigma = Parameter(_D.Lssigma, unit="H", min=0.0, description="Stator stray inductance per phase")
    Lszero = Parameter(_D.Lszero, unit="H", min=0.0, description="Stator zero sequence inductance")
    Lmd = Parameter(_D.Lmd, unit="H", min=0.0, description="Stator main field inductance per phase in d-axis")
    Lmq = Parameter(_D.Lmq, unit="H", min=0.0, description="Stator main field inductance per phase in q-axis")
    VsOpenCircuit = Parameter(_D.VsOpenCircuit, unit="V", description="Open circuit RMS voltage per phase @ fsNominal")
    Jr = Parameter(_D.Jr, unit="kg.m2", min=0.0, description="Rotor's moment of inertia")
    Js = Parameter(_D.Js, unit="kg.m2", min=0.0, description="Stator's moment of inertia")
    friction_PRef = Parameter(_D.friction_PRef, unit="W", min=0.0, description="Reference friction losses at wRef")
    friction_wRef = Parameter(_D.friction_wRef, unit="rad/s", description="Reference angular velocity of friction")
    friction_power_w = Parameter(_D.friction_power_w, unit="1", description="Exponent of friction torque")
    statorCore_PRef = Parameter(_D.statorCore_PRef, unit="W", min=0.0, description="Reference core losses at VRef")
    statorCore_VRef = Parameter(_D.statorCore_VRef, unit="V", description="Reference inner RMS voltage of core losses")
    statorCore_wRef = Parameter(_D.statorCore_wRef, unit="rad/s", description="Reference angular velocity of core losses")
    strayLoad_PRef = Parameter(_D.strayLoad_PRef, unit="W", min=0.0, description="Reference stray load losses")
    strayLoad_IRef = Parameter(_D.strayLoad_IRef, unit="A", description="Reference RMS current of stray load losses")
    strayLoad_wRef = Parameter(_D.strayLoad_wRef, unit="rad/s", description="Reference angular velocity of stray load losses")
    strayLoad_power_w = Parameter(_D.strayLoad_power_w, unit="1", description="Exponent of stray load torque")
    pm_PRef = Parameter(_D.pm_PRef, unit="W", min=0.0, description="Reference permanent magnet losses")
    pm_c = Parameter(_D.pm_c, unit="1", min=0.0, max=1.0, description="Current independent part of PM losses")
    pm_IRef = Parameter(_D.pm_IRef, unit="A", description="Reference RMS current of PM losses")
    pm_power_I = Parameter(_D.pm_power_I, unit="1", description="Exponent of PM loss torque w.r.t. current")
    pm_wRef = Parameter(_D.pm_wRef, unit="rad/s", description="Reference angular velocity of PM losses")
    pm_power_w = Parameter(_D.pm_power_w, unit="1", description="Exponent of PM loss torque w.r.t. speed")
    useSupport = Parameter(False, structural=True, description="Enable support (else the stator is fixed)")
    useFriction = Parameter(False, structural=True, description="Enable friction losses")
    useStatorCore = Parameter(False, structural=True, description="Enable stator core losses")
    useStrayLoad = Parameter(False, structural=True, description="Enable stray load losses")
    usePermanentMagnetLosses = Parameter(False, structural=True, description="Enable permanent magnet losses")

    vs = Variable(unit="V", shape=3, description="Stator instantaneous voltages")
    i_0_s = Variable(0.0, unit="A", description="Stator zero-sequence current")
    idq_ss = Variable(unit="A", shape=2, description="Stator space phasor current / stator fixed frame")
    idq_sr = Variable([0.0, 0.0], unit="A", description="Stator space phasor current / rotor fixed frame")
    phiMechanical = Variable(0.0, unit="rad", description="Mechanical angle of rotor against stator")
    wMechanical = Variable(0.0, unit="rad/s", description="Mechanical angular velocity of rotor against stator")
    tauElectrical = Variable(unit="N.m", description="Electromagnetic torque")
    tauShaft = Variable(unit="N.m", description="Shaft torque")
    powerStator = Variable(unit="W", description="Electrical power into the stator plugs")
    powerMechanical = Variable(unit="W", description="Mechanical output power")
    lossPowerStatorWinding = Variable(unit="W", description="Stator copper losses")

    def __init__(self, **kw):
        is_start = kw.pop("is", None)
        super().__init__(**kw)
        # MSL's variable name 'is' is a Python keyword: declared by name, read with getattr(self, "is")
        self._decls["is"] = Variable(unit="A", shape=3, description="Stator instantaneous currents")
        self._decls["is"].name = "is"
        if is_start is not None:
            self._set_decl_value(self._decls["is"], is_start)
        if self.useSupport:
            self.support = Port(Flange, "Support at which the reaction torque is acting")
            self.phiStator = Variable(0.0, unit="rad", description="Absolute angle of the stator")
            self.wStator = Variable(0.0, unit="rad/s", description="Absolute angular velocity of the stator")
        if self.useFriction:
            self.lossPowerFriction = Variable(unit="W", description="Friction losses")
        if self.useStatorCore:
            self.lossPowerStatorCore = Variable(unit="W", description="Stator core losses")
        if self.useStrayLoad:
            self.lossPowerStrayLoad = Variable(unit="W", description="Stray load losses")
        if self.usePermanentMagnetLosses:
            self.lossPowerPermanentMagnet = Variable(unit="W", description="Permanent magnet losses")

    # derived quantities -------------------------------------------------
    def _psi_pm(self):
        return math.sqrt(2) * self.VsOpenCircuit / (2 * math.pi * self.fsNominal)

    def equations(self):
        m = 3
        i_s = getattr(self, "is")
        vs = self.vs
        # stator plugs
        self.eq(vs, self.plug_sp.v - self.plug_sn.v)
        self.eq(i_s, self.plug_sp.i)
        self.eq(self.plug_sn.i, -self.plug_sp.i)
        alpha = self.alpha20s / (1 + self.alpha20s * (self.TsRef - 293.15))
        rs = self.Rs * (1 + alpha * (self.TsOperational - self.TsRef))
        self.eq(self.lossPowerStatorWinding, rs * ca.sumsqr(i_s))
        self.eq(self.powerStator, ca.dot(vs, i_s))
        # rotor position and speed
        if self.useSupport:
            phi_stator = self.support.phi
            self.eq(self.phiStator, phi_stator)
            self.eq(self.wStator, self.der(self.phiStator))
        else:
            phi_stator = 0.0
        self.eq(self.phiMechanical, self.flange.phi - phi_stator)
        self.eq(self.wMechanical, self.der(self.phiMechanical))
        gamma = self.p * self.phiMechanical
        w_el = self.p * self.wMechanical
        # stray inductance and air gap in the rotor frame: the inner voltage space phasor
        ie = self._psi_pm() / self.Lmd
        i_d, i_q = self.idq_sr[0], self.idq_sr[1]
        psi_d = self.Lmd * (i_d + ie)
        psi_q = self.Lmq * i_q
        did, diq = self.der(i_d), self.der(i_q)
        v_r = ca.vertcat(self.Lssigma * (did - w_el * i_q) + self.Lmd * did - w_el * psi_q,
                         self.Lssigma * (diq + w_el * i_d) + self.Lmq * diq + w_el * psi_d)
        v_sp = rotate(v_r, -gamma)                  # stator frame
        # currents: zero sequence and space phasor of the phase currents; the core loss current
        # (conductance on v_sp) bypasses the air gap; air gap current in the rotor frame
        i_sp, i0 = to_space_phasor(i_s, m)
        self.eq(self.i_0_s, i0)
        # zero sequence; with the star point open the connections give sum(is) = 0, so i_0_s = 0 is a
        # hidden linear constraint on this differentiated variable (exposed by the alias stage,
        # vlvl.core.alias.expose_linear_constraints, then handled by the index reduction)
        v0 = self.Lszero * self.der(self.i_0_s)
        if self.useStatorCore:
            gc = self.statorCore_PRef / self.statorCore_VRef ** 2 / m
            i_core = gc * v_sp
            self.eq(self.lossPowerStatorCore, m / 2 * ca.dot(v_sp, i_core))
            self.eq(self.idq_ss, i_sp - i_core)
        else:
            self.eq(self.idq_ss, i_sp)
        self.eq(self.idq_sr, rotate(self.idq_ss, gamma))
        # phase voltages, explicit in vs (so they leave the implicit DAE where possible)
        self.eq(vs, rs * i_s + from_space_phasor(v_sp, v0, m))
        self.eq(self.tauElectrical, m / 2 * self.p * (i_q * psi_d - i_d * psi_q))
        # loss torques on the rotor (reaction on the stator)
        w = self.wMechanical
        tau_loss = 0.0
        irms2 = ca.sumsqr(i_s) / m
        if self.useFriction:
            tau_f = friction_torque(w, self.friction_PRef, self.friction_wRef, self.friction_power_w)
            self.eq(self.lossPowerFriction, -tau_f * w)
            tau_loss = tau_loss + tau_f
        # one border for every speed law (MSL's friction w_linear): the loss laws switch together at
        # one shared relation instead of at several relations that cross at the same instant
        w_lin = 0.001 * self.friction_wRef
        if self.useStrayLoad:
            tau_sl = stray_load_torque(w, irms2, self.strayLoad_PRef, self.strayLoad_IRef, self.strayLoad_wRef,
                                       self.strayLoad_power_w, w_lin)
            self.eq(self.lossPowerStrayLoad, -tau_sl * w)
            tau_loss = tau_loss + tau_sl
        if self.usePermanentMagnetLosses:
            tau_pm = permanent_magnet_torque(w, irms2, self.pm_PRef, self.pm_c, self.pm_IRef, self.pm_power_I,
                                             self.pm_wRef, self.pm_power_w, w_lin)
            self.eq(self.lossPowerPermanentMagnet, -tau_pm * w)
            tau_loss = tau_loss + tau_pm
        # mechanics
        if self.useSupport:
            self.eq(self.Jr * self.der(self.wMechanical + self.wStator),
                    self.tauElectrical + tau_loss + self.flange.tau)
            self.eq(self.Js * self.der(self.wStator), self.support.tau - self.tauElectrical - tau_loss)
        else:
            self.eq(self.Jr * self.der(self.wMechanical), self.tauElectrical + tau_loss + self.flange.tau)
        self.eq(self.tauShaft, -self.flange.tau)
        self.eq(self.powerMechanical, self.wMechanical * self.tauShaft)
