"""The contact assembly on a vehicle: Callisto (dry, no tanks) dropped upright on the ring of contact points of
its aft skirt. At rest the normal forces sum to the weight and every point has the analytic static
penetration; with no thrust the mechanical energy (rigid body, contact springs, patches) never rises."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.contact import ContactPoints, Ground, skirt_and_side_points
from vlvl.multibody.frames import from_Q
from vlvl.tanks import NoTanks
from vlvl.vehicles import Callisto, NoContact
from vlvl.vehicles.callisto import CALLISTO_DRY_BODY

G = 9.80665
N_RING, RADIUS, C_BODY = 8, 0.55, 2.0e6
INPUTS = {"Thrust": [0.0, 0.0, 0.0], "beta1": 0.0, "beta2": 0.0, "deployCmd": 0, "F_rcs": [0.0, 0.0, 0.0],
          "T_rcs": [0.0, 0.0, 0.0]}


@pytest.fixture(scope="module")
def skirt_model():
    pts = skirt_and_side_points(RADIUS, n_ring=N_RING)
    # the body points with the stick/slip brakes on a 1 kg patch (the default for body points is regularized)
    veh = Callisto(tanksAssembly=NoTanks(), contact=ContactPoints(nFeet=0, r_points=pts, c_body=C_BODY,
                                                                   bodyTangential="compliant", m_patch=1.0),
                   r_0_start=[0.0, 0.0, 0.01], v_0_start=[0.0, 0.0, -0.5])
    return vl.compile(veh)


@pytest.fixture(scope="module")
def skirt_drop(skirt_model):
    """Dropped with a lateral velocity: the friction stops the skirt, the vehicle rocks on its ring."""
    return skirt_model.simulate(t_end=0.6, dt_out=0.01, rtol=1e-7, atol=1e-9, inputs=INPUTS,
                                start={"body.v_0[1]": 0.05})


def test_at_rest_the_ring_carries_the_weight_with_the_static_penetration(skirt_model):
    res = skirt_model.simulate(t_end=1.0, dt_out=0.05, rtol=1e-7, atol=1e-9, inputs=INPUTS)
    W = CALLISTO_DRY_BODY["m"] * G
    assert res["contact.normalForceTotal"][-1] == pytest.approx(W, rel=1e-3)
    delta = np.array([res[f"contact.point[{k}].penetration"][-1] for k in range(1, N_RING + 1)])
    assert delta == pytest.approx(W / (N_RING * C_BODY), rel=1e-3)   # upright, centre of mass on the axis
    assert res["contact.bodyContact"][-1] == 1
    assert np.max(np.abs(res["body.v_0[3]"][-10:])) < 1e-4


def _mechanical_energy(res):
    dry = CALLISTO_DRY_BODY
    m, r_cm = dry["m"], np.array(dry["r_CM"])
    I = np.diag([dry["I_11"], dry["I_22"], dry["I_33"]])
    r0 = np.column_stack([res[f"body.r_0[{k}]"] for k in (1, 2, 3)])
    v0 = np.column_stack([res[f"body.v_0[{k}]"] for k in (1, 2, 3)])
    w = np.column_stack([res[f"body.w_a[{k}]"] for k in (1, 2, 3)])
    Q = np.column_stack([res[f"body.Q[{k}]"] for k in (1, 2, 3, 4)])
    E = np.zeros(len(res.t))
    for i in range(len(res.t)):
        R = np.array(vl.ca.DM(from_Q(Q[i] / np.linalg.norm(Q[i]))))
        v_cm = v0[i] + R.T @ np.cross(w[i], r_cm)
        z_cm = r0[i, 2] + (R.T @ r_cm)[2]
        E[i] = 0.5 * m * v_cm @ v_cm + 0.5 * w[i] @ I @ w[i] + m * G * z_cm
    for k in range(1, N_RING + 1):
        pre = f"contact.point[{k}]"
        delta = np.maximum(res[f"{pre}.penetration"], 0.0)
        tie = np.column_stack([res[f"{pre}.q[{j}]"] - res[f"{pre}.p[{j}]"] for j in (1, 2)])
        u = np.column_stack([res[f"{pre}.u[{j}]"] for j in (1, 2)])
        E += 0.5 * C_BODY * delta ** 2 + 0.5 * 2.0e6 * np.sum(tie ** 2, axis=1) + 0.5 * 1.0 * np.sum(u ** 2, axis=1)
    return E


def test_with_no_thrust_the_mechanical_energy_never_rises(skirt_drop):
    assert skirt_drop["body.v_0[1]"][0] == 0.05
    E = _mechanical_energy(skirt_drop)
    scale = 0.5 * CALLISTO_DRY_BODY["m"] * (0.5 ** 2 + 0.05 ** 2)     # kinetic energy at the start
    assert np.max(np.diff(E)) < 1e-4 * scale
    assert E[-1] < E[0] - 0.5 * scale                                  # the contact dissipates


def test_vehicle_contact_wiring_errors():
    with pytest.raises(vl.VlvlError, match="foot ports"):
        Callisto(tanksAssembly=NoTanks(), contact=ContactPoints(nFeet=4))
    with pytest.raises(vl.VlvlError, match="NoContact"):
        Callisto(tanksAssembly=NoTanks(), contact=NoContact(), ground=Ground())
    with pytest.raises(vl.VlvlError, match="no contact point"):
        ContactPoints(nFeet=0)
