"""Bad input gets a clear VlvlError naming the path, never a raw exception, a hang or a silent answer.

Each class of bad input is checked at its entry point: the run arguments of ``simulate``
(``params``, ``start``, ``inputs``, times, grid, tolerances), declarations (bounds, strict bounds,
types, shapes), the component tree (duplicate names, self-connections, typos in ``equations()``,
``eq(x == y)``, ``reinit`` of an algebraic variable), parameter assertions (inertia tensors) and
output paths. Every test asserts the exception type and that the message names the culprit.
"""
import numpy as np
import pytest

import vlvl as vl
from vlvl.core.inputs import InputError
from vlvl.mechanics.translational import Fixed, Mass

from .models import MassSpringDamper


class Driven(vl.Component):
    """First-order lag ``T der(x) = F + v[1] - v[2] - x`` driven by a scalar and a 2-vector input."""

    F = vl.RealInput(unit="N")
    v = vl.RealInput(shape=(2,))
    T = vl.Parameter(0.1, unit="s", min=0.0, min_exclusive=True)
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.T * self.der(self.x), self.F + self.v[0] - self.v[1] - self.x)


@pytest.fixture(scope="module")
def msd():
    return vl.compile(MassSpringDamper())


@pytest.fixture(scope="module")
def driven():
    return vl.compile(Driven())


GOOD_INPUTS = {"F": 1.0, "v": [0.5, 0.5]}


# ------------------------------------------------------------------ params / start values
@pytest.mark.parametrize("value, words", [
    ("abc", "string"), (None, "None"), ([1.0, 2.0], "expected 1 value"), (float("nan"), "not finite"),
    (float("inf"), "not finite"), ({"a": 1}, "dict"), ([[1, 2], [3]], "not a number"),
    (0.0, "greater than 0.0"), (-2.0, "below its minimum"),
])
def test_bad_parameter_values_name_the_parameter(msd, value, words):
    with pytest.raises(vl.ParameterError, match="mass.m") as info:
        msd.simulate(t_end=0.1, params={"mass.m": value})
    assert words in str(info.value)


@pytest.mark.parametrize("params", [[("mass.m", 1.0)], "mass.m=1", 3.0, {1: 2.0}])
def test_params_must_be_a_dict_of_paths(msd, params):
    with pytest.raises(vl.ParameterError, match="params|keys"):
        msd.simulate(t_end=0.1, params=params)


@pytest.mark.parametrize("value, words", [
    ("x", "string"), (None, "None"), ([1.0, 2.0], "expected 1 values"), (np.inf, "not finite"),
    (float("nan"), "not finite"),
])
def test_bad_start_values_name_the_variable(msd, value, words):
    with pytest.raises(vl.InitializationError, match=r"start\['mass.s'\]") as info:
        msd.simulate(t_end=0.1, start={"mass.s": value})
    assert words in str(info.value)


@pytest.mark.parametrize("start", [3.0, [("mass.s", 1.0)], "mass.s"])
def test_start_must_be_a_dict(msd, start):
    with pytest.raises(vl.VlvlError, match="start must be a dict"):
        msd.simulate(t_end=0.1, start=start)


def test_unknown_start_and_parameter_name_the_key(msd):
    with pytest.raises(vl.InitializationError, match="start\\['mass.ss'\\]: no such variable"):
        msd.simulate(t_end=0.1, start={"mass.ss": 1.0})
    with pytest.raises(vl.ParameterError, match="unknown parameter 'mass.mm'"):
        msd.simulate(t_end=0.1, params={"mass.mm": 1.0})


# ------------------------------------------------------------------ inputs
@pytest.mark.parametrize("name, value, words", [
    ("F", "strong", "string"), ("F", None, "None"), ("F", [1.0, 2.0], "expected a number"),
    ("F", float("nan"), "not finite"), ("v", [1.0, 2.0, 3.0], "expected 2 values"), ("v", 1.0, "expected 2 values"),
    ("v", [1.0, float("inf")], "not finite"), ("F", ([0.0, 1.0], [1.0, "x"]), "table values"),
    ("F", ([0.0, 1.0], [1.0, 2.0, 3.0]), "shape"), ("F", ([1.0, 0.0], [1.0, 2.0]), "non-decreasing"),
    ("F", ([0.0, 1.0, 2.0],), "pair"), ("v", ([0.0, 1.0], [1.0, 2.0]), "expected (2, 2)"),
])
def test_bad_input_values_name_the_input(driven, name, value, words):
    inputs = dict(GOOD_INPUTS, **{name: value})
    with pytest.raises(InputError, match=f"input '{name}'") as info:
        driven.simulate(t_end=0.1, inputs=inputs)
    assert words in str(info.value)
    assert isinstance(info.value, vl.VlvlError)


