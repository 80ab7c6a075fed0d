"""Rotational Coulomb friction with exact stick-slip: Clutch, Brake, BearingFriction (MSL semantics).

The state machine (mode -1 backward, 0 stuck, 1 forward, 2 free; startForward, startBackward,
locked; path parameter ``sa``) is shared with the translational elements, see
:func:`vlvl.mechanics.translational.friction.friction_logic`. ``w_small`` defaults to 1e10 rad/s as
in MSL (a velocity reversal never restarts sliding directly: the element passes through Stuck).

Sign convention (MSL): the friction torque ``tau`` is positive when it opposes a positive relative
speed (``tau = flange_b.tau`` for the clutch, ``tau = flange_a.tau + flange_b.tau`` for brake and
bearing).
"""
from __future__ import annotations

import casadi as ca

from ...core import Parameter, Port, RealInput, Variable
from ..translational.friction import _FrictionStates, friction_logic, interp_linear, sliding_direction
from .interfaces import Flange, PartialCompliantWithRelativeStates
from .sources import PartialSupport


def _table_value(table, x, sgn):
    """``sgn*table(sgn*x)``: the characteristic mirrored for backward sliding."""
    return ca.if_else(sgn > 0, interp_linear(x, table), -interp_linear(-x, table))


class Clutch(PartialCompliantWithRelativeStates, _FrictionStates):
    """Clutch: friction between flange_a and flange_b pressed together by ``fn = fn_max*f_normalized``.

    Sliding ``tau = cgeo*fn*mu(w_rel)`` (sign of w_rel; ``mu_pos`` rows ``[w, mu]``, linear
    segments); stuck while the transmitted torque stays within ``tau0_max = peak*cgeo*fn*mu(0)``;
    free (``tau = 0``) when ``fn <= 0``.

    Ports
    -----
    flange_a, flange_b : Flange
    f_normalized : RealInput, 1
        Normalized normal force 0..1.
    Parameters
    ----------
    mu_pos : structural, 1 vs rad/s
        Positive sliding friction coefficient. peak : 1 static over sliding at w = 0.
    cgeo : m
        Geometry constant. fn_max : N maximum normal force. w_small : rad/s see module.
    Variables
    ---------
    phi_rel, w_rel, a_rel : relative angle, speed, acceleration. tau : N.m friction torque.
    fn : N
        Normal force. mode, startForward, startBackward, locked, free : discrete state machine.
    """

    partial = False
    mu_pos = Parameter(((0.0, 0.5),), structural=True, description="Positive sliding friction coefficient vs w_rel")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum value of mu at w == 0")
    cgeo = Parameter(1.0, unit="m", min=0.0, description="Geometry constant containing friction distribution")
    fn_max = Parameter(1.0, unit="N", min=0.0, description="Maximum normal force")
    w_small = Parameter(1.0e10, unit="rad/s", description="Relative angular velocity near to zero")
    f_normalized = RealInput(unit="1", description="Normalized force signal 0..1 (clutch is engaged if > 0)")
    fn = Variable(0.0, unit="N", description="Normal force (fn = fn_max*f_normalized)")

    def equations(self):
        super().equations()
        self.eq(self.fn, self.fn_max * self.f_normalized)
        self.eq(self.free, self.fn <= 0)
        tau0 = interp_linear(0.0, self.mu_pos) * self.cgeo * self.fn
        a_fric, locked = friction_logic(self, self.w_rel, tau0, self.peak * tau0, self.w_small)
        self.eq(self.a_rel, a_fric)
        mu = _table_value(self.mu_pos, self.w_rel, sliding_direction(self))
        self.eq(self.tau, ca.if_else(locked, self.sa, ca.if_else(self.free, 0.0, mu * self.cgeo * self.fn)))


