"""Structural diagnostics: every modelling error is reported at compile time with names."""
import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical.analog import Ground, Resistor
from vlvl.mechanics.translational import Fixed, Flange, Mass, Spring


class Undetermined(vl.Component):
    x = vl.Variable(0.0, fixed=True)
    y = vl.Variable(description="never determined")
    z = vl.Variable()

    def equations(self):
        self.eq(self.der(self.x), -self.x)
        self.eq(self.z, self.y + 1)


def test_under_determined_names_the_variable():
    with pytest.raises(vl.StructuralError) as info:
        vl.compile(Undetermined())
    msg = str(info.value)
    assert "2 equations and 3 unknowns (under-determined)" in msg
    assert ("y (root)" in msg) or ("z (root)" in msg)


class Overdetermined(vl.Component):
    x = vl.Variable(0.0, fixed=True)
    y = vl.Variable()

    def equations(self):
        self.eq(self.der(self.x), -self.x)
        self.eq(self.y, 2 * self.x, description="first definition of y")
        self.eq(self.y, 3 * self.x + self.x ** 2, description="second definition of y")


def test_over_determined_names_the_equation():
    with pytest.raises(vl.StructuralError) as info:
        vl.compile(Overdetermined())
    msg = str(info.value)
    assert "over-determined" in msg
    assert "definition of y" in msg


class TwoMassesFree(vl.Component):
    """A spring between a mass and nothing: the free flange is fine, flows are zero."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.mass = Mass(m=1.0, s=vl.Start(0.0))
        self.spring = Spring(c=10.0)
        self.connect(self.mass.flange_b, self.spring.flange_a)


def test_unconnected_flange_gets_zero_flow_and_a_warning():
    model = vl.compile(TwoMassesFree())
    assert any("spring.flange_b is not connected" in w for w in model.warnings())
    res = model.simulate(t_end=0.1, dt_out=0.05)
    assert np.all(res["spring.f"] == 0.0)


class Mismatch(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.mass = Mass()
        self.r = Resistor()
        self.connect(self.mass.flange_a, self.r.p)


def test_connector_type_mismatch():
    with pytest.raises(vl.ConnectError) as info:
        Mismatch()
    msg = str(info.value)
    assert "connector type mismatch" in msg and "mass.flange_a" in msg and "r.p" in msg
    assert "Translational.Flange" in msg and "Electrical.Pin" in msg


class Gain(vl.Component):
    k = vl.Parameter(2.0)
    u = vl.RealInput()
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k * self.u)


class OpenLoop(vl.Component):
    def __init__(self, connect_input=False, **kw):
        super().__init__(**kw)
        self.gain = Gain()
        self.gain2 = Gain()
        self.connect(self.gain.y, self.gain2.u)
        if connect_input:
            self.u = vl.RealInput()
            self.connect(self.u, self.gain.u)


def test_unconnected_input_is_an_error():
    with pytest.raises(vl.ConnectError, match="unconnected input 'gain.u'"):
        vl.compile(OpenLoop())


def test_top_level_input_is_a_model_input():
    model = vl.compile(OpenLoop(connect_input=True))
    assert model.inputs() == ["u"]
    res = model.simulate(t_end=1.0, dt_out=0.5, inputs={"u": 1.5})
    assert np.allclose(res["gain2.y"], 6.0)


class TwoOutputs(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.a = Gain()
        self.b = Gain()
        self.c = Gain()
        self.u = vl.RealInput()
        self.connect(self.u, self.a.u, self.b.u)
        self.connect(self.a.y, self.b.y, self.c.u)


def test_two_outputs_driving_one_signal():
    with pytest.raises(vl.ConnectError, match="2 sources"):
        vl.compile(TwoOutputs())


def test_connect_to_foreign_component():
    class Bad(vl.Component):
        def __init__(self, other, **kw):
            super().__init__(**kw)
            self.mass = Mass()
            self.connect(self.mass.flange_a, other.flange_a)
    with pytest.raises(vl.ConnectError, match="not part of"):
        Bad(Mass())


def test_connect_requires_ports():
    class Bad(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.mass = Mass()
            self.connect(self.mass.flange_a, self.mass.m)
    with pytest.raises(vl.ConnectError, match="takes ports, got the parameter 'mass.m'"):
        Bad()


def test_unknown_constructor_argument():
    with pytest.raises(vl.ModelDefinitionError, match="unknown argument 'mass'.*Parameters, variables"):
        Mass(mass=1.0)


def test_parameter_bounds_at_construction():
    with pytest.raises(vl.ParameterError, match="Mass.m = -2.0 is below its minimum 0.0 kg"):
        Mass(m=-2.0)


def test_component_used_twice():
    class Twice(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            m = Mass()
            self.a = m
            self.b = m
    with pytest.raises(vl.ModelDefinitionError, match="already used as 'a'"):
        Twice()


def test_partial_contract_cannot_be_compiled():
    from vlvl.mechanics.translational import PartialCompliant
    with pytest.raises(vl.ModelDefinitionError, match="partial contract"):
        vl.compile(PartialCompliant())


class Inconsistent(vl.Component):
    """Two fixed starts that contradict an algebraic constraint."""

    x = vl.Variable(1.0, fixed=True)
    y = vl.Variable(1.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), -self.y)
        self.eq(self.x ** 2 + self.y ** 2, 1.0, description="unit circle")


def test_inconsistent_initial_conditions_name_the_conflict():
    model = vl.compile(Inconsistent())
    with pytest.raises(vl.InitializationError) as info:
        model.simulate(t_end=1.0)
    msg = str(info.value)
    assert "unit circle" in msg and "fixed start values: x" in msg


class Circle(vl.Component):
    x = vl.Variable(1.0, fixed=True)
    y = vl.Variable(1.0, description="guess only")

    def equations(self):
        self.eq(self.der(self.x), -self.y)
        self.eq(self.x ** 2 + self.y ** 2, 1.0, description="unit circle")


def test_consistent_initialization_solves_the_rest():
    model = vl.compile(Circle())
    res = model.simulate(t_end=0.5, dt_out=0.1, start={"x": 0.6})   # y follows from the circle
    assert res["y"][0] == pytest.approx(0.8, abs=1e-10)              # the root nearest the guess
    # x' = -y with x^2 + y^2 = 1 -> x = sin(asin(0.6) - t)
    assert np.max(np.abs(res["x"] - np.sin(np.arcsin(0.6) - res.t))) < 1e-7


class ConflictingAliases(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.m1 = Mass(s=vl.Start(0.0, fixed=True))
        self.m2 = Mass(s=vl.Start(1.0, fixed=True))
        self.connect(self.m1.flange_b, self.m2.flange_a)


def test_conflicting_fixed_starts_of_rigidly_connected_masses():
    with pytest.raises(vl.InitializationError, match="conflicting fixed start values"):
        vl.compile(ConflictingAliases())


class Floating(vl.Component):
    """A resistor loop without ground: potentials are undetermined."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.r1 = Resistor(R=1.0)
        self.r2 = Resistor(R=2.0)
        self.connect(self.r1.n, self.r2.p)
        self.connect(self.r2.n, self.r1.p)


def test_floating_circuit_is_structurally_singular():
    with pytest.raises(vl.StructuralError, match="structurally singular|under-determined"):
        vl.compile(Floating())
