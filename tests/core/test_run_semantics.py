"""Run semantics: input defaults and strict mode, dense linear tables without events, exact time
events whatever the form of the condition, non-finite values stop the run naming the variable,
IDAS's scaled time translated to model time, CSV of the output bus."""
import csv

import numpy as np
import pytest

import vlvl as vl
from vlvl.core.simulator import model_time_text


class Integrator(vl.Component):
    """x' = u, y = 2 u + x (an alias expression evaluated from the recorded rows)."""

    u = vl.RealInput()
    x = vl.Variable(0.0, fixed=True)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.der(self.x), self.u)
        self.eq(self.y, 2 * self.u + self.x)


class TwoInputs(vl.Component):
    u = vl.RealInput()
    on = vl.BooleanInput()
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), vl.ca.if_else(self.on, self.u, 1.0))


def test_inputs_take_declared_defaults_and_are_listed():
    model = vl.compile(TwoInputs())
    res = model.simulate(t_end=1.0, dt_out=0.1)
    assert sorted(res.metadata["defaulted_inputs"]) == ["on", "u"]
    assert res.final("x") == pytest.approx(1.0, abs=1e-9)        # on = false -> x' = 1
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"on": True, "u": 3.0})
    assert res.metadata["defaulted_inputs"] == []
    assert res.final("x") == pytest.approx(3.0, abs=1e-9)
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"on": True})
    assert res.metadata["defaulted_inputs"] == ["u"]
    assert res.final("x") == pytest.approx(0.0, abs=1e-12)       # u = 0 by default
    with pytest.raises(vl.VlvlError, match="input 'u' is not given"):
        model.simulate(t_end=1.0, inputs={"on": True}, strict_inputs=True)


def test_dense_linear_table_is_read_inside_the_dae_without_events_or_restarts():
    """A 3,001-row table is a linear interpolant inside the DAE: IDAS steps over its kinks under its
    own error control (a handful of calls, no restarts, nothing in res.events), and the result
    converges to the integral of the piecewise-linear table as the tolerance tightens; a short
    table still ends a chunk at each breakpoint and is integrated exactly."""
    model = vl.compile(Integrator())
    tt = np.linspace(0.0, 3.0, 3001)
    vv = np.sin(7.0 * tt) + 0.3 * np.cos(31.0 * tt)
    exact = float(np.sum(0.5 * (vv[1:] + vv[:-1]) * np.diff(tt)))   # integral of the piecewise linear table
    res = model.simulate(t_end=3.0, dt_out=0.01, inputs={"u": (tt, vv)})
    assert res.events == []                                      # kinks of a linear table are no events
    assert res.stats["input_breakpoints"] == 0 and res.stats["event_iterations"] == 0
    assert res.stats["integrator_calls"] < 30                    # not one call per breakpoint (3,000)
    # the global error of IDAS at its default tolerance (rtol 1e-6; x ~ 0.21): a callable input of
    # the same signal is off by 7.7e-6 from its analytic integral
    assert res.final("x") == pytest.approx(exact, abs=5e-5)
    tight = model.simulate(t_end=3.0, dt_out=0.01, inputs={"u": (tt, vv)}, rtol=1e-10, atol=1e-10)
    assert tight.final("x") == pytest.approx(exact, abs=1e-7)
    # every recorded row sees the table's exact value (outputs from the rows)
    for tk in (0.0, 1.2345, 2.0005, 3.0):
        k = int(np.argmin(np.abs(res.t - tk)))
        assert res["y"][k] == pytest.approx(2 * np.interp(res.t[k], tt, vv) + res["x"][k], abs=1e-12)
    # a short table: each breakpoint ends a chunk (IDAS restarts there), no event
    ts = np.linspace(0.0, 3.0, 12)
    short = model.simulate(t_end=3.0, dt_out=0.01, inputs={"u": (ts, np.cos(ts))})
    assert short.events == [] and short.stats["input_breakpoints"] == 10
    assert short.final("x") == pytest.approx(float(np.sum(0.5 * (np.cos(ts[1:]) + np.cos(ts[:-1])) * np.diff(ts))),
                                             abs=1e-6)
    # a step (repeated time) is a jump: that one stays an event
    step = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": ([0.0, 0.5, 0.5, 1.0], [0.0, 0.0, 1.0, 1.0])})
    assert [round(t, 12) for t, _ in step.events] == [0.5]
    assert step.final("x") == pytest.approx(0.5, abs=1e-9)


class Bouncer(vl.Component):
    """x' = u with a state event where x reaches 0.5 (the relation reads the state and the input)."""

    u = vl.RealInput()
    x = vl.Variable(0.0, fixed=True)
    n = vl.Variable(0, discrete=True)

    def equations(self):
        self.eq(self.der(self.x), self.u)
        self.when(self.x + 0.0 * self.u >= 0.5, self.assign(self.n, self.pre(self.n) + 1))


def test_state_event_is_located_on_a_dense_table_input():
    model = vl.compile(Bouncer())
    tt = np.linspace(0.0, 2.0, 2001)
    vv = 0.5 + 0.5 * tt                                          # x = t/2 + t^2/4 reaches 0.5 at sqrt(3) - 1
    res = model.simulate(t_end=2.0, dt_out=0.01, inputs={"u": (tt, vv)}, rtol=1e-10, atol=1e-10)
    assert res.stats["input_breakpoints"] == 0
    times = [t for t, d in res.events if "n" in d]
    assert len(times) >= 1 and times[0] == pytest.approx(np.sqrt(3.0) - 1.0, abs=1e-8)
    assert res.final("n") == 1


