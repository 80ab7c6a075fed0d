"""Tank and TanksAssembly: analytic cylinder data, momentum of a free vehicle, Eqs. 1-2 while draining,
empty event, nSloshModes = 0, data checks, contracts."""
import numpy as np
import pytest

import vlvl as vl
from vlvl import multibody as mb
from vlvl.blocks import BooleanConstant
from vlvl.tanks import (NoTanks, Tank, TankContract, TanksAssembly, TanksAssemblyContract, cylinder_slosh,
                        cylinder_tank_table)

G = 9.80665


class FixedTankRig(vl.Component):
    """A tank fixed in the world (gravity -z, tank axis +z); mdot and the flag as inputs."""

    mdot = vl.RealInput(unit="kg/s")
    suppress = vl.BooleanInput()

    def __init__(self, tank, g=G, **kw):
        super().__init__(**kw)
        self.world = mb.World(g=g, n=[0.0, 0.0, -1.0])
        self.fixed = mb.Fixed()
        self.tank = tank
        self.connect(self.fixed.frame_b, self.tank.frame_a)
        self.connect(self.mdot, self.tank.mdot)
        self.connect(self.suppress, self.tank.suppressSloshing)


def period(t, y):
    i = np.flatnonzero((y[:-1] < 0) & (y[1:] >= 0))
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return float(np.mean(np.diff(tc)))


# ------------------------------------------------------------------------- analytic cylinder
@pytest.mark.parametrize("fill", [0.37, 1.3, 2.61])
def test_cylinder_frequency_and_slosh_mass_through_the_tank(fill):
    """Three modes of the analytic cylinder table, measured in the simulated tank (axial a = 5 m/s2)."""
    R, H, rho, a = 1.0, 3.0, 1000.0, 5.0
    tank = Tank.cylinder(R, H, rho, fill0=fill, n_modes=3, theta_start=[[0.01, 0.0], [0.0, 0.01], [0.01, 0.0]],
                         g=a)
    model = vl.compile(FixedTankRig(tank, g=a))
    ref = cylinder_slosh(R, fill, rho, g=a, n_modes=3).modes
    res = model.simulate(t_end=8 * 2 * np.pi / ref[0].omega, dt_out=0.002, inputs=dict(mdot=0.0, suppress=False))
    for i, axis in ((1, 1), (2, 2), (3, 1)):
        omega = 2 * np.pi / period(res.t, res[f"tank.theta{i}[{axis}]"])
        assert abs(omega / ref[i - 1].omega - 1) < 0.01               # measured: < 3e-4 (table interpolation)
        assert abs(res[f"tank.pendulum{i}.m"][0] / ref[i - 1].m - 1) < 0.01   # measured: < 1e-3
        assert abs(res[f"tank.pendulum{i}.l"][0] / ref[i - 1].l - 1) < 0.01
    m_liq = rho * np.pi * R ** 2 * fill
    assert abs(res["tank.m_liq"][0] / m_liq - 1) < 1e-12
    assert abs(res["tank.fill"][0] - fill) < 1e-12


class ThrustedStage(vl.Component):
    """No gravity: a stage sliding along its axis (z) pushed by a constant force, carrying a tank."""

    force = vl.RealInput(shape=(3,), unit="N")
    mdot = vl.RealInput(unit="kg/s")
    suppress = vl.BooleanInput()

    def __init__(self, tank, **kw):
        super().__init__(**kw)
        self.world = mb.World(g=0.0)
        self.fixed = mb.Fixed()
        self.slider = mb.Prismatic(n=[0.0, 0.0, 1.0])
        self.stage = mb.Body(m=200.0, r_CM=[0.0, 0.0, 0.0])
        self.push = mb.WorldForce()
        self.tank = tank
        self.connect(self.fixed.frame_b, self.slider.frame_a)
        self.connect(self.slider.frame_b, self.stage.frame_a, self.push.frame_b, self.tank.frame_a)
        self.connect(self.force, self.push.force)
        self.connect(self.suppress, self.tank.suppressSloshing)
        self.connect(self.mdot, self.tank.mdot)