class _SupportFriction(PartialSupport, _FrictionStates):
    """Two rigidly joined flanges with friction against the support (MSL PartialElementaryTwoFlangesAndSupport2)."""

    partial = True
    flange_a = Port(Flange, "Flange of left shaft")
    flange_b = Port(Flange, "Flange of right shaft")
    w_small = Parameter(1.0e10, unit="rad/s", description="Relative angular velocity near to zero")
    phi = Variable(0.0, unit="rad", description="Angle between shaft flanges and support")
    w = Variable(0.0, unit="rad/s", description="Absolute angular velocity of flange_a and flange_b")
    a = Variable(0.0, unit="rad/s2", description="Absolute angular acceleration of flange_a and flange_b")
    tau = Variable(0.0, unit="N.m", description="Friction torque")

    def rigid_equations(self):
        self.eq(self.phi, self.flange_a.phi - self.support_angle())
        self.eq(self.flange_b.phi, self.flange_a.phi)
        self.eq(self.w, self.der(self.phi))
        self.eq(self.a, self.der(self.w))
        self.eq(self.flange_a.tau + self.flange_b.tau - self.tau, 0.0)
        self.support_torque(-self.tau)


class Brake(_SupportFriction):
    """Brake: friction between the flanges and the housing, normal force ``fn = fn_max*f_normalized``.

    Sliding ``tau = cgeo*fn*mu(w)`` with the sign of ``w``; stuck while the holding torque stays
    within ``peak*cgeo*fn*mu(0)``; free when ``fn <= 0``.

    Ports
    -----
    flange_a, flange_b : Flange
        Rigidly joined. support : Flange, only with use_support=True (else fixed housing).
    f_normalized : RealInput, 1
        Normalized normal force 0..1.
    Parameters
    ----------
    mu_pos : structural
        Rows ``[w, mu]``. peak : 1. cgeo : m. fn_max : N. w_small : rad/s.
    Variables
    ---------
    phi, w, a : angle, speed, acceleration against the support. tau : N.m brake torque. fn : N.
    """

    partial = False
    mu_pos = Parameter(((0.0, 0.5),), structural=True, description="Positive sliding friction coefficient vs w")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum value of mu at w == 0")
    cgeo = Parameter(1.0, unit="m", min=0.0, description="Geometry constant containing friction distribution")
    fn_max = Parameter(1.0, unit="N", min=0.0, description="Maximum normal force")
    f_normalized = RealInput(unit="1", description="Normalized force signal 0..1 (brake is active if > 0)")
    fn = Variable(0.0, unit="N", description="Normal force (= fn_max*f_normalized)")

    def equations(self):
        self.rigid_equations()
        self.eq(self.fn, self.fn_max * self.f_normalized)
        self.eq(self.free, self.fn <= 0)
        tau0 = interp_linear(0.0, self.mu_pos) * self.cgeo * self.fn
        a_fric, locked = friction_logic(self, self.w, tau0, self.peak * tau0, self.w_small)
        self.eq(self.a, a_fric)
        mu = _table_value(self.mu_pos, self.w, sliding_direction(self))
        self.eq(self.tau, ca.if_else(locked, self.sa, ca.if_else(self.free, 0.0, self.cgeo * self.fn * mu)))


class BearingFriction(_SupportFriction):
    """Coulomb friction in a bearing: sliding ``tau = tau_pos(w)`` (sign of ``w``), stuck within ``peak*tau_pos(0)``.

    Ports
    -----
    flange_a, flange_b : Flange
        Rigidly joined. support : Flange, only with use_support=True.
    Parameters
    ----------
    tau_pos : structural
        Rows ``[w, tau]`` of the positive sliding friction torque (N.m vs rad/s).
    peak : 1
        Static over sliding friction at w = 0. w_small : rad/s.
    """

    partial = False
    tau_pos = Parameter(((0.0, 1.0),), structural=True, description="Positive sliding friction torque vs w")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum friction torque at w == 0")

    def equations(self):
        self.rigid_equations()
        self.eq(self.free, 0.0)
        tau0 = interp_linear(0.0, self.tau_pos)
        a_fric, locked = friction_logic(self, self.w, tau0, self.peak * tau0, self.w_small)
        self.eq(self.a, a_fric)
        tau = _table_value(self.tau_pos, self.w, sliding_direction(self))
        self.eq(self.tau, ca.if_else(locked, self.sa, tau))
