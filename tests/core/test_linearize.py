"""Trim and exact linearization: closed forms, finite-difference cross-checks, exports."""
import importlib.util
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

import vlvl as vl
from vlvl.multibody.frames import QUATERNION_GAIN
from vlvl.core.linearize import LinearizationError, _solve_algebraic
from vlvl.mechanics.translational import Fixed, Force, Mass, Spring, Damper
from vlvl.multibody import Body, FixedTranslation, ForceAndTorque, Revolute, VectorConstant, World

from .models import MassSpringDamper

ROOT = Path(__file__).resolve().parents[2]


def _example(name):
    path = ROOT / "examples" / "msl" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name.replace(".", "_"), path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.build()


def fd_state_matrix(model, point, h=1e-6):
    """Central finite differences of dx/dt over the states, algebraics re-solved at each point."""
    states, algs = model._partition(point.dummies)
    xd = [model.reduced.var_deriv[j] for j in states]
    sim = SimpleNamespace(p=point.p)
    cols = []
    for j in states:
        step = h * max(1.0, abs(point.w[j]))
        out = []
        for sgn in (1.0, -1.0):
            w = point.w.copy()
            w[j] += sgn * step
            w = _solve_algebraic(model, sim, w, point.d, point.u, point.t, point.dummies, tol=1e-15)
            out.append(w[xd])
        cols.append((out[0] - out[1]) / (2 * step))
    return np.array(cols).T


