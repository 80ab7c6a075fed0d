"""LegSimple on a structure at rest without gravity: release, push-off window, monotonic deployment,
final latch, closed loop and pneumatic force against the closed forms of vlvl.legs.geometry/GasSpring,
and the energy balance of the deployment (kinetic energy = gas work + push-off work)."""
import math

import numpy as np
import pytest

import vlvl
from vlvl.legs import GasSpring, LegGeometry

from .benches import T_CMD, LegOnFixedStructure, deploy_inputs

DELAY = 0.05
G = LegGeometry()
TOL = dict(rtol=1e-8, atol=1e-10)


@pytest.fixture(scope="module")
def run():
    root = LegOnFixedStructure(delay=DELAY)
    model = vlvl.compile(root)
    res = model.simulate(t_end=1.4, dt_out=0.002, inputs=deploy_inputs(), **TOL)
    return root, model, res


def _event_time(res, text):
    times = [t for t, what in res.events if text in what]
    assert times, f"no event containing {text!r}: {res.events}"
    return times[0]


def test_release_after_delay_and_latch(run):
    _, _, res = run
    t_rel = _event_time(res, "leg.cmdDelay: ")
    assert t_rel == pytest.approx(T_CMD + DELAY, abs=1e-9)
    rel = res["leg.released"]
    assert np.all(rel[res.t < t_rel - 1e-9] == 0) and np.all(rel[res.t > t_rel + 1e-9] == 1)
    lam = res["leg.lambda"]
    assert np.max(np.abs(lam[res.t < t_rel])) < 1e-9          # held stowed before the command arrives
    t_lat = _event_time(res, "final latch")
    assert t_rel + 0.3 < t_lat < 1.3
    lat = res["leg.latched"]
    assert np.all(lat[res.t < t_lat - 1e-9] == 0) and lat[-1] == 1
    # ends latched at the latch angle (the stiff lock deflects by less than 0.5 deg at the impact)
    after = res.t > t_lat + 0.1
    assert np.max(np.abs(lam[after] - G.lambda_latch)) < math.radians(0.05)
    assert np.max(lam) - G.lambda_latch < math.radians(0.5)
    assert np.max(np.abs(res["leg.lambda_d"][res.t > t_lat + 0.2])) < 1e-3


def test_deployment_is_monotonic_once_released(run):
    _, _, res = run
    t_rel = _event_time(res, "leg.cmdDelay: ")
    t_lat = _event_time(res, "final latch")
    k = (res.t > t_rel + 1e-6) & (res.t <= t_lat)
    lam = res["leg.lambda"][k]
    assert np.all(np.diff(lam) >= 0.0)                 # (event rows repeat a time)
    assert np.all(res["leg.lambda_d"][k] > 0.0)
    assert lam[-1] == pytest.approx(G.lambda_latch, abs=math.radians(0.2))


def test_pushoff_acts_only_in_its_window(run):
    _, _, res = run
    T = res["leg.pushOff.T"]
    lam = res["leg.lambda"]
    t_rel = _event_time(res, "leg.cmdDelay: ")
    t_end = _event_time(res, "lambda_pushoff becomes false")
    assert lam[np.searchsorted(res.t, t_end)] == pytest.approx(math.radians(1.0), abs=math.radians(0.05))
    inside = (res.t > t_rel + 1e-9) & (res.t < t_end - 1e-9)
    outside = (res.t < t_rel - 1e-9) | (res.t > t_end + 1e-9)
    assert np.all(T[outside] == 0.0)
    tau0, c = 200.0, 3000.0
    assert np.max(np.abs(T[inside] - (tau0 - c * lam[inside]))) < 1e-9
    assert np.min(T[inside]) > tau0 - c * math.radians(1.0) - 1e-9


def test_loop_residual_and_closed_forms(run):
    _, _, res = run
    lam = res["leg.lambda"]
    # the loop B - C: secondary strut length (the analytic JointRRP solution keeps it exactly)
    bc = res["leg.jointRRP.frame_im.r_0"] - res["leg.jointRRP.frame_a.r_0"]
    assert np.max(np.abs(np.linalg.norm(bc, axis=1) - G.l_secondary)) < 1e-8
    # stroke and foot against the closed-form triangle of vlvl.legs.geometry
    stroke = np.array([G.stroke(v) for v in lam])
    assert np.max(np.abs(res["leg.stroke"] - stroke)) < 1e-8
    foot = np.array([G.foot(v) for v in lam])
    assert np.max(np.abs(res["leg.r_foot"][:, 0] - foot[:, 0])) < 1e-8
    assert np.max(np.abs(res["leg.r_foot"][:, 2] - foot[:, 1])) < 1e-8
    assert np.max(np.abs(res["leg.r_foot"][:, 1])) < 1e-12               # in the leg plane
    assert res["leg.stroke"][-1] == pytest.approx(G.stroke_deployed, abs=2e-3)


