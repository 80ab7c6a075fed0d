"""Nominal touchdown (``callisto-touchdown``, paper §8.4, Figs 35-36): Callisto on its four legs with foot and
body contact points, tilted 2.5 deg, 0.3 m/s lateral, 1.5 m/s descent, engine cut at the first foot
contact. It rocks on its legs, upright, the rocking decaying; on average the foot forces carry the weight,
every foot obeys the limited penalty law, and after the engine cut the mechanical energy never rises.
(At rest: test_touchdown_rest.py; tip-over: test_tipover.py.)
"""

import numpy as np
import pytest


from ._touchdown import G0, foot_force_sum, run_scenario

pytestmark = pytest.mark.slow
from ._energy import mechanical_energy, parameter_resolver


@pytest.fixture(scope="module")
def nominal():
    return run_scenario("callisto-touchdown", codegen="wait")


def test_nominal_touchdown_lands_on_the_legs_and_comes_to_rest_upright(nominal):
    model, res = nominal
    c = "vehicle.contact.bus"
    assert np.all(res["vehicle.legsAssembly.bus.latched[1]"][res.t > 1.2] == 1)   # latched before touchdown
    t_td = res.t[np.argmax(res["sequencer.touchdown"] > 0.5)]
    assert 2.0 < t_td < 3.0
    assert not np.any(res["sequencer.tippedOver"] > 0.5)
    assert np.max(res[f"{c}.bodyForce"]) < 1e-6                   # the body never touches
    assert np.degrees(np.max(res["sequencer.tilt"])) < 10.0
    # it settles: the rocking on the legs decays second by second (std of the foot-force sum)
    W = res["vehicle.bus.mass.m"][-1] * G0
    F = foot_force_sum(res)
    spread = [F[(res.t > a) & (res.t <= a + 1.0)].std() / W for a in range(3, int(res.t[-1]))]
    assert all(b < a for a, b in zip(spread, spread[1:])), spread
    assert spread[-1] < 0.1
    # at the end: upright, still
    last = res.t > res.t[-1] - 0.2
    assert np.degrees(np.max(res["sequencer.tilt"][last])) < 0.5
    v = np.column_stack([res[f"vehicle.bus.kinematics.v_0[{k}]"] for k in (1, 2, 3)])[last]
    assert np.max(np.abs(v)) < 0.02


def test_the_feet_carry_the_weight_by_the_limited_penalty_law(nominal):
    """Over the last 2 s the residual rocking averages out (the mean vertical acceleration over the
    window is the change of vertical velocity, below 1e-2 m/s, over 2 s): the foot forces carry the
    weight, all four feet share it, and at every sample each foot in contact obeys the ElastoGap law
    f_n = c delta + clip(d der(delta), -c delta, c delta), der(delta) = -v_rel[3] (flat ground)."""
    model, res = nominal
    c = "vehicle.contact.bus"
    p = model.parameters()
    W = res["vehicle.bus.mass.m"][-1] * G0
    win = res.t > res.t[-1] - 2.0
    assert foot_force_sum(res)[win].mean() == pytest.approx(W, rel=1e-2)
    assert res[f"{c}.normalForceTotal"][win].mean() == pytest.approx(W, rel=1e-2)
    F = np.array([res[f"{c}.footForce[{k}]"][win].mean() for k in range(1, 5)])
    assert np.all(F > 0.1 * W / 4)                                   # all four feet loaded
    cf, df = p["vehicle.contact.c_foot"], p["vehicle.contact.d_foot"]
    after = res.t > res.t[np.argmax(res["sequencer.touchdown"] > 0.5)]
    # rows at an event instant (a repeated time: left and right limits) may hold either side of the
    # contact switch or of the damping clip: the law is checked on the rows between events
    rep = np.zeros(len(res.t), dtype=bool)
    rep[1:] |= np.diff(res.t) == 0.0
    rep[:-1] |= np.diff(res.t) == 0.0
    rows = after & ~rep
    for k in range(1, 5):
        delta = res[f"{c}.footPenetration[{k}]"][rows]
        fn = res[f"{c}.footForce[{k}]"][rows]
        inside = res[f"vehicle.contact.foot[{k}].contact"][rows] > 0.5     # the recorded mode
        assert inside.sum() > 100 and np.all(delta[inside] > 0.0) and np.all(delta[~inside] < 0.0)
        spring = cf * delta[inside]
        damp = np.clip(-df * res[f"vehicle.contact.foot[{k}].v_rel[3]"][rows][inside], -spring, spring)
        np.testing.assert_allclose(fn[inside], spring + damp, rtol=1e-9, atol=1e-6 * W)
        assert np.all(fn[~inside] == 0.0)
    # the static penetration of the mean load: W / (4 c), about 3.5 mm at this load
    delta_mean = np.mean([res[f"{c}.footPenetration[{k}]"][win].mean() for k in range(1, 5)])
    assert delta_mean == pytest.approx(W / (4 * cf), rel=5e-2)


def test_after_touchdown_the_mechanical_energy_only_decreases(nominal):
    """Engine cut, no propellant flow: every force left is conservative (gravity, gas springs, latch
    springs, contact springs) or dissipative (contact and strut damping, friction, slosh damping), so
    the total mechanical energy of all bodies never rises (to solver tolerance) and the impact and the
    rocking dissipate it."""
    model, res = nominal
    vals = {n: np.asarray(res[n]) for n in res.names()}
    E, _ = mechanical_energy(vals, parameter_resolver(model), "vehicle")
    after = res.t > res.t[np.argmax(res["sequencer.touchdown"] > 0.5)] + 0.02
    m = res["vehicle.bus.mass.m"][-1]
    scale = 0.5 * m * 1.5 ** 2                                      # kinetic energy of the descent
    assert np.max(np.diff(E[after])) < 1e-4 * scale
    assert E[after][-1] < E[after][0] - 0.1 * scale
