"""Closed-form checks of the analog electrical library (vlvl.electrical.analog)."""
import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical.analog import (Capacitor, ConstantCurrent, ConstantVoltage, CurrentSensor, Ground,
                                    Inductor, OnePort, Pin, Resistor, SignalCurrent, SignalVoltage,
                                    SineVoltage, VoltageSensor)

trapezoid = getattr(np, "trapezoid", None) or np.trapz   # np.trapz was removed in NumPy 2.x

V0, R0, C0 = 10.0, 100.0, 1e-3          # RC circuit: tau = R*C = 0.1 s


# ---------------------------------------------------------------- circuits
class RCCircuit(vl.Component):
    """Step of V volts on a series R-C, capacitor initially discharged."""

    def __init__(self, V=V0, R=R0, C=C0, **kw):
        super().__init__(**kw)
        self.source = ConstantVoltage(V=V)
        self.resistor = Resistor(R=R)
        self.capacitor = Capacitor(C=C, v=vl.Start(0.0, fixed=True))
        self.ground = Ground()
        self.connect(self.source.p, self.resistor.p)
        self.connect(self.resistor.n, self.capacitor.p)
        self.connect(self.capacitor.n, self.source.n, self.ground.p)


class RLCircuit(vl.Component):
    """Step of V volts on a series R-L, no initial current."""

    def __init__(self, V=10.0, R=10.0, L=0.5, **kw):
        super().__init__(**kw)
        self.source = ConstantVoltage(V=V)
        self.resistor = Resistor(R=R)
        self.inductor = Inductor(L=L, i=vl.Start(0.0, fixed=True))
        self.ground = Ground()
        self.connect(self.source.p, self.resistor.p)
        self.connect(self.resistor.n, self.inductor.p)
        self.connect(self.inductor.n, self.source.n, self.ground.p)


class RLCCircuit(vl.Component):
    """Step of V volts on a series R-L-C, everything at rest initially."""

    def __init__(self, V=10.0, R=10.0, L=0.1, C=1e-4, **kw):
        super().__init__(**kw)
        self.source = ConstantVoltage(V=V)
        self.resistor = Resistor(R=R)
        self.inductor = Inductor(L=L, i=vl.Start(0.0, fixed=True))
        self.capacitor = Capacitor(C=C, v=vl.Start(0.0, fixed=True))
        self.ground = Ground()
        self.connect(self.source.p, self.resistor.p)
        self.connect(self.resistor.n, self.inductor.p)
        self.connect(self.inductor.n, self.capacitor.p)
        self.connect(self.capacitor.n, self.source.n, self.ground.p)


class SensedRC(vl.Component):
    """RC circuit driven by a top-level input through SignalVoltage, with both sensors."""

    u = vl.RealInput(unit="V", description="Source voltage")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.source = SignalVoltage()
        self.ammeter = CurrentSensor()
        self.resistor = Resistor(R=R0)
        self.capacitor = Capacitor(C=C0, v=vl.Start(0.0, fixed=True))
        self.voltmeter = VoltageSensor()
        self.ground = Ground()
        self.connect(self.u, self.source.v)
        self.connect(self.source.p, self.ammeter.p)
        self.connect(self.ammeter.n, self.resistor.p)
        self.connect(self.resistor.n, self.capacitor.p, self.voltmeter.p)
        self.connect(self.capacitor.n, self.voltmeter.n, self.source.n, self.ground.p)


class CurrentDrivenRC(vl.Component):
    """Current source into R parallel C; ``signal=True`` uses SignalCurrent fed by input ``u``."""

    def __init__(self, signal=False, I=0.1, **kw):
        super().__init__(**kw)
        if signal:
            self.u = vl.RealInput(unit="A", description="Source current")   # conditional port
            self.source = SignalCurrent()
            self.connect(self.u, self.source.i)
        else:
            self.source = ConstantCurrent(I=I)
        self.resistor = Resistor(R=R0)
        self.capacitor = Capacitor(C=C0, v=vl.Start(0.0, fixed=True))
        self.ground = Ground()
        # MSL: i flows from p to n *through* the source, so it leaves the source at n
        self.connect(self.source.n, self.resistor.p, self.capacitor.p)
        self.connect(self.source.p, self.resistor.n, self.capacitor.n, self.ground.p)


