"""Hybrid behaviour: zero crossings in both directions, when/reinit, pre, latches, time events, Zeno."""
import numpy as np
import pytest

import vlvl as vl

from .models import BouncingMass, bounce_times


def test_bouncing_mass_event_times_closed_form():
    model = vl.compile(BouncingMass())
    res = model.simulate(t_end=3.0, dt_out=0.01)
    impacts = [t for t, desc in res.events if "when fired" in desc]
    expected = bounce_times(len(impacts))
    assert len(impacts) == 6            # impacts before t = 3 s: 0.45, 1.17, 1.75, 2.21, 2.58, 2.88
    assert np.max(np.abs(np.array(impacts) - expected)) < 1e-8
    # each impact appears as two rows (left and right limit) with v+ = -e v-
    k = int(np.flatnonzero(res.t == impacts[0])[0])
    assert res.t[k + 1] == res.t[k]
    assert res["v"][k + 1] == pytest.approx(-0.8 * res["v"][k], rel=1e-12)
    assert res["v"][k] == pytest.approx(-9.81 * expected[0], rel=1e-7)
    # between impacts the flight is ballistic: max height after first bounce = e^2 h0
    mask = (res.t > impacts[0]) & (res.t < impacts[1])
    assert np.max(res["h"][mask]) == pytest.approx(0.64, abs=2e-4)   # grid sampling of the apex


def test_restitution_is_tunable_without_recompiling():
    model = vl.compile(BouncingMass())
    model.simulate(t_end=1.0, dt_out=0.01)
    before = dict(model.build_counts)
    res = model.simulate(t_end=1.3, dt_out=0.01, params={"e": 0.5})
    impacts = [t for t, d in res.events if "when fired" in d]
    assert np.max(np.abs(np.array(impacts) - bounce_times(len(impacts), e=0.5))) < 1e-8
    # nothing recompiled; IDAS integrators are cached per power-of-two chunk length, and the
    # other horizon may use a length the first run did not
    after = dict(model.build_counts)
    assert after.pop("integrators") >= before.pop("integrators")
    assert after == before and set(after) >= {"dae_functions", "zsolvers"}


def test_zeno_is_reported_with_partial_result():
    model = vl.compile(BouncingMass())
    with pytest.raises(vl.ZenoError) as info:
        model.simulate(t_end=6.0, dt_out=0.01)
    t_zeno = np.sqrt(2 / 9.81) * (1 + 0.8) / (1 - 0.8)
    err = info.value
    assert t_zeno - 0.01 < err.time < t_zeno
    assert "chattering" in str(err)
    predicted = float(str(err).split("accumulate towards t = ")[1].split(" s")[0])
    assert predicted == pytest.approx(t_zeno, abs=1e-4)
    assert err.result is not None and err.result.t[-1] <= err.time + 1e-12
    assert err.result.stats["partial"] is True


class Parabola(vl.Component):
    """x(t) = x0 + v0 t - t^2; counts up- and down-crossings of x = 0."""

    x = vl.Variable(-0.2925, fixed=True)
    v = vl.Variable(1.1, fixed=True)
    n_up = vl.Integer(0)
    n_down = vl.Integer(0)
    t_up = vl.Variable(-1.0, discrete=True)
    t_down = vl.Variable(-1.0, discrete=True)

    def equations(self):
        self.eq(self.der(self.x), self.v)
        self.eq(self.der(self.v), -2.0)
        self.when(self.x > 0, self.assign(self.n_up, self.pre(self.n_up) + 1), self.assign(self.t_up, self.time))
        self.when(self.x < 0, self.assign(self.n_down, self.pre(self.n_down) + 1),
                  self.assign(self.t_down, self.time))


def test_two_crossings_within_one_output_interval():
    # x > 0 only on (0.45, 0.65): both crossings lie inside the output interval [0.4, 0.8]
    model = vl.compile(Parabola())
    res = model.simulate(t_end=1.2, dt_out=0.4, detect_dt=0.4)
    assert res.final("n_up") == 1 and res.final("n_down") == 1
    assert res.final("t_up") == pytest.approx(0.45, abs=1e-9)
    assert res.final("t_down") == pytest.approx(0.65, abs=1e-9)


