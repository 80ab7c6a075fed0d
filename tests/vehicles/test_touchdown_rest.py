"""Callisto at rest on its legs (paper §8.4): the touchdown vehicle with its legs deployed and latched
from the start (``callisto-standing``: ``CallistoTouchdown(legs_deployed=True)``), upright, 1 cm above the ground at 0.2 m/s,
engine cut at the first foot contact. It settles within a second; at rest the vertical foot forces sum
to the weight and every foot has the analytic static penetration of the penalty law.

The nominal touchdown (test_touchdown.py) is not at rest at its end (8 s: it still rocks on its legs),
so its force balance is shown on a window average there; this run shows the rest state itself.
"""
import numpy as np
import pytest

from vlvl.vehicles.scenarios_touchdown import STANDING_CLEARANCE, STANDING_DESCENT, standing_start_height

from ._touchdown import G0, run_scenario

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def at_rest():
    model, res = run_scenario("callisto-standing")
    return model, res, res["vehicle.legsAssembly.bus.r_foot[1,3]"][0]


def test_the_deployed_legs_start_latched_and_touch_down(at_rest):
    model, res, foot_z = at_rest
    L = "vehicle.legsAssembly.bus"
    assert foot_z == pytest.approx(STANDING_CLEARANCE - standing_start_height(), abs=1e-9)   # deployed feet
    assert res["vehicle.body.r_0[3]"][0] + foot_z == pytest.approx(STANDING_CLEARANCE, abs=1e-9)
    for k in range(1, 5):
        assert np.all(res[f"{L}.latched[{k}]"] == 1)              # latched from the first row on
        lam = res[f"{L}.lambda[{k}]"]
        assert np.max(np.abs(lam - lam[0])) < 1e-3                # held by the latch (its elastic deflection)
    t_td = res.t[np.argmax(res["sequencer.touchdown"] > 0.5)]
    assert t_td == pytest.approx(STANDING_CLEARANCE / STANDING_DESCENT, rel=2e-2)  # constant descent until the first contact
    assert np.max(res["vehicle.contact.bus.bodyForce"]) < 1e-6


def test_at_rest_the_foot_forces_carry_the_weight_with_the_static_penetration(at_rest):
    model, res, _ = at_rest
    c = "vehicle.contact.bus"
    W = res["vehicle.bus.mass.m"][-1] * G0
    last = res.t > res.t[-1] - 0.5
    assert np.max(np.abs(res["vehicle.body.v_0[3]"][last])) < 1e-5        # still
    F = sum(res[f"{c}.footForce[{k}]"] for k in range(1, 5))
    assert np.all(np.abs(F[last] - W) < 1e-3 * W)                          # the weight, within 0.1 %
    # upright with the centre of mass on the axis, the four identical feet share the weight equally:
    # each penalty spring is compressed by the static value W / (4 c_foot)
    assert np.hypot(res["vehicle.bus.mass.r_CM[1]"][-1], res["vehicle.bus.mass.r_CM[2]"][-1]) < 1e-9
    c_foot = model.parameters()["vehicle.contact.c_foot"]
    for k in range(1, 5):
        delta = res[f"{c}.footPenetration[{k}]"][last]
        np.testing.assert_allclose(delta, W / (4 * c_foot), rtol=1e-3)
        np.testing.assert_allclose(res[f"{c}.footForce[{k}]"][last], W / 4, rtol=1e-3)
    # the splayed legs load the feet sideways too: the stuck feet hold it by friction below the
    # sliding limit (mu_foot = 0.5 of the normal force), and at rest the four horizontal forces cancel
    fx = np.array([res[f"{c}.footFriction[{k},1]"][last] for k in range(1, 5)])
    fy = np.array([res[f"{c}.footFriction[{k},2]"][last] for k in range(1, 5)])
    assert np.all(np.hypot(fx, fy) < 0.5 * W / 4)
    assert np.all(np.abs(fx.sum(axis=0)) < 1e-3 * W) and np.all(np.abs(fy.sum(axis=0)) < 1e-3 * W)
