"""Rotational lost-motion element: ElastoBacklash (MSL Rotational.Components.ElastoBacklash).

Sign convention (MSL): ``phi_rel = flange_b.phi - flange_a.phi``, ``tau = flange_b.tau = -flange_a.tau``.
"""
from __future__ import annotations

import casadi as ca

from ...core import Parameter, Variable
from .interfaces import PartialCompliantWithRelativeStates

B_EPS = 1e-10   # below this total backlash the element is a plain spring-damper (no events)


class ElastoBacklash(PartialCompliantWithRelativeStates):
    """Backlash in series with a spring-damper; the contact torque never pulls.

    With ``phi_diff = phi_rel - phi_rel0`` and half backlash ``b/2``: inside ``|phi_diff| <= b/2`` no
    torque; beyond, ``tau_c = c*(phi_diff -/+ b/2)``, ``tau_d = d*w_rel`` and
    ``tau = tau_c + min(tau_c, tau_d)`` (``max`` on the negative side), set to 0 whenever
    ``tau_c + tau_d`` would reverse the contact torque. So ``|damping part| <= |tau_c|`` and ``tau`` is
    continuous at the start of contact. For ``b < 1e-10`` rad it is ``tau = c*phi_diff + d*w_rel``.
    MSL's modified characteristic during initialization is not reproduced (the law above is used).

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    c : N.m/rad
        Spring constant (> 0). d : N.m.s/rad damping constant. b : rad total backlash.
    phi_rel0 : rad
        Unstretched spring angle.
    Variables
    ---------
    tau_c, tau_d : N.m
        Spring and damper torque of the contact.
    """

    partial = False
    c = Parameter(1.0e5, unit="N.m/rad", min=1e-60, description="Spring constant (c > 0 required)")
    d = Parameter(0.0, unit="N.m.s/rad", min=0.0, description="Damping constant")
    b = Parameter(0.0, unit="rad", min=0.0, description="Total backlash")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")
    tau_c = Variable(0.0, unit="N.m", description="Spring torque of the contact")
    tau_d = Variable(0.0, unit="N.m", description="Damper torque of the contact")

    def equations(self):
        super().equations()
        no_gap = self.b <= B_EPS                      # parameter-only: no event
        half = self.b / 2
        phi_diff = self.phi_rel - self.phi_rel0
        above, below = phi_diff > half, phi_diff < -half
        self.eq(self.tau_c, ca.if_else(no_gap, self.c * phi_diff,
                                       ca.if_else(above, self.c * (phi_diff - half),
                                                  ca.if_else(below, self.c * (phi_diff + half), 0.0))))
        self.eq(self.tau_d, self.d * self.w_rel)
        tc, td = self.tau_c, self.tau_d
        pos = ca.if_else(tc + td <= 0, 0.0, tc + ca.fmin(tc, td))
        neg = ca.if_else(tc + td >= 0, 0.0, tc + ca.fmax(tc, td))
        self.eq(self.tau, ca.if_else(no_gap, tc + td, ca.if_else(above, pos, ca.if_else(below, neg, 0.0))))