@pytest.mark.parametrize("inputs", [5, [1.0, 2.0], "F"])
def test_inputs_must_be_a_dict(driven, inputs):
    with pytest.raises(InputError, match="inputs must be a dict"):
        driven.simulate(t_end=0.1, inputs=inputs)


def test_good_inputs_still_run(driven):
    res = driven.simulate(t_end=1.0, inputs={"F": 1.0, "v": ([0.0, 1.0], [[0.0, 0.0], [0.0, 0.0]])})
    assert res.final("x") == pytest.approx(1.0 - np.exp(-10.0), rel=1e-6)


# ------------------------------------------------------------------ times, grid, tolerances
@pytest.mark.parametrize("kw, name", [
    ({"t_end": float("nan")}, "t_end"), ({"t_end": float("inf")}, "t_end"), ({"t_end": "1"}, "t_end"),
    ({"t_end": None}, "t_end"), ({"t_end": -1.0}, "t_end"), ({"t_end": 0.0}, "t_end"),
    ({"t_start": float("nan")}, "t_start"),
    ({"dt_out": float("nan")}, "dt_out"), ({"dt_out": 0}, "dt_out"), ({"dt_out": 0.0}, "dt_out"),
    ({"dt_out": -0.1}, "dt_out"), ({"dt_out": float("inf")}, "dt_out"), ({"dt_out": "0.1"}, "dt_out"),
    ({"rtol": 0.0}, "rtol"), ({"rtol": -1e-6}, "rtol"), ({"rtol": float("nan")}, "rtol"),
    ({"rtol": float("inf")}, "rtol"), ({"rtol": 2.0}, "rtol"),
    ({"atol": 0.0}, "atol"), ({"atol": -1e-6}, "atol"), ({"atol": float("nan")}, "atol"),
    ({"atol": float("inf")}, "atol"), ({"atol": "small"}, "atol"),
    ({"detect_dt": 0.0}, "detect_dt"), ({"detect_dt": float("nan")}, "detect_dt"),
    ({"max_events": -1}, "max_events"), ({"max_events": 1.5}, "max_events"), ({"chunk": 0}, "chunk"),
    ({"ic_horizon": 0.0}, "ic_horizon"), ({"ic_horizon": float("nan")}, "ic_horizon"),
    ({"ic_horizon": 2.0}, "ic_horizon"), ({"ic_horizon": "short"}, "ic_horizon"),
])
def test_bad_run_arguments_name_the_argument(msd, kw, name):
    args = {"t_end": 0.1, **kw}
    with pytest.raises(vl.ArgumentError, match=name):
        msd.simulate(**args)


def test_huge_output_grid_is_refused_before_allocating(msd):
    with pytest.raises(vl.ArgumentError, match=r"dt_out = 1e-15 s .* output rows") as info:
        msd.simulate(t_end=1.0, dt_out=1e-15)
    assert "GiB" in str(info.value)
    with pytest.raises(vl.ArgumentError, match="dt_out"):
        msd.simulate(t_end=1e12, dt_out=1e-3)


# ------------------------------------------------------------------ declarations
def test_strict_bounds_on_physical_quantities():
    with pytest.raises(vl.ParameterError, match=r"Mass.m = 0.0 must be greater than 0.0 kg"):
        Mass(m=0.0)
    from vlvl.mechanics.rotational import Inertia
    with pytest.raises(vl.ParameterError, match="Inertia.J = 0.0 must be greater than 0.0"):
        Inertia(J=0.0)
    from vlvl.tanks import Tank, TanksAssembly
    with pytest.raises(vl.ParameterError, match="Isp = 0.0 must be greater than 0.0 s"):
        TanksAssembly(tanks=[Tank.cylinder(0.5, 2.0, 1000.0)], Isp=0.0)
    with pytest.raises(vl.ParameterError, match=r"Mass.m = -1.0 is below its minimum 0.0 kg"):
        Mass(m=-1.0)
    assert Mass(m=1e-9).parameter_value("m") == 1e-9