class ForcedMSD(vl.Component):
    """Mass-spring-damper driven by a force input."""

    def __init__(self, m=2.0, c=100.0, d=3.0, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.spring = Spring(c=c)
        self.damper = Damper(d=d)
        self.mass = Mass(m=m, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.force = Force()
        self.f = vl.RealInput(unit="N", description="Force on the mass")
        self.connect(self.fixed.flange, self.spring.flange_a, self.damper.flange_a)
        self.connect(self.spring.flange_b, self.damper.flange_b, self.mass.flange_a)
        self.connect(self.force.flange, self.mass.flange_b)
        self.connect(self.f, self.force.f)


def test_spring_mass_damper_exact_matrices():
    m, c, d = 2.0, 100.0, 3.0
    model = vl.compile(ForcedMSD(m=m, c=c, d=d))
    lin = model.linearize(inputs=["f"], outputs=["mass.s", "mass.v", "spring.f"])
    assert lin.state_names == ["mass.s", "mass.v"]
    np.testing.assert_allclose(lin.A, [[0, 1], [-c / m, -d / m]], rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(lin.B, [[0], [1 / m]], rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(lin.C, [[1, 0], [0, 1], [c, 0]], rtol=1e-14, atol=1e-14)
    np.testing.assert_allclose(lin.D, [[0], [0], [0]], atol=1e-14)
    wn, z = np.sqrt(c / m), d / (2 * np.sqrt(c * m))
    np.testing.assert_allclose(sorted(lin.poles().imag), [-wn * np.sqrt(1 - z * z), wn * np.sqrt(1 - z * z)],
                               rtol=1e-12)
    # static gain of the force -> position channel is 1/c
    assert abs(lin.frequency_response(0.0, "f", "mass.s")[0] - 1 / c) < 1e-14


def test_double_pendulum_small_oscillation_frequencies():
    model = vl.compile(_example("Modelica.Mechanics.MultiBody.Examples.Elementary.DoublePendulum"))
    point = model.operating_point(start={"revolute1.phi": -np.pi / 2}, params={"damper.d": 0.0})
    assert point.residual < 1e-10
    lin = model.linearize(point)
    # two steel boxes, length l = 0.5, width = height = 0.06, hinged at their ends
    rho, l, a, g = 7700.0, 0.5, 0.06, 9.80665
    mb = rho * l * a * a
    Ih = mb * (l * l + a * a) / 12 + mb * (l / 2) ** 2
    Mm = np.array([[Ih + mb * l * l, mb * l * l / 2], [mb * l * l / 2, Ih]])
    K = np.diag([(mb * l / 2 + mb * l) * g, mb * l / 2 * g])
    w_exact = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(Mm, K)).real))
    w_lin = np.sort(np.abs(lin.poles().imag))[::2]
    np.testing.assert_allclose(w_lin, w_exact, rtol=1e-9)
    assert np.max(np.abs(lin.poles().real)) < 1e-9   # undamped


def test_fourbar_closed_loop_against_finite_differences():
    model = vl.compile(_example("Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar_analytic"))
    res = model.simulate(t_end=0.3, dt_out=0.05)
    point = model.operating_point(res.at(0.2))
    assert point.residual < 1e-9
    lin = model.linearize(point)
    A_fd = fd_state_matrix(model, point)
    scale = np.max(np.abs(lin.A))
    assert np.max(np.abs(lin.A - A_fd)) <= 1e-6 * scale


class SloshingVehicle(vl.Component):
    """A free body (mass M, pitch inertia J) pushed by a body-fixed thrust T through its CoM in zero
    gravity, carrying one pendulum (point mass m, length L) hinged h above the CoM."""

    def __init__(self, M=1000.0, J=2000.0, m=200.0, L=0.8, h=0.5, **kw):
        super().__init__(**kw)
        self.world = World(g=0.0)
        self.body = Body(m=M, I_11=J, I_22=J, I_33=J, r_CM=[0.0, 0.0, 0.0], free=True)
        self.thrust = ForceAndTorque()
        self.F = vl.RealInput(shape=(3,), unit="N", description="Thrust resolved in the body frame (y: axis)")
        self.no_torque = VectorConstant(k=[0.0, 0.0, 0.0])
        self.hinge = FixedTranslation(r=[0.0, h, 0.0])
        self.rev = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.rod = FixedTranslation(r=[0.0, -L, 0.0])
        self.bob = Body(m=m, I_11=0.0, I_22=0.0, I_33=0.0, r_CM=[0.0, 0.0, 0.0])
        self.connect(self.world.frame_b, self.thrust.frame_a)
        self.connect(self.body.frame_a, self.thrust.frame_b, self.thrust.frame_resolve, self.hinge.frame_a)
        self.connect(self.hinge.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.rod.frame_a)
        self.connect(self.rod.frame_b, self.bob.frame_a)
        self.connect(self.F, self.thrust.force)
        self.connect(self.no_torque.y, self.thrust.torque)


def test_coupled_slosh_frequency_under_thrust():
    M, J, m, L, h, T = 1000.0, 2000.0, 200.0, 0.8, 0.5, 24000.0
    model = vl.compile(SloshingVehicle(M=M, J=J, m=m, L=L, h=h))
    lin = model.linearize(model.operating_point(inputs={"F": [0.0, T, 0.0]}), inputs=["F[2]"],
                          outputs=["rev.phi"])
    a0 = T / (M + m)
    w2 = a0 / L * (1 + m / M + m * h * (h - L) / J)
    osc = lin.poles()[np.abs(lin.poles().imag) > 1e-6]
    assert len(osc) == 2
    np.testing.assert_allclose(np.abs(osc.imag), np.sqrt(w2), rtol=1e-9)
    assert np.max(np.abs(osc.real)) < 1e-9
    # the rest: rigid-body integrators (0) and the quaternion norm stabilization -2k of the free body
    rest = lin.poles()[np.abs(lin.poles().imag) <= 1e-6]
    far = rest[np.abs(rest) > 1e-6]
    np.testing.assert_allclose(far.real, [-2 * QUATERNION_GAIN], rtol=1e-9)


def test_linear_and_nonlinear_agree_to_second_order():
    model = vl.compile(_example("Modelica.Mechanics.MultiBody.Examples.Elementary.DoublePendulum"))
    base = {"revolute1.phi": -np.pi / 2}
    point = model.operating_point(start=base)
    lin = model.linearize(point, outputs=["revolute1.phi", "revolute2.phi"])
    t = np.linspace(0.0, 1.0, 101)
    errs = []
    for eps in (1e-2, 5e-3):
        res = model.simulate(t_end=1.0, dt_out=0.01, start={"revolute1.phi": -np.pi / 2 + eps})
        dx0 = np.zeros(lin.nx)
        dx0[lin.state_names.index("revolute1.phi")] = eps
        dy, _ = lin.simulate(t, dx0=dx0)
        y_nl = np.stack([res["revolute1.phi"] + np.pi / 2, res["revolute2.phi"]], axis=1)
        errs.append(np.max(np.abs(np.interp(t, res.t, y_nl[:, 0]) - dy[:, 0])))
        assert errs[-1] < 5 * eps ** 2
    # the linear model is exact to first order: halving the perturbation divides the error by at least
    # about four (here about eight: at the symmetric bottom position the quadratic term vanishes)
    assert errs[0] / errs[1] > 3.5


def test_trim_finds_static_equilibrium_and_names_bad_problems():
    m, c = 2.0, 100.0
    model = vl.compile(ForcedMSD(m=m, c=c))
    # free the force: hold the mass at s = 0.05 m at rest
    pt = model.trim(free=["mass.s", "f"], targets={"mass.s": 0.05})
    assert abs(pt.inputs["f"] - c * 0.05) < 1e-9
    assert abs(pt["mass.s"] - 0.05) < 1e-12 and abs(pt["der(mass.v)"]) < 1e-9
    # equilibrium position for a given force: free s only, steady acceleration implied
    pt2 = model.trim(free=["mass.s"], inputs={"f": 3.0})
    assert abs(pt2["mass.s"] - 3.0 / c) < 1e-12
    with pytest.raises(LinearizationError, match="mass.s"):
        model.trim(free=["mass.s", "f"])            # one condition short: named
    with pytest.raises(LinearizationError, match="nosuch"):
        model.trim(free=["nosuch"])
    with pytest.raises(LinearizationError, match="not an input"):
        model.linearize(inputs=["g"])


def test_mat_export_and_python_control(tmp_path):
    scipy_io = pytest.importorskip("scipy.io")
    model = vl.compile(ForcedMSD())
    lin = model.linearize(inputs=["f"], outputs=["mass.s"])
    path = lin.to_mat(tmp_path / "lin.mat")
    data = scipy_io.loadmat(path)
    np.testing.assert_allclose(data["A"], lin.A)
    np.testing.assert_allclose(data["B"], lin.B)
    assert [str(x[0][0]) for x in data["StateName"]] == ["mass.s", "mass.v"]
    assert str(data["InputName"][0][0][0]) == "f"
    control = pytest.importorskip("control")
    sys = lin.to_control()
    np.testing.assert_allclose(np.sort_complex(control.poles(sys)), np.sort_complex(lin.poles()), rtol=1e-12)


class MassOnGap(vl.Component):
    """A mass pushed by a constant force onto an elastic gap (contact for s < 0)."""

    def __init__(self, m=1.0, c=1e4, **kw):
        super().__init__(**kw)
        from vlvl.mechanics.translational import ElastoGap
        self.fixed = Fixed()
        self.gap = ElastoGap(c=c, d=0.0)
        self.mass = Mass(m=m, s=vl.Start(0.05, fixed=True), v=vl.Start(0.0, fixed=True))
        self.force = Force()
        self.f = vl.RealInput(unit="N")
        self.connect(self.fixed.flange, self.gap.flange_a)
        self.connect(self.gap.flange_b, self.mass.flange_a)
        self.connect(self.force.flange, self.mass.flange_b)
        self.connect(self.f, self.force.f)


def test_mode_dependent_linearization_after_events():
    m, c = 1.0, 1e4
    model = vl.compile(MassOnGap(m=m, c=c))
    res = model.simulate(t_end=0.5, dt_out=1e-3, inputs={"f": -10.0})
    assert any("gap" in d for _, d in res.events)
    t_free = 0.05                                   # falling towards the gap
    t_contact = res.t[np.argmin(res["mass.s"])]     # deepest penetration: in contact
    assert res.at("mass.s", t_free) > 0 > res.at("mass.s", t_contact)
    A_free = model.linearize(res.at(t_free), inputs=["f"]).A
    A_contact = model.linearize(res.at(t_contact), inputs=["f"]).A
    np.testing.assert_allclose(A_free, [[0, 1], [0, 0]], atol=1e-12)
    np.testing.assert_allclose(A_contact, [[0, 1], [-c / m, 0]], rtol=1e-12, atol=1e-12)


@pytest.fixture(scope="module")
def callisto_hover():
    from vlvl.vehicles import Callisto
    model = vl.compile(Callisto())
    point = model.trim("hover", start={"body.r_0[3]": 10.0})
    return model, point


def test_callisto_hover_trim(callisto_hover):
    model, point = callisto_hover
    m0 = point["bus.mass.m"]
    g = model.parameters()["world.g"]
    assert abs(point.inputs["Thrust[3]"] - m0 * g) <= 1e-9 * m0 * g      # thrust = weight
    assert abs(point["der(body.v_0[3])"]) < 1e-9
    assert point.residual < 1e-8
    assert abs(point["body.r_0[3]"] - 10.0) < 1e-12


def test_callisto_linearization_against_finite_differences(callisto_hover):
    model, point = callisto_hover
    lin = model.linearize(point, inputs=["Thrust[1]"], outputs=["bus.kinematics.euler[2]"])
    A_fd = fd_state_matrix(model, point)
    assert np.max(np.abs(lin.A - A_fd)) <= 1e-6 * np.max(np.abs(lin.A))
    # slosh: one lightly damped pair per tank and lateral axis; pitch channel: the notch (zero) pairs
    osc = lin.poles()[lin.poles().imag > 1e-3]
    assert len(osc) == 4
    zeta = -osc.real / np.abs(osc)
    assert np.all((zeta > 0) & (zeta < 0.01))
    zeros = lin.zeros("Thrust[1]", "bus.kinematics.euler[2]")
    zosc = zeros[zeros.imag > 1e-3]
    assert len(zosc) == 2           # the yaw pairs are invisible from pitch; two notch pairs remain
    for z in zosc:                  # each zero pair lies next to a slosh pole pair
        assert np.min(np.abs(np.abs(osc) - abs(z)) / abs(z)) < 0.05