def test_frequency_under_thrust_acceleration_is_sqrt_a_over_l():
    """The restoring field is a real (non-gravitational) axial acceleration a = F / m_total."""
    tank = Tank.cylinder(0.7, 2.0, 1000.0, fill0=1.0, n_modes=1, theta_start=[[0.0, 0.01]])
    model = vl.compile(ThrustedStage(tank))
    F = 2.0e4
    res = model.simulate(t_end=12.0, dt_out=0.002, inputs=dict(force=[0.0, 0.0, F], mdot=0.0, suppress=False))
    a = res["tank.pendulum1.a_axial"]
    m_tot = 200.0 + 1000.0 * np.pi * 0.49
    assert np.max(np.abs(a / (F / m_tot) - 1)) < 1e-4           # measured 2.8e-5: second order in the angle
    l_ = res["tank.pendulum1.l"][0]
    omega = 2 * np.pi / period(res.t, res["tank.theta1[2]"])
    assert abs(omega / np.sqrt(np.mean(a) / l_) - 1) < 5e-3      # measured: 6e-7
    assert abs(res.final("slider.v") - F / m_tot * 12.0) < 1e-6 * F / m_tot * 12.0


def test_coast_with_suppressed_sloshing_and_relight():
    """Paper §8.1: thrust, then a coast (no axial acceleration) with suppressSloshing = true, then thrust
    again with the flag cleared: the pendulum returns to neutral within tSuppress and stays there."""
    tank = Tank.cylinder(0.7, 2.0, 1000.0, fill0=1.0, n_modes=2, theta_start=[[0.08, 0.0], [0.0, 0.03]],
                         tSuppress=1.0)
    model = vl.compile(ThrustedStage(tank))
    F = 2.0e4
    t_cut, t_relight = 3.0, 8.0
    res = model.simulate(t_end=12.0, dt_out=0.005, inputs={
        "force[1]": 0.0, "force[2]": 0.0, "force[3]": ([0.0, t_cut, t_cut, t_relight, t_relight, 12.0],
                                                       [F, F, 0.0, 0.0, F, F]),
        "mdot": 0.0, "suppress": lambda t: t_cut <= t < t_relight})
    t = res.t
    amp = np.max([np.hypot(res[f"tank.theta{i}[1]"], res[f"tank.theta{i}[2]"]) for i in (1, 2)], axis=0)
    assert amp[t < t_cut].max() > 0.07
    coast = (t > t_cut + 0.05) & (t < t_relight - 0.05)
    # no thrust: only the swinging pendula's reaction accelerates the stage axially, and that dies out
    a_thrust = F / (200.0 + 1000.0 * np.pi * 0.49)
    assert np.max(np.abs(res["tank.pendulum1.a_axial"][coast])) < 2e-3 * a_thrust
    assert np.max(np.abs(res["tank.pendulum1.a_axial"][(t > t_cut + 2.0) & (t < t_relight)])) < 1e-9
    assert amp[(t >= t_cut + 1.0) & (t < t_relight)].max() < 2e-3 * 0.08
    assert amp[t >= t_relight].max() < 2e-3 * 0.08
    assert np.all(res["tank.theta1_norm[1]"] == res["tank.theta1[1]"] / 0.35)


def test_static_tank_loads_the_structure_with_its_weight_at_its_centre():
    tank = Tank.cylinder(0.6, 2.0, 800.0, fill0=1.1, n_modes=2, r_tank=[0.3, -1.0, 0.2])
    model = vl.compile(FixedTankRig(tank))
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs=dict(mdot=0.0, suppress=False))
    m = 800.0 * np.pi * 0.36 * 1.1
    f = np.array([res.final(f"tank.f_liq[{i}]") for i in (1, 2, 3)])
    t = np.array([res.final(f"tank.t_liq[{i}]") for i in (1, 2, 3)])
    c = np.array([res.final(f"tank.r_CM_liq[{i}]") for i in (1, 2, 3)])
    assert np.allclose(c, [0.3, -1.0, 0.2 + 0.55], atol=1e-9)    # static CoM preserved (Eq. 2)
    assert np.allclose(f, [0.0, 0.0, -m * G], rtol=0, atol=1e-6 * m * G)
    assert np.allclose(t, np.cross(c, f), atol=1e-6 * m * G)


