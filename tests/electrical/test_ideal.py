"""Ideal switching elements (vlvl.electrical.analog.ideal) and polyphase connections, closed form."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical import multiphase as mp
from vlvl.electrical.analog import (ConstantVoltage, Ground, IdealClosingSwitch, IdealDiode, IdealOpeningSwitch,
                                    IdealSwitch, Resistor, SineVoltage, VariableResistor)

trapezoid = getattr(np, "trapezoid", None) or np.trapz


class DiodeResistor(vl.Component):
    """Source -> diode (anode at the source) -> resistor -> ground."""

    def __init__(self, source, R=10.0, **diode):
        super().__init__()
        self.source = source
        self.diode = IdealDiode(**diode)
        self.load = Resistor(R=R)
        self.ground = Ground()
        self.connect(self.source.p, self.diode.p)
        self.connect(self.diode.n, self.load.p)
        self.connect(self.load.n, self.source.n, self.ground.p)


def test_diode_blocks_reverse_voltage():
    R, Goff = 10.0, 1e-5
    res = vl.compile(DiodeResistor(ConstantVoltage(V=-10.0), R=R)).simulate(t_end=0.1, dt_out=0.01)
    i = -10.0 / (R + 1 / Goff)                  # the blocking diode is a conductance Goff
    assert np.allclose(res["diode.i"], i, rtol=1e-10)
    assert np.allclose(res["diode.v"], i / Goff, rtol=1e-10)
    assert res.final("diode.off") == 1.0
    assert res.final("diode.s") < 0


def test_diode_conducts_forward_with_knee():
    R, Ron, Goff, Vk, V = 10.0, 1e-5, 1e-5, 0.7, 10.0
    res = vl.compile(DiodeResistor(ConstantVoltage(V=V), R=R, Vknee=Vk)).simulate(t_end=0.1, dt_out=0.01)
    # V = R*i + Ron*s + Vk with i = s + Goff*Vk
    s = (V - Vk - R * Goff * Vk) / (R + Ron)
    assert np.allclose(res["diode.i"], s + Goff * Vk, rtol=1e-10)
    assert np.allclose(res["diode.v"], Ron * s + Vk, rtol=1e-10)
    assert res.final("diode.off") == 0.0


def test_half_wave_rectifier_switching_events_are_exact():
    V, f, R, Vk, Goff = 10.0, 50.0, 10.0, 0.7, 1e-5
    model = vl.compile(DiodeResistor(SineVoltage(V=V, f=f), R=R, Vknee=Vk))
    res = model.simulate(t_end=0.1, dt_out=1e-4)
    on = [t for t, d in res.events if "diode.s < 0 becomes false" in d]
    off = [t for t, d in res.events if "diode.s < 0 becomes true" in d]
    # switching at s = 0: diode voltage Vknee and current Goff*Vknee, i.e. source = Vk*(1 + R*Goff)
    a = math.asin(Vk * (1 + R * Goff) / V) / (2 * math.pi * f)
    T = 1 / f
    assert len(on) == 5 and len(off) == 5
    assert np.max(np.abs(np.array(on) - (a + T * np.arange(5)))) < 1e-9
    assert np.max(np.abs(np.array(off) - (T / 2 - a + T * np.arange(5)))) < 1e-9


def test_half_wave_rectifier_average_output():
    V, f, R, Ron, Goff = 10.0, 50.0, 10.0, 1e-5, 1e-5
    model = vl.compile(DiodeResistor(SineVoltage(V=V, f=f), R=R))
    res = model.simulate(t_end=0.1, dt_out=1e-5)
    t, v = res.t, res["load.v"]
    avg = trapezoid(v, t) / 0.1
    # forward half wave divided by (R + Ron), reverse half wave leaks through Goff
    expected = V / math.pi * (R / (R + Ron) - R * Goff / (1 + R * Goff))
    assert avg == pytest.approx(expected, rel=1e-6)
    assert avg == pytest.approx(V / math.pi, rel=2e-4)      # the ideal half-wave value V/pi


class BooleanStep(vl.Component):
    """y = time >= startTime (a time event)."""
    startTime = vl.Parameter(0.5, unit="s")
    y = vl.BooleanOutput()

    def equations(self):
        self.eq(self.y, self.time >= self.startTime)


class SwitchedResistor(vl.Component):
    def __init__(self, switch, **kw):
        super().__init__(**kw)
        self.source = ConstantVoltage(V=10.0)
        self.switch = switch
        self.load = Resistor(R=10.0)
        self.ground = Ground()
        self.step = BooleanStep(startTime=0.5)
        self.connect(self.step.y, self.switch.control)
        self.connect(self.source.p, self.switch.p)
        self.connect(self.switch.n, self.load.p)
        self.connect(self.load.n, self.source.n, self.ground.p)


@pytest.mark.parametrize("cls, closed_after", [(IdealSwitch, True), (IdealClosingSwitch, True),
                                               (IdealOpeningSwitch, False)])
def test_switches_follow_control(cls, closed_after):
    Ron, Goff, R, V = 1e-5, 1e-5, 10.0, 10.0
    res = vl.compile(SwitchedResistor(cls())).simulate(t_end=1.0, dt_out=0.01)
    i_closed, i_open = V / (R + Ron), V / (R + 1 / Goff)
    before, after = res.t < 0.5 - 1e-9, res.t > 0.5 + 1e-9
    i = res["load.i"]
    assert np.allclose(i[before], i_open if closed_after else i_closed, rtol=1e-9)
    assert np.allclose(i[after], i_closed if closed_after else i_open, rtol=1e-9)
    assert any(abs(t - 0.5) < 1e-9 for t, _ in res.events)     # a time event


class SignalR(vl.Component):
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, 1.0 + self.time)


def test_variable_resistor():
    class Circuit(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.source = ConstantVoltage(V=6.0)
            self.r = VariableResistor()
            self.sig = SignalR()
            self.ground = Ground()
            self.connect(self.sig.y, self.r.R)
            self.connect(self.source.p, self.r.p)
            self.connect(self.r.n, self.source.n, self.ground.p)
    res = vl.compile(Circuit()).simulate(t_end=1.0, dt_out=0.1)
    assert np.allclose(res["r.i"], 6.0 / (1.0 + res.t), rtol=1e-7)
    assert np.allclose(res["r.LossPower"], 36.0 / (1.0 + res.t), rtol=1e-7)


# ------------------------------------------------------------------ polyphase
def test_plug_types_carry_the_number_of_phases():
    assert mp.Plug.of(3) is mp.Plug
    assert mp.Plug.of(5) is mp.Plug.of(5) and mp.Plug.of(5).m == 5
    a, b = mp.Resistor(m=3), mp.Resistor(m=5)
    assert not a.plug_p.compatible_with(b.plug_n)

    class Bad(vl.Component):
        def __init__(self):
            super().__init__()
            self.a, self.b = mp.Resistor(m=3), mp.Resistor(m=5)
            self.connect(self.a.plug_n, self.b.plug_p)
    with pytest.raises(vl.ConnectError):
        Bad()


class ConstantVector(vl.Component):
    def __init__(self, k, **kw):
        super().__init__(**kw)
        self._k = np.asarray(k, dtype=float)
        self.y = vl.RealOutput(shape=len(self._k))

    def equations(self):
        self.eq(self.y, self._k)


V_DC = np.array([100.0, -30.0, -50.0])


class StarDeltaLoad(vl.Component):
    """Three voltage sources (DC values V_DC) in star; resistors in star (Y) or in delta (D)."""

    def __init__(self, connection="Y", R=(10.0, 20.0, 40.0), **kw):
        super().__init__(**kw)
        self.values = ConstantVector(V_DC)
        self.source = mp.SignalVoltage(m=3)
        self.star = mp.Star(m=3)
        self.ground = Ground()
        self.load = mp.Resistor(m=3, R=list(R))
        self.connect(self.values.y, self.source.v)
        self.connect(self.source.plug_n, self.star.plug_p)
        self.connect(self.star.pin_n, self.ground.p)
        self.connect(self.source.plug_p, self.load.plug_p)
        if connection == "Y":
            self.starLoad = mp.Star(m=3)
            self.connect(self.load.plug_n, self.starLoad.plug_p)
        else:
            self.delta = mp.Delta(m=3)
            self.connect(self.load.plug_n, self.delta.plug_n)
            self.connect(self.delta.plug_p, self.source.plug_p)


def test_star_and_delta_connections():
    R = np.array([10.0, 20.0, 40.0])
    y = vl.compile(StarDeltaLoad("Y", R=R)).simulate(t_end=0.1, dt_out=0.01)
    d = vl.compile(StarDeltaLoad("D", R=R)).simulate(t_end=0.1, dt_out=0.01)
    # star: floating star point at the conductance-weighted mean of the source potentials
    v_star = np.sum(V_DC / R) / np.sum(1 / R)
    for k in range(3):
        assert y.final(f"load.i[{k + 1}]") == pytest.approx((V_DC[k] - v_star) / R[k], rel=1e-12)
    assert sum(y.final(f"load.i[{k}]") for k in (1, 2, 3)) == pytest.approx(0.0, abs=1e-12)
    # delta: resistor k lies between phase k+1 (its plug_n pin k is pin k+1 of delta.plug_p) and phase k
    for k in range(3):
        j = (k + 1) % 3
        assert d.final(f"load.v[{k + 1}]") == pytest.approx(V_DC[k] - V_DC[j], rel=1e-12)


def test_symmetric_sine_voltage_phases():
    src = mp.SineVoltage(m=3, V=100.0, f=50.0)
    assert np.allclose(src.parameter_value("phase"), -2 * np.pi * np.arange(3) / 3)


def test_plug_to_pins_splits_phases():
    class Split(vl.Component):
        def __init__(self):
            super().__init__()
            self.source = mp.SineVoltage(m=3, V=1.0, f=1.0)
            self.star = mp.Star(m=3)
            self.ground = Ground()
            self.toPins = mp.PlugToPins_p(m=3)
            self.r = [Resistor(R=float(k + 1)) for k in range(3)]
            self.connect(self.source.plug_n, self.star.plug_p)
            self.connect(self.star.pin_n, self.ground.p)
            self.connect(self.source.plug_p, self.toPins.plug_p)
            for k in range(3):
                self.connect(self.toPins.pin_p[k], self.r[k].p)
                self.connect(self.r[k].n, self.ground.p)
    res = vl.compile(Split()).simulate(t_end=1.0, dt_out=0.01)
    for k in range(3):
        assert np.allclose(res[f"r[{k + 1}].i"], res[f"source.v[{k + 1}]"] / (k + 1), atol=1e-12)
