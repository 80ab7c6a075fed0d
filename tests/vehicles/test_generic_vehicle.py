"""GenericVehicle and Callisto: closed-form rigid-body checks, slot contracts, registry and CLI."""
import numpy as np
import pytest

import vlvl
from vlvl.multibody.frames import axes_rotations, from_Q
from vlvl.vehicles import Callisto, GenericVehicle, NoContact, NoLegs

G = 9.80665


def _inputs(thrust=(0.0, 0.0, 0.0), F_rcs=(0.0, 0.0, 0.0), T_rcs=(0.0, 0.0, 0.0)):
    return {"Thrust": list(thrust), "beta1": 0.0, "beta2": 0.0, "deployCmd": False,
            "F_rcs": list(F_rcs), "T_rcs": list(T_rcs)}


@pytest.fixture(scope="module")
def generic_model():
    return vlvl.compile(GenericVehicle())


def _R(angles):
    return np.array(vlvl.ca.DM(axes_rotations((3, 2, 1), angles)))


def test_free_fall_matches_closed_form():
    v0 = np.array([3.0, -1.0, 20.0])
    r0 = np.array([0.0, 5.0, 100.0])
    model = vlvl.compile(GenericVehicle(r_0_start=list(r0), v_0_start=list(v0),
                                        angles_start=[0.3, 0.2, -0.1], w_0_start=[0.0, 0.0, 0.4]))
    res = model.simulate(t_end=3.0, dt_out=0.05, inputs=_inputs(), rtol=1e-10, atol=1e-10)
    t = res.t
    # the centre of mass follows the parabola (F_S's origin also turns about it: w != 0)
    r_cm = res["bus.mass.r_CM"][0]
    r = np.array([r0_ + np.array(vlvl.ca.DM(from_Q(q))).T @ r_cm
                  for r0_, q in zip(res["body.r_0"], res["bus.kinematics.Q"])])
    rc0 = r[0]
    vc0 = v0 + np.cross(_R([0.3, 0.2, -0.1]).T @ (_R([0.3, 0.2, -0.1]) @ [0.0, 0.0, 0.4]),
                        r[0] - r0)
    exact = rc0 + np.outer(t, vc0) - 0.5 * G * np.outer(t ** 2, [0.0, 0.0, 1.0])
    err = np.max(np.abs(r - exact))
    assert err < 1e-6, err
    # weightless: the sensed (non-gravitational) acceleration of the centre of mass is zero
    a, w, z = res["bus.kinematics.a"], res["bus.kinematics.w"], res["bus.kinematics.z"]
    a_cm = a + np.cross(z, r_cm) + np.cross(w, np.cross(w, r_cm))
    assert np.max(np.abs(a_cm)) < 1e-8


def test_axial_thrust_through_com_gives_f_over_m_without_rotation(generic_model):
    m = generic_model.parameters()["dryBody.m"]
    F = 15000.0
    res = generic_model.simulate(t_end=2.0, dt_out=0.05, inputs=_inputs(thrust=(0.0, 0.0, F)))
    a = F / m - G
    assert np.max(np.abs(res["body.r_0[3]"] - 0.5 * a * res.t ** 2)) < 1e-7
    assert np.max(np.abs(res["bus.kinematics.a[3]"] - F / m)) < 1e-9
    assert np.max(np.abs(res["bus.kinematics.w"])) < 1e-12
    assert np.max(np.abs(res["bus.kinematics.euler"])) < 1e-12


def test_axial_thrust_on_tilted_vehicle_follows_the_body_axis():
    angles = [0.0, 0.2, 0.1]
    model = vlvl.compile(GenericVehicle(angles_start=angles))
    m = model.parameters()["dryBody.m"]
    F = 12000.0
    res = model.simulate(t_end=1.0, dt_out=0.05, inputs=_inputs(thrust=(0.0, 0.0, F)))
    a_w = _R(angles).T @ np.array([0.0, 0.0, F / m]) - np.array([0.0, 0.0, G])
    exact = 0.5 * np.outer(res.t ** 2, a_w)
    assert np.max(np.abs(res["body.r_0"] - exact)) < 1e-7
    assert np.max(np.abs(res["bus.kinematics.w"])) < 1e-12


