"""ContactPoints: the contact variant of a vehicle, penalty contact points on the feet and on the body.

Every point is a :class:`~vlvl.contact.GroundForce` on the :class:`~vlvl.contact.Ground` environment:

* ``foot[i]`` (``i = 1..nFeet``) on the instance port ``frame_foot<i>`` (``frame_foot1``, ...), which the vehicle connects to
  the foot frame ``frame_ground`` of leg ``i`` (paper §6.2: the contact at the tip of the primary strut);
* ``point[k]`` on the structure at ``r_points[k]`` (F_S), by default a ring on the aft skirt and lines
  along the side of the body, so that a vehicle that tips over lands on its body, not through the
  ground.

Foot and body points have their own normal law (``c_foot``, ``d_foot`` / ``c_body``, ``d_body``) and
friction coefficient. The feet have the compliant tangential form (a patch per point with the stick/slip
brakes) so that any number of them may stick at once; the body points have regularized Coulomb
friction by default (``bodyTangential``): no states and no events while the body is in the air. Contact reactions go into the ground (prescribed motion); ``frame_ground`` carries
no load.

Bus signals (also outputs of the assembly)
------------------------------------------
=====================  ==============  ==================================================================
``footContact``        Boolean (nFeet)  foot ``i`` below the surface
``footForce``          N (nFeet)        normal force on foot ``i`` (>= 0)
``footPenetration``    m (nFeet)        penetration of foot ``i`` (negative: height above the surface,
                                        the leg-ground distance)
``footFriction``       N (nFeet, 2)     tangential force on foot ``i`` along the ground's on-ground axes
``bodyContact``        Boolean          some body point is below the surface (the vehicle lies on its body)
``bodyForce``          N                sum of the normal forces on the body points
``bodyPenetration``    m (nPoints)      penetration of each body point
``normalForceTotal``   N                sum of all normal forces (feet and body)
=====================  ==============  ==================================================================
"""
from __future__ import annotations

import math

import casadi as ca

from ..core import BooleanOutput, Parameter, Port, RealOutput
from ..core.errors import ParameterError
from ..multibody import FixedTranslation
from ..multibody.frames import Frame_a
from .ground_force import GroundForce
from .interfaces import ContactContract


def skirt_and_side_points(radius, n_ring=8, z_ring=0.0, side_heights=(), n_side=4, azimuth0=0.0):
    """Contact points on a cylindrical body (F_S, ``z`` along the axis): a ring of ``n_ring`` points at
    ``z_ring`` and ``n_side`` lines of points at ``side_heights``, all at ``radius``; the side lines at
    azimuths ``azimuth0 + (j + 1/2) 360/n_side`` (between legs at ``azimuth0 + j 360/n_side``)."""
    pts = [[radius * math.cos(2 * math.pi * k / n_ring + azimuth0), radius * math.sin(2 * math.pi * k / n_ring + azimuth0),
            float(z_ring)] for k in range(n_ring)]
    for z in side_heights:
        for j in range(n_side):
            a = azimuth0 + 2 * math.pi * (j + 0.5) / n_side
            pts.append([radius * math.cos(a), radius * math.sin(a), float(z)])
    return pts


