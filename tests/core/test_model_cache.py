"""The on-disk model cache (vlvl.core.model_cache) and the batched SX pickling under it.

A cache hit must give the very model a fresh compile gives (same runs, bit for bit), any change of
the content a different key, and a damaged or unwritable cache never a failed compile."""
import os
import pickle

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.core import model_cache, serialization

from .models import BouncingMass, CartesianPendulum, MassSpringDamper, bounce_times, msd_solution


@pytest.fixture
def cache(tmp_path, monkeypatch):
    """A private cache directory, the cache on."""
    monkeypatch.setenv("VLVL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("VLVL_MODEL_CACHE", "1")
    monkeypatch.delenv("VLVL_MODEL_CACHE_MB", raising=False)
    return tmp_path / "cache" / "models"


def _entries(directory):
    return sorted(directory.glob("*.vlvlmodel")) if directory.exists() else []


def test_batched_pickle_keeps_one_shared_set_of_named_symbols():
    x, y = ca.SX.sym("x"), ca.SX.sym("y", 2)
    q = ca.SX.sym("q", 2, 2)
    obj = {"x": x, "e": ca.sin(x) * y + 2.5, "m": q @ y, "const": ca.SX(3.0), "empty": ca.SX(0, 1),
           "f": ca.Function("f", [x], [x ** 2]), "n": [1, "a", 2.0]}
    back = serialization.loads(serialization.dumps(obj))
    assert back["n"] == [1, "a", 2.0] and float(back["f"](3.0)) == 9.0
    assert back["x"].name() == "x" and back["m"].shape == (2, 1) and back["empty"].shape == (0, 1)
    assert float(ca.evalf(back["const"])) == 3.0
    # the expressions depend on the unpickled symbols themselves, and evaluate as the originals
    assert ca.depends_on(back["e"], back["x"])
    sym = {s.name(): s for s in ca.symvar(ca.veccat(back["e"], back["m"]))}
    f0 = ca.Function("f0", [x, y, q], [obj["e"], obj["m"]])
    f1 = ca.Function("f1", [sym["x"], ca.vertcat(sym["y_0"], sym["y_1"]),
                            ca.reshape(ca.vertcat(*[sym[f"q_{k}"] for k in range(4)]), 2, 2)],
                     [back["e"], back["m"]])
    args = [0.7, np.array([1.5, -2.0]), np.array([[1.0, 2.0], [3.0, 4.0]])]
    for a, b in zip(f0(*args), f1(*args)):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_pickled_model_runs_bit_for_bit_like_the_original():
    model = vl.compile(BouncingMass(), cache=False)
    back = pickle.loads(pickle.dumps(model))
    r0 = model.simulate(t_end=2.0, dt_out=0.01)
    r1 = back.simulate(t_end=2.0, dt_out=0.01)
    np.testing.assert_array_equal(r0["h"], r1["h"])
    assert r0.events == r1.events
    # the unknowns' symbols are the ones the residual uses (one shared set): same Jacobian pattern
    def pattern(m):
        return ca.jacobian(m._res_expr, m.layout.W).sparsity()
    assert pattern(back).nnz() > 0 and pattern(back) == pattern(model)


def test_second_compile_loads_the_model_and_runs_identically(cache):
    m1 = vl.compile(MassSpringDamper())
    t1 = m1.compile_timings()
    assert t1["cache_hit"] is False and t1["cache_stored"] is True
    assert len(_entries(cache)) == 1
    m2 = vl.compile(MassSpringDamper(), name="again")
    t2 = m2.compile_timings()
    assert t2["cache_hit"] is True and "alias" not in t2       # the stages after flatten did not run
    assert m2.name == "again" and m1.name != "again"
    assert "loaded from the model cache" in m2.summary()
    r1 = m1.simulate(t_end=1.0, dt_out=0.01)
    r2 = m2.simulate(t_end=1.0, dt_out=0.01)
    np.testing.assert_array_equal(r1["mass.s"], r2["mass.s"])
    np.testing.assert_allclose(r2["mass.s"], msd_solution(r2.t), atol=1e-6)
    assert m2.states() == m1.states() and m2.parameters() == m1.parameters()
    # tunable parameters still work on the loaded model
    r3 = m2.simulate(t_end=1.0, dt_out=0.01, params={"spring.c": 50.0})
    np.testing.assert_allclose(r3["mass.s"], msd_solution(r3.t, c=50.0), atol=1e-6)


def test_loaded_model_with_events_and_index_reduction(cache):
    m1 = vl.compile(BouncingMass())
    m2 = vl.compile(BouncingMass())
    assert m2.compile_timings()["cache_hit"]
    r1, r2 = m1.simulate(t_end=3.0, dt_out=0.01), m2.simulate(t_end=3.0, dt_out=0.01)
    np.testing.assert_array_equal(r1["h"], r2["h"])
    impacts = [t for t, desc in r2.events if "when fired" in desc]
    assert len(impacts) == 6
    assert np.max(np.abs(np.array(impacts) - bounce_times(6))) < 1e-8
    # an index-3 pendulum: the loaded model keeps its index reduction and constraint
    p1 = vl.compile(CartesianPendulum())
    p2 = vl.compile(CartesianPendulum())
    assert p2.compile_timings()["cache_hit"]
    r1, r2 = p1.simulate(t_end=2.0, dt_out=0.01), p2.simulate(t_end=2.0, dt_out=0.01)
    np.testing.assert_array_equal(r1["x"], r2["x"])
    np.testing.assert_allclose(r2["x"] ** 2 + r2["y"] ** 2, 1.0, atol=1e-6)


def test_any_change_of_content_or_options_is_another_key(cache):
    from vlvl.core.flatten import flatten
    base = model_cache.key(flatten(MassSpringDamper()), tearing=False)
    assert base == model_cache.key(flatten(MassSpringDamper()), tearing=False)
    assert base != model_cache.key(flatten(MassSpringDamper()), tearing=True)
    assert base != model_cache.key(flatten(MassSpringDamper(c=100.0 * (1 + 1e-15))), tearing=False)
    assert base != model_cache.key(flatten(MassSpringDamper(s0=0.1000001)), tearing=False)
    flat = flatten(MassSpringDamper())
    flat.variables[0].unit = "mm"
    assert base != model_cache.key(flat, tearing=False)
    flat = flatten(MassSpringDamper())
    flat.equations[-1].description = "another text"
    assert base != model_cache.key(flat, tearing=False)
    # a changed parameter value compiles anew and gives its own physics
    vl.compile(MassSpringDamper())
    m = vl.compile(MassSpringDamper(m=4.0))
    assert not m.compile_timings()["cache_hit"]
    r = m.simulate(t_end=1.0, dt_out=0.01)
    np.testing.assert_allclose(r["mass.s"], msd_solution(r.t, m=4.0), atol=1e-6)


def test_cache_off_by_option_or_environment(cache, monkeypatch):
    m = vl.compile(MassSpringDamper(), cache=False)
    assert not m.compile_timings()["cache_hit"] and _entries(cache) == []
    monkeypatch.setenv("VLVL_MODEL_CACHE", "0")
    vl.compile(MassSpringDamper())
    assert _entries(cache) == []
    vl.compile(MassSpringDamper(), cache=True)      # the option wins over the environment
    assert len(_entries(cache)) == 1


def test_bad_options_are_argument_errors(cache):
    from vlvl.core.errors import ArgumentError
    for kw in (dict(cache="yes"), dict(cache=1), dict(tearing="no"), dict(tearing=None)):
        with pytest.raises(ArgumentError, match=next(iter(kw))):
            vl.compile(MassSpringDamper(), **kw)


def test_damaged_entry_is_a_miss_and_is_rewritten(cache):
    vl.compile(MassSpringDamper())
    (entry,) = _entries(cache)
    entry.write_bytes(entry.read_bytes()[:1000])
    m = vl.compile(MassSpringDamper())
    assert not m.compile_timings()["cache_hit"]
    assert vl.compile(MassSpringDamper()).compile_timings()["cache_hit"]
    entry.write_bytes(b"not a pickle")
    r = vl.compile(MassSpringDamper()).simulate(t_end=0.5, dt_out=0.01)
    np.testing.assert_allclose(r["mass.s"], msd_solution(r.t), atol=1e-6)


def test_unwritable_cache_directory_never_fails_a_compile(tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    monkeypatch.setenv("VLVL_CACHE_DIR", str(blocker))
    monkeypatch.setenv("VLVL_MODEL_CACHE", "1")
    m = vl.compile(MassSpringDamper())
    assert m.compile_timings()["cache_stored"] is False
    r = m.simulate(t_end=0.5, dt_out=0.01)
    np.testing.assert_allclose(r["mass.s"], msd_solution(r.t), atol=1e-6)


def test_size_limit_removes_the_least_recently_used(cache, monkeypatch):
    vl.compile(MassSpringDamper(m=1.0))
    (first,) = _entries(cache)
    size = first.stat().st_size
    monkeypatch.setenv("VLVL_MODEL_CACHE_MB", str(2.5 * size / 1e6))    # room for two
    vl.compile(MassSpringDamper(m=2.0))
    os.utime(first, (1, 1))                 # the oldest use
    vl.compile(MassSpringDamper(m=3.0))
    left = _entries(cache)
    assert len(left) == 2 and first not in left


class _WithPresets(MassSpringDamper):
    def __init__(self, label, **kw):
        super().__init__(**kw)
        self._label = label

    def trim_presets(self):
        return {"rest": {"free": ["mass.s"], "targets": {}, "description": self._label}}


def test_trim_presets_come_from_the_component_of_this_compile(cache):
    vl.compile(_WithPresets("first"))
    m = vl.compile(_WithPresets("second"))
    assert m.compile_timings()["cache_hit"]
    assert m.trim_presets()["rest"]["description"] == "second"
