"""Rotational sources (MSL Rotational.Sources): Torque, ConstantTorque, QuadraticSpeedDependentTorque, Position.

Sign convention (MSL): ``tau`` is the torque the source applies to the shaft at ``flange``
(``flange.tau = -tau``); with ``use_support=True`` the reaction acts on ``support``
(``support.tau = tau``), otherwise the housing is fixed.
"""
from __future__ import annotations

import math

import casadi as ca

from ...core import Component, Parameter, Port, RealInput, Variable
from .interfaces import Flange


class PartialSupport(Component):
    """Optional housing flange ``support`` (MSL ``useSupport``); ``phi_support`` is 0 without it."""

    partial = True
    use_support = Parameter(False, structural=True, description="Enable the support flange")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.use_support:
            self.support = Port(Flange, "Support/housing of component")

    def support_angle(self):
        return self.support.phi if self.use_support else 0.0

    def support_torque(self, tau):
        """Write ``support.tau = tau`` (reaction) when the support exists."""
        if self.use_support:
            self.eq(self.support.tau, tau)


class PartialTorque(PartialSupport):
    """One flange driven by the torque ``tau`` (``flange.tau = -tau``); ``phi = flange.phi - phi_support``.

    Variables
    ---------
    phi : rad
        Angle of flange with respect to the support. w : rad/s its speed.
    """

    partial = True
    flange = Port(Flange, "Flange driven by the torque")
    phi = Variable(0.0, unit="rad", description="Angle of flange with respect to support")

    def torque(self):
        raise NotImplementedError

    def equations(self):
        tau = self.torque()
        self.eq(self.phi, self.flange.phi - self.support_angle())
        self.eq(self.flange.tau, -tau)
        self.support_torque(tau)


class Torque(PartialTorque):
    """Torque given by the input signal ``tau`` (N.m), acting on ``flange`` about the axis.

    Ports
    -----
    flange : Flange
    tau : RealInput, N.m
        Accelerating torque acting at flange (= -flange.tau).
    support : Flange, only with use_support=True
    """

    partial = False
    tau = RealInput(unit="N.m", description="Accelerating torque acting at flange (= -flange.tau)")

    def torque(self):
        return self.tau


class ConstantTorque(PartialTorque):
    """Constant torque ``tau = tau_constant``, independent of speed.

    Parameters
    ----------
    tau_constant : N.m
        Accelerating torque acting at flange (= -flange.tau).
    """

    partial = False
    tau_constant = Parameter(1.0, unit="N.m", description="Constant torque (if negative, braking)")
    tau = Variable(0.0, unit="N.m", description="Accelerating torque acting at flange (= -flange.tau)")

    def torque(self):
        self.eq(self.tau, self.tau_constant)
        return self.tau


class QuadraticSpeedDependentTorque(PartialTorque):
    """Load torque quadratic in speed: ``tau = tau_nominal*(w/w_nominal)^2``.

    With ``TorqueDirection=False`` the torque changes sign with the speed,
    ``tau = tau_nominal*sign(w)*(w/w_nominal)^2`` (a fan: negative ``tau_nominal`` brakes both ways).

    Parameters
    ----------
    tau_nominal : N.m
        Nominal torque (if negative, braking). w_nominal : rad/s nominal speed (> 0).
    TorqueDirection : structural bool
        Same direction of torque in both directions of rotation.
    Variables
    ---------
    w : rad/s
        Angular velocity of flange with respect to support. tau : N.m accelerating torque.
    """

    partial = False
    tau_nominal = Parameter(1.0, unit="N.m", description="Nominal torque (if negative, torque is acting as load)")
    w_nominal = Parameter(1.0, unit="rad/s", min=0.0, min_exclusive=True, description="Nominal speed")
    TorqueDirection = Parameter(True, structural=True, description="Same direction of torque in both directions")
    w = Variable(0.0, unit="rad/s", description="Angular velocity of flange with respect to support")
    tau = Variable(0.0, unit="N.m", description="Accelerating torque acting at flange (= -flange.tau)")

    def torque(self):
        self.eq(self.w, self.der(self.phi))
        q = (self.w / self.w_nominal) ** 2
        if self.TorqueDirection:
            self.eq(self.tau, self.tau_nominal * q)
        else:
            self.eq(self.tau, self.tau_nominal * ca.if_else(self.w >= 0, q, -q))
        return self.tau


class Position(PartialSupport):
    """Forced movement of ``flange`` according to the reference angle ``phi_ref`` (MSL ``Sources.Position``).

    ``phi = flange.phi - phi_support`` follows the input:

    * ``exact=True``: ``phi = phi_ref`` exactly; ``phi_ref`` must be differentiable twice (index
      reduction differentiates it), ``w`` and ``a`` are dummies set to 0 (as in MSL);
    * ``exact=False`` (default): ``phi_ref`` is filtered by MSL's second-order filter
      ``phi / phi_ref = 1 / (1 + (af/w_crit) s + (bf/w_crit^2) s^2)`` with ``w_crit = 2 pi f_crit``
      and the Bessel coefficients ``af = 1.3617``, ``bf = 0.6180``: ``w = der(phi)``, ``a = der(w)``,
      ``a = ((phi_ref - phi) w_crit - af w) w_crit / bf``; initially ``phi = phi_ref`` (``w`` starts
      at its start value 0).

    The torque needed to move the flange is supplied by the source; with ``use_support=True`` the
    reaction acts on ``support`` (``support.tau = -flange.tau``).

    Ports
    -----
    flange : Flange
    phi_ref : RealInput, rad
        Reference angle of flange with respect to support.
    support : Flange, only with use_support=True
    Parameters
    ----------
    exact : structural bool
        Exact treatment (true) or filtering (false) of the input signal.
    f_crit : Hz
        Critical frequency of the filter (``exact=False``), > 0.
    Variables
    ---------
    phi : rad
        Rotation angle of flange with respect to support. w : rad/s its speed (dummy 0 if exact).
    a : rad/s2
        Its acceleration (dummy 0 if exact).
    """

    partial = False
    AF = 1.3617      # s coefficient of the Bessel filter (MSL)
    BF = 0.6180      # s*s coefficient of the Bessel filter (MSL)

    flange = Port(Flange, "Flange of shaft")
    exact = Parameter(False, structural=True, description="true/false exact treatment/filtering the input signal")
    f_crit = Parameter(50.0, unit="Hz", min=0.0, min_exclusive=True,
                       description="If exact=false, critical frequency of filter to filter input signal")
    phi_ref = RealInput(unit="rad", description="Reference angle of flange with respect to support as input signal")
    phi = Variable(0.0, unit="rad", description="Rotation angle of flange with respect to support")
    w = Variable(0.0, unit="rad/s", description="If exact=false, angular velocity of flange with respect to support")
    a = Variable(0.0, unit="rad/s2", description="If exact=false, angular acceleration of flange with respect to support")

    def equations(self):
        self.eq(self.phi, self.flange.phi - self.support_angle())
        if self.exact:
            self.eq(self.phi, self.phi_ref)
            self.eq(self.w, 0.0)
            self.eq(self.a, 0.0)
        else:
            w_crit = 2 * math.pi * self.f_crit
            self.eq(self.w, self.der(self.phi))
            self.eq(self.a, self.der(self.w))
            self.eq(self.a, ((self.phi_ref - self.phi) * w_crit - self.AF * self.w) * (w_crit / self.BF))
            self.initial_eq(self.phi, self.phi_ref)
        self.support_torque(-self.flange.tau)