def test_strict_bound_declaration_and_override():
    class Part(vl.Component):
        L = vl.Parameter(1.0, unit="m", min=0.0, min_exclusive=True, max=10.0, max_exclusive=True)
        x = vl.Variable(0.0, fixed=True)

        def equations(self):
            self.eq(self.der(self.x), self.L)

    for bad in (0.0, 10.0, -1.0, 11.0):
        with pytest.raises(vl.ParameterError, match=r"Part.L = "):
            Part(L=bad)
    model = vl.compile(Part())
    for bad in (0.0, 10.0):
        with pytest.raises(vl.ParameterError, match=r"parameter 'L' = .* (greater|less) than"):
            model.simulate(t_end=0.1, params={"L": bad})
    res = model.simulate(t_end=1.0, params={"L": 9.5})
    assert res.final("x") == pytest.approx(9.5, rel=1e-9)


@pytest.mark.parametrize("value, words", [("heavy", "string"), ([1.0, 2.0], "shape"), (float("nan"), "finite"),
                                          ({"m": 1}, "dict")])
def test_bad_constructor_values_name_the_parameter(value, words):
    with pytest.raises(vl.ParameterError, match="Mass.m") as info:
        Mass(m=value)
    assert words in str(info.value)


def test_bad_start_value_at_construction():
    with pytest.raises(vl.ModelDefinitionError, match=r"Mass.s \(start value\)"):
        Mass(s="x")
    with pytest.raises(vl.ModelDefinitionError, match="Mass.s"):
        Mass(s=vl.Start([1.0, 2.0]))


# ------------------------------------------------------------------ the component tree
def test_duplicate_child_name():
    class Dup(vl.Component):
        def __init__(self):
            super().__init__()
            self.fixed = Fixed()
            self.m = Mass()
            self.connect(self.fixed.flange, self.m.flange_a)
            self.m = Mass()

    with pytest.raises(vl.ModelDefinitionError, match="Dup.m: duplicate sub-component name 'm'"):
        Dup()


def test_child_name_that_is_a_port_or_parameter():
    from vlvl.mechanics.translational import Flange

    class ClashPort(vl.Component):
        flange = vl.Port(Flange)

        def __init__(self):
            super().__init__()
            self.flange = Mass()

    with pytest.raises(vl.ModelDefinitionError, match="ClashPort.flange: the sub-component name 'flange' is already a port"):
        ClashPort()

    class ClashParameter(vl.Component):
        k = vl.Parameter(1.0)

        def __init__(self):
            super().__init__()
            self.k = Mass()

    with pytest.raises(vl.ModelDefinitionError, match="ClashParameter.k is a declared parameter"):
        ClashParameter()


def test_port_connected_to_itself():
    class SelfConn(vl.Component):
        def __init__(self):
            super().__init__()
            self.m = Mass()
            self.connect(self.m.flange_a, self.m.flange_a)

    with pytest.raises(vl.ConnectError, match="m.flange_a twice"):
        SelfConn()


def test_typo_in_equations_names_component_and_member():
    class Typo(vl.Component):
        x = vl.Variable(0.0, fixed=True)
        rate = vl.Parameter(1.0)

        def equations(self):
            self.eq(self.der(self.x), self.rat)

    with pytest.raises(vl.MemberError, match=r"Typo \(Typo\) has no member 'rat'; did you mean rate") as info:
        vl.compile(Typo())
    assert isinstance(info.value, vl.ModelDefinitionError)

    class Holder(vl.Component):
        def __init__(self):
            super().__init__()
            self.inner = Typo()

    with pytest.raises(vl.MemberError, match=r"inner \(Typo\) has no member 'rat'"):
        vl.compile(Holder())


def test_raw_exception_in_equations_is_wrapped_with_the_path():
    import casadi as ca

    class Broken(vl.Component):
        x = vl.Variable(0.0, fixed=True)

        def equations(self):
            self.eq(self.der(self.x), ca.sqrtt(self.x))       # noqa: typo in a library call

    class Holder(vl.Component):
        def __init__(self):
            super().__init__()
            self.part = Broken()

    with pytest.raises(vl.ModelDefinitionError, match=r"part \(Broken\): equations\(\) raised AttributeError"):
        vl.compile(Holder())


def test_hasattr_still_works_on_components():
    m = Mass()
    assert not hasattr(m, "no_such_member")
    assert getattr(m, "no_such_member", 42) == 42


@pytest.mark.parametrize("form", ["eq", "bool"])
def test_comparison_as_an_equation(form):
    class EqCmp(vl.Component):
        x = vl.Variable(0.0, fixed=True)
        y = vl.Variable(0.0)

        def equations(self):
            self.eq(self.der(self.x), 1.0)
            if form == "eq":
                self.eq(self.y == self.x)
            else:
                self.eq(1.0 == 2.0)          # a Python bool

    with pytest.raises(vl.ModelDefinitionError, match=r"EqCmp: eq\(\) got a comparison"):
        vl.compile(EqCmp())