class ContactPoints(ContactContract):
    """Penalty contact points on the feet of the legs and on the body; see the module docstring.

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S; every body point hangs on it.
    frame_ground : Frame
        The world frame (no load: the ground's motion is prescribed).
    frame_foot<i> : Frame (instance level, ``nFeet`` of them)
        Foot frames (connect ``leg[i].frame_ground``).
    bus : Bus
        See the module docstring.
    Parameters
    ----------
    nFeet : structural
        Number of foot ports. r_points : m (structural) body points in F_S.
    c_foot, d_foot, c_body, d_body : N/m, N.s/m
        Normal stiffness and damping of the foot and body points.
    mu_foot, mu_body : 1 (structural)
        Sliding friction coefficients (constant).
    m_patch : kg, c_t : N/m, d_t : N.s/m
        Patch mass and tangential tie of the feet (``d_t < 0``: critical for the patch).
    bodyTangential : structural
        Tangential law of the body points: ``"regularized"`` (default: regularized Coulomb friction,
        no states, no events; the body touches only when the vehicle tips over) or ``"compliant"``
        (the feet's stick/slip brakes on a patch).
    """

    partial = False
    nFeet = Parameter(4, structural=True, description="Number of foot contact ports")  # noqa: N815
    r_points = Parameter((), structural=True, description="Body contact points in F_S (m)")
    c_foot = Parameter(2.0e6, unit="N/m", min=0.0, description="Normal stiffness of a foot")
    d_foot = Parameter(4.0e4, unit="N.s/m", min=0.0, description="Normal damping of a foot")
    c_body = Parameter(2.0e6, unit="N/m", min=0.0, description="Normal stiffness of a body point")
    d_body = Parameter(4.0e4, unit="N.s/m", min=0.0, description="Normal damping of a body point")
    mu_foot = Parameter(0.5, structural=True, description="Sliding friction coefficient of a foot")
    mu_body = Parameter(0.4, structural=True, description="Sliding friction coefficient of a body point")
    m_patch = Parameter(0.01, unit="kg", min=0.0, description="Contact patch mass (inertia only; small: an ideal patch)")
    c_t = Parameter(2.0e6, unit="N/m", min=0.0, description="Tangential tie stiffness")
    d_t = Parameter(-1.0, unit="N.s/m", description="Tangential tie damping (< 0: critical for the patch)")
    bodyTangential = Parameter("regularized", structural=True,  # noqa: N815
                               description="Tangential law of the body points ('regularized' or 'compliant')")

    def __init__(self, **kw):
        super().__init__(**kw)
        n = int(self.nFeet)
        if n < 0:
            raise ParameterError(f"{self._path_or_class('nFeet')}: must be >= 0, got {n}")
        pts = [list(map(float, p)) for p in self.r_points]
        if any(len(p) != 3 for p in pts):
            raise ParameterError(f"{self._path_or_class('r_points')}: every body point needs 3 coordinates (m)")
        if n == 0 and not pts:
            raise ParameterError(f"{self._path_or_class()}: no contact point (nFeet = 0 and no r_points); "
                                 f"use NoContact for free flight")
        tie = dict(m_patch=self.m_patch, c_t=self.c_t, d_t=self.d_t, tangential="compliant")
        fn_scale = 1.0e4
        if n:
            for i in range(n):
                setattr(self, f"frame_foot{i + 1}", Port(Frame_a, f"Foot frame {i + 1} (leg[{i + 1}].frame_ground)"))
            self.foot = [GroundForce(c=self.c_foot, d=self.d_foot, mu_pos=((0.0, float(self.mu_foot)),),
                                     fn_max=fn_scale, **tie) for _ in range(n)]
            for port, gf in zip(self.foot_ports(), self.foot):
                self.connect(port, gf.frame_a)
        if pts:
            self.mount = [FixedTranslation(r=p) for p in pts]
            body_tie = dict(tie, tangential=self.bodyTangential) if self.bodyTangential != "regularized" else \
                dict(tangential="regularized")
            self.point = [GroundForce(c=self.c_body, d=self.d_body, mu_pos=((0.0, float(self.mu_body)),),
                                      fn_max=fn_scale, **body_tie) for _ in pts]
            for mnt, gf in zip(self.mount, self.point):
                self.connect(self.frame_struct, mnt.frame_a)
                self.connect(mnt.frame_b, gf.frame_a)
        signals = {}
        if n:
            signals.update(footContact=BooleanOutput(shape=(n,), description="Foot below the surface"),
                           footForce=RealOutput(shape=(n,), unit="N", description="Normal force on each foot"),
                           footPenetration=RealOutput(shape=(n,), unit="m", description="Penetration of each foot"),
                           footFriction=RealOutput(shape=(n, 2), unit="N", description="Tangential force on each foot"))
        if pts:
            signals.update(bodyContact=BooleanOutput(description="Some body point below the surface"),
                           bodyForce=RealOutput(unit="N", description="Sum of the normal forces on the body points"),
                           bodyPenetration=RealOutput(shape=(len(pts),), unit="m",
                                                      description="Penetration of each body point"))
        signals["normalForceTotal"] = RealOutput(unit="N", description="Sum of all normal contact forces")
        for name, port in signals.items():
            setattr(self, name, port)
            self.connect(getattr(self, name), getattr(self.bus, name))

    def foot_ports(self):
        """The ``frame_foot`` ports in order (empty without feet)."""
        return [getattr(self, f"frame_foot{i + 1}") for i in range(int(self.nFeet))]

    def equations(self):
        Z = ca.SX.zeros(3)
        self.eq(self.frame_ground.f, Z)
        self.eq(self.frame_ground.t, Z)
        if not len(self.r_points):
            # feet only: the feet's loads reach the structure through the legs, nothing through F_S here
            self.eq(self.frame_struct.f, Z)
            self.eq(self.frame_struct.t, Z)
        feet = list(self.foot) if int(self.nFeet) else []
        pts = list(self.point) if len(self.r_points) else []
        total = ca.SX(0.0)
        if feet:
            self.eq(self.footContact, ca.vertcat(*[gf.contact for gf in feet]))
            self.eq(self.footForce, ca.vertcat(*[gf.f_n for gf in feet]))
            self.eq(self.footPenetration, ca.vertcat(*[gf.penetration for gf in feet]))
            self.eq(self.footFriction, ca.horzcat(*[gf.f_t for gf in feet]).T)
            total = total + sum((gf.f_n for gf in feet[1:]), feet[0].f_n)
        if pts:
            anyc = pts[0].contact
            for gf in pts[1:]:
                anyc = ca.logic_or(anyc, gf.contact)
            self.eq(self.bodyContact, anyc)
            fb = sum((gf.f_n for gf in pts[1:]), pts[0].f_n)
            self.eq(self.bodyForce, fb)
            self.eq(self.bodyPenetration, ca.vertcat(*[gf.penetration for gf in pts]))
            total = total + fb
        self.eq(self.normalForceTotal, total)