def test_gas_spring_force_closed_form(run):
    _, model, res = run
    P = model.parameters()
    F = GasSpring.force(res["leg.stroke"], P["leg.A_piston"], P["leg.p0"], P["leg.V0"], P["leg.n_gas"],
                        P["leg.p_amb"])
    assert np.max(np.abs(res["leg.F_strut"] - F)) < 1e-9 * np.max(F)
    assert res["leg.F_strut"][0] == pytest.approx(P["leg.A_piston"] * (P["leg.p0"] - P["leg.p_amb"]), rel=1e-12)
    assert np.ptp(res["leg.F_strut"]) > 500.0


def _kinetic_energy(res, root):
    E = np.zeros(len(res.t))
    for b in root.leg.leg_bodies():
        p = b.path
        P = res.params
        m = P[f"{p}.m"]
        rc = np.array([P[f"{p}.r_CM[{i}]"] for i in (1, 2, 3)])
        I = np.array([[P[f"{p}.I_11"], P[f"{p}.I_21"], P[f"{p}.I_31"]],
                      [P[f"{p}.I_21"], P[f"{p}.I_22"], P[f"{p}.I_32"]],
                      [P[f"{p}.I_31"], P[f"{p}.I_32"], P[f"{p}.I_33"]]])
        R, v0, w = res[f"{p}.frame_a.R"], res[f"{p}.v_0"], res[f"{p}.w_a"]
        for k in range(len(res.t)):
            vcm = v0[k] + R[k].T @ np.cross(w[k], rc)
            E[k] += 0.5 * m * vcm @ vcm + 0.5 * w[k] @ I @ w[k]
    return E


def test_deployment_energy_balance(run):
    """Between the end of the push-off and the latch nothing dissipates: the kinetic energy of the leg is
    the work of the gas, ``p0 V0 / (n-1) (1 - (V0/V)^(n-1)) - p_amb A x``, plus the push-off work
    ``tau0 lambda_po - c lambda_po^2 / 2``."""
    root, model, res = run
    P = model.parameters()
    A, p0, V0, n, pa = P["leg.A_piston"], P["leg.p0"], P["leg.V0"], P["leg.n_gas"], P["leg.p_amb"]
    x = res["leg.stroke"]
    W_gas = p0 * V0 / (n - 1.0) * (1.0 - (V0 / (V0 + A * x)) ** (n - 1.0)) - pa * A * x
    lp = P["leg.lambda_pushoff"]
    W_push = P["leg.tau_pushoff"] * lp - 0.5 * P["leg.c_pushoff"] * lp ** 2
    t_po = _event_time(res, "lambda_pushoff becomes false")
    t_lat = _event_time(res, "final latch")
    k = (res.t > t_po + 1e-6) & (res.t < t_lat - 1e-6)
    assert k.sum() > 100
    KE = _kinetic_energy(res, root)
    assert KE[k][-1] > 100.0                            # J, a real deployment
    assert np.max(np.abs(KE[k] - (W_gas[k] + W_push))) < 1e-5 * KE[k][-1]
    # the latch absorbs it: at rest at the end
    assert KE[-1] < 1e-6 * KE[k][-1]


def test_a_deployed_leg_starts_latched_and_holds_under_gravity():
    """``LegSimple(deployed=True)``: latched from the first row at the latch angle; under gravity the
    latch spring deflects elastically only, and stroke and foot follow the
    closed forms of the loop at that angle; the command changes nothing."""
    model = vlvl.compile(LegOnFixedStructure(delay=0.0, g=9.80665, deployed=True))
    res = model.simulate(t_end=0.5, dt_out=0.01, inputs={"deployCmd": True}, **TOL)
    assert np.all(res["leg.latched"] == 1)
    lam = res["leg.lambda"]
    assert lam[0] == pytest.approx(G.lambda_latch, abs=1e-12)
    # only the elastic deflection of the latch (c_lock = 5e6 N.m/rad) under the leg's weight and gas
    # force: a fraction of a milliradian, settled by its damping
    assert 0.0 < np.max(np.abs(lam - G.lambda_latch)) < 1e-3
    assert np.max(np.abs(res["leg.lambda_d"][res.t > 0.3])) < 1e-6
    np.testing.assert_allclose(res["leg.stroke"], [G.stroke(x) for x in lam], atol=1e-9)
    foot = np.array([G.foot(x) for x in lam])
    np.testing.assert_allclose(res["leg.r_foot[1]"], foot[:, 0], atol=1e-9)
    np.testing.assert_allclose(res["leg.r_foot[3]"], foot[:, 1], atol=1e-9)
    assert not [e for e in res.events if "final latch" in e[1] or "pushOff" in e[1]]
