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
