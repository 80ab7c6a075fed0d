"""The IDAS option sets a failed call falls back to (``Simulation._call_robust``): tried in order, the
set that worked moved first and kept on the model for later runs, and after the first set the sets
that failed fewest calls of the model tried first (a set that failed before is the least likely to
work on this restart; some crawl instead of failing fast).

The failures are injected: a wrapper around ``Simulation._call`` raises for chosen option sets and
records every set tried, the real IDAS call runs for the others, so the run's physics is checked too.
"""
import numpy as np
import vlvl as vl
from vlvl.core.simulator import Simulation

from .models import BouncingMass, bounce_times


class _Injector:
    """Fails ``Simulation._call`` while ``rule(call_index, t, opts)`` is true; records the tries."""

    def __init__(self, rule):
        self.rule = rule
        self.tries = []           # (call index, t, opts) for every try
        self.call = -1            # index of the robust call (one per _call_robust)

    def install(self, monkeypatch):
        real = Simulation._call
        robust = Simulation._call_robust
        inj = self

        def call(sim, t, w, d, pts, opts=None):
            inj.tries.append((inj.call, float(t), dict(opts)))
            if inj.rule(inj.call, float(t), dict(opts)):
                raise RuntimeError("injected: IDA_CONV_FAIL")
            return real(sim, t, w, d, pts, opts)

        def call_robust(sim, t, w, d, pts):
            inj.call += 1
            return robust(sim, t, w, d, pts)

        monkeypatch.setattr(Simulation, "_call", call)
        monkeypatch.setattr(Simulation, "_call_robust", call_robust)

    def sets_tried(self, k):
        return [o for c, _, o in self.tries if c == k]


def _kind(o):
    """A short name of an option set: primary, h=<ic horizon>, no_ic, no_ic+sup, sup."""
    sup = o.get("suppress_algebraic", False)
    if not o.get("calc_ic"):
        return "no_ic+sup" if sup else "no_ic"
    if sup:
        return "sup"
    return f"h={o['ic_horizon']:g}" if "ic_horizon" in o else "primary"


ORDER = ["primary", "h=1", "h=0.001", "no_ic", "no_ic+sup", "sup"]


def test_a_failed_call_tries_the_fallbacks_in_order_and_the_set_that_worked_goes_first(monkeypatch):
    model = vl.compile(BouncingMass(), name="fallback_order")
    # the first call fails on every set but the last (CalcIC, algebraic unknowns out of the error test)
    inj = _Injector(lambda k, t, o: k == 0 and _kind(o) != "sup")
    inj.install(monkeypatch)
    res = model.simulate(t_end=2.0, dt_out=0.01)
    # primary (CalcIC, the run's horizon), CalcIC with the other horizons, without CalcIC, then the
    # sets with the algebraic unknowns out of the error test, without CalcIC first
    assert [_kind(o) for o in inj.sets_tried(0)] == ORDER
    assert res.stats["option_fallbacks"] == 5
    # every later call starts on the set that worked, and needs no fallback
    assert inj.call >= 3                                    # the bounces restart IDAS
    assert all([_kind(o) for o in inj.sets_tried(k)] == ["sup"] for k in range(1, inj.call + 1))
    # the physics is that of the set that worked: the impacts at the analytic instants
    t_ev = np.array([t for t, _ in res.events])
    np.testing.assert_allclose(t_ev[:3], bounce_times(3), atol=1e-8)
    # the order and the failure counts are kept on the model: a second run starts on that set
    inj2 = _Injector(lambda k, t, o: False)
    inj2.install(monkeypatch)
    model.simulate(t_end=0.2, dt_out=0.01)
    assert [_kind(o) for o in inj2.sets_tried(0)] == ["sup"]
    sets = [v for key, v in model._integrators.items() if key[0] == "option_sets"]
    assert len(sets) == 1 and [_kind(dict(o)) for o in sets[0].order] == ["sup"] + ORDER[:-1]
    counts = sets[0].failures
    assert sorted(_kind(dict(o)) for o in counts) == sorted(ORDER[:-1]) and set(counts.values()) == {1}


def test_after_the_first_set_the_sets_that_failed_fewest_calls_are_tried_first(monkeypatch):
    model = vl.compile(BouncingMass(), name="fallback_failures")
    late = {}

    def rule(k, t, o):
        if k == 0:                           # first call: only CalcIC with the long horizon works
            return _kind(o) != "h=1"
        if t >= 1.0 and late.setdefault("k", k) == k:
            return _kind(o) == "h=1"         # one later call: the established set fails once
        return False

    inj = _Injector(rule)
    inj.install(monkeypatch)
    res = model.simulate(t_end=2.0, dt_out=0.01)
    assert [_kind(o) for o in inj.sets_tried(0)] == ["primary", "h=1"]
    # the established set, then the next set that never failed (the short horizon) instead of the
    # primary set, which is next in the list but failed the first call
    assert [_kind(o) for o in inj.sets_tried(late["k"])] == ["h=1", "h=0.001"]
    assert [_kind(o) for o in inj.sets_tried(late["k"] + 1)] == ["h=0.001"]    # first from then on
    assert res.stats["option_fallbacks"] == 1 + 1
    t_ev = np.array([t for t, _ in res.events])
    np.testing.assert_allclose(t_ev[:3], bounce_times(3), atol=1e-8)
