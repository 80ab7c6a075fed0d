"""Callisto with a TVC that carries the engine (TvcArchitecture): zero commands reproduce NoTvc, the
gimbal reaction on the body (tail-wags-dog) matches angular-momentum conservation, mass bus with the moving
engine. The propellant is left out (NoTanks) to keep the runs short; the TVC and the dry vehicle are
Callisto's."""
import math

import numpy as np
import pytest

import vlvl
from vlvl.tanks import NoTanks
from vlvl.tvc.architecture import TvcSystemIdeal
from vlvl.vehicles import Callisto
from vlvl.vehicles.callisto import CALLISTO_DRY_BODY

DEG = math.pi / 180.0


def _inputs(thrust=0.0, beta1=0.0, beta2=0.0):
    return {"Thrust": [0.0, 0.0, thrust], "beta1": beta1, "beta2": beta2, "deployCmd": False,
            "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}


def test_zero_commands_equal_notvc_within_1e_6_of_scale():
    """Axial thrust 40 kN for 1 s with zero gimbal commands: the engine stays on the axis, so the vehicle with
    the TVC (engine on its gimbal, taken out of the dry body) moves exactly like the one with NoTvc.
    Scales: the displacement of F_S (2.8 m), its speed (5.6 m/s), |Q| = 1, the total mass (2600 kg), CoM (m),
    inertia (30 000 kg.m2)."""
    res = {}
    for name, tvc in (("notvc", None), ("tvc", TvcSystemIdeal)):
        kw = dict(tanksAssembly=NoTanks())
        if tvc is None:
            kw["enable_tvc"] = False
        else:
            kw["tvc"] = tvc
        res[name] = vlvl.compile(Callisto(**kw)).simulate(t_end=1.0, dt_out=0.01, inputs=_inputs(thrust=40.0e3))
    a, b = res["notvc"], res["tvc"]
    d = a["body.r_0"] - a["body.r_0"][0]
    for name, scale in (("body.r_0", np.max(np.abs(d))), ("body.v_0", np.max(np.abs(a["body.v_0"]))),
                        ("bus.kinematics.Q", 1.0), ("bus.mass.m", CALLISTO_DRY_BODY["m"]),
                        ("bus.mass.r_CM", 4.0), ("bus.mass.I", 3.0e4)):
        err = np.max(np.abs(np.asarray(a[name]) - np.asarray(b[name])))
        assert err < 1e-6 * scale, (name, err, scale)
    assert np.max(np.abs(b["bus.kinematics.w"])) < 1e-9
    assert np.max(np.abs(b["tvc.beta1_act"])) < 1e-9 and np.max(np.abs(b["tvc.beta2_act"])) < 1e-9
    # the engine is counted in the mass bus (dry body = the rest)
    assert b["dryBody.mass"][0] == pytest.approx(CALLISTO_DRY_BODY["m"] - 150.0)


def test_gimbal_reaction_turns_the_body_as_angular_momentum_conservation_says():
    """Engine off, free fall (uniform gravity: no external torque), beta1 = 3 deg commanded: the EMAs swing
    the engine and the body turns the other way (tail-wags-dog). Angular momentum about the system's centre of
    mass stays zero, so for small angles theta_body = -beta (J_E + mu d l) / (I_B + J_E + mu d^2) with the
    reduced mass mu = m M / (m + M), d the distance between the engine and body centres of mass and l from the
    gimbal to the engine centre of mass (along z_S)."""
    model = vlvl.compile(Callisto(tvc=TvcSystemIdeal, tanksAssembly=NoTanks(), r_0_start=[0.0, 0.0, 1000.0]))
    b_cmd = 3.0 * DEG
    res = model.simulate(t_end=1.0, dt_out=0.01, inputs=_inputs(beta1=lambda t: b_cmd if t >= 0.1 else 0.0))
    p = model.parameters()
    M, I_B, z_B = p["dryBody.m"], p["dryBody.I_11"], p["dryBody.r_CM[3]"]
    m, J_E = p["tvc.engine.m"], p["tvc.engine.I_11"]
    z_g = p["r_gimbal[3]"]
    l = p["tvc.engine.r_CM[3]"]
    d = z_g + l - z_B
    mu = m * M / (m + M)
    ratio = -(J_E + mu * d * l) / (I_B + J_E + mu * d * d)
    beta = res["tvc.beta1_act"][-1]
    phi = res["bus.kinematics.euler"][-1][2]      # body rotation about x_S
    assert beta == pytest.approx(b_cmd, rel=5e-2)
    assert phi == pytest.approx(ratio * beta, rel=2e-2), (phi, ratio * beta)
    assert abs(phi) > 3e-4                          # 0.025 deg: visible in the attitude
    # and nothing else turns
    e = res["bus.kinematics.euler"][-1]
    assert abs(e[0]) < 1e-2 * abs(phi) and abs(e[1]) < 1e-2 * abs(phi)


@pytest.fixture(scope="module")
def flight():
    """``callisto-tvc`` closed loop (TvcSystemV1: EM L1, MPT functional, PDE L2 on both legs), the first 3 s
    of the ascent (40 kN) started 2 deg off in pitch (theta about y_S), so that the attitude controller
    commands beta2 at once. Dry vehicle (NoTanks) to keep the run short."""
    from vlvl.vehicles.scenarios_tvc import CallistoTvcFlight
    model = vlvl.compile(CallistoTvcFlight(vehicle=dict(angles_start=[0.0, 2.0 * DEG, 0.0], tanksAssembly=NoTanks())))
    return model.simulate(t_end=3.0, dt_out=0.01)


def test_callisto_tvc_gimbal_tracks_the_attitude_commands(flight):
    """The EMAs (position loop zeta = 0.7, omega_n = 40.3 rad/s, settling about 0.15 s) follow the gimbal
    command of the attitude loop (2 rad/s): after 0.5 s the actual angle is within 0.12 deg of the command
    (5.5 % of the 2.18 deg peak command; what is left is the lag of the EMA loop behind the moving
    command), the command of the other axis stays below 0.01 deg and is tracked within 0.002 deg."""
    r, t = flight, flight.t
    cmd2, act2 = r["vehicle.tvc.beta2_cmd"], r["vehicle.tvc.beta2_act"]
    assert np.max(np.abs(cmd2)) == pytest.approx(2.18 * DEG, rel=0.02)
    late = t > 0.5
    assert np.max(np.abs(act2 - cmd2)[late]) < 0.12 * DEG
    assert abs(act2[-1] - cmd2[-1]) < 0.01 * DEG
    cmd1, act1 = r["vehicle.tvc.beta1_cmd"], r["vehicle.tvc.beta1_act"]
    assert np.max(np.abs(cmd1)) < 0.01 * DEG
    assert np.max(np.abs(act1 - cmd1)[late]) < 0.002 * DEG
    # the strokes follow their commands (exact inverse kinematics) and the EMA 2 motor works for it
    assert np.max(np.abs(r["vehicle.tvc.x2"] - r["vehicle.tvc.x_ref2"])[late]) < 0.12 * DEG * 0.35
    assert np.max(np.abs(r["vehicle.tvc.i_q2"])) > 1.0


def test_callisto_tvc_thrust_acts_along_the_engine_axis(flight):
    """The engine frame's z axis, resolved in the mount frame (parallel to F_S), is the axis of the actual
    gimbal angles, {sin b2, -sin b1 cos b2, cos b1 cos b2} (vlvl/tvc/geometry.py), within 1e-9; the thrust
    is applied along it ({0, 0, T} in the engine frame), so it is vectored: its lateral part reaches
    T sin(2 deg)."""
    from vlvl.tvc.geometry import engine_axis
    r = flight
    R_E = np.stack([np.array([[r[f"vehicle.tvc.frame_engine.R[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])
                    for k in range(len(r.t))])
    R_M = np.stack([np.array([[r[f"vehicle.tvc.engine.frame_a.R[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])
                    for k in range(len(r.t))])
    z_M = np.einsum("kij,kj->ki", R_M, np.einsum("kji,j->ki", R_E, np.array([0.0, 0.0, 1.0])))
    b1, b2 = r["vehicle.tvc.beta1_act"], r["vehicle.tvc.beta2_act"]
    expected = np.array([np.asarray(engine_axis(x, y), float).ravel() for x, y in zip(b1, b2)])
    assert np.max(np.abs(z_M - expected)) < 1e-9
    T = r["controller.thrustMagnitude"]
    thrust = np.column_stack([r[f"controller.ThrustEngine[{i}]"] for i in (1, 2, 3)])
    assert np.max(np.abs(thrust[:, :2])) == 0.0 and np.allclose(thrust[:, 2], T)
    lateral = np.max(np.abs(T * z_M[:, 0]))
    assert lateral == pytest.approx(40.0e3 * math.sin(np.max(np.abs(b2))), rel=1e-6)
    assert lateral > 0.03 * 40.0e3


def test_callisto_tvc_attitude_stays_bounded_and_converges(flight):
    """Through the EMAs the PD loop (omega_n = 2 rad/s, zeta = 0.8) brings the 2 deg pitch error back: theta
    never exceeds its start, undershoots by less than 0.05 deg and is within 0.02 deg after 3 s; the rates
    stay below 0.04 rad/s, roll and yaw are not excited (< 0.001 deg)."""
    r = flight
    e = r["vehicle.bus.kinematics.euler"]
    theta = e[:, 1]
    assert np.max(theta) <= 2.0 * DEG + 1e-9
    assert np.min(theta) > -0.05 * DEG
    assert abs(theta[-1]) < 0.02 * DEG
    assert np.max(np.abs(r["vehicle.bus.kinematics.w"])) < 0.04
    assert np.max(np.abs(e[:, 0])) < 1e-3 * DEG and np.max(np.abs(e[:, 2])) < 1e-3 * DEG