def test_reinit_of_an_algebraic_variable():
    class ReinitAlg(vl.Component):
        x = vl.Variable(1.0, fixed=True)
        y = vl.Variable(0.0)

        def equations(self):
            self.eq(self.der(self.x), -1.0)
            self.eq(self.y, 2 * self.x)
            self.when(self.x < 0.5, self.reinit(self.y, 5.0))

    with pytest.raises(vl.ModelDefinitionError, match=r"reinit\(y\) targets an algebraic variable"):
        vl.compile(ReinitAlg())


# ------------------------------------------------------------------ parameter assertions
class FreeBody(vl.Component):
    def __init__(self, **kw):
        super().__init__()
        from vlvl.multibody import Body, World
        self.world = World()
        self.body = Body(free=True, m=1.0, r_CM=[0.0, 0.0, 0.0], **kw)


@pytest.mark.parametrize("inertia", [
    dict(I_11=1.0, I_22=1.0, I_33=3.0),                 # I_11 + I_22 < I_33
    dict(I_11=1.0, I_22=1.0, I_33=1.0, I_21=2.0),       # not positive semi-definite
    dict(I_11=1.0, I_22=2.0, I_33=0.5, I_32=0.9),       # rotated triangle violation
])
def test_inertia_tensor_must_be_physical(inertia):
    with pytest.raises(vl.ParameterError, match=r"^body: inertia tensor .* triangle") as info:
        vl.compile(FreeBody(**inertia))
    assert "body.I_33 = " in str(info.value)


def test_inertia_checked_on_overrides_and_limits_accepted():
    model = vl.compile(FreeBody(I_11=1.0, I_22=1.0, I_33=2.0))      # flat plate: the limit
    with pytest.raises(vl.ParameterError, match="body: inertia tensor"):
        model.simulate(t_end=0.1, params={"body.I_33": 2.5})
    vl.compile(FreeBody(I_11=0.0, I_22=0.0, I_33=0.0))               # point mass
    vl.compile(FreeBody(I_11=0.0, I_22=1.0, I_33=1.0))               # thin rod
    res = model.simulate(t_end=0.1, params={"body.I_33": 1.5})
    assert np.all(np.isfinite(res["body.r_0[2]"]))


def test_assertion_must_use_parameters_only():
    class Bad(vl.Component):
        x = vl.Variable(0.0, fixed=True)

        def equations(self):
            self.eq(self.der(self.x), 1.0)
            self.assert_(self.x > 0, "x positive")

    with pytest.raises(vl.ModelDefinitionError, match="may only use parameters"):
        vl.compile(Bad())


# ------------------------------------------------------------------ output paths
@pytest.fixture(scope="module")
def short_result(msd):
    return msd.simulate(t_end=0.05)


@pytest.mark.parametrize("where", ["missing_folder", "is_a_directory", "parent_is_a_file"])
@pytest.mark.parametrize("writer", ["to_csv", "to_mcap"])
def test_unwritable_output_paths(short_result, tmp_path, where, writer):
    (tmp_path / "afile").write_text("x")
    path = {"missing_folder": tmp_path / "no" / "such" / "out.dat",
            "is_a_directory": tmp_path,
            "parent_is_a_file": tmp_path / "afile" / "out.dat"}[where]
    if writer == "to_mcap" and where == "missing_folder":
        short_result.to_mcap(path)      # the MCAP writer creates missing folders, as documented
        assert path.is_file()
        return
    with pytest.raises(vl.OutputPathError, match="cannot write") as info:
        getattr(short_result, writer)(path)
    assert str(path) in str(info.value) or str(path.parent) in str(info.value)


def test_unwritable_fmu_path(msd, tmp_path):
    with pytest.raises(vl.OutputPathError, match="cannot write the FMU"):
        msd.export_fmu(tmp_path / "no" / "such" / "m.fmu")


# ------------------------------------------------------------------ tanks
def _table():
    from vlvl.tanks import cylinder_tank_table
    tab = cylinder_tank_table(1.0, [0.5, 1.0, 2.0], 1000.0)
    return {k: np.array(v, dtype=float) for k, v in tab.items() if k != "omega"}


@pytest.mark.parametrize("key, index", [("l", (0, 1)), ("m_liq", (1,)), ("h_liq", (2,)), ("I0", (1, 0, 0))])
def test_nan_in_a_tank_table_is_reported_as_nan(key, index):
    from vlvl.tanks import Tank
    tab = _table()
    tab[key][index] = np.nan
    with pytest.raises(vl.ParameterError, match=f"table '{key}' has a non-finite value nan"):
        Tank(table=tab, nSloshModes=1)