class Oscillator(vl.Component):
    """Harmonic oscillator x = sin(w t); counts crossings of x = 0.5 in both directions."""

    w = vl.Parameter(2 * np.pi)
    x = vl.Variable(0.0, fixed=True)
    v = vl.Variable(2 * np.pi, fixed=True)
    n_up = vl.Integer(0)
    n_down = vl.Integer(0)
    last = vl.Variable(0.0, discrete=True)

    def equations(self):
        self.eq(self.der(self.x), self.v)
        self.eq(self.der(self.v), -self.w ** 2 * self.x)
        self.when(self.x > 0.5, self.assign(self.n_up, self.pre(self.n_up) + 1), self.assign(self.last, self.time))
        self.when(self.x < 0.5, self.assign(self.n_down, self.pre(self.n_down) + 1),
                  self.assign(self.last, self.time))


def test_crossings_in_both_directions():
    model = vl.compile(Oscillator())
    res = model.simulate(t_end=3.0, dt_out=0.05)
    # sin(2 pi t) = 0.5 at t = 1/12 + k and 5/12 + k
    ups = np.array([t for t, d in res.events if "x > 0.5" in d and "n_up" not in d and "true" in d])
    fired = [(t, d) for t, d in res.events if "when fired" in d]
    times = np.array([t for t, _ in fired])
    expected = np.sort(np.concatenate([np.arange(3) + 1 / 12, np.arange(3) + 5 / 12]))
    assert res.final("n_up") == 3 and res.final("n_down") == 3
    assert np.max(np.abs(times - expected)) < 1e-6     # IDAS phase error at rtol 1e-8 over 3 periods
    assert ups.size == 0 or ups.size == 3


class Graze(vl.Component):
    """x(t) = -(t - 0.5)^2 touches zero from below at t = 0.5 without crossing."""

    x = vl.Variable(-0.25, fixed=True)
    v = vl.Variable(1.0, fixed=True)
    hits = vl.Integer(0)

    def equations(self):
        self.eq(self.der(self.x), self.v)
        self.eq(self.der(self.v), -2.0)
        self.when(self.x > 1e-9, self.assign(self.hits, self.pre(self.hits) + 1))


def test_grazing_contact_does_not_fire_or_fail():
    model = vl.compile(Graze())
    res = model.simulate(t_end=1.0, dt_out=0.01)
    assert res.final("hits") == 0
    assert np.max(np.abs(res["x"] + (res.t - 0.5) ** 2)) < 1e-9


class GrazeCeiling(vl.Component):
    """A ball that just reaches a ceiling at h = 1 bounces off it; one that misses it by 1 mm does not."""

    top = vl.Parameter(1.0)
    h = vl.Variable(0.0, fixed=True)
    v = vl.Variable(np.sqrt(2 * 9.81), fixed=True)

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -9.81)
        self.when(self.h > self.top, self.reinit(self.v, -0.5 * self.pre(self.v)))


def test_grazing_ceiling():
    model = vl.compile(GrazeCeiling())
    v0, g = np.sqrt(2 * 9.81), 9.81
    # missing the ceiling by 1 mm: no event, ballistic flight
    res = model.simulate(t_end=0.9, dt_out=0.01, params={"top": 1.001})
    assert not res.events
    assert np.max(np.abs(res["h"] - (v0 * res.t - 0.5 * g * res.t ** 2))) < 1e-8
    # reaching 1 um above the ceiling for 0.9 ms (far less than the 9 ms detection grid): the bounce
    # is found, at the crossing time, with the restitution applied
    res = model.simulate(t_end=0.9, dt_out=0.01, params={"top": 1.0 - 1e-6})
    assert len(res.events) >= 1
    te = res.events[0][0]
    t_cross = (v0 - np.sqrt(v0 ** 2 - 2 * g * (1.0 - 1e-6))) / g
    assert te == pytest.approx(t_cross, abs=1e-7)
    k = int(np.flatnonzero(res.t == te)[0])
    assert res["v"][k + 1] == pytest.approx(-0.5 * res["v"][k], rel=1e-9)
    assert res["v"][k] == pytest.approx(np.sqrt(2 * g * 1e-6), rel=1e-3)


