"""A mass dropped on the penalty law: contact duration and restitution against closed forms.

Linear law (``dampingLaw="linear"``, no gravity): contact lasts half a damped period, t_c = pi/w_d, and
the rebound speed is e*v_in with e = exp(-zeta*pi/sqrt(1 - zeta^2)). Limited law (MSL ElastoGap,
the default) with gravity: the force is piecewise linear in (delta, der(delta)) - 2*c*delta while the
damping would exceed the spring force, c*delta + d*der(delta), then 0 once it would pull - so the
exact solution is a chain of linear-ODE solutions joined where the branch changes (matrix
exponentials, switching instants by root finding on the closed form).
"""
import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

import vlvl as vl
from vlvl.contact import GroundForce

from .models import G, PointOnGround, contact_intervals

M, C, D = 10.0, 1.0e5, 200.0          # zeta = 0.1, w_n = 100 rad/s
Z0, V_IN = 0.01, -1.0


def _exit_speed(res, t_out):
    return res.at("body.v_0[3]", t_out)


def test_linear_law_half_period_and_restitution():
    model = vl.compile(PointOnGround(m=M, g=0.0, r_0=(0, 0, Z0), v_0=(0, 0, V_IN),
                                     contact=dict(c=C, d=D, dampingLaw="linear", tangential="rigid")))
    res = model.simulate(t_end=0.05, dt_out=1e-3)
    (t_in, t_out), = contact_intervals(res)
    zeta = D / (2 * math.sqrt(C * M))
    w_d = math.sqrt(C / M) * math.sqrt(1 - zeta ** 2)
    e = math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2))
    assert t_in == pytest.approx(Z0 / -V_IN, abs=1e-9)
    assert t_out - t_in == pytest.approx(math.pi / w_d, rel=1e-6)
    assert _exit_speed(res, t_out) / -V_IN == pytest.approx(e, rel=1e-6)
    # the linear law pulls just before lift-off (the reason for the limited law)
    assert res["groundForce.f_n"].min() < -1.0


def _limited_law_closed_form(m, c, d, g, v_in):
    """Exact (delta, der(delta)) history of the limited law from touchdown (delta = 0, rate v_in > 0)."""
    branches = {  # A, b of x' = A x + b, x = (delta, delta_dot), delta positive into the ground
        "spring2": (np.array([[0, 1], [-2 * c / m, 0]]), np.array([0, g])),
        "linear": (np.array([[0, 1], [-c / m, -d / m]]), np.array([0, g])),
        "free": (np.array([[0, 1], [0, 0]]), np.array([0, g])),
    }

    def flow(name, x0, t):
        A, b = branches[name]
        aug = np.zeros((3, 3))
        aug[:2, :2], aug[:2, 2] = A, b
        return (expm(aug * t) @ np.r_[x0, 1.0])[:2]

    def branch(x):
        fc, fd = c * x[0], d * x[1]
        return "spring2" if fd > fc else ("free" if fd < -fc else "linear")

    def guard(name, x):          # > 0 while the branch holds
        fc, fd = c * x[0], d * x[1]
        return {"spring2": fd - fc, "linear": min(fc - fd, fd + fc), "free": -fd - fc}[name], x[0]

    x, t, name, switches = np.array([0.0, v_in]), 0.0, "spring2", []
    while True:
        step, h = 5e-5, 5e-5
        while True:        # march on the closed form to bracket the next switch, then refine
            xs = flow(name, x, h)
            gv, delta = guard(name, xs)
            if delta <= 0 or gv <= 0:
                break
            h += step
        lo = h - step
        if delta <= 0 and gv <= 0:      # both in one step: whichever comes first
            delta = 1.0 if brentq(lambda s: guard(name, flow(name, x, s))[0], lo, h) < \
                brentq(lambda s: flow(name, x, s)[0], lo, h) else 0.0
        f = (lambda s: flow(name, x, s)[0]) if delta <= 0 else (lambda s: guard(name, flow(name, x, s))[0])
        s = brentq(f, lo, h, xtol=1e-15, rtol=1e-15)
        x, t = flow(name, x, s), t + s
        switches.append((t, name))
        if delta <= 0:
            return t, -x[1], switches      # lift-off: duration, exit speed (upwards)
        name = {"spring2": "linear", "linear": "free" if d * x[1] < 0 else "spring2", "free": "linear"}[name]


def test_limited_law_drop_with_gravity_matches_piecewise_closed_form():
    model = vl.compile(PointOnGround(m=M, r_0=(0, 0, Z0), v_0=(0, 0, V_IN),
                                     contact=dict(c=C, d=D, tangential="rigid")))
    res = model.simulate(t_end=0.05, dt_out=1e-3)
    (t_in, t_out), = contact_intervals(res)[:1]
    v_td = math.sqrt(V_IN ** 2 + 2 * G * Z0)
    assert t_in == pytest.approx((-V_IN - math.sqrt(V_IN ** 2 + 2 * G * Z0)) / -G, abs=1e-9)
    t_c, v_out, switches = _limited_law_closed_form(M, C, D, G, v_td)
    assert [n for _, n in switches] == ["spring2", "linear", "free"]
    assert t_out - t_in == pytest.approx(t_c, rel=1e-6)
    assert _exit_speed(res, t_out) == pytest.approx(v_out, rel=1e-6)
    # never pulls, never more than twice the spring force
    f, delta = res["groundForce.f_n"], res["groundForce.penetration"]
    assert f.min() >= -1e-7 * f.max()        # zero up to the event location (left-limit row)
    assert np.all(f <= 2 * C * np.maximum(delta, 0.0) + 1e-6)


def test_bad_choices_are_named_errors():
    with pytest.raises(vl.VlvlError, match="dampingLaw"):
        GroundForce(dampingLaw="hertz")
    with pytest.raises(vl.VlvlError, match="tangential"):
        GroundForce(tangential="sticky")
    with pytest.raises(vl.VlvlError, match="m_patch"):
        GroundForce(m_patch=0.0)
