"""Pendulum slosh analog of any axisymmetric tank (spheres, cylinders with domed ends) at any fill level.

There is no closed form beyond the flat-bottomed cylinder (:mod:`vlvl.tanks.slosh_parameters`); the
literature (Abramson, NASA SP-106, 1966, ch. 2; Dodge, SwRI 2000, ch. 3; Budiansky 1960 for the
sphere) gives the spherical-tank curves as figures only. They are computed here from the same
linear potential-flow problem those curves come from, and checked against the exact cylinder
formulas and Budiansky's half-full sphere (tests/tanks/test_axisymmetric_slosh.py).

Problem (first azimuthal harmonic, ``phi(r, z) cos(theta)``; tank axis ``z`` from the tank bottom,
axial acceleration ``g``): ``laplace(phi) = 0`` in the liquid, ``d phi / dn = 0`` on the wall,
``d phi / dz = kappa phi`` on the free surface ``z = h``, ``kappa = omega^2 / g``. Rayleigh-Ritz on
the harmonic polynomials ``rho^n P_n^1(cos theta) cos(azimuth)`` (n = 1..N, about a centre on the
axis, scaled to the unit ball): ``K c = kappa M c`` with ``K = int_V grad.grad``, ``M = int_F``; the
wall condition is natural. The volume and surface integrals are Gauss-Legendre quadratures over the
meridian section (exact for the polynomial integrands up to the wall representation).

Mechanical analog of mode n (matching the lateral force and the moment of a laterally excited tank,
i.e. the linear and angular momentum of the sloshing flow):

* ``omega_n^2 = kappa_n g``; pendulum arm ``l_n = g / omega_n^2 = 1 / kappa_n``;
* slosh mass ``m_n = rho kappa_n (int_F x phi_n dA)^2 / int_F phi_n^2 dA``;
* height of the slosh mass above the bottom ``z_n = D_n / (kappa_n C_n)`` with
  ``C_n = int_F x phi_n dA`` and ``D_n = oint phi_n (z n_x - x n_z) dA`` over the wall and the free
  surface (the angular momentum of the flow about the bottom); hinge ``z_n + l_n``. For a sphere the
  wall term vanishes about the centre (pressure passes through it): the hinge is at the centre at
  every fill level, the classical result;
* the rigid part ``m_0 = m_liq - sum m_n`` at the height that preserves the static centre of mass
  (paper Eqs. 1-2); ``I0`` is the frozen liquid's inertia about its centre of mass (the convention
  of the cylinder tables, an upper bound: potential flow in a sphere carries almost no roll inertia).

Damping (smooth walls, Mikishev-Dorozhkin as quoted in SP-106; about +-30 %): sphere
``B = 1e4/(2 sqrt 2) nu R^-3/2 g^-1/2``, ``zeta = 0.131 B^0.359 (R/h) / 2 pi`` for ``h <= R``,
``0.131 B^0.359 (1 + 0.46 (2 - h/R)) / (1.46 (2 - h/R)) / 2 pi`` above (``zeta ~ g^-0.18``);
domed cylinder: the cylinder correlation with the depth of liquid (``zeta ~ g^-1/4``, an assumption).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ..core.errors import ParameterError
from .slosh_parameters import SloshMode, _zeta as _zeta_cylinder, derive_rigid_part

#: exponent p of zeta ~ g^-p of the damping correlations
ZETA_EXPONENT = {"sphere": 0.359 * 0.5, "cylinder": 0.25}


@dataclass(frozen=True)
class Contour:
    """Meridian of an axisymmetric tank: wall radius ``radius(z)`` for ``0 <= z <= height`` (m, from the
    bottom), the breakpoints where it is not smooth, and the Ritz expansion centre/scale."""

    kind: str
    R: float
    height: float
    breaks: tuple
    centre: float
    scale: float
    dome: float = 0.0

    def radius(self, z):
        z = np.asarray(z, float)
        R, d, H = self.R, self.dome, self.height
        if self.kind == "sphere":
            return np.sqrt(np.clip(z * (2 * R - z), 0.0, None))
        if d == 0.0:
            return np.full_like(z, R)
        lo = np.clip(1 - ((d - z) / d) ** 2, 0.0, None)
        hi = np.clip(1 - ((z - (H - d)) / d) ** 2, 0.0, None)
        return np.where(z < d, R * np.sqrt(lo), np.where(z > H - d, R * np.sqrt(hi), R))

    def dradius_r(self, z):
        """``r r'(z)`` (smooth even where ``r'`` is infinite at a pole)."""
        z = np.asarray(z, float)
        R, d, H = self.R, self.dome, self.height
        if self.kind == "sphere":
            return R - z
        if d == 0.0:
            return np.zeros_like(z)
        k = (R / d) ** 2
        return np.where(z < d, k * (d - z), np.where(z > H - d, -k * (z - (H - d)), 0.0))

    def volume_below(self, h, n=200):
        z, w = _gauss(0.0, h, n, self.breaks)
        r = self.radius(z)
        return float(np.sum(w * np.pi * r ** 2))


def sphere_contour(R: float) -> Contour:
    """Sphere of radius ``R`` (bottom pole at z = 0)."""
    return Contour("sphere", float(R), 2.0 * float(R), (), float(R), float(R))


def domed_cylinder_contour(R: float, length: float, dome: float | None = None) -> Contour:
    """Cylinder of radius ``R`` with a cylindrical section ``length`` long and two elliptic end domes of
    height ``dome`` (default ``R``: hemispheres; ``0``: flat ends)."""
    d = float(R) if dome is None else float(dome)
    H = 2 * d + float(length)
    return Contour("domed", float(R), H, (d, H - d) if d > 0 else (), H / 2, float(np.hypot(R, H / 2)), d)


@lru_cache(maxsize=8)
def _leggauss(n):
    return np.polynomial.legendre.leggauss(n)


def _gauss(a, b, n, breaks=()):
    pts = [a] + [x for x in sorted(breaks) if a < x < b] + [b]
    xs, ws = [], []
    g, gw = _leggauss(n)
    for lo, hi in zip(pts[:-1], pts[1:]):
        xs.append(lo + (hi - lo) * (g + 1) / 2)
        ws.append(gw * (hi - lo) / 2)
    return np.concatenate(xs), np.concatenate(ws)


def _harmonics(N, r, z):
    """``S_n = rho^n P_n^1`` (n = 1..N) with d/dr and d/dz, and ``S_n / r`` (all polynomials)."""
    rho2 = r ** 2 + z ** 2
    S = [np.zeros_like(r), r.copy()]          # S_0 = 0, S_1 = r (m = 1, sign dropped)
    Sr = [np.zeros_like(r), np.ones_like(r)]
    Sz = [np.zeros_like(r), np.zeros_like(r)]
    Q = [np.zeros_like(r), np.ones_like(r)]   # S_n / r
    for n in range(1, N):
        a, b = (2 * n + 1) / n, (n + 1) / n
        S.append(a * z * S[n] - b * rho2 * S[n - 1])
        Sr.append(a * z * Sr[n] - b * (2 * r * S[n - 1] + rho2 * Sr[n - 1]))
        Sz.append(a * (S[n] + z * Sz[n]) - b * (2 * z * S[n - 1] + rho2 * Sz[n - 1]))
        Q.append(a * z * Q[n] - b * rho2 * Q[n - 1])
    return np.array(S[1:]), np.array(Sr[1:]), np.array(Sz[1:]), np.array(Q[1:])


def _gram(A, w):
    """``A diag(w) A'`` without BLAS (tiny matrices: multithreaded BLAS only costs here)."""
    return np.einsum("ik,jk->ij", A * w, A)