class SineRC(vl.Component):
    """Sine source (offset, phase and start time) on a series R-C."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.source = SineVoltage(V=2.0, f=20.0, phase=0.3, offset=1.0, startTime=0.05)
        self.resistor = Resistor(R=R0)
        self.capacitor = Capacitor(C=C0, v=vl.Start(0.0, fixed=True))
        self.ground = Ground()
        self.connect(self.source.p, self.resistor.p)
        self.connect(self.resistor.n, self.capacitor.p)
        self.connect(self.capacitor.n, self.source.n, self.ground.p)


def rc_voltage(t, V=V0, R=R0, C=C0):
    return V * (1.0 - np.exp(-t / (R * C)))


@pytest.fixture(scope="module")
def rc_model():
    return vl.compile(RCCircuit())


# ---------------------------------------------------------------- tests
def test_connector_and_partial_declarations():
    assert set(Pin.fields()) == {"v", "i"}
    assert Pin.fields()["v"].unit == "V" and not Pin.fields()["v"].is_flow
    assert Pin.fields()["i"].unit == "A" and Pin.fields()["i"].is_flow
    assert Pin.domain == "Electrical"
    assert OnePort.partial and not Resistor.partial and not Capacitor.partial
    assert Resistor.R.unit == "Ohm" and Capacitor.C.unit == "F" and Inductor.L.unit == "H"
    with pytest.raises(vl.ModelDefinitionError, match="partial"):
        vl.compile(OnePort())


def test_rc_step_closed_form(rc_model):
    assert rc_model.states() == ["capacitor.v"]
    res = rc_model.simulate(t_end=0.5, dt_out=0.001)
    t = res.t
    assert len(t) == 501 and t[-1] == pytest.approx(0.5)
    # capacitor voltage: V (1 - exp(-t/RC)); measured max error ~6e-8 V
    assert np.max(np.abs(res["capacitor.v"] - rc_voltage(t))) < 1e-6
    # resistor current = C dv/dt = V/R exp(-t/RC); measured ~6e-10 A
    i_exact = C0 * V0 / (R0 * C0) * np.exp(-t / (R0 * C0))
    assert np.max(np.abs(res["resistor.i"] - i_exact)) < 1e-6
    assert np.max(np.abs(res["capacitor.i"] - i_exact)) < 1e-6
    # MSL sign convention: the source carries the loop current from n to p (i = p.i < 0)
    assert np.max(np.abs(res["source.i"] + res["resistor.i"])) < 1e-12
    assert np.max(np.abs(res["source.v"] - V0)) < 1e-12
    assert np.max(np.abs(res["ground.p.v"])) == 0.0
    # KVL and Ohm's law hold at every output point
    assert np.max(np.abs(res["resistor.v"] + res["capacitor.v"] - V0)) < 1e-9
    assert np.max(np.abs(res["resistor.v"] - R0 * res["resistor.i"])) < 1e-9


def test_rc_energy_balance(rc_model):
    res = rc_model.simulate(t_end=0.5, dt_out=0.001)
    t = res.t
    e_source = trapezoid(-res["source.v"] * res["source.i"], t)     # power delivered by the source
    e_resistor = trapezoid(res["resistor.LossPower"], t)
    e_capacitor = 0.5 * C0 * res["capacitor.v"][-1] ** 2
    # LossPower is an algebraic unknown: it holds to solver tolerance (measured 1.6e-9 W)
    assert np.max(np.abs(res["resistor.LossPower"] - res["resistor.v"] * res["resistor.i"])) < 1e-8
    # closed form of the delivered energy: V^2 C (1 - exp(-t_end/RC))
    assert e_source == pytest.approx(V0 ** 2 * C0 * (1 - np.exp(-5.0)), rel=2e-5)
    # Measured imbalance -8.4e-6: the trapezoidal rule's own error on this grid
    # (h/tau = 0.01 gives (h/tau)^2/12 = 8.3e-6 on exp(-t/tau), 4x that on the
    # loss power ~ exp(-2t/tau)), not solver error. 3e-5 leaves a 3.5x margin.
    imbalance = (e_source - e_resistor - e_capacitor) / e_source
    assert abs(imbalance) < 3e-5


def test_rc_parameter_override_without_recompiling(rc_model):
    rc_model.simulate(t_end=0.5, dt_out=0.001)
    counts = dict(getattr(rc_model, "build_counts", {}))
    n_integrators = len(rc_model._integrators)
    res = rc_model.simulate(t_end=0.5, dt_out=0.001, params={"resistor.R": 200.0})
    assert dict(getattr(rc_model, "build_counts", {})) == counts
    assert len(rc_model._integrators) == n_integrators
    assert res.params["resistor.R"] == 200.0
    # tau doubles to 0.2 s; measured max error ~6e-8 V
    assert np.max(np.abs(res["capacitor.v"] - rc_voltage(res.t, R=200.0))) < 1e-6
    assert res.at("capacitor.v", 0.2) == pytest.approx(V0 * (1 - np.exp(-1.0)), abs=1e-6)
    # and the default still holds afterwards
    res = rc_model.simulate(t_end=0.5, dt_out=0.001)
    assert np.max(np.abs(res["capacitor.v"] - rc_voltage(res.t))) < 1e-6


def test_rl_step_closed_form():
    V, R, L = 10.0, 10.0, 0.5
    model = vl.compile(RLCircuit(V=V, R=R, L=L))
    assert model.states() == ["inductor.i"]
    res = model.simulate(t_end=0.3, dt_out=0.001)
    t = res.t
    i_exact = V / R * (1.0 - np.exp(-t * R / L))
    assert np.max(np.abs(res["inductor.i"] - i_exact)) < 1e-6
    assert np.max(np.abs(res["inductor.v"] - V * np.exp(-t * R / L))) < 1e-6
    assert np.max(np.abs(res["resistor.i"] - res["inductor.i"])) < 1e-12


def test_series_rlc_underdamped_closed_form():
    V, R, L, C = 10.0, 10.0, 0.1, 1e-4
    model = vl.compile(RLCCircuit(V=V, R=R, L=L, C=C))
    assert sorted(model.states()) == ["capacitor.v", "inductor.i"]
    res = model.simulate(t_end=0.1, dt_out=1e-4)
    t = res.t
    alpha = R / (2 * L)                              # 50 1/s
    w0 = 1 / np.sqrt(L * C)                          # 316 rad/s
    assert alpha < w0                                # underdamped
    wd = np.sqrt(w0 ** 2 - alpha ** 2)
    env = np.exp(-alpha * t)
    vc = V * (1 - env * (np.cos(wd * t) + alpha / wd * np.sin(wd * t)))
    i = C * V * w0 ** 2 / wd * env * np.sin(wd * t)
    assert np.max(np.abs(res["capacitor.v"] - vc)) < 1e-6
    assert np.max(np.abs(res["inductor.i"] - i)) < 1e-6
    # the overshoot is there: first peak at pi/wd with V (1 + exp(-alpha pi / wd))
    assert res.at("capacitor.v", np.pi / wd) == pytest.approx(V * (1 + np.exp(-alpha * np.pi / wd)), abs=1e-3)


def test_sensors_and_signal_voltage():
    model = vl.compile(SensedRC())
    assert model.inputs() == ["u"]
    # a ramp u = u0 + k t: v_C = u0 (1 - exp(-t/tau)) + k (t - tau (1 - exp(-t/tau)))
    # (u0 != 0 works around a core bug: algebraic unknowns starting at exactly 0 with a
    # nonzero rate make IDAS fail at t = 0 with the default atol, see the report)
    u0, k, tau = 2.0, 20.0, R0 * C0
    res = model.simulate(t_end=0.5, dt_out=0.001, inputs={"u": ([0.0, 0.5], [u0, u0 + 0.5 * k])})
    t = res.t
    decay = np.exp(-t / tau)
    vc = u0 * (1 - decay) + k * (t - tau * (1 - decay))
    assert np.max(np.abs(res["capacitor.v"] - vc)) < 1e-6
    assert np.max(np.abs(res["voltmeter.v"] - res["capacitor.v"])) < 1e-12
    assert np.max(np.abs(res["ammeter.i"] - res["resistor.i"])) < 1e-12
    assert np.max(np.abs(res["ammeter.i"] - (u0 / R0 * decay + k * C0 * (1 - decay)))) < 1e-6
    assert np.max(np.abs(res["voltmeter.p.i"])) == 0.0 and np.max(np.abs(res["voltmeter.n.i"])) == 0.0
    assert np.max(np.abs(res["source.i"] + res["ammeter.i"])) < 1e-12
    # a constant input reproduces the RC step
    res = model.simulate(t_end=0.5, dt_out=0.001, inputs={"u": V0})
    assert np.max(np.abs(res["voltmeter.v"] - rc_voltage(res.t))) < 1e-6


@pytest.mark.parametrize("signal", [False, True])
def test_current_sources_sign_convention(signal):
    I = 0.1
    model = vl.compile(CurrentDrivenRC(signal=signal, I=I))
    res = model.simulate(t_end=0.5, dt_out=0.001, inputs={"u": I} if signal else None)
    t = res.t
    # I > 0 leaves the source at n: node voltage rises to I R
    v_exact = I * R0 * (1 - np.exp(-t / (R0 * C0)))
    assert np.max(np.abs(res["capacitor.v"] - v_exact)) < 1e-6
    assert np.max(np.abs(res["source.i"] - I)) < 1e-8      # 3e-9 A on the initial row (SignalCurrent)
    assert np.max(np.abs(res["source.v"] + res["capacitor.v"])) < 1e-9
    assert np.max(np.abs(res["resistor.i"] + res["capacitor.i"] - I)) < 1e-8   # 6e-9 A on the initial row


def test_sine_voltage_offset_phase_start_time():
    model = vl.compile(SineRC())
    res = model.simulate(t_end=0.3, dt_out=0.001)
    t = res.t
    V, f, phase, offset, t0, tau = 2.0, 20.0, 0.3, 1.0, 0.05, R0 * C0
    w = 2 * np.pi * f
    src = offset + np.where(t < t0, 0.0, V * np.sin(w * (t - t0) + phase))
    away = np.abs(t - t0) > 1e-9
    # source.v is an algebraic unknown of IDAS: it holds to solver tolerance (measured 3.6e-9 V)
    assert np.max(np.abs(res["source.v"][away] - src[away])) < 1e-8
    # the jump at startTime (V sin(phase)) is an event, recorded with left and right limits;
    # the core locates time-only relations like state events, to event_tol (measured 6e-11 s late)
    assert len(res.events) == 1 and "startTime" in res.events[0][1]
    te = res.events[0][0]
    assert abs(te - t0) < 1e-9
    k = np.flatnonzero(t == te)
    assert len(k) == 2
    assert res["source.v"][k[0]] == pytest.approx(offset, abs=1e-8)
    assert res["source.v"][k[1]] == pytest.approx(offset + V * np.sin(w * (te - t0) + phase), abs=1e-8)
    # linear RC response: offset step plus the sine switched on at t0 (transient + steady state)
    s = np.maximum(t - t0, 0.0)
    gain, lag = V / np.sqrt(1 + (w * tau) ** 2), np.arctan(w * tau)
    sine_part = gain * (np.sin(w * s + phase - lag) - np.sin(phase - lag) * np.exp(-s / tau))
    vc = offset * (1 - np.exp(-t / tau)) + np.where(t < t0, 0.0, sine_part)
    assert np.max(np.abs(res["capacitor.v"] - vc)) < 1e-6


def test_floating_circuit_without_ground_is_structurally_singular():
    class Floating(vl.Component):
        def __init__(self):
            super().__init__()
            self.source = ConstantVoltage(V=10.0)
            self.resistor = Resistor(R=100.0)
            self.capacitor = Capacitor(C=1e-3, v=vl.Start(0.0, fixed=True))
            self.connect(self.source.p, self.resistor.p)
            self.connect(self.resistor.n, self.capacitor.p)
            self.connect(self.capacitor.n, self.source.n)

    with pytest.raises(vl.StructuralError, match="structurally singular") as err:
        vl.compile(Floating())
    msg = str(err.value)
    assert "more unknown(s) than equations among: " in msg
    undetermined = msg.split("more unknown(s) than equations among: ")[1].split("\n")[0]
    assert any(f"{c}." in undetermined for c in ("source", "resistor", "capacitor"))
    assert ".v (" in undetermined           # the floating node potentials are among them
    assert "sum of flows i" in msg           # the redundant Kirchhoff current law is named


def test_unconnected_resistor_is_structurally_singular():
    class LoneResistor(vl.Component):
        def __init__(self):
            super().__init__()
            self.resistor = Resistor(R=100.0)

    with pytest.raises(vl.StructuralError) as err:
        vl.compile(LoneResistor())
    msg = str(err.value)
    assert "resistor." in msg and "unconnected resistor." in msg


class Divider(vl.Component):
    """Purely resistive voltage divider: no state at all."""

    def __init__(self):
        super().__init__()
        self.source = ConstantVoltage(V=10.0)
        self.r1 = Resistor(R=100.0)
        self.r2 = Resistor(R=300.0)
        self.ground = Ground()
        self.connect(self.source.p, self.r1.p)
        self.connect(self.r1.n, self.r2.p)
        self.connect(self.r2.n, self.source.n, self.ground.p)


def test_resistive_divider_without_states():
    # a purely algebraic circuit: every unknown is eliminated or algebraic, no IDAS state
    model = vl.compile(Divider())
    assert model.states() == []
    res = model.simulate(t_end=1.0, dt_out=0.1)
    assert np.max(np.abs(res["r2.v"] - 7.5)) < 1e-12
    assert np.max(np.abs(res["r1.i"] - 0.025)) < 1e-12
