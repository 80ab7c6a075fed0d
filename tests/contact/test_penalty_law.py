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

import vlvl as vl
from vlvl.contact import GroundForce
from vlvl.contact.closed_forms import limited_law_impact, linear_law_impact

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
    assert (math.pi / w_d, e) == pytest.approx(linear_law_impact(M, C, D))
    assert t_in == pytest.approx(Z0 / -V_IN, abs=1e-9)
    assert t_out - t_in == pytest.approx(math.pi / w_d, rel=1e-6)
    assert _exit_speed(res, t_out) / -V_IN == pytest.approx(e, rel=1e-6)
    # the linear law pulls just before lift-off (the reason for the limited law)
    assert res["groundForce.f_n"].min() < -1.0


def test_limited_law_drop_with_gravity_matches_piecewise_closed_form():
    model = vl.compile(PointOnGround(m=M, r_0=(0, 0, Z0), v_0=(0, 0, V_IN),
                                     contact=dict(c=C, d=D, tangential="rigid")))
    res = model.simulate(t_end=0.05, dt_out=1e-3)
    (t_in, t_out), = contact_intervals(res)[:1]
    v_td = math.sqrt(V_IN ** 2 + 2 * G * Z0)
    assert t_in == pytest.approx((-V_IN - math.sqrt(V_IN ** 2 + 2 * G * Z0)) / -G, abs=1e-9)
    t_c, v_out, switches = limited_law_impact(M, C, D, G, v_td)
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
