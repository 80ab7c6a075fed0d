"""TVC gimbal kinematics (vlvl/tvc/geometry.py): exact inverse map (angles -> strokes) checked against an
independent construction, the forward map (strokes -> angles) as its inverse, the linear limit and bad input."""
import math

import casadi as ca
import numpy as np
import pytest

from vlvl.core.errors import ParameterError
from vlvl.tvc.geometry import (TvcGeometry, engine_axis, gimbal_angles_of_axis, gimbal_rotation,
                               gimbal_angles_from_strokes, strokes)

DEG = math.pi / 180.0
GEOM = TvcGeometry()


def _rot_active(axis, a):
    """Active rotation matrix (numpy, independent of vlvl's MSL helpers)."""
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def test_gimbal_rotation_is_the_cardan_sequence_x_then_y():
    b1, b2 = 4.0 * DEG, -7.0 * DEG
    # engine axes in the mount frame: first beta1 about x_M, then beta2 about the new y
    A = _rot_active("x", b1) @ _rot_active("y", b2)
    R = gimbal_rotation(b1, b2)               # MSL: v_E = R v_M, so R' = A
    assert np.max(np.abs(R.T - A)) < 1e-15
    z = engine_axis(b1, b2)
    assert np.max(np.abs(z - A[:, 2])) < 1e-15
    assert gimbal_angles_of_axis(z) == pytest.approx((b1, b2), abs=1e-15)
    # symbolic and numeric versions agree
    s1, s2 = ca.SX.sym("b1"), ca.SX.sym("b2")
    Rs = ca.Function("R", [s1, s2], [gimbal_rotation(s1, s2)])(b1, b2)
    assert np.max(np.abs(np.array(Rs) - R)) < 1e-15


@pytest.mark.parametrize("b1,b2", [(0.0, 0.0), (3 * DEG, 0.0), (0.0, -5 * DEG), (6 * DEG, 6 * DEG),
                                   (-8 * DEG, 4 * DEG), (15 * DEG, -12 * DEG)])
def test_inverse_kinematics_equals_the_attachment_distance(b1, b2):
    A = _rot_active("x", b1) @ _rot_active("y", b2)
    x1, x2 = strokes(b1, b2, TvcGeometry(twist="cardan"))
    for i, x in ((1, x1), (2, x2)):
        L = np.linalg.norm(A @ GEOM.attach(i) - GEOM.anchor(i))
        assert x == pytest.approx(L - GEOM.neutral_length(i), abs=1e-15)
    # and the forward map recovers the angles (Newton on the exact equations), both conventions
    assert gimbal_angles_from_strokes(x1, x2, TvcGeometry(twist="cardan")) == pytest.approx((b1, b2), abs=1e-12)
    assert gimbal_angles_from_strokes(*strokes(b1, b2, GEOM), GEOM) == pytest.approx((b1, b2), abs=1e-12)


def test_twist_free_orientation_of_a_spherical_gimbal():
    from vlvl.tvc.geometry import engine_rotation, engine_axis
    b1, b2 = 5 * DEG, -4 * DEG
    R = engine_rotation(b1, b2, "tilt")
    assert np.max(np.abs(R @ R.T - np.eye(3))) < 1e-15
    assert np.max(np.abs(R[2, :] - engine_axis(b1, b2))) < 1e-15       # same nozzle axis as the Cardan chain
    # rotation axis in the x-y plane: no twist about the nozzle axis
    W = R - R.T
    assert abs(W[0, 1]) < 1e-15
    # and it is the Cardan chain followed by a roll gamma = -beta1*beta2/2 about the nozzle axis (to third
    # order): R_tilt = R_z(gamma) R_cardan
    Rc = engine_rotation(b1, b2, "cardan")
    D = R @ Rc.T                                                       # = R_z(gamma), MSL convention
    assert abs(D[2, 2] - 1.0) < 1e-15
    roll = math.atan2(D[0, 1], D[0, 0])
    assert roll == pytest.approx(-0.5 * b1 * b2, rel=2e-2)
    # strokes of the two conventions differ at second order
    xt = TvcGeometry(twist="tilt").strokes(b1, b2)
    xc = TvcGeometry(twist="cardan").strokes(b1, b2)
    assert 1e-7 < abs(xt[1] - xc[1]) < 1e-4
    with pytest.raises(ParameterError, match="twist"):
        TvcGeometry(twist="screw")


def test_small_angle_limit_is_the_lever_arm_and_large_angles_are_not_linear():
    # Callisto geometry: actuator 1 at y = 0.35 m (lever arm for beta1), actuator 2 at x = 0.35 m (beta2)
    J = GEOM.jacobian(0.0, 0.0)
    assert J[0, 0] == pytest.approx(-0.35, abs=1e-14)   # beta1 > 0 lifts the +y attachment: shorter
    assert J[1, 1] == pytest.approx(0.35, abs=1e-14)    # beta2 > 0 lowers the +x attachment: longer
    assert abs(J[0, 1]) < 1e-14 and abs(J[1, 0]) < 1e-14
    b = 6.0 * DEG
    x1, _ = strokes(b, 0.0, GEOM)        # single-axis deflection: tilt and Cardan coincide
    lin = J[0, 0] * b
    # exact: L = |(0, r cos b + h sin b, r sin b - h cos b) - (0, r, H)| with r = 0.35, h = 0.25, H = 0.45
    r, h, H = 0.35, 0.25, 0.45
    exact = math.hypot(r * math.cos(b) + h * math.sin(b) - r, r * math.sin(b) - h * math.cos(b) - H) - (h + H)
    assert x1 == pytest.approx(exact, abs=1e-15)
    assert abs(x1 - lin) > 1e-4 * abs(lin)               # the nonlinearity is visible at 6 deg ...
    assert abs(x1 - lin) < 5e-2 * abs(lin)               # ... and small


def test_cross_coupling_at_combined_deflection():
    # with both angles deflected each stroke also depends on the other angle (second order)
    x1a, x2a = strokes(5 * DEG, 0.0, GEOM)
    x1b, x2b = strokes(5 * DEG, 5 * DEG, GEOM)
    assert abs(x1b - x1a) > 1e-5
    assert abs(x2b - strokes(0.0, 5 * DEG, GEOM)[1]) > 1e-6


def test_bad_geometry_is_refused_with_the_field_named():
    with pytest.raises(ParameterError, match="anchor1"):
        TvcGeometry(anchor1=(0.0, 0.35))
    with pytest.raises(ParameterError, match="actuator 2 has zero length"):
        TvcGeometry(anchor2=(0.35, 0.0, -0.25))
    with pytest.raises(ParameterError, match="independently"):
        TvcGeometry(attach2=(0.0, 0.35, -0.25), anchor2=(0.0, 0.35, 0.45))
    with pytest.raises(ParameterError, match="out of reach"):
        GEOM.gimbal_angles_from_strokes(5.0, 5.0)