# ---------------------------------------------------------------------- momentum of a free body
class FreeVehicle(vl.Component):
    """Free body carrying two sloshing tanks (three pendula), no gravity, no external load."""

    mdot = vl.RealInput(shape=(2,), unit="kg/s")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = mb.World(g=0.0)
        self.body = mb.Body(m=800.0, free=True, r_CM=[0.0, 0.0, 0.0], I_11=900.0, I_22=300.0, I_33=900.0,
                            w_0_start=[0.05, 0.3, -0.1], v_0_start=[1.0, 0.0, 0.0])
        t1 = Tank.cylinder(0.8, 2.0, 1100.0, fill0=1.2, n_modes=2, r_tank=[0.2, 0.5, 0.1],
                           theta_start=[[0.1, -0.05], [0.02, 0.03]], w_start=[[0.0, 0.4], [0.1, 0.0]])
        t2 = Tank.cylinder(0.8, 1.5, 400.0, fill0=1.0, n_modes=1, r_tank=[-0.1, -1.8, 0.0],
                           theta_start=[[0.0, 0.15]], w_start=[[-0.3, 0.0]])
        self.tanks = TanksAssembly(tanks=[t1, t2])
        self.flag = BooleanConstant(k=False)
        self.connect(self.body.frame_a, self.tanks.frame_a)
        self.connect(self.flag.y, self.tanks.suppressSloshing)
        self.connect(self.mdot, self.tanks.mdot)


def _momentum(res):
    n = res.t.size

    def vec(name):
        return np.stack([res[f"{name}[{i}]"] for i in (1, 2, 3)], 1)

    def mat(name):
        return np.stack([np.stack([res[f"{name}[{i},{j}]"] for j in (1, 2, 3)], -1) for i in (1, 2, 3)], 1)

    P, H = np.zeros((n, 3)), np.zeros((n, 3))

    def add(m, rc, vc, I=None, R=None, w=None):  # noqa: E741
        P[:] += m[:, None] * vc
        H[:] += m[:, None] * np.cross(rc, vc)
        if I is not None:
            H[:] += np.einsum("tji,tjk,tk->ti", R, I, w)      # R' I w, I and w in the body frame

    b = "body.frame_a"
    add(np.full(n, 800.0), vec(b + ".r_0"), vec(b + ".v_0"),
        np.broadcast_to(np.diag([900.0, 300.0, 900.0]), (n, 3, 3)), mat(b + ".R"), vec(b + ".w"))
    for k, modes in ((1, 2), (2, 1)):
        lq = f"tanks.tank[{k}].liquid"
        R, w, rcm = mat(lq + ".frame_a.R"), vec(lq + ".frame_a.w"), vec(lq + ".r_CM")
        r0 = vec(lq + ".frame_a.r_0") + np.einsum("tji,tj->ti", R, rcm)
        v0 = vec(lq + ".frame_a.v_0") + np.einsum("tji,tj->ti", R, np.cross(w, rcm))
        iv = np.stack([res[f"{lq}.I[{i}]"] for i in range(1, 7)], 1)
        I = np.zeros((n, 3, 3))  # noqa: E741
        for (i, j), c in zip(((0, 0), (1, 1), (2, 2), (1, 0), (2, 0), (2, 1)), iv.T):
            I[:, i, j] = I[:, j, i] = c
        add(res[lq + ".m"], r0, v0, I, R, w)
        for i in range(1, modes + 1):
            pm = f"tanks.tank[{k}].pendulum{i}.mass"
            add(res[pm + ".m"], vec(pm + ".frame_a.r_0"), vec(pm + ".frame_a.v_0"))
    return P, H


