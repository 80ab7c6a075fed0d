"""Translational contact and lost-motion elements: Rod, ElastoGap, PreloadedBacklash.

Sign convention (MSL): ``s_rel = flange_b.s - flange_a.s``, ``f = flange_b.f = -flange_a.f``; a
positive ``f`` pushes the flanges apart (compression of a contact gives ``f < 0`` on flange_b).
Every comparison below becomes an exact state event (vlvl relations), so the piecewise laws are
integrated piece by piece.
"""
from __future__ import annotations

import casadi as ca

from ...core import Parameter, Variable
from .interfaces import PartialCompliant, PartialRigid


class PartialCompliantWithRelativeStates(PartialCompliant):
    """Compliant connection with ``v_rel = der(s_rel)`` and ``a_rel = der(v_rel)``.

    Variables
    ---------
    v_rel : m/s
        Relative velocity (= der(s_rel)).
    a_rel : m/s2
        Relative acceleration (= der(v_rel)).
    """

    partial = True
    v_rel = Variable(0.0, unit="m/s", description="Relative velocity (= der(s_rel))")
    a_rel = Variable(0.0, unit="m/s2", description="Relative acceleration (= der(v_rel))")

    def equations(self):
        super().equations()
        self.eq(self.v_rel, self.der(self.s_rel))
        self.eq(self.a_rel, self.der(self.v_rel))


class Rod(PartialRigid):
    """Massless rigid rod of length ``L``: ``flange_b.s = flange_a.s + L``, ``flange_a.f + flange_b.f = 0``.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    L : m
        Length of the rod (from flange_a to flange_b).
    Variables
    ---------
    s : m
        Position of the rod centre.
    """

    partial = False

    def equations(self):
        super().equations()
        self.eq(self.flange_a.f + self.flange_b.f, 0.0)


class ElastoGap(PartialCompliantWithRelativeStates):
    """Spring-damper that only pushes, with a gap: contact iff ``s_rel < s_rel0``.

    In contact, ``f_c = -c*(s_rel0 - s_rel)^n`` and the linear damping force ``d*v_rel`` is limited to
    ``|f_d| <= |f_c|``, so the contact force ``f = f_c + f_d`` is continuous at touch-down and never
    pulls (``f <= 0`` always). Out of contact ``f = 0``.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    c : N/m
        Contact stiffness. d : N.s/m contact damping. s_rel0 : m gap width (contact for s_rel < s_rel0).
    n : 1
        Exponent of the spring force (1 linear plates, 1.5 Hertzian spheres).
    Variables
    ---------
    contact : Boolean
        True while in contact. f_c, f_d : N spring and limited damping force.
    """

    partial = False
    c = Parameter(1.0, unit="N/m", min=0.0, description="Spring constant")
    d = Parameter(1.0, unit="N.s/m", min=0.0, description="Damping constant")
    s_rel0 = Parameter(0.0, unit="m", description="Unstretched spring length")
    n = Parameter(1.0, unit="1", min=1.0, description="Exponent of spring force (f_c = -c*|s_rel-s_rel0|^n)")
    f_c = Variable(0.0, unit="N", description="Spring force")
    f_d = Variable(0.0, unit="N", description="Linear damping force limited by the spring force")

    def equations(self):
        super().equations()
        contact = self.s_rel < self.s_rel0
        pen = ca.if_else(contact, self.s_rel0 - self.s_rel, 0.0)     # penetration >= 0
        self.eq(self.f_c, ca.if_else(contact, -self.c * ca.constpow(pen, self.n), 0.0))
        fd2 = self.d * self.v_rel
        # f_c <= 0: clip the damping force into [f_c, -f_c]
        limited = ca.if_else(fd2 < self.f_c, self.f_c, ca.if_else(fd2 > -self.f_c, -self.f_c, fd2))
        self.eq(self.f_d, ca.if_else(contact, limited, 0.0))
        self.eq(self.f, self.f_c + self.f_d)


class PreloadedBacklash(PartialCompliantWithRelativeStates):
    """Backlash with preload between two flanges (VLVLib paper Eqs. 7-8).

    Two springs of stiffness ``c``, each preloaded by ``c*s0``, hold the flanges: inside the lost-motion
    zone ``|s_rel| <= s0`` both act, ``f_e = 2*c*s_rel``; beyond it one lifts off,
    ``f_e = c*(s_rel + s0)`` for ``s_rel > s0`` and ``c*(s_rel - s0)`` for ``s_rel < -s0`` (the
    continuous form of Eq. 7). Damping acts outside the zone only and is limited so that it never
    reverses the elastic force (Eq. 8): ``f_d = clip(d*v_rel, -|f_e|, |f_e|)``, ``f = f_e + f_d``.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    c : N/m
        Stiffness of each preloaded spring. d : N.s/m damping. s0 : m half width of the zone.
    Variables
    ---------
    f_e : N
        Elastic force. f_d : N limited damping force.
    """

    partial = False
    c = Parameter(1.0e5, unit="N/m", min=0.0, description="Stiffness of each preloaded spring")
    d = Parameter(0.0, unit="N.s/m", min=0.0, description="Damping constant (outside the zone)")
    s0 = Parameter(1.0e-3, unit="m", min=0.0, description="Backlash (half width of the preload zone)")
    f_e = Variable(0.0, unit="N", description="Elastic force")
    f_d = Variable(0.0, unit="N", description="Damping force limited by the elastic force")

    def equations(self):
        super().equations()
        x, x0 = self.s_rel, self.s0
        above, below = x > x0, x < -x0
        self.eq(self.f_e, ca.if_else(above, self.c * (x + x0),
                                     ca.if_else(below, self.c * (x - x0), 2 * self.c * x)))
        fd2 = self.d * self.v_rel
        lim_pos = ca.fmin(ca.fmax(fd2, -self.f_e), self.f_e)      # f_e > 0 above the zone
        lim_neg = ca.fmin(ca.fmax(fd2, self.f_e), -self.f_e)      # f_e < 0 below the zone
        self.eq(self.f_d, ca.if_else(above, lim_pos, ca.if_else(below, lim_neg, 0.0)))
        self.eq(self.f, self.f_e + self.f_d)
