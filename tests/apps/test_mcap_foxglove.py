"""Foxglove 3D playback in the MCAP log of a vehicle: /tf (foxglove.FrameTransform) and /scene
(foxglove.SceneUpdate) validated against the official JSON schemas of @foxglove/schemas
(vendored in tests/apps/data/foxglove, see the README there)."""
import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader

import vlvl as vl
from vlvl.apps.mcap_log import channel_layout, foxglove_schema
from vlvl.vehicles import Callisto

jsonschema = pytest.importorskip("jsonschema")

DATA = Path(__file__).parent / "data" / "foxglove"
INPUTS = {"Thrust": [0.0, 0.0, 40.0e3], "beta1": 0.0, "beta2": 0.0, "deployCmd": False,
          "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}


def _vendored(name):
    return json.loads((DATA / f"{name}.json").read_text())


def _validator(schema):
    cls = jsonschema.validators.validator_for(schema, default=jsonschema.Draft202012Validator)
    cls.check_schema(schema)
    return cls(schema)


def _R_from_quat(x, y, z, w):
    """Hamilton quaternion -> rotation matrix (child coordinates to parent coordinates)."""
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@pytest.fixture(scope="module")
def callisto_log(tmp_path_factory):
    # tilted and spinning so that the rotation is not trivial
    model = vl.compile(Callisto(angles_start=[0.3, 0.15, -0.1], w_0_start=[0.05, -0.1, 0.2]))
    res = model.simulate(t_end=0.5, dt_out=0.1, inputs=INPUTS)
    path = tmp_path_factory.mktemp("fox") / "callisto.mcap"
    res.to_mcap(path, model=model, metadata={"scenario": {"name": "test"}})
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        msgs = [(sc, ch, m) for sc, ch, m in reader.iter_messages()]
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return model, res, summary, msgs, meta


def test_embedded_schemas_are_the_vendored_official_ones():
    for name in ("FrameTransform", "SceneUpdate"):
        ref = _vendored(name)
        assert ref["title"] == f"foxglove.{name}"
        assert foxglove_schema(f"foxglove.{name}") == ref


def test_schemas_are_readable_package_data():
    from importlib import resources
    files = resources.files("vlvl.apps").joinpath("foxglove_schemas")
    for name in ("FrameTransform", "SceneUpdate"):
        text = files.joinpath(f"{name}.json").read_text()
        assert text.lstrip().startswith("{") and json.loads(text)["title"] == f"foxglove.{name}"
    import vlvl.apps.mcap_log as ml
    assert "b64decode" not in Path(ml.__file__).read_text()


def test_channels_follow_the_output_bus_groups(callisto_log):
    model, res, summary, _, _ = callisto_log
    topics = {ch.topic for ch in summary.channels.values()}
    assert {"/bus/kinematics", "/bus/mass", "/bus/tanks", "/tanksAssembly", "/dryBody", "/model"} <= topics
    assert not {"/world", "/gimbal", "/noSuppression", "/rcsMount", "/states", "/body"} & topics
    layout = channel_layout(res.names(), model)
    assert ("r_0[3]", "bus.kinematics.r_0[3]") in layout["/bus/kinematics"]
    assert ("theta1_norm[2,1]", "bus.tanks.theta1_norm[2,1]") in layout["/bus/tanks"]
    assert ("tank[1].pendulum1.theta[1]", "tanksAssembly.tank[1].pendulum1.theta[1]") in layout["/tanksAssembly"]
    assert ("gimbal.frame_b.r_0[1]", "gimbal.frame_b.r_0[1]") in layout["/model"]
    # every recorded variable is in exactly one channel
    assert sorted(n for props in layout.values() for _, n in props) == sorted(res.names())
    # the 3-D scene is what the model declares (no vehicle constants in the logger)
    assert [f for _, v in model.flat.visuals for f in [v.frame]] == ["body", "engine", "tank[1]", "tank[1].pendulum1",
                                                                     "tank[2]", "tank[2].pendulum1"]


def test_channels_schemas_and_metadata(callisto_log):
    _, res, summary, msgs, meta = callisto_log
    topics = {ch.topic: ch for ch in summary.channels.values()}
    assert "/tf" in topics and "/scene" in topics
    assert "/bus/kinematics" in topics and "/tanksAssembly" in topics  # the bus-group channels are still there
    for topic, name in (("/tf", "FrameTransform"), ("/scene", "SceneUpdate")):
        ch = topics[topic]
        assert ch.message_encoding == "json"
        sc = summary.schemas[ch.schema_id]
        assert sc.name == f"foxglove.{name}" and sc.encoding == "jsonschema"
        assert json.loads(sc.data) == _vendored(name)
    for rec in ("run", "solver_stats", "parameters", "events", "scenario", "foxglove"):
        assert rec in meta
    assert meta["foxglove"]["frames"].split(", ") == ["world", "body", "engine", "tank[1]", "tank[1].pendulum1",
                                                      "tank[2]", "tank[2].pendulum1"]
    assert int(meta["run"]["rows"]) == len(res.t)


def test_messages_validate_against_the_official_schemas(callisto_log):
    _, res, _, msgs, _ = callisto_log
    v_tf = _validator(_vendored("FrameTransform"))
    v_sc = _validator(_vendored("SceneUpdate"))
    n_tf = n_sc = 0
    for _, ch, m in msgs:
        if ch.topic == "/tf":
            v_tf.validate(json.loads(m.data))
            n_tf += 1
        elif ch.topic == "/scene":
            v_sc.validate(json.loads(m.data))
            n_sc += 1
    assert n_tf == 6 * len(res.t)  # world->body, body->engine, body->tank[1..2], tank[k]->pendulum1 per row
    assert 1 <= n_sc <= len(res.t)
    # a message that breaks the schema is caught (the check is not vacuous)
    bad = {"timestamp": {"sec": 0, "nsec": 0}, "parent_frame_id": "world", "child_frame_id": "body",
           "translation": {"x": 0.0, "y": 0.0}, "rotation": {"x": 0, "y": 0, "z": 0, "w": 1}}
    with pytest.raises(jsonschema.ValidationError):
        v_tf.validate(bad)


def test_transforms_match_the_result(callisto_log):
    _, res, _, msgs, _ = callisto_log
    t_ns = np.round(np.asarray(res.t) * 1e9).astype(np.int64)
    tfs = [(m.log_time, json.loads(m.data)) for _, ch, m in msgs if ch.topic == "/tf"]
    body = [(lt, d) for lt, d in tfs if d["child_frame_id"] == "body"]
    assert len(body) == len(res.t)
    for k, (lt, d) in enumerate(body):
        assert lt == t_ns[k]
        assert d["timestamp"]["sec"] * 1_000_000_000 + d["timestamp"]["nsec"] == lt
        assert d["parent_frame_id"] == "world"
        q = d["rotation"]
        assert np.isclose(q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2, 1.0, atol=1e-12)
        r = [d["translation"][c] for c in "xyz"]
        np.testing.assert_allclose(r, [res[f"body.r_0[{i}]"][k] for i in (1, 2, 3)], rtol=0, atol=1e-12)
        # Foxglove's rotation maps body coordinates to world coordinates: the transpose of MSL's R
        R = np.array([[res[f"body.frame_a.R[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])
        np.testing.assert_allclose(_R_from_quat(q["x"], q["y"], q["z"], q["w"]), R.T, atol=1e-9)
    assert not np.allclose(R, np.eye(3), atol=1e-3)
    for _, d in tfs:
        q = d["rotation"]
        assert np.isclose(np.linalg.norm([q["x"], q["y"], q["z"], q["w"]]), 1.0, atol=1e-12)
    # the chained tree reproduces the recorded world positions of the tank frames and pendulum masses
    k = len(res.t) - 1
    last = {d["child_frame_id"]: d for lt, d in tfs if lt == t_ns[k]}
    Rbw = R.T
    r_b = np.array([last["body"]["translation"][c] for c in "xyz"])
    for tk in (1, 2):
        r_t = np.array([last[f"tank[{tk}]"]["translation"][c] for c in "xyz"])
        assert last[f"tank[{tk}]"]["parent_frame_id"] == "body"
        np.testing.assert_allclose(r_t, [res.params[f"tanksAssembly.tank[{tk}].r_tank[{i}]"] for i in (1, 2, 3)])
        path = f"tanksAssembly.tank[{tk}]"
        np.testing.assert_allclose(r_b + Rbw @ r_t, [res[f"{path}.mount.frame_b.r_0[{i}]"][k] for i in (1, 2, 3)],
                                   atol=1e-9)
        pend = last[f"tank[{tk}].pendulum1"]
        assert pend["parent_frame_id"] == f"tank[{tk}]"
        r_m = np.array([pend["translation"][c] for c in "xyz"])
        np.testing.assert_allclose(r_b + Rbw @ (r_t + r_m),
                                   [res[f"{path}.pendulum1.mass.frame_a.r_0[{i}]"][k] for i in (1, 2, 3)], atol=1e-9)


def test_scene_geometry(callisto_log):
    _, res, _, msgs, _ = callisto_log
    scenes = [(m.log_time, json.loads(m.data)) for _, ch, m in msgs if ch.topic == "/scene"]
    lt, first = scenes[0]
    assert lt == 0
    ents = {e["id"]: e for e in first["entities"]}
    assert set(ents) == {"body", "engine", "tank[1]", "tank[1].pendulum1", "tank[2]", "tank[2].pendulum1"}
    body = ents["body"]["cylinders"][0]
    assert ents["body"]["frame_id"] == "body"
    nozzle = ents["engine"]["cylinders"][0]      # a cone hanging from the gimbal point
    assert nozzle["pose"]["position"]["z"] < 0 and nozzle["top_scale"] == 0.0
    assert body["size"] == {"x": 1.1, "y": 1.1, "z": 13.0}
    assert body["pose"]["position"]["z"] == pytest.approx(6.5)
    from vlvl.vehicles.callisto import CALLISTO_TANKS
    for k, name in ((1, "LOX"), (2, "LH2")):
        cyl = ents[f"tank[{k}]"]["cylinders"][0]
        assert cyl["size"]["z"] == pytest.approx(CALLISTO_TANKS[name]["length"], rel=1e-9)
        assert cyl["size"]["x"] == pytest.approx(2 * CALLISTO_TANKS[name]["radius"])
    # the heavier LOX pendulum gets the bigger sphere
    d1 = ents["tank[1].pendulum1"]["spheres"][0]["size"]["x"]
    d2 = ents["tank[2].pendulum1"]["spheres"][0]["size"]["x"]
    assert res["tanksAssembly.tank[1].pendulum1.m"][0] > res["tanksAssembly.tank[2].pendulum1.m"][0]
    assert d1 > d2 > 0
    # resent only when the geometry changes
    geoms = [tuple(e["spheres"][0]["size"]["x"] for e in s["entities"] if e["spheres"]) for _, s in scenes]
    assert all(a != b for a, b in zip(geoms, geoms[1:]))


def test_non_vehicle_results_have_no_foxglove_channels(tmp_path):
    from vlvl.apps.demos import Oscillator
    res = vl.compile(Oscillator()).simulate(t_end=0.1, dt_out=0.05)
    path = res.to_mcap(tmp_path / "osc.mcap")
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        topics = {ch.topic for ch in reader.get_summary().channels.values()}
        meta = {m.name for m in reader.iter_metadata()}
    assert "/tf" not in topics and "/scene" not in topics and "foxglove" not in meta


def test_callisto_slosh_scenario_log(tmp_path):
    """The vehicle inside the closed-loop scenario (prefix ``vehicle.``) gets the same frame tree."""
    from vlvl.apps.scenarios import get_scenario
    sc = get_scenario("callisto-slosh")
    model = vl.compile(sc.build())
    res = model.simulate(t_end=0.3, dt_out=0.1, inputs=sc.inputs)
    path = res.to_mcap(tmp_path / "slosh.mcap", model=model)
    v_tf = _validator(_vendored("FrameTransform"))
    v_sc = _validator(_vendored("SceneUpdate"))
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        msgs = [(ch.topic, m.log_time, json.loads(m.data))
                for _, ch, m in reader.iter_messages(topics=["/tf", "/scene"])]
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    assert meta["foxglove"]["vehicle_prefix"] == "vehicle."
    for topic, _, d in msgs:
        (v_tf if topic == "/tf" else v_sc).validate(d)
    body = [d for topic, _, d in msgs if topic == "/tf" and d["child_frame_id"] == "body"]
    assert len(body) == len(res.t)
    for k, d in enumerate(body):
        np.testing.assert_allclose([d["translation"][c] for c in "xyz"],
                                   [res[f"vehicle.body.r_0[{i}]"][k] for i in (1, 2, 3)], rtol=0, atol=1e-12)
    assert sum(topic == "/scene" for topic, _, _ in msgs) >= 1