def test_text_in_a_tank_table():
    from vlvl.tanks import Tank
    tab = _table()
    tab["zeta"] = [["a", "b", "c"]]
    with pytest.raises(vl.ParameterError, match="table 'zeta' must contain numbers"):
        Tank(table=tab, nSloshModes=1)


@pytest.mark.parametrize("kw, name", [(dict(R=-1.0, height=3.0, rho=1000.0), "R = -1.0"),
                                      (dict(R=1.0, height=0.0, rho=1000.0), "height = 0.0"),
                                      (dict(R=1.0, height=3.0, rho=float("nan")), "rho = nan"),
                                      (dict(R="1", height=3.0, rho=1000.0), "R = '1'")])
def test_tank_geometry_named(kw, name):
    from vlvl.tanks import Tank
    with pytest.raises(vl.ParameterError, match=f"Tank.cylinder: {name}"):
        Tank.cylinder(**kw)


def test_tank_theta_max_strict():
    from vlvl.tanks import Tank
    with pytest.raises(vl.ParameterError, match="theta_max = 0.0 must be greater than 0.0 rad"):
        Tank.cylinder(1.0, 3.0, 1000.0, theta_max=0.0)


# ------------------------------------------------------------------ the messages stay useful at init
def test_nan_at_the_start_names_equation_quantities_not_an_expression():
    class Div(vl.Component):
        k = vl.Parameter(0.0)
        x = vl.Variable(1.0, fixed=True)
        y = vl.Variable(0.0)

        def equations(self):
            self.eq(self.der(self.x), -self.x)
            self.eq(self.y * self.k, self.x / self.k)

    model = vl.compile(Div())
    with pytest.raises(vl.InitializationError, match=r"NaN/inf: \(root\): .*\(parameters at 0: k\)") as info:
        model.simulate(t_end=0.1)
    assert "@1" not in str(info.value)


@pytest.mark.parametrize("path", [None, 3.5])
def test_output_path_that_is_not_a_path(short_result, path):
    for writer in ("to_csv", "to_mcap"):
        with pytest.raises(vl.OutputPathError, match="path must be a str or path-like"):
            getattr(short_result, writer)(path)


def test_limits_in_the_wrong_order_are_reported():
    from vlvl.blocks import Constant, Limiter

    class Lim(vl.Component):
        def __init__(self, **kw):
            super().__init__()
            self.c = Constant(k=0.5)
            self.lim = Limiter(**kw)
            self.connect(self.c.y, self.lim.u)

    with pytest.raises(vl.ParameterError, match=r"^lim: uMax must be >= uMin \(.*lim.uMax = -1"):
        vl.compile(Lim(uMax=-1.0, uMin=1.0))
    model = vl.compile(Lim(uMax=1.0))                      # uMin = -uMax by default
    with pytest.raises(vl.ParameterError, match="lim: uMax must be >= uMin"):
        model.simulate(t_end=0.1, params={"lim.uMax": -2.0})
    assert model.simulate(t_end=0.1, params={"lim.uMax": 0.2}).final("lim.y") == pytest.approx(0.2)


def test_bad_table_values_in_blocks():
    from vlvl.blocks import KinematicPTP, TimeTable
    with pytest.raises(vl.ModelDefinitionError, match="TimeTable.table: value .* is not finite"):
        TimeTable(table=[[0.0, 1.0], [1.0, float("nan")]])
    with pytest.raises(vl.ModelDefinitionError, match="TimeTable.table: .* not a number"):
        TimeTable(table=[[0.0, "a"], [1.0, 2.0]])
    with pytest.raises(vl.ModelDefinitionError, match="KinematicPTP.qd_max"):
        KinematicPTP(qd_max=["fast"])


def test_long_equation_labels_name_quantities_not_expressions():
    import casadi as ca
    from vlvl.core.flat import FlatEq
    x, y = ca.SX.sym("tank.x"), ca.SX.sym("u#c0")
    e = ca.sin(x) * ca.cos(x) + ca.exp(ca.sin(x)) * y + ca.sqrt(x * x + 1) * ca.sin(x) + y * y
    label = FlatEq(e, "tank").label()
    assert label == "tank: equation in tank.x, u" and "@" not in label
    assert FlatEq(x - y * 0 + 1.0, "").label().startswith("(root): 0 = ")
