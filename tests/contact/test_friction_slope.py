"""A block on a slope, on a fixed and on a heaving ground, against the Coulomb closed forms.

Slope ``alpha`` (``Ground(angles=[0, alpha, 0])``), friction coefficient ``mu`` (one-row table, peak 1):
the block stays stuck for ``mu > tan(alpha)`` and slides down the slope with ``a = g (sin(alpha) -
mu cos(alpha))`` otherwise. On a deck heaving along its normal with ``h(t)``, the normal load is
``m (g cos(alpha) + h''(t))`` and the sliding distance from rest is ``s(t) = g (sin(alpha) - mu
cos(alpha)) t^2 / 2 - mu (h(t) - h(0) - h'(0) t)``. The block starts on the surface at the static
penetration with the deck's velocity, so the normal spring starts in equilibrium.
"""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.contact import Ground

from .models import G, PointOnGround, slope_axes

M, C, D = 10.0, 1.0e6, 2.0e3
ALPHA = math.radians(20.0)


def _block(mu, ground, n0, r_surface, v0=(0.0, 0.0, 0.0), load=None, **contact):
    """Block on the surface point ``r_surface`` (world) under the normal ``n0``, at the static penetration."""
    load = M * G * n0[2] if load is None else load
    r0 = np.asarray(r_surface) - n0 * load / C
    kw = dict(c=C, d=D, mu_pos=((0.0, mu),), tangential="rigid")
    kw.update(contact)
    return vl.compile(PointOnGround(m=M, r_0=tuple(r0), v_0=tuple(v0), ground=ground, contact=kw))


def _downslope(res, x_axis):
    r = np.column_stack([res[f"body.r_0[{k}]"] for k in (1, 2, 3)])
    return (r - r[0]) @ x_axis


@pytest.mark.parametrize("mu", [0.5, 0.3])
def test_block_on_slope_sticks_or_slides(mu):
    x_G, z_G = slope_axes(ALPHA)
    model = _block(mu, Ground(angles=[0.0, ALPHA, 0.0]), z_G, (0.0, 0.0, 0.0))
    res = model.simulate(t_end=1.0, dt_out=0.01)
    s = _downslope(res, x_G)
    if mu > math.tan(ALPHA):
        assert np.max(np.abs(s)) < 1e-9
        assert np.all(res["groundForce.brake_n1.mode"][1:] == 0)
        f_hold = -res["groundForce.f_t[1]"]
        assert f_hold[-1] == pytest.approx(M * G * math.sin(ALPHA), rel=1e-6)   # holding force, up the slope
    else:
        a = G * (math.sin(ALPHA) - mu * math.cos(ALPHA))
        assert s == pytest.approx(0.5 * a * res.t ** 2, rel=1e-6, abs=1e-8)
        assert np.all(res["groundForce.brake_n1.mode"][res.t > 1e-9] == 1)   # starts forward at t = 0+
    assert res["groundForce.f_n"][-1] == pytest.approx(M * G * math.cos(ALPHA), rel=1e-6)


def test_compliant_patch_slides_with_its_own_inertia_and_holds_with_its_tie():
    """The compliant form: sliding acceleration ``m g (sin - mu cos) / (m + m_patch)`` once the tie has
    settled; stuck, the tie holds the weight's slope component (deflection ``m g sin(alpha) / c_t``)."""
    x_G, z_G = slope_axes(ALPHA)
    m_p, c_t = 0.1, 1.0e6           # tie critically damped for the patch: damping ratio 0.1 for the block
    for mu in (0.5, 0.3):
        model = _block(mu, Ground(angles=[0.0, ALPHA, 0.0]), z_G, (0.0, 0.0, 0.0),
                       tangential="compliant", m_patch=m_p, c_t=c_t)
        res = model.simulate(t_end=1.0, dt_out=0.01)
        s = _downslope(res, x_G)
        v = np.column_stack([res[f"body.v_0[{k}]"] for k in (1, 2, 3)]) @ x_G
        if mu > math.tan(ALPHA):
            deflection = res["groundForce.p[1]"][-1] - res["groundForce.q[1]"][-1]
            assert deflection == pytest.approx(M * G * math.sin(ALPHA) / c_t, rel=1e-4)
            assert -res["groundForce.f_t[1]"][-1] == pytest.approx(M * G * math.sin(ALPHA), rel=1e-4)
            assert res["groundForce.brake_n1.mode"][-1] == 0
            assert abs(v[-1]) < 1e-6
        else:
            a = M * G * (math.sin(ALPHA) - mu * math.cos(ALPHA)) / (M + m_p)
            assert (v[-1] - v[-11]) / (res.t[-1] - res.t[-11]) == pytest.approx(a, rel=1e-6)