def test_off_axis_thrust_gives_analytic_angular_acceleration(generic_model):
    p = generic_model.parameters()
    m = p["dryBody.m"]
    I = np.diag([p["dryBody.I_11"], p["dryBody.I_22"], p["dryBody.I_33"]])
    r_cm = np.array([p[f"dryBody.r_CM[{i}]"] for i in (1, 2, 3)])
    r_g = np.array([p[f"r_gimbal[{i}]"] for i in (1, 2, 3)])
    F = np.array([300.0, -200.0, 9000.0])
    res = generic_model.simulate(t_end=0.2, dt_out=0.01, inputs=_inputs(thrust=F))
    z_exact = np.linalg.solve(I, np.cross(r_g - r_cm, F))
    z0 = res["bus.kinematics.z"][0]
    assert np.max(np.abs(z0 - z_exact)) < 1e-9 * max(1.0, np.max(np.abs(z_exact)))
    # acceleration of the F_S origin at t = 0 (w = 0): a_cm + z x (r_0 - r_cm)
    a_cm = F / m
    a_origin = a_cm + np.cross(z_exact, -r_cm)
    assert np.max(np.abs(res["bus.kinematics.a"][0] - a_origin)) < 1e-8
    # small-time rotation: w ~ z t (gyroscopic terms are second order)
    w = res["bus.kinematics.w"]
    k = 5
    assert np.max(np.abs(w[k] - z_exact * res.t[k])) < 1e-3 * np.max(np.abs(z_exact)) * res.t[k]


def test_rcs_torque_spins_about_the_com(generic_model):
    p = generic_model.parameters()
    T = np.array([0.0, 0.0, 30.0])
    res = generic_model.simulate(t_end=1.0, dt_out=0.1, inputs=_inputs(T_rcs=T))
    w3 = res["bus.kinematics.w[3]"]
    assert np.max(np.abs(w3 - T[2] / p["dryBody.I_33"] * res.t)) < 1e-9


def test_wrong_slot_variant_is_rejected_with_the_slot_name():
    with pytest.raises(vlvl.SlotError, match=r"tvc.*NoLegs.*TvcContract"):
        GenericVehicle(tvc=NoLegs())
    with pytest.raises(vlvl.SlotError, match=r"legsAssembly.*NoContact"):
        GenericVehicle(legsAssembly=NoContact())
    with pytest.raises(vlvl.SlotError, match=r"tanksAssembly"):
        GenericVehicle(tanksAssembly=NoLegs())


def test_callisto_compiles_and_simulates_one_second():
    vehicle = Callisto()
    # legs and TVC are opt-in (docs/legs.md, docs/tvc.md: compile and run cost); NoTvc is the ideal gimbal
    assert not vehicle.enableTvc and not vehicle.enableLegs
    assert type(vehicle.legsAssembly).__name__ == "NoLegs" and type(vehicle.tvc).__name__ == "NoTvc"
    assert type(Callisto(enable_tvc=True).tvc).__name__ == "TvcSystemV1"
    assert type(Callisto(enable_legs=True).legsAssembly).__name__ == "LegsAssembly"
    assert Callisto(enable_legs=False).enableLegs is False
    assert Callisto(enable_tvc=False).enableTvc is False
    model = vlvl.compile(vehicle)
    m0 = model.parameters()["dryBody.m"]
    res = model.simulate(t_end=1.0, dt_out=0.01, inputs=_inputs(thrust=(0.0, 0.0, 40.0e3)))
    assert res.t[-1] == pytest.approx(1.0)
    # lift-off mass: dry + LOX + LH2, full tanks; drained at |Thrust| / (Isp g0)
    from vlvl.vehicles.callisto import CALLISTO_ISP, CALLISTO_TANKS
    m = res["bus.mass.m"]
    liq = {k: d["m_liq"] for k, d in CALLISTO_TANKS.items()}
    assert m[0] == pytest.approx(m0 + liq["LOX"] + liq["LH2"], rel=1e-12)
    assert m[0] == pytest.approx(4000.0)
    mdot = 40.0e3 / (CALLISTO_ISP * G)
    assert np.max(np.abs(m - (m[0] - mdot * res.t))) < 1e-6
    # centre of mass at lift-off: each liquid at half its fill height above its tank bottom
    z = m0 * model.parameters()["dryBody.r_CM[3]"]
    for d in CALLISTO_TANKS.values():
        fill = d["m_liq"] / (d["density"] * np.pi * d["radius"] ** 2)
        z += d["m_liq"] * (d["r_tank"][2] + fill / 2)
    assert res["bus.mass.r_CM[3]"][0] == pytest.approx(z / m[0], rel=1e-9)
    assert res["bus.kinematics.r_0[3]"][-1] > 0.0   # T/W > 1
    assert "tanksAssembly.bus.theta1_norm[2,1]" in res
