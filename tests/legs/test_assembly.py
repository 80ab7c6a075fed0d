"""LegsAssembly with staggered command delays on a free body without gravity: per-leg delays in lambda(t),
every leg latched, mass properties on the bus against the closed form, and conservation of the total
linear and angular momentum (nothing external acts on body + legs).

Three legs (120 deg apart) keep the compile time of the test short; the four-leg assembly of the paper
(Fig. 24) is the same class with ``nLegs=4`` (its wiring is checked in test_vehicle_legs.py)."""
import math

import numpy as np
import pytest

import vlvl
from vlvl.legs import LegGeometry, assembly_mass_properties

from .benches import T_CMD, VEHICLE, LegsOnFreeBody, deploy_inputs

DELAYS = (0.0, 0.1, 0.2)
N = len(DELAYS)
G = LegGeometry()
AZ = [k * 2 * math.pi / N for k in range(N)]


@pytest.fixture(scope="module")
def run():
    root = LegsOnFreeBody(delays=DELAYS)
    model = vlvl.compile(root)
    res = model.simulate(t_end=1.45, dt_out=0.005, inputs=deploy_inputs(), rtol=1e-7, atol=1e-9)
    return root, model, res


def _crossing(t, y, level):
    k = int(np.argmax(y > level))
    assert y[k] > level
    return t[k - 1] + (level - y[k - 1]) * (t[k] - t[k - 1]) / (y[k] - y[k - 1])


def test_per_leg_delays_and_latches(run):
    _, _, res = run
    rel_times = []
    for k in range(1, N + 1):
        rel = res[f"legsAssembly.bus.released[{k}]"]
        rel_times.append(res.t[int(np.argmax(rel > 0.5))])
    assert np.allclose(rel_times, [T_CMD + d for d in DELAYS], atol=0.006)
    t5 = [_crossing(res.t, res[f"legsAssembly.leg[{k}].lambda"], math.radians(5.0)) for k in range(1, N + 1)]
    assert np.all(np.diff(t5) > 0.08) and np.all(np.diff(t5) < 0.12)     # the 0.1 s stagger shows in lambda(t)
    lam = res["legsAssembly.bus.lambda"]
    assert lam.shape == (len(res.t), N)
    assert np.all(res["legsAssembly.bus.latched"][-1] == 1.0)
    assert np.max(np.abs(lam[-1] - G.lambda_latch)) < math.radians(0.1)
    # the bus vector and the legs' own signals agree
    for k in range(1, N + 1):
        assert np.array_equal(lam[:, k - 1], res[f"legsAssembly.leg[{k}].lambda"])


def test_mass_properties_on_the_bus(run):
    _, _, res = run
    m_st, r_st, I_st = assembly_mass_properties(G, AZ, 0.0)
    m_dep, r_dep, I_dep = assembly_mass_properties(G, AZ, float(np.mean(res["legsAssembly.bus.lambda"][-1])))
    assert res["legsAssembly.bus.m_legs"][0] == pytest.approx(N * G.mass) == pytest.approx(m_st)
    assert np.max(np.abs(res["legsAssembly.bus.r_CM_legs"][0] - r_st)) < 1e-9
    assert np.max(np.abs(res["legsAssembly.bus.r_CM_legs"][-1] - r_dep)) < 1e-5
    I_bus0 = res["legsAssembly.bus.I_legs"][0]
    assert np.allclose(I_bus0[:3], np.diag(I_st), rtol=1e-9)
    I_bus1 = res["legsAssembly.bus.I_legs"][-1]
    assert np.allclose(I_bus1[:3], np.diag(I_dep), rtol=1e-4)
    # the legs move their centre of mass up and spread out: the lateral inertia grows
    assert r_dep[2] - r_st[2] > 0.05 and I_dep[0, 0] > 1.5 * I_st[0, 0]


def _momenta(res, root):
    P = res.params
    L = np.zeros((len(res.t), 3))
    p = np.zeros((len(res.t), 3))
    p_scale = np.zeros(len(res.t))
    L_scale = np.zeros(len(res.t))
    from vlvl.multibody.parts import Body
    for b in (c for c in root.walk() if isinstance(c, Body)):
        n = b.path
        m = P[f"{n}.m"]
        rc = np.array([P[f"{n}.r_CM[{i}]"] for i in (1, 2, 3)])
        I = np.array([[P[f"{n}.I_11"], P[f"{n}.I_21"], P[f"{n}.I_31"]],
                      [P[f"{n}.I_21"], P[f"{n}.I_22"], P[f"{n}.I_32"]],
                      [P[f"{n}.I_31"], P[f"{n}.I_32"], P[f"{n}.I_33"]]])
        R, r0, v0, w = res[f"{n}.frame_a.R"], res[f"{n}.frame_a.r_0"], res[f"{n}.v_0"], res[f"{n}.w_a"]
        for k in range(len(res.t)):
            rcm = r0[k] + R[k].T @ rc
            vcm = v0[k] + R[k].T @ np.cross(w[k], rc)
            p[k] += m * vcm
            L[k] += m * np.cross(rcm, vcm) + R[k].T @ (I @ w[k])
            p_scale[k] += m * np.linalg.norm(vcm)
            L_scale[k] += np.linalg.norm(m * np.cross(rcm, vcm)) + np.linalg.norm(I @ w[k])
    return p, L, np.max(p_scale), np.max(L_scale)


def test_momentum_is_conserved(run):
    root, _, res = run
    p, L, p_scale, L_scale = _momenta(res, root)
    assert p_scale > 50.0 and L_scale > 100.0                # kg.m/s, kg.m2/s: the parts do move
    assert np.max(np.abs(p)) < 1e-6 * p_scale               # starts at rest, nothing external
    assert np.max(np.abs(L)) < 1e-6 * L_scale
    # ... while the legs do move the body: it tilts and its CoM shifts
    w = res["body.w_a"]
    assert np.max(np.abs(w[:, :2])) > 1e-3
    assert np.max(np.abs(res["body.frame_a.r_0"][:, :2])) > 1e-4
    # all four identical legs latched: the body is at rest again
    assert np.max(np.abs(w[-1])) < 1e-5


def test_feet_in_the_foxglove_scene(run, tmp_path):
    from mcap.reader import make_reader

    _, model, res = run
    frames = [v.frame for _, v in getattr(model.flat, "visuals", []) if v.frame.endswith(".foot")]
    assert frames == [f"leg[{k}].foot" for k in range(1, N + 1)]
    path = tmp_path / "legs.mcap"
    # the bench has no vehicle to declare the frame "body" (F_S): declare it here, as GenericVehicle does
    from vlvl.buses.visuals import VisualFrame
    body = VisualFrame("body", "world", tuple(f"body.r_0[{i}]" for i in (1, 2, 3)),
                       tuple(f"body.Q[{i}]" for i in (1, 2, 3, 4)))
    res.to_mcap(path, model=model, geometry=[("", body)])
    feet = {}
    with open(path, "rb") as fh:
        for _, ch, msg in make_reader(fh, validate_crcs=True).iter_messages(topics=["/tf"]):
            import json
            d = json.loads(msg.data)
            for tf in d.get("transforms", [d]):
                if tf["child_frame_id"].endswith(".foot"):
                    feet.setdefault(tf["child_frame_id"], []).append(tf["translation"])
    assert sorted(feet) == [f"leg[{k}].foot" for k in range(1, N + 1)]
    last = feet["leg[1].foot"][-1]
    assert [last["x"], last["y"], last["z"]] == pytest.approx(list(res["legsAssembly.leg[1].r_foot"][-1]), abs=1e-9)