class LatchModel(vl.Component):
    """Boolean latch: y becomes true at the first rising edge of u and stays true (like deployCmd)."""

    u = vl.BooleanInput()
    y = vl.BooleanOutput()
    t_set = vl.Variable(-1.0, discrete=True)

    def equations(self):
        self.when(self.u, self.assign(self.y, True), self.assign(self.t_set, self.time))


def test_boolean_latch_with_callable_input():
    model = vl.compile(LatchModel())
    pulse = lambda t: 0.1 < t < 0.3   # noqa: E731
    res = model.simulate(t_end=1.0, dt_out=0.05, inputs={"u": pulse})
    assert res.final("t_set") == pytest.approx(0.1, abs=1e-11)   # located by bisection
    assert res.at("y", 0.05) == 0.0
    assert res.at("y", 0.2) == 1.0 and res.final("y") == 1.0    # stays true after u drops
    assert res.at("u", 0.5) == 0.0


class DelayedDeploy(vl.Component):
    """y rises delay seconds after u rose (fixed on-delay of a deployment command)."""

    delay = vl.Parameter(0.1, unit="s")
    u = vl.BooleanInput()
    y = vl.BooleanOutput()
    t_on = vl.Variable(1e30, discrete=True, unit="s")

    def equations(self):
        self.when(self.u, self.assign(self.t_on, self.time))
        self.eq(self.y, self.time >= self.t_on + self.delay)


def test_fixed_delay_time_event():
    model = vl.compile(DelayedDeploy())
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": lambda t: t >= 0.237})
    rise = [t for t, d in res.events if "becomes true" in d and "t_on" in d]
    k = np.flatnonzero(np.diff(res["y"]) > 0)
    assert len(k) == 1
    assert res.t[k[0] + 1] == pytest.approx(0.337, abs=2e-12)     # time event: exact to the relation hysteresis
    assert rise == [] or rise[0] == pytest.approx(0.337, abs=1e-9)


class TableDriven(vl.Component):
    """x' = u with u a (t, values) table: breakpoints are time events."""

    u = vl.RealInput()
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), self.u)


def test_table_input_integrates_exactly():
    model = vl.compile(TableDriven())
    table = ([0.0, 0.33, 0.33, 1.0], [0.0, 0.0, 2.0, 2.0])   # a step at 0.33, off the output grid
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": table})
    assert res.final("x") == pytest.approx(2.0 * 0.67, abs=1e-8)
    ramp = model.simulate(t_end=1.0, dt_out=0.1, inputs={"u": ([0.0, 1.0], [0.0, 3.0])})
    assert ramp.final("x") == pytest.approx(1.5, abs=1e-7)
    f = model.simulate(t_end=1.0, dt_out=0.001, inputs={"u": lambda t: np.cos(t)})
    assert f.final("x") == pytest.approx(np.sin(1.0), abs=1e-6)   # callables: linear between samples


def test_missing_and_unknown_inputs_are_errors():
    model = vl.compile(TableDriven())
    with pytest.raises(vl.VlvlError, match="input 'u' is not given"):
        model.simulate(t_end=1.0, strict_inputs=True)
    with pytest.raises(vl.VlvlError, match="unknown input"):
        model.simulate(t_end=1.0, inputs={"u": 1.0, "w": 2.0})


class Relay(vl.Component):
    """x' = -sign(x) style relay with abs(): a kink handled as an event."""

    x = vl.Variable(1.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), -1.0 + 0.5 * vl.ca.fabs(self.x - 0.5) * 0 + 0.0 * self.x
                if False else -vl.ca.fmin(vl.ca.fabs(self.x), 1.0) - 0.5)


def test_kinks_become_events():
    model = vl.compile(Relay())
    assert model.reduced is not None and len(model.relation_info) == 2   # abs and min
    res = model.simulate(t_end=2.0, dt_out=0.1)
    # x' = -|x| - 0.5 on x>0 (|x|<=1): x = 1.5 e^-t - 0.5 until x = 0 at t = ln 3; then x' = x - 0.5
    t0 = np.log(3.0)
    assert any(abs(t - t0) < 1e-7 for t, _ in res.events)
    tt = res.t[res.t > t0 + 1e-6]
    assert np.max(np.abs(res["x"][res.t > t0 + 1e-6] - (0.5 - 0.5 * np.exp(tt - t0)))) < 1e-7