def slosh_modes(contour: Contour, h: float, n_modes: int = 1, N: int = 16, nq: int = 48):
    """``(kappa_n, m_n / rho, z_n)`` of the first ``n_modes`` modes at fill height ``h`` (m): frequency
    parameter ``kappa = omega^2 / g`` (1/m), slosh mass over density (m3), slosh-mass height above the
    bottom (m)."""
    L, zc = contour.scale, contour.centre
    zq, wz = _gauss(0.0, h, nq, contour.breaks)
    rw = contour.radius(zq)
    g, gw = _leggauss(nq)
    # volume: (r, z) grid
    R2 = (rw[:, None] * (g[None, :] + 1) / 2)
    W2 = wz[:, None] * gw[None, :] * rw[:, None] / 2
    rr, zz, ww = R2.ravel(), np.repeat(zq, nq), W2.ravel()
    S, Sr, Sz, Q = _harmonics(N, rr / L, (zz - zc) / L)
    # int grad.grad dV over the azimuth: pi * int (S_r S_r + S_z S_z + S S / r^2) r dr dz  (lengths / L)
    wr = ww * rr
    K = np.pi / L ** 2 * (_gram(Sr, wr) + _gram(Sz, wr) + _gram(Q, wr))
    # free surface z = h, 0 <= r <= r_F
    rF = float(contour.radius(np.array([h]))[0])
    rs = rF * (g + 1) / 2
    ws = gw * rF / 2
    SF, _, _, _ = _harmonics(N, rs / L, np.full_like(rs, (h - zc) / L))
    M = np.pi * _gram(SF, ws * rs)
    q = np.pi * np.einsum("ik,k->i", SF, ws * rs ** 2)   # int_F x phi dA per basis function
    # angular momentum about the bottom: wall (z + r r') dz, flat bottom r, free surface -r
    Sw, _, _, _ = _harmonics(N, rw / L, (zq - zc) / L)
    dw = np.pi * np.einsum("ik,k->i", Sw, wz * rw * (zq + contour.dradius_r(zq)))
    d = dw - q
    r0 = float(contour.radius(np.array([0.0]))[0])
    if r0 > 0:                                          # flat bottom disk
        rb = r0 * (g + 1) / 2
        Sb, _, _, _ = _harmonics(N, rb / L, np.full_like(rb, -zc / L))
        d = d + np.pi * np.einsum("ik,k->i", Sb, gw * r0 / 2 * rb * rb)
    # K c = kappa M c, K positive definite on the harmonic basis: reduce by K's eigenbasis
    s, V = np.linalg.eigh((K + K.T) / 2)
    keep = s > 1e-13 * s.max()
    T = V[:, keep] / np.sqrt(s[keep])
    Mr = T.T @ ((M + M.T) / 2) @ T
    mu, U = np.linalg.eigh(Mr)                          # mu = 1 / kappa, largest first below
    order = np.argsort(mu)[::-1]
    out = []
    for k in order[: max(n_modes, 1) * 3]:
        if mu[k] <= 0:
            break
        c = T @ U[:, k]
        kappa = 1.0 / mu[k]
        C = float(q @ c)
        if abs(C) < 1e-12 * np.sqrt(abs(c @ M @ c)) * L ** 1.5:
            continue        # a mode that no lateral motion excites
        m_over_rho = kappa * C ** 2 / float(c @ M @ c)
        z_mass = float(d @ c) / (kappa * C)
        out.append((kappa, m_over_rho, z_mass))
        if len(out) == n_modes:
            break
    if len(out) < n_modes:
        raise ParameterError(f"slosh_modes: only {len(out)} laterally excited modes found at h = {h} m")
    return out


