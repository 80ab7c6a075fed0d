"""Architecture features: slots (replaceable/constrainedby), none variants, environments, arrays,
conditional components, parameter bindings, buses."""
import numpy as np
import pytest

import vlvl as vl
from vlvl.mechanics.translational import Damper, Fixed, Flange, Mass, Spring, SpringDamper


# ---------------------------------------------------------------- slots
class SuspensionContract(vl.Component):
    """Contract: two flanges and a stiffness parameter."""

    partial = True
    flange_a = vl.Port(Flange)
    flange_b = vl.Port(Flange)
    c = vl.Parameter(1000.0, unit="N/m")


class LinearSuspension(SuspensionContract):
    partial = False

    def __init__(self, **kw):
        super().__init__(**kw)
        self.sd = SpringDamper(c=self.c, d=20.0)
        self.connect(self.flange_a, self.sd.flange_a)
        self.connect(self.sd.flange_b, self.flange_b)


class NoSuspension(SuspensionContract):
    """The 'none' variant: transmits no force."""

    partial = False

    def equations(self):
        self.eq(self.flange_a.f, 0.0)
        self.eq(self.flange_b.f, 0.0)


class DuckTypedSuspension(vl.Component):
    """Not a subclass, but plug-compatible (Modelica's structural compatibility)."""

    flange_a = vl.Port(Flange)
    flange_b = vl.Port(Flange)
    c = vl.Parameter(500.0, unit="N/m")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.spring = Spring(c=self.c)
        self.connect(self.flange_a, self.spring.flange_a)
        self.connect(self.spring.flange_b, self.flange_b)


class MissingPort(vl.Component):
    flange_a = vl.Port(Flange)
    c = vl.Parameter(1.0, unit="N/m")


class WrongUnit(vl.Component):
    flange_a = vl.Port(Flange)
    flange_b = vl.Port(Flange)
    c = vl.Parameter(1.0, unit="N.m/rad")


class QuarterCar(vl.Component):
    """Architecture: a mass on a replaceable suspension."""

    suspension = vl.Slot(SuspensionContract, default=LinearSuspension)

    def __init__(self, **kw):
        super().__init__(**kw)
        self.ground = Fixed()
        self.body = Mass(m=100.0, s=vl.Start(0.1, fixed=True), v=vl.Start(0.0, fixed=True))
        self.connect(self.ground.flange, self.suspension.flange_a)
        self.connect(self.suspension.flange_b, self.body.flange_a)


def test_default_variant_fills_the_slot():
    car = QuarterCar()
    assert isinstance(car.suspension, LinearSuspension)
    res = vl.compile(car).simulate(t_end=1.0, dt_out=0.01)
    # damped oscillation at sqrt(c/m) = 3.162 rad/s
    wn, z = np.sqrt(10.0), 20.0 / (2 * np.sqrt(1000.0 * 100.0))
    wd = wn * np.sqrt(1 - z * z)
    ref = 0.1 * np.exp(-z * wn * res.t) * (np.cos(wd * res.t) + z * wn / wd * np.sin(wd * res.t))
    assert np.max(np.abs(res["body.s"] - ref)) < 1e-6


def test_variants_swap_without_touching_the_architecture():
    res = vl.compile(QuarterCar(suspension=DuckTypedSuspension(c=2000.0))).simulate(t_end=1.0, dt_out=0.01)
    assert np.max(np.abs(res["body.s"] - 0.1 * np.cos(np.sqrt(20.0) * res.t))) < 1e-6
    free = vl.compile(QuarterCar(suspension=NoSuspension)).simulate(t_end=1.0, dt_out=0.1)
    assert np.allclose(free["body.s"], 0.1)


def test_slot_with_missing_port_is_rejected_at_construction():
    with pytest.raises(vl.SlotError) as info:
        QuarterCar(suspension=MissingPort())
    msg = str(info.value)
    assert "QuarterCar.suspension" in msg and "SuspensionContract" in msg
    assert "missing port 'flange_b'" in msg