def test_free_vehicle_conserves_linear_and_angular_momentum():
    model = vl.compile(FreeVehicle())
    res = model.simulate(t_end=10.0, dt_out=0.01, inputs=dict(mdot=np.zeros(2)))
    P, H = _momentum(res)
    dP = np.max(np.abs(P - P[0])) / np.linalg.norm(P[0])
    dH = np.max(np.abs(H - H[0])) / np.linalg.norm(H[0])
    assert dP < 1e-8 and dH < 1e-7      # integration error at rtol 1e-8 over 10 s (measured: 4e-10 and 4e-9..4e-8)
    # the pendula really move (relative to the body) and the body really tumbles
    assert np.ptp(res["tanks.tank[1].pendulum1.theta[2]"]) > 0.1
    assert np.ptp(res["body.w_a[1]"]) > 1e-3


# --------------------------------------------------------------- draining: Eqs. 1-2, empty event
@pytest.fixture(scope="module")
def draining():
    tank = Tank.cylinder(0.5, 1.0, 1000.0, fill0=0.6, n_modes=3, n_table=12,
                         theta_start=[[0.05, 0.0], [0.0, 0.02], [0.01, 0.01]])
    model = vl.compile(FixedTankRig(tank))
    m_start = 1000.0 * np.pi * 0.25 * 0.6
    m_empty = tank._table["m_liq"][0]
    mdot = 20.0
    t_empty = (m_start - m_empty) / mdot
    res = model.simulate(t_end=t_empty + 3.0, dt_out=0.01, inputs=dict(mdot=mdot, suppress=False))
    return res, m_start, m_empty, mdot, t_empty


def test_static_properties_hold_at_every_instant_while_draining(draining):
    res, *_ = draining
    tb = "tank.tables"
    m_liq, h_liq, m0, h0 = (res[f"{tb}.{k}"] for k in ("m_liq", "h_liq", "m0", "h0"))
    m = np.array([res[f"{tb}.m{i}"] for i in (1, 2, 3)])
    h = np.array([res[f"{tb}.h{i}"] for i in (1, 2, 3)])
    l = np.array([res[f"{tb}.l{i}"] for i in (1, 2, 3)])  # noqa: E741
    eq1 = m0 + m.sum(0) - m_liq
    eq2 = m0 * h0 + (m * (h - l)).sum(0) - m_liq * h_liq
    assert np.max(np.abs(eq1) / m_liq) < 1e-9                     # measured: ~1e-16
    assert np.max(np.abs(eq2) / (m_liq * h_liq)) < 1e-9             # measured: 2.7e-11 (h0 from Newton)
    assert np.ptp(m_liq) > 0.8 * m_liq[0]                         # the run crossed most of the table
    # pendulum data follow the fill level: mass of the first mode against the analytic value mid-run
    k = np.argmin(np.abs(res.t - 0.4 * res.t[-1]))
    ref = cylinder_slosh(0.5, float(res["tank.fill"][k]), 1000.0, n_modes=1).modes[0]
    assert abs(m[0, k] / ref.m - 1) < 0.02


def test_empty_tank_is_an_event_and_never_negative(draining):
    res, m_start, m_empty, mdot, t_empty = draining
    m_liq = res["tank.m_liq"]
    t = res.t
    before = t < t_empty - 1e-6
    assert np.max(np.abs(m_liq[before] - (m_start - mdot * t[before]))) < 1e-6
    # the crossing is localized to ~1e-9 s: only the left-limit row of the event lies below, by mdot * dt
    assert m_liq.min() >= m_empty - 1e-6
    after = t > t_empty - 1e-6
    after[np.flatnonzero(after)[0]] = False                       # left limit of the event row
    assert np.all(np.abs(m_liq[after] - m_empty) < 1e-12)
    assert np.all(res["tank.tables.mdot_eff"][after] == 0.0)
    assert np.all(res["tank.tables.empty"][after] == 1.0)
    empty_events = [te for te, text in res.events if "when fired in tank.tables" in text]
    assert len(empty_events) == 1 and abs(empty_events[0] - t_empty) < 1e-6
    # every table breakpoint passed is an exact event (duplicated left/right rows)
    rows = res.t[np.flatnonzero(np.diff(res.t) == 0)]
    assert len(rows) == len(res.events) >= 8