@dataclass(frozen=True)
class AxisymmetricSlosh:
    """Slosh analog of an axisymmetric tank at one fill level (fields as :class:`CylinderSlosh`)."""

    kind: str
    R: float
    h: float
    g: float
    m_liq: float
    h_liq: float
    modes: tuple
    m0: float
    h0: float
    I0: np.ndarray = field(repr=False)


def _liquid_properties(contour, h, rho, n=200):
    z, w = _gauss(0.0, h, n, contour.breaks)
    r = contour.radius(z)
    a = np.pi * r ** 2
    m = rho * float(np.sum(w * a))
    zc = rho * float(np.sum(w * a * z)) / m
    I33 = rho * float(np.sum(w * np.pi * r ** 4 / 2))
    I11 = rho * float(np.sum(w * (np.pi * r ** 4 / 4 + a * (z - zc) ** 2)))
    return m, zc, np.diag([I11, I11, I33])


def _zeta(contour, h, g, nu):
    R = contour.R
    if contour.kind == "sphere":
        B = 1e4 / (2 * np.sqrt(2)) * nu * R ** -1.5 * g ** -0.5
        hr = h / R
        f = (1 / hr) if hr <= 1 else (1 + 0.46 * (2 - hr)) / (1.46 * (2 - hr))
        return 0.131 * B ** 0.359 * f / (2 * np.pi)
    return float(_zeta_cylinder(R, h, g, nu))


