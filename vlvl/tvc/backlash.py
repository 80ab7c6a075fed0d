"""Backlash with preload as printed in paper Eqs. 7-8 (the nut-screw link of ``MptAdvanced``).

``x_r = flange_b.s - flange_a.s`` (the relative displacement ``x_2 - x_1``)::

    F_e = k_e (x_r - x0)     x_r >  x0        the contact spring, engaged from the edge of the zone
    F_e = 2 k_e x_r          |x_r| <= x0      the preload springs, while the motion is lost
    F_e = k_e (x_r + x0)     x_r < -x0

The force drops from ``2 k_e x0`` to 0 when the relative displacement leaves the zone: the
transmission loses its grip for an instant, which delays the load and makes the nut chatter about
the zone edge (paper §8.2, Fig. 29). The damping (Eq. 8) acts outside the zone only and is limited
by the elastic force, so that the link never pulls against its contact: ``F_d = clip(d_e v_e,
-|F_e|, |F_e|)`` outside, 0 inside. ``f = F_e + F_d``. Every zone edge and limit is an exact
state event.

The continuous reading of the same idea (two preloaded springs, ``k_e (x_r +- x0)`` outside) is
:class:`vlvl.mechanics.translational.PreloadedBacklash`; ``MptAdvanced(backlashLaw="continuous")``
uses it.
"""
from __future__ import annotations

import casadi as ca

from ..core import Parameter, Variable
from ..mechanics.translational.compliant import PartialCompliantWithRelativeStates


class BacklashPreload(PartialCompliantWithRelativeStates):
    """Backlash with preload, paper Eqs. 7-8 as printed (module docstring).

    Ports
    -----
    flange_a, flange_b : translational Flange
        ``s_rel = flange_b.s - flange_a.s``; ``f = flange_b.f = -flange_a.f`` (tension positive).
    Parameters
    ----------
    c : N/m
        Stiffness ``k_e``. d : N.s/m damping ``d_e`` (outside the zone). s0 : m backlash ``x0``.
    Variables
    ---------
    f_e : N
        Elastic force (Eq. 7). f_d : N limited damping force (Eq. 8).
    """

    partial = False
    c = Parameter(1.0e8, unit="N/m", min=0.0, description="Stiffness k_e")
    d = Parameter(0.0, unit="N.s/m", min=0.0, description="Damping d_e (outside the zone)")
    s0 = Parameter(1.0e-4, unit="m", min=0.0, description="Backlash x0")
    f_e = Variable(0.0, unit="N", description="Elastic force (Eq. 7)")
    f_d = Variable(0.0, unit="N", description="Damping force (Eq. 8)")

    def equations(self):
        super().equations()
        x, x0, k = self.s_rel, self.s0, self.c
        above, below = x > x0, x < -x0
        self.eq(self.f_e, ca.if_else(above, k * (x - x0), ca.if_else(below, k * (x + x0), 2 * k * x)))
        fd = self.d * self.v_rel
        lim_pos = ca.fmin(ca.fmax(fd, -self.f_e), self.f_e)      # f_e >= 0 above the zone
        lim_neg = ca.fmin(ca.fmax(fd, self.f_e), -self.f_e)      # f_e <= 0 below the zone
        self.eq(self.f_d, ca.if_else(above, lim_pos, ca.if_else(below, lim_neg, 0.0)))
        self.eq(self.f, self.f_e + self.f_d)