# ------------------------------------------------------------------------------ structure
def test_no_slosh_modes_removes_every_pendulum_state():
    tank = Tank(table=cylinder_tank_table(1.0, np.linspace(0.1, 3.0, 8), 1000.0, n_modes=1),
                nSloshModes=0, m_liq_start=5000.0)
    model = vl.compile(FixedTankRig(tank))
    assert model.states() == ["tank.tables.m_liq"]
    assert not any("pendulum" in c.path for c in tank.walk())
    res = model.simulate(t_end=1.0, dt_out=0.1, inputs=dict(mdot=100.0, suppress=False))
    assert abs(res.final("tank.m_liq") - 4900.0) < 1e-8
    assert np.all(res["tank.theta1[1]"] == 0.0)
    one = vl.compile(FixedTankRig(Tank(table=cylinder_tank_table(1.0, np.linspace(0.1, 3.0, 8), 1000.0, n_modes=1),
                                       nSloshModes=1, m_liq_start=5000.0)))
    assert len(one.states()) == 5 and sum("pendulum1.universal" in s for s in one.states()) == 4


def test_invalid_data_rejected_at_construction():
    tab = cylinder_tank_table(1.0, [0.5, 1.0, 2.0], 1000.0, n_modes=2)
    bad = dict(tab, m0=tab["m0"] * np.array([1.0, 1.001, 1.0]))
    with pytest.raises(vl.ParameterError, match="Eq. 1 violated at table row 1"):
        Tank(table=bad, nSloshModes=2)
    bad = dict(tab, h0=tab["h0"] + np.array([0.0, 0.0, 1e-3]))
    with pytest.raises(vl.ParameterError, match="Eq. 2 violated at table row 2"):
        Tank(table=bad, nSloshModes=2)
    with pytest.raises(vl.ParameterError, match="nSloshModes = 3 but the table has 2 modes"):
        Tank(table=tab, nSloshModes=3)
    with pytest.raises(vl.ParameterError, match="strictly increasing"):
        Tank(table=dict(tab, m_liq=tab["m_liq"][::-1]), nSloshModes=1)
    with pytest.raises(vl.ParameterError, match="'m0' and 'h0'"):
        Tank(table={k: v for k, v in tab.items() if k not in ("m0",)}, nSloshModes=1)
    # derive_rigid_part fills m0, h0 from Eqs. 1-2 and reproduces the analytic table
    derived = Tank(table={k: v for k, v in tab.items() if k not in ("m0", "h0")}, nSloshModes=2,
                   derive_rigid_part=True)
    assert np.allclose(derived._table["m0"], tab["m0"], rtol=1e-12)
    assert np.allclose(derived._table["h0"], tab["h0"], rtol=1e-12)
    with pytest.raises(vl.ParameterError, match="below the first table row"):
        Tank(table=tab, nSloshModes=1, m_liq_start=1.0)


def test_thrust_mode_splits_flow_by_mixture_ratio():
    class Vehicle(vl.Component):
        thrust = vl.RealInput(unit="N")

        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = mb.World(n=[0.0, 0.0, -1.0])
            self.fixed = mb.Fixed()
            self.tanks = TanksAssembly(tanks=[Tank.cylinder(0.5, 1.0, 1140.0, n_modes=1),
                                              Tank.cylinder(0.5, 1.0, 420.0, n_modes=1)],
                                       massFlow="thrust", Isp=320.0, mixtureRatio=3.4)
            self.flag = BooleanConstant(k=False)
            self.connect(self.fixed.frame_b, self.tanks.frame_a)
            self.connect(self.flag.y, self.tanks.suppressSloshing)
            self.connect(self.thrust, self.tanks.thrust)

    res = vl.compile(Vehicle()).simulate(t_end=2.0, dt_out=0.1, inputs=dict(thrust=-4.0e4))
    total = 4.0e4 / (320.0 * G)
    d_ox = res["tanks.m_liq[1]"][0] - res.final("tanks.m_liq[1]")
    d_fu = res["tanks.m_liq[2]"][0] - res.final("tanks.m_liq[2]")
    assert abs(d_ox / (2.0 * total * 3.4 / 4.4) - 1) < 1e-9
    assert abs(d_fu / (2.0 * total / 4.4) - 1) < 1e-9
    m_tot = res["tanks.m_liq_total"]
    assert np.allclose(m_tot, res["tanks.m_liq[1]"] + res["tanks.m_liq[2]"], rtol=1e-12)


