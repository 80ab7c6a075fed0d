"""Pendulum slosh analog parameters for an upright flat-bottomed circular cylinder.

Classical potential-flow results (Abramson, NASA SP-106, 1966; Dodge, SwRI 2000, ch. 3), as
collected in ``tests/data/refdata/slosh/SLOSH_REFERENCE.md``. For mode ``n`` with
``xi_n`` the n-th root of J1'(xi) = 0, tank radius ``R``, fill height ``h`` and axial acceleration
``g``:

* ``omega_n^2 = (g xi_n / R) tanh(xi_n h / R)``, pendulum length ``l_n = g / omega_n^2``;
* ``m_n / m_liq = 2 tanh(xi_n h/R) / (xi_n (xi_n^2 - 1) h / R)``;
* slosh mass above the liquid centre of gravity ``L_n = h/2 - (2R/xi_n) tanh(xi_n h / (2R))``;
  hinge ``H_n = L_n + l_n`` above it;
* the rigid (non-sloshing) part ``m_0 = m_liq - sum m_n`` sits where the static centre of mass is
  preserved (paper Eqs. 1-2);
* damping ratio of the first mode: Mikishev-Dorozhkin smooth-wall correlation (about +-30 %);
  higher modes use the same correlation (an assumption, stated here and in the docs).

Heights returned here are measured from the tank bottom, as the paper's ``h_0`` and ``h_i``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.errors import ParameterError

XI = (1.8411837813, 5.3314427735, 8.5363163663)   # roots of J1'(xi) = 0


@dataclass(frozen=True)
class SloshMode:
    """One pendulum mode: frequency (rad/s), mass (kg), arm length (m), heights above the bottom (m), damping."""

    omega: float
    m: float
    l: float
    hinge_height: float
    mass_height: float
    zeta: float

    @property
    def f(self) -> float:
        """Natural frequency in Hz."""
        return self.omega / (2 * np.pi)


@dataclass(frozen=True)
class CylinderSlosh:
    """Slosh analog of a cylinder at one fill level. ``I0`` is the whole liquid's inertia about its CG."""

    R: float
    h: float
    g: float
    m_liq: float
    h_liq: float
    modes: tuple
    m0: float
    h0: float
    I0: np.ndarray = field(repr=False)


def _zeta(R, h, g, nu):
    hr = h / R
    return (4.98 / (2 * np.pi)) * np.sqrt(nu) * R ** -0.75 * g ** -0.25 * \
        (1 + 0.318 / np.sinh(1.84 * hr) * (1 + (1 - hr) / np.cosh(1.84 * hr)))


def cylinder_slosh(R: float, h: float, rho: float, g: float = 9.80665, nu: float = 1e-6,
                   n_modes: int = 1) -> CylinderSlosh:
    """Pendulum analog of the first ``n_modes`` (0..3) lateral slosh modes of a cylinder.

    Parameters
    ----------
    R : m
        Tank radius. h : m fill height (> 0). rho : kg/m3 liquid density.
    g : m/s2
        Axial acceleration (the slosh restoring field), > 0.
    nu : m2/s
        Kinematic viscosity (for damping).
    """
    for name, val in (("R", R), ("h", h), ("rho", rho), ("g", g), ("nu", nu)):
        if not (np.isfinite(val) and val > 0):
            raise ParameterError(f"cylinder_slosh: {name} = {val} must be positive and finite")
    if not 0 <= n_modes <= 3:
        raise ParameterError(f"cylinder_slosh: n_modes = {n_modes} must be 0..3")
    m_liq = rho * np.pi * R ** 2 * h
    h_liq = h / 2
    modes = []
    for n in range(n_modes):
        xi = XI[n]
        th = np.tanh(xi * h / R)
        omega = np.sqrt(g * xi / R * th)
        m = m_liq * 2 * th / (xi * (xi ** 2 - 1) * h / R)
        length = g / omega ** 2
        L = h / 2 - (2 * R / xi) * np.tanh(xi * h / (2 * R))
        modes.append(SloshMode(float(omega), float(m), float(length), float(h_liq + L + length),
                               float(h_liq + L), float(_zeta(R, h, g, nu))))
    m0, h0 = derive_rigid_part(m_liq, h_liq, [md.m for md in modes], [md.hinge_height for md in modes],
                               [md.l for md in modes])
    I_t = m_liq * (3 * R ** 2 + h ** 2) / 12
    I0 = np.diag([I_t, I_t, m_liq * R ** 2 / 2])   # tank axis along z of the tank frame
    return CylinderSlosh(R, h, g, float(m_liq), float(h_liq), tuple(modes), float(m0), float(h0), I0)


