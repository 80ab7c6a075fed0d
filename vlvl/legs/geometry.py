"""Planar geometry of a :class:`~vlvl.legs.LegSimple` leg in closed form (numpy, no symbols).

Used by ``LegSimple`` to derive its joint parameters (stowed stroke offset, secondary-strut vector),
by vehicles to account for the stowed legs in their dry mass, and by tests and docs as the
independent closed form of the loop.

Leg frame ``L`` (parallel to F_S, rotated by the leg's azimuth about ``z_S``): ``x_L`` radially
outward through the leg, ``z_L = z_S`` towards the nose, ``y_L = z_L x x_L``. Points are given as
``(radial, axial)`` pairs in the ``x_L``/``z_L`` plane.

* ``A`` hinge of the primary strut on the structure; the deployment angle ``lambda`` is the rotation
  of the primary strut about ``-y_L`` (positive: the foot swings outward), zero when stowed with the
  strut pointing along ``-z_L``.
* ``B`` hinge of the secondary strut on the structure; ``C`` the joint of the secondary strut on the
  inner (sliding) tube of the primary strut, at distance ``c = c0 + stroke`` from ``A`` along the
  strut; ``|BC| = l_secondary``. With ``d = A - B`` and ``u`` the strut direction,
  ``c = -(d.u) - sqrt((d.u)^2 - |d|^2 + l_secondary^2)`` (the near root: C between A and B when stowed).
* The foot is ``l_foot`` beyond ``C`` on the strut axis: ``r_foot = A + (c + l_foot) u``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import ParameterError


def _rot_y_neg(lam):
    """Rotation of the leg-plane vectors (radial, axial) by ``lam`` about ``-y_L``: the downward strut
    direction (0, -1) turns outward to (sin lam, -cos lam)."""
    return np.array([math.sin(lam), -math.cos(lam)])


@dataclass(frozen=True)
class LegGeometry:
    """Dimensions and masses of one leg (leg frame, see the module docstring). All lengths in m,
    masses in kg, angles in rad.

    Parameters
    ----------
    r_A, r_B : (radial, axial) m
        Hinges of the primary and of the secondary strut on the structure.
    l_secondary : m
        Length of the secondary strut (B to C).
    l_foot : m
        Distance from C to the foot on the primary strut axis.
    l_outer : m
        Length of the outer tube of the primary strut (from A).
    l_inner : m
        Length of the inner tube; it reaches ``l_inner - l_foot`` above C (inside the outer tube).
    m_outer, m_inner, m_foot, m_secondary : kg
        Outer tube, inner tube, foot pad (a point mass at the foot), secondary strut.
    r_tube : m
        Radius used for the axial inertia of the tubes (thin walls: ``I_axial = m r^2``).
    lambda_latch : rad
        Deployment angle at which the final latch engages.
    """

    r_A: tuple = (0.60, 2.50)
    r_B: tuple = (0.60, 0.20)
    l_secondary: float = 1.63
    l_foot: float = 2.66
    l_outer: float = 1.50
    l_inner: float = 3.00
    m_outer: float = 12.0
    m_inner: float = 14.0
    m_foot: float = 6.0
    m_secondary: float = 8.0
    r_tube: float = 0.045
    lambda_latch: float = math.radians(30.0)
    _check: bool = field(default=True, repr=False)

    def __post_init__(self):
        if self._check:
            self.validate()

    # ------------------------------------------------------------------ checks
    def validate(self, where: str = "LegGeometry"):
        for name in ("l_secondary", "l_foot", "l_outer", "l_inner", "r_tube"):
            if not getattr(self, name) > 0.0:
                raise ParameterError(f"{where}.{name} = {getattr(self, name)!r} must be positive")
        for name in ("m_outer", "m_inner", "m_foot", "m_secondary"):
            if getattr(self, name) < 0.0:
                raise ParameterError(f"{where}.{name} = {getattr(self, name)!r} must not be negative")
        if not 0.0 < self.lambda_latch < math.pi / 2:
            raise ParameterError(f"{where}.lambda_latch = {self.lambda_latch!r} rad must lie in (0, pi/2)")
        for lam in np.linspace(0.0, self.lambda_latch + math.radians(5.0), 37):
            if self._disc(lam) <= 0.0:
                raise ParameterError(
                    f"{where}: the secondary strut (l_secondary = {self.l_secondary} m) cannot reach the primary "
                    f"strut at lambda = {math.degrees(lam):.1f} deg (the loop must close up to 5 deg beyond "
                    f"lambda_latch); lengthen it or move r_B")
        if self.c(0.0) <= 0.0:
            raise ParameterError(f"{where}: the stowed joint C is not below A (c0 = {self.c(0.0):.3f} m); "
                                 f"check r_A, r_B, l_secondary")
        if self.l_inner <= self.l_foot:
            raise ParameterError(f"{where}.l_inner = {self.l_inner} m must exceed l_foot = {self.l_foot} m "
                                 f"(the inner tube carries C)")

    # --------------------------------------------------------------- kinematics
    def _disc(self, lam):
        d = np.subtract(self.r_A, self.r_B)
        u = _rot_y_neg(lam)
        du = float(d @ u)
        return du * du - float(d @ d) + self.l_secondary ** 2

    @property
    def lambda_singular(self) -> float:
        """Deployment angle at which the loop reaches its toggle (the secondary strut perpendicular to
        the primary strut; beyond it the loop cannot close), rad."""
        lo, hi = 0.0, math.pi / 2
        if self._disc(hi) > 0.0:
            return hi
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._disc(mid) > 0.0 else (lo, mid)
        return lo

    def strut_direction(self, lam):
        """Unit vector A -> foot in the leg plane (radial, axial)."""
        return _rot_y_neg(lam)

    def c(self, lam):
        """Distance A -> C along the strut at the deployment angle ``lam`` (closed form)."""
        d = np.subtract(self.r_A, self.r_B)
        du = float(d @ _rot_y_neg(lam))
        return -du - math.sqrt(self._disc(lam))

    @property
    def c0(self) -> float:
        """Stowed distance A -> C (the prismatic offset)."""
        return self.c(0.0)

    def stroke(self, lam):
        """Extension of the primary strut from the stowed length (m)."""
        return self.c(lam) - self.c0

    @property
    def stroke_deployed(self) -> float:
        return self.stroke(self.lambda_latch)

    def dstroke_dlambda(self, lam, h=1e-6):
        """Transmission ratio d(stroke)/d(lambda) (m/rad), central difference of the closed form."""
        return (self.c(lam + h) - self.c(lam - h)) / (2 * h)

    def point_C(self, lam):
        return np.asarray(self.r_A, float) + self.c(lam) * _rot_y_neg(lam)

    def foot(self, lam):
        """Foot position (radial, axial) in the leg frame."""
        return np.asarray(self.r_A, float) + (self.c(lam) + self.l_foot) * _rot_y_neg(lam)

    @property
    def rRod_secondary_stowed(self) -> np.ndarray:
        """Vector B -> C at lambda = 0 in the leg frame, 3-D (x_L, y_L, z_L)."""
        v = self.point_C(0.0) - np.asarray(self.r_B, float)
        return np.array([v[0], 0.0, v[1]])

    # ------------------------------------------------------------------ bodies
    def bodies(self):
        """Rigid bodies of the leg: name -> (mass, centre of mass along its axis, transverse inertia about
        its CoM, axial inertia). The outer tube's axis runs from A along the strut (CoM ``l_outer/2``
        from A); the lower part (inner tube and foot) from C along the strut (CoM ``z_lower`` beyond C,
        negative: towards the foot is positive here); the secondary strut from B to C."""
        lo = self.l_outer
        mo = self.m_outer
        outer = (mo, 0.5 * lo, mo * lo ** 2 / 12.0, mo * self.r_tube ** 2)
        # inner tube from (l_inner - l_foot) above C to the foot; foot pad at l_foot beyond C
        zi = self.l_foot - 0.5 * self.l_inner          # CoM of the inner tube beyond C
        mi, mf = self.m_inner, self.m_foot
        ml = mi + mf
        zl = (mi * zi + mf * self.l_foot) / ml if ml > 0 else 0.0
        Il = mi * self.l_inner ** 2 / 12.0 + mi * (zi - zl) ** 2 + mf * (self.l_foot - zl) ** 2
        lower = (ml, zl, Il, mi * (0.8 * self.r_tube) ** 2)
        ms, ls = self.m_secondary, self.l_secondary
        secondary = (ms, 0.5 * ls, ms * ls ** 2 / 12.0, ms * (0.6 * self.r_tube) ** 2)
        return {"outer": outer, "lower": lower, "secondary": secondary}

    @property
    def mass(self) -> float:
        return sum(b[0] for b in self.bodies().values())

    def mass_properties(self, lam):
        """Mass, centre of mass (3, leg frame) and inertia about that CoM (3x3, leg frame) at ``lam``."""
        parts = []
        u = self.strut_direction(lam)
        b = self.bodies()
        A = np.asarray(self.r_A, float)
        C = self.point_C(lam)
        Bp = np.asarray(self.r_B, float)
        e_sec = (C - Bp) / np.linalg.norm(C - Bp)
        for (m, z, It, Ia), origin, axis in ((b["outer"], A, u), (b["lower"], C, u), (b["secondary"], Bp, e_sec)):
            p = origin + z * axis
            a3 = np.array([axis[0], 0.0, axis[1]])
            I = It * (np.eye(3) - np.outer(a3, a3)) + Ia * np.outer(a3, a3)
            parts.append((m, np.array([p[0], 0.0, p[1]]), I))
        m = sum(p[0] for p in parts)
        r = sum(p[0] * p[1] for p in parts) / m
        I = np.zeros((3, 3))
        for mk, rk, Ik in parts:
            dk = rk - r
            I += Ik + mk * (dk @ dk * np.eye(3) - np.outer(dk, dk))
        return m, r, I


def rotate_z(v, angle):
    """Rotate the 3-vector (or the 3x3 tensor) ``v`` from the leg frame into F_S (azimuth ``angle``, rad)."""
    c, s = math.cos(angle), math.sin(angle)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    v = np.asarray(v, float)
    return Rz @ v @ Rz.T if v.ndim == 2 else Rz @ v


def assembly_mass_properties(geometry: LegGeometry, azimuths, lam=0.0):
    """Total mass, CoM (F_S) and inertia about it (F_S) of identical legs at the given azimuths (rad)."""
    parts = []
    for az in azimuths:
        m, r, I = geometry.mass_properties(lam)
        parts.append((m, rotate_z(r, az), rotate_z(I, az)))
    m = sum(p[0] for p in parts)
    r = sum(p[0] * p[1] for p in parts) / m
    I = np.zeros((3, 3))
    for mk, rk, Ik in parts:
        dk = rk - r
        I += Ik + mk * (dk @ dk * np.eye(3) - np.outer(dk, dk))
    return m, r, I
