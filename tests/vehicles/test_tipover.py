"""Dispersed touchdown (``callisto-tipover``): 6 deg and 3 m/s across the legs with the thrust along the
tilted axis (5.4 m/s sideways at touchdown). It pivots over one foot and tips over: the latched
``tippedOver`` event records it. The run ends at 4.7 s (about 60 deg), before the body reaches the ground."""

import numpy as np
import pytest


from ._touchdown import run_scenario

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def tipover():
    return run_scenario("callisto-tipover")


def test_dispersed_touchdown_tips_over_on_one_foot(tipover):
    _, res = tipover
    c = "vehicle.contact.bus"
    tipped = res["sequencer.tippedOver"] > 0.5
    assert tipped[-1] and not tipped[0]
    t_tip = res.t[np.argmax(tipped)]
    assert any(d.startswith("sequencer:") for t, d in res.events if abs(t - t_tip) < 1e-6)   # an exact event
    assert np.degrees(res["sequencer.tilt"][np.argmax(tipped)]) == pytest.approx(45.0, abs=0.5)
    assert np.degrees(res["sequencer.tilt"][-1]) > 55.0
    # sideways at touchdown: the thrust along the tilted axis accelerated it at about g tan(6 deg)
    t_td = res.t[np.argmax(res["sequencer.touchdown"] > 0.5)]
    assert res["vehicle.bus.kinematics.v_0[1]"][np.argmin(abs(res.t - t_td))] > 5.0
    # at the end it stands on one foot; the body is still above the ground (never through it)
    F = np.array([res[f"{c}.footForce[{k}]"][-1] for k in range(1, 5)])
    assert np.count_nonzero(F) == 1 and F.max() > 0.0
    body = np.column_stack([res[f"{c}.bodyPenetration[{k}]"] for k in range(1, 21)])
    assert np.all(body < 0.0)
