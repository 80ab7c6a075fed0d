"""The default touchdown campaign (``vlvl campaign callisto-touchdown``): its dispersions reach the model."""
import math

import pytest

pytestmark = pytest.mark.slow


def test_default_campaign_disperses_the_touchdown_start():
    """``vlvl campaign callisto-touchdown``: every dispersion reaches the model (start values of the
    body, the tanks' liquid masses with one common factor, the ground slope and the leg delays are
    tunable: one compile), and a run starts where its sample says (short span: the start only)."""
    from vlvl.campaign import Campaign
    camp = Campaign("callisto-touchdown", runs=3, seed=7, t_end=0.05)
    s = camp.sample(1)
    assert len(s) == 15 and all(k in s for k in ("vehicle.ground.roll_amplitude", "vehicle.legsAssembly.leg[4].delay",
                                                  "vehicle.body.Q[1]", "vehicle.body.v_0[3]"))
    lox, lh2 = (s[f"vehicle.tanksAssembly.tank[{k}].tables.m_liq"] for k in (1, 2))
    assert lh2 / lox == pytest.approx(43.0 / 237.0, rel=1e-9)         # one load factor for both tanks
    row = camp.run_one(1)
    assert row["status"] == "ok", row
    q1, q2 = s["vehicle.body.Q[1]"], s["vehicle.body.Q[2]"]
    q3, q4 = math.sin(1.0 * math.pi / 180) * math.sin(0.75 * math.pi / 180), \
        math.cos(1.0 * math.pi / 180) * math.cos(0.75 * math.pi / 180)   # nominal, from angles0 (psi = 0)
    tilt0 = math.acos(1.0 - 2.0 * (q1 ** 2 + q2 ** 2) / (q1 ** 2 + q2 ** 2 + q3 ** 2 + q4 ** 2))
    assert row["max_tilt"] == pytest.approx(tilt0, abs=2e-3)           # + at most 0.05 s of body rate
    assert row["touchdown_vz"] == pytest.approx(s["vehicle.body.v_0[3]"], abs=1e-3)
    assert row["tipped_over"] == 0.0
