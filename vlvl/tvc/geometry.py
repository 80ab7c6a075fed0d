"""Gimbal kinematics of a two-actuator TVC: gimbal angles <-> actuator strokes through the real
attachment geometry (exact, not linearized).

Frames and angles
-----------------
* Mount frame ``F_M``: the structure frame at the gimbal point (parallel to F_S, ``z`` towards
  the nose).
* Engine frame ``F_E``: origin at the gimbal point, ``z_E`` along the nozzle axis towards the nose
  (the thrust direction). It is reached from ``F_M`` by a rotation ``beta1`` about ``x_M``, then
  ``beta2`` about the new ``y`` axis (Cardan sequence 1-2, the angles "about the engine frame x and
  y axes" of :class:`~vlvl.vehicles.GenericVehicle`); MSL transformation matrix
  ``R_ME = R_y(beta2) R_x(beta1)`` (``v_E = R_ME v_M``). The engine axis resolved in ``F_M`` is
  ``z_E = {sin(beta2), -sin(beta1) cos(beta2), cos(beta1) cos(beta2)}``, so
  ``beta2 = asin(z_E[1])``, ``beta1 = atan2(-z_E[2], z_E[3])`` (:func:`gimbal_angles_of_axis`); a
  rotation of the engine about its own axis (roll, held by the flex-seal torsional stiffness)
  does not change ``beta1``/``beta2``.
* Actuator ``i`` runs from its anchorage point ``A_i`` (fixed in ``F_M``, from the gimbal point) to
  its attachment point ``B_i`` (fixed in ``F_E``, from the gimbal point). Its length is
  ``L_i = |R_ME' B_i - A_i|``; the **stroke** is ``x_i = L_i - L_i0`` with ``L_i0`` the length at
  ``beta1 = beta2 = 0`` (``x > 0``: extension, the sign of ``vlvl.tvc.interfaces``).

The inverse kinematics (angles -> strokes, :func:`strokes`) is closed form; the forward map (strokes
-> angles, :func:`gimbal_angles_from_strokes`) is solved by Newton's method on the exact equations
(quadratic convergence, the Jacobian is analytic). The orientation that goes with the two angles is
the twist-free one of a spherical gimbal (``twist="tilt"``: the flex seal holds the torsion at zero)
or the Cardan chain of a universal gimbal (``twist="cardan"``), :func:`engine_rotation`.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..core.errors import ParameterError

#: Assumed attachment geometry of Callisto's TVC (m; no public source, see docs/tvc.md): actuator 1
#: acts on ``beta1`` (on the ``+y_M`` side), actuator 2 on ``beta2`` (on the ``+x_M`` side); both
#: anchored 0.45 m above the gimbal plane on the thrust frame, attached 0.25 m below it on the
#: nozzle, lever arm 0.35 m, neutral length 0.70 m.
CALLISTO_ANCHOR1 = (0.0, 0.35, 0.45)
CALLISTO_ANCHOR2 = (0.35, 0.0, 0.45)
CALLISTO_ATTACH1 = (0.0, 0.35, -0.25)
CALLISTO_ATTACH2 = (0.35, 0.0, -0.25)


def gimbal_rotation(beta1, beta2):
    """MSL transformation matrix ``R_ME`` (mount -> engine, ``v_E = R_ME v_M``) of the gimbal angles.

    Works on floats (returns a numpy array) and on CasADi expressions (returns SX/MX)."""
    sym = isinstance(beta1, (ca.SX, ca.MX)) or isinstance(beta2, (ca.SX, ca.MX))
    if sym:
        c1, s1, c2, s2 = ca.cos(beta1), ca.sin(beta1), ca.cos(beta2), ca.sin(beta2)
        Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c1, s1), ca.horzcat(0, -s1, c1))
        Ry = ca.vertcat(ca.horzcat(c2, 0, -s2), ca.horzcat(0, 1, 0), ca.horzcat(s2, 0, c2))
        return Ry @ Rx
    c1, s1, c2, s2 = np.cos(beta1), np.sin(beta1), np.cos(beta2), np.sin(beta2)
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, c1, s1], [0.0, -s1, c1]])
    Ry = np.array([[c2, 0.0, -s2], [0.0, 1.0, 0.0], [s2, 0.0, c2]])
    return Ry @ Rx


def _is_sym(*a):
    return any(isinstance(x, (ca.SX, ca.MX)) for x in a)


def engine_rotation(beta1, beta2, twist="tilt"):
    """MSL transformation matrix mount -> engine of the engine orientation that points the nozzle axis
    at ``(beta1, beta2)``.

    ``twist="cardan"``: the Cardan chain itself (:func:`gimbal_rotation`, a universal gimbal, zero roll
    coordinate). ``twist="tilt"``: the twist-free orientation of a spherical joint whose flex seal
    holds the torsion at zero, i.e. the rotation about an axis in the mount's x-y plane that takes
    ``z_M`` to the engine axis ``z_E``: ``A = I + [v]x + [v]x^2 / (1 + c)`` with ``v = z_M x z_E``,
    ``c = z_M . z_E`` (Rodrigues, smooth at zero); it differs from the Cardan chain by a roll of about
    ``-beta1 beta2 / 2``.
    """
    if twist == "cardan":
        return gimbal_rotation(beta1, beta2)
    if twist != "tilt":
        raise ParameterError(f"engine_rotation: twist must be 'tilt' or 'cardan', got {twist!r}")
    z = engine_axis(beta1, beta2)
    if _is_sym(beta1, beta2):
        v = ca.vertcat(-z[1], z[0], 0.0)
        c = z[2]
        V = ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]), ca.horzcat(-v[1], v[0], 0))
        A = ca.SX.eye(3) + V + V @ V / (1.0 + c)
        return A.T
    v = np.array([-z[1], z[0], 0.0])
    c = z[2]
    V = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return (np.eye(3) + V + V @ V / (1.0 + c)).T


def engine_axis(beta1, beta2):
    """Engine axis ``z_E`` resolved in the mount frame (unit vector)."""
    if isinstance(beta1, (ca.SX, ca.MX)) or isinstance(beta2, (ca.SX, ca.MX)):
        return ca.vertcat(ca.sin(beta2), -ca.sin(beta1) * ca.cos(beta2), ca.cos(beta1) * ca.cos(beta2))
    return np.array([np.sin(beta2), -np.sin(beta1) * np.cos(beta2), np.cos(beta1) * np.cos(beta2)])


def gimbal_angles_of_axis(z):
    """``(beta1, beta2)`` of an engine axis ``z`` resolved in the mount frame (need not be unit)."""
    if isinstance(z, (ca.SX, ca.MX)):
        n = ca.sqrt(ca.dot(z, z))
        return ca.atan2(-z[1], z[2]), ca.asin(z[0] / n)
    z = np.asarray(z, float)
    return float(np.arctan2(-z[1], z[2])), float(np.arcsin(z[0] / np.linalg.norm(z)))


@dataclass(frozen=True)
class TvcGeometry:
    """Attachment geometry of the two actuators (m, from the gimbal point).

    Attributes
    ----------
    anchor1, anchor2 : 3-vectors (m)
        Anchorage points ``A_1``, ``A_2`` on the structure, resolved in the mount frame.
    attach1, attach2 : 3-vectors (m)
        Attachment points ``B_1``, ``B_2`` on the engine, resolved in the engine frame.
    twist : {"tilt", "cardan"}
        Engine orientation for given angles (:func:`engine_rotation`): "tilt" for a spherical gimbal
        with a torsion-free flex seal (default), "cardan" for a universal gimbal.
    """

    anchor1: tuple = CALLISTO_ANCHOR1
    anchor2: tuple = CALLISTO_ANCHOR2
    attach1: tuple = CALLISTO_ATTACH1
    attach2: tuple = CALLISTO_ATTACH2
    twist: str = "tilt"
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self):
        if self.twist not in ("tilt", "cardan"):
            raise ParameterError(f"TvcGeometry.twist: 'tilt' or 'cardan', got {self.twist!r}")
        for name in ("anchor1", "anchor2", "attach1", "attach2"):
            v = np.asarray(getattr(self, name), float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise ParameterError(f"TvcGeometry.{name}: a finite 3-vector (m) is needed, got {getattr(self, name)!r}")
            object.__setattr__(self, name, tuple(float(x) for x in v))
        for i in (1, 2):
            if self.neutral_length(i) < 1e-6:
                raise ParameterError(f"TvcGeometry: actuator {i} has zero length at neutral (anchor{i} = attach{i})")
        J = self.jacobian(0.0, 0.0)
        if abs(np.linalg.det(J)) < 1e-9:
            raise ParameterError("TvcGeometry: the two actuators do not control beta1 and beta2 independently "
                                 f"(singular stroke Jacobian at neutral, {J.tolist()})")

    def anchor(self, i):
        return np.asarray(self.anchor1 if i == 1 else self.anchor2, float)

    def attach(self, i):
        return np.asarray(self.attach1 if i == 1 else self.attach2, float)

    def neutral_length(self, i) -> float:
        """Length ``L_i0`` of actuator ``i`` at ``beta1 = beta2 = 0`` (m)."""
        return float(np.linalg.norm(self.attach(i) - self.anchor(i)))

    def lengths(self, beta1, beta2):
        """Actuator lengths ``(L_1, L_2)`` (m) at the gimbal angles (floats or CasADi expressions)."""
        R = engine_rotation(beta1, beta2, self.twist)
        out = []
        for i in (1, 2):
            if isinstance(R, (ca.SX, ca.MX)):
                d = R.T @ ca.DM(self.attach(i)) - ca.DM(self.anchor(i))
                out.append(ca.sqrt(ca.dot(d, d)))
            else:
                out.append(float(np.linalg.norm(R.T @ self.attach(i) - self.anchor(i))))
        return tuple(out)

    def strokes(self, beta1, beta2):
        """Exact inverse kinematics: strokes ``(x_1, x_2)`` (m) that put the engine at ``beta1, beta2``."""
        L1, L2 = self.lengths(beta1, beta2)
        return L1 - self.neutral_length(1), L2 - self.neutral_length(2)

    def jacobian(self, beta1, beta2):
        """``d(x_1, x_2)/d(beta1, beta2)`` (m/rad), exact."""
        if "jac" not in self._cache:
            b = ca.SX.sym("b", 2)
            x = ca.vertcat(*self.strokes(b[0], b[1]))
            self._cache["jac"] = ca.Function("J", [b], [ca.jacobian(x, b)])
        return np.array(self._cache["jac"](ca.DM([beta1, beta2])))

    def lever_arms(self):
        """Effective lever arms ``|dx_i/dbeta_i|`` at neutral (m)."""
        J = self.jacobian(0.0, 0.0)
        return abs(J[0, 0]), abs(J[1, 1])

    def gimbal_angles_from_strokes(self, x1, x2, tol=1e-13, max_iter=50):
        """Forward kinematics: gimbal angles ``(beta1, beta2)`` (rad) of strokes ``x1, x2`` (m), by
        Newton's method on the exact inverse map (zero engine roll)."""
        target = np.array([x1, x2], float)
        J0 = self.jacobian(0.0, 0.0)
        b = np.linalg.solve(J0, target)
        for _ in range(max_iter):
            r = np.array(self.strokes(b[0], b[1])) - target
            if np.max(np.abs(r)) < tol:
                return float(b[0]), float(b[1])
            b = b - np.linalg.solve(self.jacobian(b[0], b[1]), r)
        r = np.array(self.strokes(b[0], b[1])) - target
        if np.max(np.abs(r)) > 1e3 * tol:
            raise ParameterError(f"TvcGeometry: strokes ({x1}, {x2}) m are out of reach of the gimbal "
                                 f"(Newton residual {np.max(np.abs(r)):.2e} m after {max_iter} iterations)")
        return float(b[0]), float(b[1])


def strokes(beta1, beta2, geometry: TvcGeometry | None = None):
    """Exact strokes ``(x_1, x_2)`` (m) of the gimbal angles for ``geometry`` (Callisto's by default)."""
    return (geometry or TvcGeometry()).strokes(beta1, beta2)


def gimbal_angles_from_strokes(x1, x2, geometry: TvcGeometry | None = None):
    """Gimbal angles ``(beta1, beta2)`` (rad) of the strokes ``x1, x2`` (m) for ``geometry``."""
    return (geometry or TvcGeometry()).gimbal_angles_from_strokes(x1, x2)
