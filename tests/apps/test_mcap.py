"""MCAP logs: channels per bus group, JSON schemas, time stamps, metadata, CRC and index checks."""
import json

import numpy as np
import pytest
from mcap.reader import NonSeekingReader, make_reader

import vlvl as vl
from vlvl.apps.demos import BouncingMass, Oscillator
from vlvl.apps.mcap_log import group_names, split_name, write_mcap
from vlvl.core.result import Result


@pytest.fixture(scope="module")
def oscillator():
    model = vl.compile(Oscillator())
    return model, model.simulate(t_end=1.0, dt_out=0.01)


@pytest.fixture(scope="module")
def bouncing():
    model = vl.compile(BouncingMass())
    return model, model.simulate(t_end=1.5, dt_out=0.01)


def read(path):
    with open(path, "rb") as fh:
        reader = make_reader(fh, validate_crcs=True)
        summary = reader.get_summary()
        msgs = [(sc, ch, m) for sc, ch, m in reader.iter_messages()]
        meta = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return summary, msgs, meta


@pytest.mark.parametrize("name, expected", [
    ("mass.s", ("mass", "s")),
    ("mass.flange_a.f", ("mass", "flange_a.f")),
    ("h", ("model", "h")),
    ("der(h)", ("model", "der(h)")),
    ("der(mass.s)", ("mass", "der(s)")),
    ("der(der(mass.s))", ("mass", "der(der(s))")),
    ("tanks.tank[1].pendulum1.theta[1]", ("tanks", "tank[1].pendulum1.theta[1]")),
    ("leg[2].lambda", ("leg[2]", "lambda")),
    ("body.r_0[3]", ("body", "r_0[3]")),
])
def test_split_name(name, expected):
    assert split_name(name) == expected


def test_groups_keep_recording_order():
    g = group_names(["b.x", "a.y", "z", "b.w"])
    assert list(g) == ["b", "a", "model"]
    assert g["b"] == [("x", "b.x"), ("w", "b.w")]


def test_channels_schemas_and_messages(oscillator, tmp_path):
    model, res = oscillator
    path = write_mcap(res, tmp_path / "osc.mcap", model=model)
    assert str(path).endswith("osc.mcap")
    summary, msgs, meta = read(path)
    topics = {ch.topic for ch in summary.channels.values()}
    assert topics == {"/fixed", "/spring", "/damper", "/mass"}
    assert len(msgs) == len(res.t) * len(topics)
    groups = group_names(res.names())
    for ch in summary.channels.values():
        assert ch.message_encoding == "json"
        schema = summary.schemas[ch.schema_id]
        assert schema.encoding == "jsonschema"
        js = json.loads(schema.data)
        assert js["type"] == "object"
        assert list(js["properties"]) == [p for p, _ in groups[ch.topic[1:]]]
        assert all(p["type"] == "number" for p in js["properties"].values())
    assert "unit m" in json.loads(summary.schemas[[c for c in summary.channels.values()
                                                   if c.topic == "/mass"][0].schema_id].data)[
        "properties"]["s"]["description"]
    # values and time stamps
    mass = [(m.log_time, json.loads(m.data)) for _, ch, m in msgs if ch.topic == "/mass"]
    assert [t for t, _ in mass] == [int(round(t * 1e9)) for t in res.t]
    np.testing.assert_array_equal([d["s"] for _, d in mass], res["mass.s"])
    np.testing.assert_array_equal([d["der(s)"] for _, d in mass], res["der(mass.s)"])
    assert mass[-1][0] == 1_000_000_000
    # summary and index
    assert summary.chunk_indexes and summary.statistics.message_count == len(msgs)
    assert summary.statistics.message_start_time == 0
    assert summary.statistics.channel_count == 4


def test_whole_file_crcs(oscillator, tmp_path):
    _, res = oscillator
    path = res.to_mcap(tmp_path / "osc.mcap")    # Result.to_mcap -> write_mcap
    with open(path, "rb") as fh:
        records = list(NonSeekingReader(fh, validate_crcs=True).iter_messages())
    assert len(records) == 4 * len(res.t)


def test_event_rows_keep_both_limits(bouncing, tmp_path):
    model, res = bouncing
    assert res.events
    path = write_mcap(res, tmp_path / "b.mcap", model=model)
    summary, msgs, meta = read(path)
    assert {ch.topic for ch in summary.channels.values()} == {"/model"}
    assert len(msgs) == len(res.t)
    stamp = int(round(res.events[0][0] * 1e9))
    at_event = [json.loads(m.data) for _, _, m in msgs if m.log_time == stamp]
    # both limits of the impact (plus the relation reset ~1e-10 s later, same nanosecond)
    assert len(at_event) == int(np.sum(np.round(res.t * 1e9).astype(np.int64) == stamp)) >= 2
    assert at_event[0]["v"] < 0 < at_event[1]["v"]          # left limit, then right limit
    assert at_event[1]["v"] == pytest.approx(-0.8 * at_event[0]["v"])
    seq = [m.sequence for _, _, m in msgs]
    assert seq == sorted(seq)


def test_metadata_records(bouncing, tmp_path):
    model, res = bouncing
    path = write_mcap(res, tmp_path / "b.mcap", model=model,
                      metadata={"scenario": "bouncing-mass", "variants": {"ground": "rigid"}})
    _, _, meta = read(path)
    run = meta["run"]
    assert run["model"] == "BouncingMass" and run["vlvl_version"] == vl.__version__
    assert run["scenario"] == "bouncing-mass" and run["states"].startswith("h")
    assert meta["variants"] == {"ground": "rigid"}
    assert meta["parameters"] == {"e": "0.8", "g": "9.81"}
    assert int(meta["solver_stats"]["events"]) == res.stats["events"]
    assert float(meta["solver_stats"]["wall_time"]) == res.stats["wall_time"]
    assert len(meta["events"]) == len(res.events)


def test_non_finite_values_are_null_and_negative_time_is_shifted(tmp_path):
    res = Result("Toy", [-1.0, 0.0, 1.0], ["x", "a.y"], [[1.0, np.nan], [2.0, np.inf], [3.0, 0.5]], [],
                 {"partial": True})
    summary, msgs, meta = read(write_mcap(res, tmp_path / "toy.mcap"))
    a = [json.loads(m.data) for _, ch, m in msgs if ch.topic == "/a"]
    assert a == [{"y": None}, {"y": None}, {"y": 0.5}]
    assert [m.log_time for _, ch, m in msgs if ch.topic == "/model"] == [0, 1_000_000_000, 2_000_000_000]
    assert meta["run"]["log_time_offset_ns"] == "1000000000"
    assert meta["run"]["partial"] == "True"


def test_empty_result(tmp_path):
    res = Result("Empty", [], ["x"], np.zeros((0, 1)), [], {})
    summary, msgs, meta = read(write_mcap(res, tmp_path / "e.mcap"))
    assert msgs == [] and meta["run"]["rows"] == "0"