def test_slot_with_wrong_parameter_unit_is_rejected():
    with pytest.raises(vl.SlotError, match="parameter 'c' has unit 'N.m/rad', the contract says 'N/m'"):
        QuarterCar(suspension=WrongUnit())


def test_slot_rejects_partial_and_non_components():
    with pytest.raises(vl.SlotError, match="partial contract"):
        QuarterCar(suspension=SuspensionContract())
    with pytest.raises(vl.SlotError, match="needs a component"):
        QuarterCar(suspension=42)


def test_replace_returns_a_new_architecture():
    car = QuarterCar()
    other = car.replace(suspension=NoSuspension())
    assert isinstance(other.suspension, NoSuspension) and isinstance(car.suspension, LinearSuspension)


def test_parameter_binding_follows_the_parent():
    model = vl.compile(QuarterCar(suspension=LinearSuspension(c=4000.0)))
    assert "suspension.c" in model.parameters() and "suspension.sd.c" not in model.parameters()
    res = model.simulate(t_end=0.5, dt_out=0.01, params={"suspension.c": 1000.0})
    ref = vl.compile(QuarterCar()).simulate(t_end=0.5, dt_out=0.01)
    assert np.max(np.abs(res["body.s"] - ref["body.s"])) < 1e-9


# ---------------------------------------------------------------- environment (inner/outer)
class Gravity(vl.Environment):
    g = vl.Parameter(9.81, unit="m/s2")


class FallingMass(vl.Component):
    world = vl.Outer(Gravity)
    h = vl.Variable(10.0, unit="m", fixed=True)
    v = vl.Variable(0.0, unit="m/s", fixed=True)

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -self.world.g)


class Drop(vl.Component):
    def __init__(self, g=9.81, **kw):
        super().__init__(**kw)
        self.world = Gravity(g=g)
        self.stack = [FallingMass(), FallingMass(h=vl.Start(5.0))]


def test_environment_is_visible_below_and_tunable():
    model = vl.compile(Drop(g=1.62))
    res = model.simulate(t_end=1.0, dt_out=0.5, params={"world.g": 3.71})
    assert res.final("stack[1].h") == pytest.approx(10.0 - 0.5 * 3.71, abs=1e-8)
    assert res.final("stack[2].h") == pytest.approx(5.0 - 0.5 * 3.71, abs=1e-8)


def test_missing_environment_is_a_clear_error():
    with pytest.raises(vl.ModelDefinitionError, match="needs an environment Gravity"):
        vl.compile(FallingMass())


# ---------------------------------------------------------------- arrays and conditional components
class Chain(vl.Component):
    """n masses joined by springs in a loop of connects (Fig. 16 style), optional end damper."""

    n = vl.Parameter(3, structural=True)
    with_damper = vl.Parameter(False, structural=True)

    def __init__(self, **kw):
        super().__init__(**kw)
        n = self.n
        self.fixed = Fixed()
        self.mass = [Mass(m=1.0, s=vl.Start(0.0 if i < n - 1 else 0.01, fixed=True),
                          v=vl.Start(0.0, fixed=True)) for i in range(n)]
        self.spring = [Spring(c=100.0) for _ in range(n)]
        self.connect(self.fixed.flange, self.spring[0].flange_a)
        for i in range(n):
            self.connect(self.spring[i].flange_b, self.mass[i].flange_a)
            if i + 1 < n:
                self.connect(self.mass[i].flange_b, self.spring[i + 1].flange_a)
        if self.with_damper:
            self.damper = Damper(d=5.0)
            self.connect(self.fixed.flange, self.damper.flange_a)
            self.connect(self.damper.flange_b, self.mass[n - 1].flange_b)


def test_component_arrays_use_one_based_paths():
    model = vl.compile(Chain(n=4))
    names = model.flat.components
    assert "mass[1]" in names and "mass[4]" in names and "spring[4]" in names
    res = model.simulate(t_end=2.0, dt_out=0.01)
    # undamped chain: total energy is conserved
    e = sum(0.5 * res[f"mass[{i}].v"] ** 2 for i in range(1, 5)) + \
        sum(0.5 * 100.0 * res[f"spring[{i}].s_rel"] ** 2 for i in range(1, 5))
    # BDF is slightly dissipative: at rtol 1e-8 the drift over 2 s is 0.9e-6 .. 1.7e-6 depending on the
    # start-up of IDAS (IDACalcIC trial step); a wrong spring or mass law gives O(1)
    assert np.max(np.abs(e - e[0])) / e[0] < 5e-6