def derive_rigid_part(m_liq, h_liq, m, h, l):
    """Rigid mass ``m0`` and its height ``h0`` from paper Eqs. 1-2 given the pendulum data.

    ``m``, ``h``, ``l`` are sequences (mass, hinge height above bottom, arm length) per mode.
    """
    m, h, l = (np.asarray(x, dtype=float) for x in (m, h, l))
    m0 = m_liq - np.sum(m, axis=0)
    if np.any(m0 <= 0):
        raise ParameterError(f"slosh data: pendulum masses {m} leave no rigid liquid mass (m0 = {m0})")
    h0 = (m_liq * h_liq - np.sum(m * (h - l), axis=0)) / m0
    return m0, h0


def check_static_properties(m_liq, h_liq, m0, h0, m, h, l, *, rtol=1e-9, where="tank"):
    """Raise :class:`ParameterError` unless paper Eqs. 1 (mass) and 2 (CoM) hold at every fill level."""
    m_liq, h_liq, m0, h0 = (np.asarray(x, dtype=float) for x in (m_liq, h_liq, m0, h0))
    m, h, l = (np.asarray(x, dtype=float).reshape(-1, np.size(m_liq)) for x in (m, h, l))
    mass_err = m0 + m.sum(axis=0) - m_liq
    com_err = m0 * h0 + (m * (h - l)).sum(axis=0) - m_liq * h_liq
    scale_m = np.maximum(np.abs(m_liq), 1e-300)
    scale_c = np.maximum(np.abs(m_liq * h_liq), np.abs(m_liq) * 1e-3 + 1e-300)
    bad_m = np.flatnonzero(np.abs(mass_err) > rtol * scale_m)
    bad_c = np.flatnonzero(np.abs(com_err) > rtol * scale_c)
    if bad_m.size:
        k = bad_m[0]
        raise ParameterError(f"{where}: Eq. 1 violated at table row {k}: m0 + sum(m_i) = "
                             f"{m0[k] + m[:, k].sum():.9g} kg but m_liq = {m_liq[k]:.9g} kg")
    if bad_c.size:
        k = bad_c[0]
        raise ParameterError(f"{where}: Eq. 2 violated at table row {k}: m0 h0 + sum m_i (h_i - l_i) = "
                             f"{m0[k] * h0[k] + (m[:, k] * (h[:, k] - l[:, k])).sum():.9g} kg.m but "
                             f"m_liq h_liq = {m_liq[k] * h_liq[k]:.9g} kg.m")


def cylinder_tank_table(R: float, fills, rho: float, g: float = 9.80665, nu: float = 1e-6,
                        n_modes: int = 1) -> dict:
    """Tables over fill heights for a Tank: m_liq, h_liq, m0, h0, I0 (n,3,3), and per mode m, h, l, zeta, omega.

    ``fills`` are fill heights in m (increasing, > 0). Per-mode arrays have shape (n_modes, n_fills).
    """
    fills = np.asarray(fills, dtype=float)
    if fills.ndim != 1 or fills.size < 2 or np.any(np.diff(fills) <= 0) or fills[0] <= 0:
        raise ParameterError("cylinder_tank_table: fills must be at least two increasing positive heights")
    data = [cylinder_slosh(R, float(hf), rho, g, nu, n_modes) for hf in fills]
    out = {"fill": fills, "m_liq": np.array([d.m_liq for d in data]), "h_liq": np.array([d.h_liq for d in data]),
           "m0": np.array([d.m0 for d in data]), "h0": np.array([d.h0 for d in data]),
           "I0": np.stack([d.I0 for d in data])}
    for key, attr in (("m", "m"), ("h", "hinge_height"), ("l", "l"), ("zeta", "zeta"), ("omega", "omega")):
        out[key] = np.array([[getattr(d.modes[n], attr) for d in data] for n in range(n_modes)],
                            dtype=float).reshape(n_modes, fills.size)
    return out