def test_registry_names_and_cli_info(capsys):
    from vlvl.apps.cli import main
    from vlvl.apps.scenarios import Registry
    reg = Registry()
    assert {"generic-vehicle", "callisto"} <= set(reg.model_names())
    assert "callisto-slosh" in reg.scenario_names()
    assert main(["info", "callisto"]) == 0
    out = capsys.readouterr().out
    assert "Callisto" in out and "body.r_0[3]" in out and "Thrust[1]" in out


def test_callisto_slosh_scenario_phases():
    from vlvl.apps.scenarios import Registry
    sc = Registry().scenario("callisto-slosh")
    res = vlvl.compile(sc.build()).simulate(t_end=sc.t_end, dt_out=0.1, params=sc.params)
    t = res.t
    sup = res["controller.suppressSloshing"] > 0.5
    coast = (t > 30.6) & (t < 39.9)
    assert np.all(sup[coast]) and not np.any(sup[(t < 30.4) | (t > 40.1)])
    # coast: zero longitudinal (non-gravitational) acceleration; powered: T/m
    a3 = res["vehicle.bus.kinematics.a[3]"]
    assert np.max(np.abs(a3[coast])) < 0.05
    assert np.all(a3[(t < 29.9) | (t > 40.6)] > 9.0)
    # the attitude loop tracks the tilt programme (theta about y_S, phi about x_S)
    E = res["vehicle.bus.kinematics.euler"]
    for tk, theta_ref, phi_ref in ((14.9, 4.0, 3.0), (29.9, -2.0, 0.0), (43.9, -8.0, 0.0), (50.0, -4.0, 0.0)):
        k = min(np.searchsorted(t, tk), len(t) - 1)
        assert abs(E[k, 1] - theta_ref * DEG_) < 0.2 * DEG_, (tk, E[k] / DEG_)
        assert abs(E[k, 2] - phi_ref * DEG_) < 0.2 * DEG_, (tk, E[k] / DEG_)
    # slosh (paper Fig. 27): LH2 (tank[2]) oscillates in ascent, is brought to neutral and held while
    # suppressed, and is released after re-ignition
    th = res["vehicle.tanksAssembly.bus.theta1_norm"]          # (time, tank, axis about x_S / y_S)
    ascent, held = (t > 5.0) & (t < 30.0), (t > 33.0) & (t < 40.0)
    assert np.max(np.abs(th[ascent, 1, :])) > 0.1
    assert np.max(np.abs(th[held])) < 0.01
    assert np.max(np.abs(th[t > 44.0, 1, :])) > 10 * np.max(np.abs(th[held, 1, :]))
    m = res["vehicle.bus.mass.m"]
    assert m[0] == pytest.approx(4000.0)
    assert np.all(np.diff(m[held]) == pytest.approx(0.0, abs=1e-6))
    # the figures docs/callisto.md states (generated by scripts/callisto_report.py) are this run's
    import re
    from pathlib import Path
    doc = (Path(__file__).resolve().parents[2] / "docs" / "callisto.md").read_text()

    def figure(label):
        return float(re.search(re.escape(label) + r"[^|]*\| ([\d.e+-]+)", doc).group(1))
    assert figure("LH2 max abs(theta1_norm) in ascent") == pytest.approx(np.max(np.abs(th[t < 30.0, 1, :])), rel=0.03)
    assert figure("LH2 max abs(theta1_norm) after the tilt at 44 s") == pytest.approx(
        np.max(np.abs(th[t > 44.0, 1, :])), rel=0.03)
    assert figure("mass at 0 s / at 50 s") == pytest.approx(m[0], rel=1e-6)


DEG_ = np.pi / 180.0


