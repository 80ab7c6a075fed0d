"""Rotational torque sources (MSL Rotational.Sources): Torque, ConstantTorque, QuadraticSpeedDependentTorque.

Sign convention (MSL): ``tau`` is the torque the source applies to the shaft at ``flange``
(``flange.tau = -tau``); with ``use_support=True`` the reaction acts on ``support``
(``support.tau = tau``), otherwise the housing is fixed.
"""
from __future__ import annotations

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
    w_nominal = Parameter(1.0, unit="rad/s", min=1e-15, description="Nominal speed")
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
