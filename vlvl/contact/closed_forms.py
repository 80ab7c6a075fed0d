"""Closed-form solutions of the contact laws (for validation and the contact report).

* :func:`linear_law_impact`: the linear spring-damper (``dampingLaw="linear"``) without gravity:
  contact time ``pi/w_d`` and restitution ``e = exp(-zeta pi / sqrt(1 - zeta^2))``.
* :func:`limited_law_impact`: the limited law (MSL ElastoGap, the default) with gravity. The normal
  force is piecewise linear in ``(delta, der(delta))``: ``2 c delta`` while ``d der(delta) > c delta``,
  ``c delta + d der(delta)`` while ``|d der(delta)| <= c delta``, ``0`` once ``d der(delta) < -c delta``;
  on each branch the motion is the exact solution of a linear ODE (matrix exponential), and the branch
  changes where its guard crosses zero (root of the closed form).
* :func:`slope_acceleration`: Coulomb block on a slope, ``0`` if ``mu >= tan(alpha)``.
"""
from __future__ import annotations

import math

import numpy as np


def linear_law_impact(m, c, d):
    """(contact duration, restitution) of the linear law, no gravity."""
    zeta = d / (2.0 * math.sqrt(c * m))
    if zeta >= 1.0:
        raise ValueError("linear_law_impact: overdamped (zeta >= 1): the mass does not leave the surface")
    w_d = math.sqrt(c / m) * math.sqrt(1.0 - zeta ** 2)
    return math.pi / w_d, math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta ** 2))


def limited_law_impact(m, c, d, g, v_in, step=5e-5):
    """Exact impact of a mass ``m`` at speed ``v_in > 0`` on the limited law with gravity ``g``.

    Returns ``(duration, exit speed, [(t_switch, branch_left), ...])``.
    """
    from scipy.linalg import expm
    from scipy.optimize import brentq

    branches = {
        "spring2": (np.array([[0.0, 1.0], [-2.0 * c / m, 0.0]]), np.array([0.0, g])),
        "linear": (np.array([[0.0, 1.0], [-c / m, -d / m]]), np.array([0.0, g])),
        "free": (np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([0.0, g])),
    }

    def flow(name, x0, t):
        A, b = branches[name]
        aug = np.zeros((3, 3))
        aug[:2, :2], aug[:2, 2] = A, b
        return (expm(aug * t) @ np.r_[x0, 1.0])[:2]

    def guard(name, x):
        fc, fd = c * x[0], d * x[1]
        return {"spring2": fd - fc, "linear": min(fc - fd, fd + fc), "free": -fd - fc}[name]

    x, t, name, switches = np.array([0.0, float(v_in)]), 0.0, "spring2", []
    for _ in range(100):
        h = step
        while True:
            xs = flow(name, x, h)
            gv, delta = guard(name, xs), xs[0]
            if delta <= 0 or gv <= 0:
                break
            h += step
        lo = h - step
        if delta <= 0 and gv <= 0:
            t_g = brentq(lambda s: guard(name, flow(name, x, s)), lo, h, xtol=1e-15, rtol=1e-15)
            t_d = brentq(lambda s: flow(name, x, s)[0], lo, h, xtol=1e-15, rtol=1e-15)
            delta = 1.0 if t_g < t_d else 0.0
        if delta <= 0:
            s = brentq(lambda s: flow(name, x, s)[0], lo, h, xtol=1e-15, rtol=1e-15)
        else:
            s = brentq(lambda s: guard(name, flow(name, x, s)), lo, h, xtol=1e-15, rtol=1e-15)
        x, t = flow(name, x, s), t + s
        switches.append((t, name))
        if delta <= 0:
            return t, -x[1], switches
        name = {"spring2": "linear", "linear": "free" if d * x[1] < 0 else "spring2", "free": "linear"}[name]
    raise RuntimeError("limited_law_impact: no lift-off after 100 branch changes")


def slope_acceleration(alpha, mu, g=9.80665):
    """Acceleration down a slope ``alpha`` (rad) of a block with friction coefficient ``mu``."""
    return 0.0 if mu >= math.tan(alpha) else g * (math.sin(alpha) - mu * math.cos(alpha))
