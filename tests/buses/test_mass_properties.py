"""bus.mass: the N-part aggregator sums every part the subsystems report (dry body, each tank's liquid
with its own inertia, any legs/TVC variant), checked against sums computed here from the parts."""
import numpy as np
import pytest

import vlvl
from vlvl.blocks.sources import Constant
from vlvl.buses import MassPart
from vlvl.multibody import Body, VectorConstant
from vlvl.vehicles import Callisto, GenericVehicle, LegsContract
from vlvl.vehicles.callisto import CALLISTO_DRY_BODY, CALLISTO_TANKS

G = 9.80665


def _inputs(thrust=(0.0, 0.0, 0.0)):
    return {"Thrust": list(thrust), "beta1": 0.0, "beta2": 0.0, "deployCmd": False,
            "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}


def _mat(i6):
    return np.array([[i6[0], i6[3], i6[4]], [i6[3], i6[1], i6[5]], [i6[4], i6[5], i6[2]]])


def _sum_parts(parts):
    """(m, r_CM, I 3x3 about r_CM) of a list of (m, r, I 3x3 about own CoM)."""
    m = sum(p[0] for p in parts)
    rc = sum(p[0] * np.asarray(p[1]) for p in parts) / m
    It = np.zeros((3, 3))
    for mk, rk, Ik in parts:
        d = np.asarray(rk) - rc
        It += Ik + mk * (d @ d * np.eye(3) - np.outer(d, d))
    return m, rc, It


@pytest.fixture(scope="module")
def callisto():
    vehicle = Callisto()
    model = vlvl.compile(vehicle)
    res = model.simulate(t_end=1.0, dt_out=0.5, inputs=_inputs(thrust=(0.0, 0.0, 40.0e3)))
    return vehicle, model, res


def test_callisto_lift_off_inertia_is_the_sum_of_its_parts(callisto):
    vehicle, _, res = callisto
    assert [p.label for p in vehicle.mass_parts()] == ["tanksAssembly.tank[1]", "tanksAssembly.tank[2]", "dryBody"]
    d = CALLISTO_DRY_BODY
    parts = [(d["m"], d["r_CM"], np.diag([d["I_11"], d["I_22"], d["I_33"]]))]
    # each tank's multibody content at lift-off (pendula at rest): the rigid liquid m0 with its tabulated
    # inertia I0 at h0 (Eqs. 1-2), every pendulum mass at h_i - l_i on the tank axis; the tables are
    # piecewise linear in the liquid mass
    for tank in vehicle.tanksAssembly.tank:
        tab = tank._table
        z0 = np.asarray(tank.parameter_value("r_tank"), float)[2]
        x = tank.tables.parameter_value("m_liq_start")
        X = tab["m_liq"]
        ms = [np.interp(x, X, tab["m"][i]) for i in range(tank.nSloshModes)]
        zs = [np.interp(x, X, tab["h"][i]) - np.interp(x, X, tab["l"][i]) for i in range(tank.nSloshModes)]
        m0 = x - sum(ms)
        h0 = (x * np.interp(x, X, tab["h_liq"]) - sum(mi * zi for mi, zi in zip(ms, zs))) / m0
        I0 = _mat([np.interp(x, X, tab["I0"][:, j]) for j in range(6)])
        parts.append((m0, [0, 0, z0 + h0], I0))
        parts += [(mi, [0, 0, z0 + zi], np.zeros((3, 3))) for mi, zi in zip(ms, zs)]
    m, rc, It = _sum_parts(parts)
    I0 = res["bus.mass.I"][0]
    assert res["bus.mass.m"][0] == pytest.approx(m, rel=1e-12)
    assert np.allclose(res["bus.mass.r_CM"][0], rc, rtol=0, atol=1e-12)
    assert np.allclose(I0, [It[0, 0], It[1, 1], It[2, 2], It[1, 0], It[2, 0], It[2, 1]], rtol=1e-10, atol=1e-8)
    # the liquid as two frozen cylinders about their own CoM gives 38,943 kg.m2 (issue 10); the pendulum
    # analog distributes the same liquid slightly differently (+28 kg.m2); the old single point mass
    # at the combined liquid CoM gave 37,020 (5 % low)
    rigid = [(d["m"], d["r_CM"][2], d["I_11"])]
    for t in CALLISTO_TANKS.values():
        R = t["radius"]
        h = t["m_liq"] / (t["density"] * np.pi * R ** 2)
        rigid.append((t["m_liq"], t["r_tank"][2] + h / 2, t["m_liq"] * (3 * R ** 2 + h ** 2) / 12))
    zc = sum(p[0] * p[1] for p in rigid) / sum(p[0] for p in rigid)
    I_rigid = sum(p[2] + p[0] * (p[1] - zc) ** 2 for p in rigid)
    assert I_rigid == pytest.approx(38943.2, abs=0.1)
    assert I0[0] == pytest.approx(I_rigid, rel=1e-3)
    assert I0[0] > 38900.0
    # each tank reports its own liquid inertia about its own CoM on the tanks bus
    assert res["tanksAssembly.bus.I_liq[1,1]"][0] == pytest.approx(res["tanksAssembly.tank[1].I_liq[1]"][0])


def test_callisto_inertia_while_draining_is_the_sum_of_the_recorded_parts(callisto):
    vehicle, _, res = callisto
    k = -1   # after 1 s of full thrust: 9.7 kg of propellant gone, tables interpolated
    d = CALLISTO_DRY_BODY
    parts = [(d["m"], d["r_CM"], np.diag([d["I_11"], d["I_22"], d["I_33"]]))]
    for j, tank in enumerate(vehicle.tanksAssembly.tank, 1):
        p = f"tanksAssembly.tank[{j}]"
        r_t = np.asarray(tank.parameter_value("r_tank"), float)
        h0 = res[f"{p}.tables.h0"][k]
        parts.append((res[f"{p}.tables.m0"][k], r_t + [0, 0, h0], _mat(res[f"{p}.tables.I0"][k])))
        for i in range(1, tank.nSloshModes + 1):
            parts.append((res[f"{p}.pendulum{i}.m"][k], r_t + res[f"{p}.pendulum{i}.r_m"][k], np.zeros((3, 3))))
    m, rc, It = _sum_parts(parts)
    assert res["bus.mass.m"][k] == pytest.approx(m, rel=1e-12)
    assert res["bus.mass.m"][0] - m == pytest.approx(40.0e3 / (420.0 * G), rel=1e-6)
    assert np.allclose(res["bus.mass.r_CM"][k], rc, rtol=0, atol=1e-10)
    assert np.allclose(res["bus.mass.I"][k], [It[0, 0], It[1, 1], It[2, 2], It[1, 0], It[2, 0], It[2, 1]],
                       rtol=1e-9, atol=1e-6)


class MassiveLegs(LegsContract):
    """A test legs variant: a rigid 120 kg ring at z = 0.8 m that reports itself with mass_parts()."""

    partial = False

    def __init__(self, **kw):
        super().__init__(**kw)
        self.ring = Body(m=120.0, r_CM=[0.0, 0.0, 0.8], I_11=30.0, I_22=30.0, I_33=60.0)
        self.connect(self.frame_struct, self.ring.frame_a)
        self.mass = Constant(k=120.0)
        self.centre = VectorConstant(k=[0.0, 0.0, 0.8])
        self.inertia = VectorConstant(k=[30.0, 30.0, 60.0, 0.0, 0.0, 0.0])

    def mass_parts(self):
        return [MassPart("legsAssembly", self.mass.y, self.centre.y, self.inertia.y)]


class SilentLegs(LegsContract):
    """A legs variant that does not say what mass it carries."""

    partial = False

    def equations(self):
        self.eq(self.frame_struct.f, np.zeros(3))
        self.eq(self.frame_struct.t, np.zeros(3))


def test_any_subsystem_adds_its_part_and_the_dynamics_agree():
    vehicle = GenericVehicle(legsAssembly=MassiveLegs())
    assert [p.label for p in vehicle.mass_parts()] == ["legsAssembly", "dryBody"]
    model = vlvl.compile(vehicle)
    p = model.parameters()
    F = 20000.0
    res = model.simulate(t_end=0.5, dt_out=0.25, inputs=_inputs(thrust=(0.0, 0.0, F)))
    m, rc, It = _sum_parts([(p["dryBody.m"], [0, 0, p["dryBody.r_CM[3]"]],
                             np.diag([p["dryBody.I_11"], p["dryBody.I_22"], p["dryBody.I_33"]])),
                            (120.0, [0, 0, 0.8], np.diag([30.0, 30.0, 60.0]))])
    assert res["bus.mass.m"][0] == pytest.approx(m)
    assert res["bus.mass.r_CM[3]"][0] == pytest.approx(rc[2], rel=1e-12)
    assert res["bus.mass.I[1]"][0] == pytest.approx(It[0, 0], rel=1e-12)
    # the sensed axial acceleration is F over the mass the bus reports (the ring is really carried)
    assert res["bus.kinematics.a[3]"][-1] == pytest.approx(F / res["bus.mass.m"][-1], rel=1e-9)


def test_a_variant_that_does_not_report_its_mass_is_rejected_by_name():
    with pytest.raises(vlvl.VlvlError, match=r"legsAssembly.*SilentLegs.*mass_parts"):
        GenericVehicle(legsAssembly=SilentLegs())


def test_a_wrong_part_is_rejected_with_the_component_path():
    class BadLegs(MassiveLegs):
        def mass_parts(self):
            return [MassPart("legsAssembly", self.mass.y, self.mass.y, self.inertia.y)]

    with pytest.raises(vlvl.VlvlError, match=r"legsAssembly.*r_CM must be a RealOutput of shape \(3,\)"):
        GenericVehicle(legsAssembly=BadLegs())
