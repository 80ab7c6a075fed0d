"""Closed-form checks of the compile pipeline and IDAS simulation."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vlvl as vl

from .models import CartesianPendulum, MassSpringDamper, msd_solution


def test_mass_spring_damper_closed_form():
    model = vl.compile(MassSpringDamper())
    assert model.states() == ["mass.s", "mass.v"]
    res = model.simulate(t_end=5.0, dt_out=0.01)
    assert res.t[0] == 0.0 and res.t[-1] == pytest.approx(5.0)
    assert len(res.t) == 501
    err = np.max(np.abs(res["mass.s"] - msd_solution(res.t)))
    assert err < 1e-6
    # derived quantities are consistent: v = der(s), spring force = -c s
    assert np.max(np.abs(res["spring.f"] - 100.0 * res["mass.s"])) < 1e-6   # algebraic: Newton tolerance
    assert np.max(np.abs(res["mass.v"] - res["der(mass.s)"])) == 0.0


def test_energy_decays_monotonically_with_damping():
    model = vl.compile(MassSpringDamper())
    res = model.simulate(t_end=3.0, dt_out=0.005)
    energy = 0.5 * 2.0 * res["mass.v"] ** 2 + 0.5 * 100.0 * res["mass.s"] ** 2
    dissipated = np.concatenate([[0.0], np.cumsum(0.5 * (res["damper.f"][1:] * res["damper.v_rel"][1:]
                                                          + res["damper.f"][:-1] * res["damper.v_rel"][:-1])
                                                   * np.diff(res.t))])
    # energy balance: E(t) + dissipated(t) = E(0), trapezoidal quadrature error only
    assert np.max(np.abs(energy + dissipated - energy[0])) / energy[0] < 2e-4
    assert np.all(np.diff(energy) <= 1e-9)


def test_parameter_override_without_recompiling():
    model = vl.compile(MassSpringDamper())
    r1 = model.simulate(t_end=2.0, dt_out=0.01)
    counts = dict(model.build_counts)
    r2 = model.simulate(t_end=2.0, dt_out=0.01, params={"spring.c": 400.0, "mass.m": 1.0})
    r3 = model.simulate(t_end=2.0, dt_out=0.01, start={"mass.s": 0.2})
    assert model.build_counts == counts, "a parameter or start override rebuilt a CasADi function"
    assert np.max(np.abs(r1["mass.s"] - msd_solution(r1.t))) < 1e-6
    assert np.max(np.abs(r2["mass.s"] - msd_solution(r2.t, m=1.0, c=400.0))) < 1e-6
    assert np.max(np.abs(r3["mass.s"] - msd_solution(r3.t, s0=0.2))) < 1e-6
    assert r2.params["spring.c"] == 400.0


def test_parameter_override_errors():
    model = vl.compile(MassSpringDamper())
    with pytest.raises(vl.ParameterError, match="spring.cc"):
        model.simulate(t_end=1.0, params={"spring.cc": 1.0})
    with pytest.raises(vl.ParameterError, match="below its minimum"):
        model.simulate(t_end=1.0, params={"mass.m": -1.0})


def test_cartesian_pendulum_index3_against_minimal_coordinates():
    model = vl.compile(CartesianPendulum())
    assert model.reduced.n_differentiated == 2          # the constraint, differentiated twice
    assert len(model.states()) == 2
    res = model.simulate(t_end=10.0, dt_out=0.01)
    theta = np.arctan2(res["x"], -res["y"])
    ref = solve_ivp(lambda t, y: [y[1], -9.81 * np.sin(y[0])], [0, 10], [1.0, 0.0], t_eval=res.t,
                    rtol=1e-12, atol=1e-12, method="DOP853")
    assert np.max(np.abs(theta - ref.y[0])) < 1e-5
    assert np.max(np.abs(res["x"] ** 2 + res["y"] ** 2 - 1.0)) < 1e-8
    # velocity-level constraint as well
    assert np.max(np.abs(res["x"] * res["vx"] + res["y"] * res["vy"])) < 1e-8
    # energy of the undamped pendulum is conserved
    energy = 0.5 * (res["vx"] ** 2 + res["vy"] ** 2) + 9.81 * res["y"]
    assert np.max(np.abs(energy - energy[0])) < 1e-6


def test_result_access():
    model = vl.compile(MassSpringDamper())
    res = model.simulate(t_end=0.5, dt_out=0.1)
    assert "mass.s" in res.names()
    assert res["mass.m"].shape == res.t.shape and res["mass.m"][0] == 2.0
    with pytest.raises(vl.VlvlError, match="not recorded"):
        res["mass.nothing"]
    assert res.at("mass.s", 0.0) == pytest.approx(0.1)
    assert res.stats["steps"] > 0 and res.stats["wall_time"] > 0


def test_summary_and_variables():
    model = vl.compile(MassSpringDamper())
    text = model.summary()
    assert "states (2)" in text and "Mass" in text
    kinds = {v.name: v.kind for v in model.variables()}
    assert kinds["mass.s"] == "state"
    units = {v.name: v.unit for v in model.variables()}
    assert units["mass.s"] == "m" and units["spring.f"] == "N"
    assert model.parameters()["spring.c"] == 100.0
    assert "0 = " in str(model.flat)


def test_uniform_output_grid_does_not_restart_idas():
    """IDAS keeps its order and step across output points of one call: the step count of a
    5 s run on 501 points stays near that of one plain CasADi IDAS call on the same grid (a
    restart at every point, as rounding of the scaled-time map once caused, doubles it)."""
    import casadi as ca

    from vlvl.core.simulator import _time_map

    model = vl.compile(MassSpringDamper())
    res = model.simulate(t_end=5.0, dt_out=0.01)
    x, v = ca.SX.sym("x"), ca.SX.sym("v")
    grid = np.arange(1, 501) * 0.01
    hand = ca.integrator("hand", "idas", {"x": ca.vertcat(x, v), "ode": ca.vertcat(v, -(100.0 * x + 1.0 * v) / 2.0)},
                         0.0, grid, {"abstol": 1e-10, "reltol": 1e-8})
    out = hand(x0=[0.1, 0.0])
    assert np.max(np.abs(np.asarray(out["xf"])[0] - msd_solution(grid))) < 1e-6
    hand_steps = hand.stats()["nsteps"]
    calls = res.stats["integrator_calls"]
    # each call restarts once (order 1, small first step): at most 30 steps per restart allowed
    assert res.stats["steps"] <= 1.2 * hand_steps + 30 * calls, (res.stats["steps"], hand_steps, calls)
    # the map is bit-identical on a run of equal spacings and meets every point to rounding
    tk = np.concatenate([[0.3], 0.3 + 0.01 * np.arange(1, 257)])
    U = _time_map(tk)
    assert np.all(U == U[:, :1])
    assert np.max(np.abs(U[1] + U[0] * np.arange(1, 257) - tk[1:])) < 1e-14
    # unequal spacings: one column pair per run, every point and end met
    tk = np.array([0.0, 0.1, 0.2, 0.25, 0.3, 0.7])
    U = _time_map(tk)
    assert np.max(np.abs(U[1] + U[0] * np.arange(1, 6) - tk[1:])) < 1e-15
    assert np.max(np.abs(U[1] + U[0] * np.arange(0, 5) - tk[:-1])) < 1e-15
    assert len({tuple(c) for c in U.T}) == 3


class _RateSwitch(vl.Component):
    """x' = -k x with k switched from 1 to 3 by a time event at t = 0.37 s."""

    x = vl.Variable(1.0, fixed=True)
    k = vl.Variable(1.0, discrete=True)

    def equations(self):
        self.when(self.time >= 0.37, self.assign(self.k, 3.0))
        self.eq(self.der(self.x), -self.k * self.x)


def test_a_stretch_of_any_length_is_one_idas_call():
    """37 points up to a time event and 63 after it: each stretch is one IDAS call (padded to a
    power of two with zero-length intervals), not a split into 32 + 4 + 1 restarts."""
    model = vl.compile(_RateSwitch())
    res = model.simulate(t_end=1.0, dt_out=0.01)
    assert [round(t, 12) for t, _ in res.events] == [0.37]
    assert res.stats["integrator_calls"] <= 3, res.stats["integrator_calls"]     # 37 | 32 + 31
    t = res.t
    exact = np.where(t < 0.37, np.exp(-t), np.exp(-0.37) * np.exp(-3.0 * (t - 0.37)))
    right = np.flatnonzero(np.isclose(t, 0.37))[-1]            # the event's right limit row
    exact[right] = np.exp(-0.37)
    assert np.max(np.abs(res["x"] - exact)) < 1e-7
    assert res["der(x)"][right] == pytest.approx(-3.0 * np.exp(-0.37), rel=1e-7)