def axisymmetric_slosh(contour: Contour, h: float, rho: float, g: float = 9.80665, nu: float = 1e-6,
                       n_modes: int = 1) -> AxisymmetricSlosh:
    """Pendulum analog of the first ``n_modes`` (1..3) lateral modes at fill height ``h`` (m) above the
    tank bottom (see the module docstring)."""
    for name, val in (("h", h), ("rho", rho), ("g", g), ("nu", nu)):
        if not (np.isfinite(val) and val > 0):
            raise ParameterError(f"axisymmetric_slosh: {name} = {val} must be positive and finite")
    if not h < contour.height:
        raise ParameterError(f"axisymmetric_slosh: fill h = {h} m must be below the tank top ({contour.height} m)")
    if not 1 <= n_modes <= 3:
        raise ParameterError(f"axisymmetric_slosh: n_modes = {n_modes} must be 1..3")
    m_liq, h_liq, I0 = _liquid_properties(contour, h, rho)
    zeta = _zeta(contour, h, g, nu)
    modes = []
    for kappa, m_rho, z_mass in slosh_modes(contour, h, n_modes):
        omega = float(np.sqrt(kappa * g))
        length = 1.0 / kappa
        modes.append(SloshMode(omega, rho * m_rho, length, z_mass + length, z_mass, zeta))
    m0, h0 = derive_rigid_part(m_liq, h_liq, [md.m for md in modes], [md.hinge_height for md in modes],
                               [md.l for md in modes])
    return AxisymmetricSlosh(contour.kind, contour.R, float(h), float(g), m_liq, h_liq, tuple(modes), float(m0),
                             float(h0), I0)


def axisymmetric_tank_table(contour: Contour, fills, rho: float, g: float = 9.80665, nu: float = 1e-6,
                            n_modes: int = 1) -> dict:
    """Table over fill heights (m, increasing, inside the tank) for a :class:`~vlvl.tanks.Tank`:
    ``fill``, ``m_liq``, ``h_liq``, ``m0``, ``h0``, ``I0`` and per mode ``m``, ``h``, ``l``, ``zeta``, ``omega``."""
    fills = np.asarray(fills, dtype=float)
    if fills.ndim != 1 or fills.size < 2 or np.any(np.diff(fills) <= 0) or fills[0] <= 0:
        raise ParameterError("axisymmetric_tank_table: fills must be at least two increasing positive heights")
    data = [axisymmetric_slosh(contour, float(h), rho, g, nu, n_modes) for h in fills]
    out = {"fill": fills, "m_liq": np.array([d.m_liq for d in data]), "h_liq": np.array([d.h_liq for d in data]),
           "m0": np.array([d.m0 for d in data]), "h0": np.array([d.h0 for d in data]),
           "I0": np.stack([d.I0 for d in data])}
    for key, attr in (("m", "m"), ("h", "hinge_height"), ("l", "l"), ("zeta", "zeta"), ("omega", "omega")):
        out[key] = np.array([[getattr(d.modes[n], attr) for d in data] for n in range(n_modes)],
                            dtype=float).reshape(n_modes, fills.size)
    return out