def test_conditional_component_exists_only_when_enabled():
    assert "damper" not in vl.compile(Chain()).flat.components
    model = vl.compile(Chain(with_damper=True))
    res = model.simulate(t_end=3.0, dt_out=0.01)
    e = sum(0.5 * res[f"mass[{i}].v"] ** 2 for i in range(1, 4)) + \
        sum(0.5 * 100.0 * res[f"spring[{i}].s_rel"] ** 2 for i in range(1, 4))
    assert e[-1] < 0.5 * e[0]


# ---------------------------------------------------------------- buses
class Sensors(vl.Component):
    bus = vl.Port(vl.Bus)
    flange = vl.Port(Flange)
    s = vl.RealOutput(unit="m")

    def equations(self):
        self.eq(self.s, self.flange.s)
        self.eq(self.flange.f, 0.0)

    def __init__(self, **kw):
        super().__init__(**kw)
        self.connect(self.s, self.bus.body.position)


class Monitor(vl.Component):
    """Reads a signal from the bus without knowing who writes it."""

    bus = vl.Port(vl.Bus)
    twice = vl.RealOutput()

    def equations(self):
        self.eq(self.twice, 2 * self.bus.body.position)


class BusSystem(vl.Component):
    bus = vl.Port(vl.Bus)

    def __init__(self, **kw):
        super().__init__(**kw)
        self.mass = Mass(m=1.0, s=vl.Start(0.3, fixed=True), v=vl.Start(0.0, fixed=True))
        self.spring = Spring(c=4.0)
        self.fixed = Fixed()
        self.sensors = Sensors()
        self.monitor = Monitor()
        self.connect(self.fixed.flange, self.spring.flange_a)
        self.connect(self.spring.flange_b, self.mass.flange_a, self.sensors.flange)
        self.connect(self.bus, self.sensors.bus)
        self.connect(self.bus, self.monitor.bus)


def test_expandable_bus_carries_signals_by_name():
    model = vl.compile(BusSystem())
    res = model.simulate(t_end=1.0, dt_out=0.1)
    assert np.max(np.abs(res["monitor.twice"] - 0.6 * np.cos(2.0 * res.t))) < 1e-6
    assert np.max(np.abs(res["bus.body.position"] - res["mass.s"])) < 1e-12


# ---------------------------------------------------------------- vector signal elements
class Mux2(vl.Component):
    u = vl.RealInput(shape=2)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.u[0] + 10 * self.u[1])


class SourcePair(vl.Component):
    a = vl.RealOutput()
    b = vl.RealOutput(shape=3)

    def equations(self):
        self.eq(self.a, 1.5)
        self.eq(self.b, vl.ca.vertcat(2.0, 3.0, 4.0))


class ElementWiring(vl.Component):
    def __init__(self, complete=True, **kw):
        super().__init__(**kw)
        self.src = SourcePair()
        self.mux = Mux2()
        self.connect(self.src.a, self.mux.u[0])
        if complete:
            self.connect(self.src.b[2], self.mux.u[1])


def test_vector_signal_elements_connect_individually():
    res = vl.compile(ElementWiring()).simulate(t_end=0.1, dt_out=0.1)
    assert np.allclose(res["mux.y"], 1.5 + 10 * 4.0)
    assert np.allclose(res["mux.u[2]"], 4.0)


def test_partially_connected_vector_input_is_an_error():
    with pytest.raises(vl.ConnectError, match=r"unconnected input element\(s\) mux.u\[2\]"):
        vl.compile(ElementWiring(complete=False))
    with pytest.raises(vl.ConnectError, match="index out of range"):
        SourcePair().b[3]