class SlotVehicle(vl.Component):
    tanks = vl.Slot(TanksAssemblyContract, default=NoTanks)
    bus = vl.Port(vl.Bus)

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = mb.World(n=[0.0, 0.0, -1.0])
        self.body = mb.Body(m=2.0, free=True, r_CM=[0.0, 0.0, 0.0])
        self.flag = BooleanConstant(k=False)
        self.connect(self.body.frame_a, self.tanks.frame_a)
        self.connect(self.flag.y, self.tanks.suppressSloshing)
        self.connect(self.bus, self.tanks.bus)
        if self.tanks.nTanks:                  # the mass-flow input exists only with tanks
            self.mdot_src = _VectorConstant(n=self.tanks.nTanks)
            self.connect(self.mdot_src.y, self.tanks.mdot)


class _VectorConstant(vl.Component):
    """Zero vector source of size n."""

    def __init__(self, n, **kw):
        super().__init__(**kw)
        self.y = vl.RealOutput(shape=(n,), unit="kg/s")

    def equations(self):
        self.eq(self.y, np.zeros(self.y.shape[0]))


def test_contracts_none_variant_and_slot():
    from vlvl.core.slots import contract_problems
    tank = Tank.cylinder(0.5, 1.0, 1000.0, n_modes=1)
    assert contract_problems(tank, TankContract) == []
    assert contract_problems(TanksAssembly(tanks=[Tank.cylinder(0.5, 1.0, 1000.0)]), TanksAssemblyContract) == []
    res = vl.compile(SlotVehicle()).simulate(t_end=1.0, dt_out=0.5)
    assert res.final("tanks.m_liq_total") == 0.0
    assert abs(res.final("body.v_0[3]") + G) < 1e-9               # nothing loads the body
    full = SlotVehicle(tanks=TanksAssembly(tanks=[Tank.cylinder(0.5, 1.0, 1000.0, n_modes=1)]))
    res = vl.compile(full).simulate(t_end=1.0, dt_out=0.5)
    assert abs(res.final("tanks.m_liq_total") - 1000.0 * np.pi * 0.25) < 1e-9
    assert abs(res.final("body.v_0[3]") + G) < 1e-6               # free fall: the liquid is weightless


def test_slosh_analog_follows_the_actual_axial_acceleration():
    """A tank tabulated for Earth gravity, flown on the Moon: frequency and damping are those of the
    analytic cylinder at 1.62 m/s2 (zeta ~ g^-1/4, Mikishev-Dorozhkin), not the table's."""
    R, H, rho, nu, fill, g_moon = 1.0, 3.0, 900.0, 1e-4, 1.3, 1.62
    tank = Tank.cylinder(R, H, rho, fill0=fill, n_modes=1, nu=nu, theta_start=[[0.02, 0.0]],   # table at G
                         zetaExponent=0.25)
    model = vl.compile(FixedTankRig(tank, g=g_moon))
    moon = cylinder_slosh(R, fill, rho, g=g_moon, nu=nu).modes[0]
    earth = cylinder_slosh(R, fill, rho, g=G, nu=nu).modes[0]
    assert moon.zeta / earth.zeta == pytest.approx((G / g_moon) ** 0.25, rel=1e-12)
    res = model.simulate(t_end=10 * 2 * np.pi / moon.omega, dt_out=0.005, inputs=dict(mdot=0.0, suppress=False))
    # damper at t = 0: C = 2 zeta(a) m l^2 omega(a), omega(a) = sqrt(a / l)
    m, l = res["tank.pendulum1.m"][0], res["tank.pendulum1.l"][0]
    assert res["tank.pendulum1.omega"][0] == pytest.approx(moon.omega, rel=2e-3)
    assert res["tank.pendulum1.C_theta"][0] == pytest.approx(2 * moon.zeta * m * l ** 2 * moon.omega, rel=5e-3)
    th = res["tank.theta1[1]"]
    omega = 2 * np.pi / period(res.t, th)
    assert omega == pytest.approx(moon.omega, rel=5e-3)
    # envelope decay exp(-zeta omega t) from the first and last positive peaks
    pk = np.flatnonzero((th[1:-1] > th[:-2]) & (th[1:-1] >= th[2:])) + 1
    zeta = np.log(th[pk[0]] / th[pk[-1]]) / (omega * (res.t[pk[-1]] - res.t[pk[0]]))
    assert zeta == pytest.approx(moon.zeta, rel=0.03)
    assert abs(zeta / earth.zeta - 1) > 0.3          # the Earth table value would be 36 % low