class Sampler(vl.Component):
    """Counts instants k/f: the condition written two ways (divided, multiplied)."""

    f = vl.Parameter(3.0, unit="Hz")
    n_div = vl.Variable(0, discrete=True)
    n_mul = vl.Variable(0, discrete=True)
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), 1.0)
        self.when(self.time >= (self.pre(self.n_div) + 1) / self.f, self.assign(self.n_div, self.pre(self.n_div) + 1))
        self.when(self.time * self.f >= self.pre(self.n_mul) + 1,
                  self.assign(self.n_mul, self.pre(self.n_mul) + 1))


def test_time_events_are_exact_whatever_the_form_of_the_condition():
    model = vl.compile(Sampler())
    res = model.simulate(t_end=2.0, dt_out=0.1)
    t_div = sorted({t for t, d in res.events if "n_div" in d})
    t_mul = sorted({t for t, d in res.events if "n_mul" in d})
    f = 3.0
    assert len(t_div) == 5 and len(t_mul) == 5                  # k = 6 falls on t_end: the run ends before it
    for k, (a, b) in enumerate(zip(t_div, t_mul), start=1):
        assert a == k / f                                        # fl(k/f): the first float where it holds
        assert b * f >= k and np.nextafter(b, -np.inf) * f < k   # the first float where t*f >= k
        assert abs(a - b) <= 2 * np.spacing(a)
    # the counter steps exactly at the instant: left limit k-1, right limit k
    n = res["n_div"]
    k1 = int(np.flatnonzero(res.t == 1.0 / f)[0])
    assert n[k1] == 0 and n[k1 + 1] == 1


class RootOfShrinking(vl.Component):
    """x' = -1 from 1; z = sqrt(x) is an alias that becomes NaN once x < 0 (at t = 1)."""

    x = vl.Variable(1.0, fixed=True)
    z = vl.RealOutput()

    def equations(self):
        self.eq(self.der(self.x), -1.0)
        self.eq(self.z, vl.ca.sqrt(self.x))


def test_nan_in_an_output_stops_the_run_naming_it():
    model = vl.compile(RootOfShrinking())
    with pytest.raises(vl.SimulationError) as ei:
        model.simulate(t_end=2.0, dt_out=0.01)
    err = ei.value
    assert "z" in str(err) and "not finite" in str(err)
    assert 1.0 < err.time <= 1.011
    part = err.result
    assert part.stats["partial"] is True
    assert part.t[-1] < err.time and np.all(np.isfinite(part["z"]))
    assert part.t[-1] == pytest.approx(1.0, abs=1e-12)             # the last finite row
    assert part["x"][-1] == pytest.approx(0.0, abs=1e-9)
    assert part["z"][-1] == pytest.approx(np.sqrt(part["x"][-1]), rel=1e-12)


def test_idas_scaled_time_is_translated_to_model_time():
    grid = [3.0, 3.5, 4.0]                # a call from 3 s over two intervals of 0.5 s
    txt = "IDASolve returned IDA_ERR_FAIL. At t = 0.803428 and h = 4.97967e-11, the error test failed"
    out = model_time_text(txt, grid)
    assert "t = 3.401714 s" in out and "h = 2.49e-11 s" in out and "0.803428" not in out
    assert "t = 3.75 s" in model_time_text("At t = 1.5 and h = 1e-3", grid)


class WithBus(vl.Component):
    x = vl.Variable(0.0, fixed=True)
    src = vl.RealOutput()

    def __init__(self, **kw):
        super().__init__(**kw)
        self.bus = Integrator()
        self.connect(self.src, self.bus.u)

    def equations(self):
        self.eq(self.der(self.x), 1.0)
        self.eq(self.src, self.x)


def test_to_csv_writes_the_output_bus_by_default(tmp_path):
    res = vl.compile(WithBus()).simulate(t_end=1.0, dt_out=0.25)
    path = res.to_csv(tmp_path / "bus.csv")
    with open(path) as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    assert header[0] == "time" and "bus.y" in header and "x" not in header
    assert all(h == "time" or h.startswith("bus.") for h in header)
    assert len(rows) == len(res.t) + 1
    k = header.index("bus.y")
    assert float(rows[-1][k]) == pytest.approx(res.final("bus.y"), abs=0)
    full = res.to_csv(tmp_path / "more.csv", names=["x", "bus.x"])
    with open(full) as fh:
        assert next(csv.reader(fh)) == ["time", "x", "bus.x"]


def test_result_with_lazy_columns_pickles_with_its_values():
    import pickle
    model = vl.compile(Integrator())
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": lambda t: 3.0 * t})
    back = pickle.loads(pickle.dumps(res))
    assert back.names() == res.names()
    np.testing.assert_array_equal(back["y"], res["y"])
    assert back["y"][-1] == pytest.approx(2 * 3.0 + 1.5, abs=1e-6)     # y = 2 u + x, x = 1.5 t^2