HEAVE_A, HEAVE_F = 0.5, 0.2           # m, Hz: h = A cos(w t), peak deck acceleration A w^2 = 0.79 m/s2


@pytest.mark.parametrize("mu", [0.5, 0.3])
def test_block_on_heaving_sloped_deck(mu):
    w = 2 * math.pi * HEAVE_F
    deck = Ground(angles=[0.0, ALPHA, 0.0], moving=True, heave_amplitude=HEAVE_A, heave_frequency=HEAVE_F,
                  heave_phase=math.pi / 2)
    x_G, z_G = slope_axes(ALPHA)
    load0 = M * (G * math.cos(ALPHA) - HEAVE_A * w ** 2)          # normal load at t = 0 (h'' = -A w^2)
    model = _block(mu, deck, z_G, z_G * HEAVE_A, load=load0)
    res = model.simulate(t_end=1.0, dt_out=0.05, detect_dt=0.05)
    t = res.t
    h = HEAVE_A * np.cos(w * t)
    r = np.column_stack([res[f"body.r_0[{k}]"] for k in (1, 2, 3)])
    s = (r - r[0]) @ x_G                          # along the slope (the deck translates along z_G only)
    f_n = M * (G * math.cos(ALPHA) - HEAVE_A * w ** 2 * np.cos(w * t))
    assert res["groundForce.f_n"] == pytest.approx(f_n, rel=1e-4)
    if mu * (G * math.cos(ALPHA) - HEAVE_A * w ** 2) > G * math.sin(ALPHA):
        assert np.max(np.abs(s)) < 1e-8
        assert np.max(np.abs((r - r[0]) @ z_G - (h - h[0]))) < 1e-4     # rides the deck
    else:
        s_ref = 0.5 * G * (math.sin(ALPHA) - mu * math.cos(ALPHA)) * t ** 2 - mu * (h - h[0])
        assert np.all(np.diff(s_ref) >= 0) and s_ref[-1] > 0.3      # keeps sliding forward over the span
        assert s == pytest.approx(s_ref, rel=1e-4, abs=1e-7)


def test_regularized_friction_slides_like_coulomb_and_creeps_when_it_would_stick():
    """The regularized form (body points): sliding well above ``v_reg`` the acceleration is Coulomb's
    ``g (sin - mu cos)``; where Coulomb sticks it creeps at the steady speed where
    ``mu v / sqrt(v^2 + v_reg^2) = tan(alpha)``, i.e. ``v = v_reg tan / sqrt(mu^2 - tan^2)``."""
    x_G, z_G = slope_axes(ALPHA)
    v_reg = 0.01
    # sliding (mu < tan alpha), started at 1 m/s down the slope: v(t) = 1 + a t, |v| >> v_reg
    mu = 0.2
    model = _block(mu, Ground(angles=[0.0, ALPHA, 0.0]), z_G, (0.0, 0.0, 0.0), v0=tuple(1.0 * x_G),
                   tangential="regularized", v_reg=v_reg)
    res = model.simulate(t_end=0.5, dt_out=0.01, rtol=1e-9, atol=1e-10)
    v = np.column_stack([res[f"body.v_0[{k}]"] for k in (1, 2, 3)]) @ x_G
    a = G * (math.sin(ALPHA) - mu * math.cos(ALPHA))
    a_reg = a - G * mu * math.cos(ALPHA) * (1.0 / math.sqrt(1.0 + (v_reg / v[-1]) ** 2) - 1.0)
    assert (v[-1] - v[-11]) / (res.t[-1] - res.t[-11]) == pytest.approx(a, rel=1e-3)
    assert (v[-1] - v[-11]) / (res.t[-1] - res.t[-11]) == pytest.approx(a_reg, rel=2e-4)
    assert res.events == [] or all("groundForce.brake" not in d for _, d in res.events)
    # "stuck" (mu > tan alpha): creeps at the analytic speed
    mu = 0.5
    model = _block(mu, Ground(angles=[0.0, ALPHA, 0.0]), z_G, (0.0, 0.0, 0.0),
                   tangential="regularized", v_reg=v_reg)
    res = model.simulate(t_end=1.0, dt_out=0.01, rtol=1e-9, atol=1e-10)
    v = np.column_stack([res[f"body.v_0[{k}]"] for k in (1, 2, 3)]) @ x_G
    ta = math.tan(ALPHA)
    assert v[-1] == pytest.approx(v_reg * ta / math.sqrt(mu ** 2 - ta ** 2), rel=1e-4)
    assert -res["groundForce.f_t[1]"][-1] == pytest.approx(M * G * math.sin(ALPHA), rel=1e-4)