def test_initial_liquid_mass_is_a_load_argument_and_an_ordinary_start_override():
    R, H, rho = 0.5, 2.0, 1000.0
    full = rho * np.pi * R ** 2 * H
    asm = TanksAssembly(tanks=[Tank.cylinder(R, H, rho), Tank.cylinder(R, H, rho)], massFlow="input",
                        load=[0.5 * full, 0.25 * full])
    assert asm["tank[1].tables.m_liq_start"] == pytest.approx(0.5 * full)
    with pytest.raises(vl.VlvlError, match=r"tank\[2\].*load 2000 kg is outside the tank's table"):
        TanksAssembly(tanks=[Tank.cylinder(R, H, rho), Tank.cylinder(R, H, rho)], load=[100.0, 2000.0])
    with pytest.raises(vl.VlvlError, match=r"load gives 1 masses for 2 tanks"):
        TanksAssembly(tanks=[Tank.cylinder(R, H, rho), Tank.cylinder(R, H, rho)], load=[100.0])

    class Rig(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = mb.World(g=G, n=[0.0, 0.0, -1.0])
            self.fixed = mb.Fixed()
            self.tanks = TanksAssembly(tanks=[Tank.cylinder(R, H, rho)], massFlow="input")
            self.flow = mb.VectorConstant(k=[0.0])
            self.off = BooleanConstant(k=False)
            self.connect(self.fixed.frame_b, self.tanks.frame_a)
            self.connect(self.flow.y, self.tanks.mdot)
            self.connect(self.off.y, self.tanks.suppressSloshing)

    model = vl.compile(Rig())
    res = model.simulate(t_end=0.1, dt_out=0.1, start={"tanks.tank[1].tables.m_liq": 0.3 * full})
    assert res["tanks.tank[1].m_liq"][0] == pytest.approx(0.3 * full, rel=1e-12)
    assert res["tanks.tank[1].fill"][0] == pytest.approx(0.3 * H, rel=1e-9)
    # the static load on the structure is the weight of that liquid
    assert -res["tanks.f_liq[3]"][0] == pytest.approx(0.3 * full * G, rel=1e-8)


def test_pendulum_beyond_theta_max_is_reported_not_silent():
    """The analog is valid for |theta| <= theta_max: a tank released at 0.2 rad with theta_max = 0.1 rad
    reports its excursion (res.metadata["validity"], a ValidityWarning naming the tank and the mode); the
    same release with the default theta_max (0.35 rad) reports nothing."""
    import warnings
    tank = Tank.cylinder(1.0, 3.0, 1000.0, fill0=1.3, n_modes=1, theta_start=[[0.2, 0.0]])
    model = vl.compile(FixedTankRig(tank))
    runs = {}
    for theta_max in (0.35, 0.1):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = model.simulate(t_end=2.0, dt_out=0.01, inputs=dict(mdot=0.0, suppress=False),
                                 params={"tank.theta_max": theta_max})
        runs[theta_max] = (res, [w for w in caught if issubclass(w.category, vl.ValidityWarning)])
    res, caught = runs[0.35]
    assert res.metadata["validity"] == [] and caught == []
    res, caught = runs[0.1]
    (v,) = res.metadata["validity"]
    assert v["name"] == "tank.theta1_norm[1]" and v["component"] == "tank" and v["t_first"] == 0.0
    assert v["worst"] == pytest.approx(2.0, rel=1e-6)                     # 0.2 rad / 0.1 rad at the release
    assert len(caught) == 1 and "slosh mode 1" in str(caught[0].message)