def test_dotted_access_on_components_is_one_based_like_the_recorded_names():
    from vlvl.tanks import Tank
    vehicle = Callisto()
    tank2 = vehicle["tanksAssembly.tank[2]"]
    assert tank2 is vehicle.tanksAssembly.tank[1] and isinstance(tank2, Tank)
    assert vehicle.find("tanksAssembly.tank[2].pendulum1") is tank2.pendulum1
    assert vehicle["tanksAssembly.tank[1].nSloshModes"] == 1          # structural parameter: its value
    assert vehicle["dryBody.m"].decl.unit == "kg"                       # tunable: its declaration
    assert vehicle["Thrust[3]"].path == "Thrust[3]"                     # an element of a vector port
    assert vehicle["bus.kinematics"] is vehicle.bus.kinematics
    with pytest.raises(vlvl.VlvlError, match=r"tank\[1\] \.\. tank\[2\] \(1-based\), not tank\[3\]"):
        vehicle["tanksAssembly.tank[3]"]
    with pytest.raises(vlvl.VlvlError, match=r"tanksAssembly has no member 'tankz'; it has: .*tank\[1\]"):
        vehicle["tanksAssembly.tankz"]
    with pytest.raises(vlvl.VlvlError, match=r"index 4 out of 1..3"):
        vehicle["Thrust[4]"]


def test_dotted_access_on_models(generic_model):
    info = generic_model["bus.kinematics.r_0[3]"]
    assert info.unit == "m" and info.name == "bus.kinematics.r_0[3]"
    assert generic_model["dryBody.m"].kind == "parameter" and generic_model["dryBody.m"].unit == "kg"
    names = [v.name for v in generic_model.find("bus.mass")]
    assert names[0] == "bus.mass.m" and "bus.mass.I[6]" in names and len(names) == 10
    assert [v.name for v in generic_model.find("body.r_0")] == [f"body.r_0[{i}]" for i in (1, 2, 3)]
    assert len(generic_model.find("bus.kinematics.euler[*]")) == 3
    with pytest.raises(vlvl.VlvlError, match=r"'bus.mass' is not a variable but contains 10"):
        generic_model["bus.mass"]
    with pytest.raises(vlvl.VlvlError, match=r"did you mean .*dryBody.m"):
        generic_model["dryBody.mm"]


def test_one_gravity_setting_with_planet_presets():
    from vlvl.vehicles.generic_vehicle import GRAVITY_PRESETS
    model = vlvl.compile(GenericVehicle(gravity="moon", r_0_start=[0.0, 0.0, 100.0]))
    assert model.parameters()["world.g"] == GRAVITY_PRESETS["moon"] == 1.62
    res = model.simulate(t_end=2.0, dt_out=0.5, inputs=_inputs())
    assert np.allclose(res["body.r_0[3]"], 100.0 - 0.5 * 1.62 * res.t ** 2, rtol=0, atol=1e-9)
    # tunable without recompiling: Mars
    res = model.simulate(t_end=2.0, dt_out=0.5, inputs=_inputs(), params={"world.g": GRAVITY_PRESETS["mars"]})
    assert np.allclose(res["body.r_0[3]"], 100.0 - 0.5 * 3.71 * res.t ** 2, rtol=0, atol=1e-9)
    # hovering: thrust = m g gives zero sensed-acceleration error and no motion
    m = model.parameters()["dryBody.m"]
    res = model.simulate(t_end=1.0, dt_out=0.5, inputs=_inputs(thrust=(0.0, 0.0, m * 1.62)))
    assert np.max(np.abs(res["body.r_0[3]"] - 100.0)) < 1e-9
    assert res["bus.kinematics.a[3]"][-1] == pytest.approx(1.62)
    with pytest.raises(vlvl.VlvlError, match=r"gravity = 'pluto': unknown preset; choose one of earth, moon, mars"):
        GenericVehicle(gravity="pluto")
    assert Callisto(gravity="Mars").world.parameter_value("g") == 3.71


def test_callisto_propellant_load_argument():
    v = Callisto(load={"LOX": 900.0})
    assert v["tanksAssembly.tank[1].tables.m_liq_start"] == pytest.approx(900.0)
    assert v["tanksAssembly.tank[2].tables.m_liq_start"] == pytest.approx(215.0)
    half = Callisto(load=0.5)
    assert half["tanksAssembly.tank[2].tables.m_liq_start"] == pytest.approx(107.5)
    with pytest.raises(vlvl.VlvlError, match=r"LOX load 2000 kg must be within \(0, 1357.0\] kg"):
        Callisto(load={"LOX": 2000.0})
    with pytest.raises(vlvl.VlvlError, match=r"unknown tanks \['RP1'\]"):
        Callisto(load={"RP1": 10.0})
