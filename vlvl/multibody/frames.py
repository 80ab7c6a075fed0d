"""Frame connector of the 3-D multibody domain and orientation helpers.

Design (see ``docs/multibody.md``): a frame carries its pose **and its motion up to second order**
as potentials, so that a kinematic tree is an index-1 DAE without any differentiation by the
compile pipeline (the velocity and acceleration of each frame are propagated explicitly by the
joints, the recursive Newton-Euler scheme written acausally).

Conventions (MSL):

* ``R`` is the transformation matrix from the world frame to the frame: ``v_frame = R * v_world``.
* ``r_0``, ``v_0``, ``a_0`` are the position, velocity and acceleration of the frame origin,
  resolved in the world frame.
* ``w``, ``z`` are the absolute angular velocity and angular acceleration of the frame, resolved in
  the frame (``skew(w) = -der(R) * R'``, ``z = der(w)``).
* ``f``, ``t`` are the cut force and cut torque acting on the component at the frame, resolved in
  the frame.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Connector, Flow, Potential


class Frame(Connector):
    """Coordinate system fixed to a component (MSL ``Interfaces.Frame``).

    Variables
    ---------
    r_0 : m
        Position vector from the world frame to the frame origin, resolved in world (3).
    R : 1
        Transformation matrix from world to frame, ``v_frame = R * v_world`` (3x3).
    v_0 : m/s
        Absolute velocity of the frame origin, resolved in world (= der(r_0)).
    w : rad/s
        Absolute angular velocity of the frame, resolved in the frame.
    a_0 : m/s2
        Absolute acceleration of the frame origin, resolved in world (= der(v_0)).
    z : rad/s2
        Absolute angular acceleration of the frame, resolved in the frame (= der(w)).
    f : N
        Cut force acting on the component at the frame, resolved in the frame.
    t : N.m
        Cut torque acting on the component at the frame, resolved in the frame.
    """

    domain = "MultiBody"
    r_0 = Potential(unit="m", shape=(3,),
                    description="Position vector from world frame to the connector frame origin, resolved in world frame")
    R = Potential(unit="1", shape=(3, 3), start=np.eye(3),
                  description="Transformation matrix from world frame to the connector frame")
    v_0 = Potential(unit="m/s", shape=(3,),
                    description="Absolute velocity of the frame origin, resolved in world frame")
    w = Potential(unit="rad/s", shape=(3,), description="Absolute angular velocity of the frame, resolved in the frame")
    a_0 = Potential(unit="m/s2", shape=(3,),
                    description="Absolute acceleration of the frame origin, resolved in world frame")
    z = Potential(unit="rad/s2", shape=(3,),
                  description="Absolute angular acceleration of the frame, resolved in the frame")
    f = Flow(unit="N", shape=(3,), description="Cut force resolved in connector frame")
    t = Flow(unit="N.m", shape=(3,), description="Cut torque resolved in connector frame")

    @classmethod
    def loop_closure(cls):
        """How a closed loop through frames is cut (:class:`~vlvl.multibody.loops.FrameLoopClosure`)."""
        from .loops import FRAME_LOOP_CLOSURE
        return FRAME_LOOP_CLOSURE


class Frame_a(Frame):  # noqa: N801 - MSL name
    """Frame ``a`` of a two-frame component (same connector type as :class:`Frame`)."""


class Frame_b(Frame):  # noqa: N801 - MSL name
    """Frame ``b`` of a two-frame component (same connector type as :class:`Frame`)."""


class Frame_resolve(Frame):  # noqa: N801 - MSL name
    """Frame in which vectors are resolved; transmits no force (its cut force and torque are zero)."""


# ----------------------------------------------------------------------------- helpers (SX)
def vec(x) -> ca.SX:
    """A 3-vector (SX column) from a list, array or SX."""
    if isinstance(x, (ca.SX, ca.MX)):
        return x
    if isinstance(x, ca.DM):
        return ca.SX(x)
    return ca.SX(ca.DM(np.asarray(x, dtype=float).reshape(-1, 1)))


def skew(v) -> ca.SX:
    """Skew-symmetric matrix with ``skew(a) * b = cross(a, b)``."""
    v = vec(v)
    return ca.vertcat(ca.horzcat(0, -v[2], v[1]), ca.horzcat(v[2], 0, -v[0]), ca.horzcat(-v[1], v[0], 0))


def normalize(n) -> ca.SX:
    n = vec(n)
    return n / ca.norm_2(n)


def planar_rotation(n, angle) -> ca.SX:
    """Transformation matrix of a rotation by ``angle`` about the unit axis ``n`` (frame_a -> frame_b)."""
    n = vec(n)
    nn = n @ n.T
    return nn + (ca.SX.eye(3) - nn) * ca.cos(angle) - skew(n) * ca.sin(angle)


def axis_rotation(axis: int, angle) -> ca.SX:
    """Rotation about coordinate axis 1, 2 or 3."""
    e = [0.0, 0.0, 0.0]
    e[axis - 1] = 1.0
    return planar_rotation(e, angle)


def axes_rotations(sequence, angles) -> ca.SX:
    """Transformation matrix of three successive rotations (MSL ``axesRotations``)."""
    R = axis_rotation(sequence[0], angles[0])
    R = axis_rotation(sequence[1], angles[1]) @ R
    return axis_rotation(sequence[2], angles[2]) @ R


def from_Q(Q) -> ca.SX:  # noqa: N802
    """Transformation matrix from a quaternion ``Q = [n*sin(phi/2); cos(phi/2)]`` (Q[4] real part)."""
    Q = vec(Q)
    q = Q[0:3]
    q4 = Q[3]
    return (2 * q4 ** 2 - 1) * ca.SX.eye(3) + 2 * (q @ q.T) - 2 * q4 * skew(q)


def quaternion_rate_matrix(Q) -> ca.SX:
    """``G(Q)`` with ``w = 2 * G(Q) * der(Q)`` (w resolved in the rotated frame)."""
    Q = vec(Q)
    return ca.vertcat(ca.horzcat(Q[3], Q[2], -Q[1], -Q[0]),
                      ca.horzcat(-Q[2], Q[3], Q[0], -Q[1]),
                      ca.horzcat(Q[1], -Q[0], Q[3], -Q[2]))


def to_Q_numeric(R) -> np.ndarray:  # noqa: N802
    """Quaternion (Q[4] real, >= 0 preferred) of a numeric transformation matrix (Shepperd)."""
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    cands = [tr, R[0, 0], R[1, 1], R[2, 2]]
    k = int(np.argmax(cands))
    if k == 0:
        q4 = 0.5 * np.sqrt(1 + tr)
        q = np.array([R[1, 2] - R[2, 1], R[2, 0] - R[0, 2], R[0, 1] - R[1, 0]]) / (4 * q4)
        Q = np.r_[q, q4]
    else:
        i = k - 1
        j, l = (i + 1) % 3, (i + 2) % 3
        qi = 0.5 * np.sqrt(1 + 2 * R[i, i] - tr)
        Q = np.zeros(4)
        Q[i] = qi
        Q[j] = (R[i, j] + R[j, i]) / (4 * qi)
        Q[l] = (R[i, l] + R[l, i]) / (4 * qi)
        Q[3] = (R[j, l] - R[l, j]) / (4 * qi)
    if Q[3] < 0:
        Q = -Q
    return Q


def to_Q_smooth(R) -> ca.SX:  # noqa: N802
    """Quaternion of ``R`` by the trace formula (SX; valid while the rotation angle is below 180 deg)."""
    q4 = 0.5 * ca.sqrt(1 + R[0, 0] + R[1, 1] + R[2, 2])
    return ca.vertcat((R[1, 2] - R[2, 1]) / (4 * q4), (R[2, 0] - R[0, 2]) / (4 * q4),
                      (R[0, 1] - R[1, 0]) / (4 * q4), q4)


def from_nxy(n_x, n_y) -> ca.SX:
    """Transformation matrix whose x axis is along ``n_x`` and whose y axis is in the n_x/n_y plane."""
    e_x = normalize(n_x)
    n_z = ca.cross(e_x, vec(n_y))
    e_z = n_z / ca.norm_2(n_z)
    e_y = ca.cross(e_z, e_x)
    return ca.vertcat(e_x.T, e_y.T, e_z.T)


# ------------------------------------------------------------------ kinematic propagation
def propagate(frame_a, p, pd, pdd, R_rel, w_rel, z_rel):
    """Kinematics of frame_b from frame_a and a relative motion.

    frame_b's origin is at ``p`` (resolved in frame_a, with time derivatives ``pd``, ``pdd`` taken in
    frame_a); its orientation is ``R_rel * R_a``; ``w_rel``, ``z_rel`` are the relative angular
    velocity of frame_b with respect to frame_a and its derivative, both resolved in frame_b.
    ``frame_a`` is anything with attributes ``r_0, R, v_0, w, a_0, z`` (SX). Returns a dict.
    """
    Ra, wa = frame_a.R, frame_a.w
    p, pd, pdd = vec(p), vec(pd), vec(pdd)
    Rb = R_rel @ Ra
    wa_b = R_rel @ wa
    return {
        "r_0": frame_a.r_0 + Ra.T @ p,
        "v_0": frame_a.v_0 + Ra.T @ (pd + ca.cross(wa, p)),
        "a_0": frame_a.a_0 + Ra.T @ (pdd + ca.cross(frame_a.z, p) + 2 * ca.cross(wa, pd)
                                     + ca.cross(wa, ca.cross(wa, p))),
        "R": Rb,
        "w": wa_b + w_rel,
        "z": R_rel @ frame_a.z + z_rel + ca.cross(wa_b, w_rel),
    }


class Kin:
    """Plain kinematic record (r_0, R, v_0, w, a_0, z) for internal frames without a connector."""

    def __init__(self, r_0, R, v_0, w, a_0, z):
        self.r_0, self.R, self.v_0, self.w, self.a_0, self.z = r_0, R, v_0, w, a_0, z

    @classmethod
    def of(cls, d: dict) -> "Kin":
        return cls(d["r_0"], d["R"], d["v_0"], d["w"], d["a_0"], d["z"])


KIN_FIELDS = ("r_0", "R", "v_0", "w", "a_0", "z")


def set_kinematics(comp, frame, kin):
    """Write ``frame``'s six kinematic potentials from ``kin`` (dict or :class:`Kin`) and declare
    ``comp`` their definer (a branch of the kinematic tree; a second definer in the same connection
    set closes a loop, which the compiler cuts: :mod:`vlvl.core.loops`)."""
    comp.define_potentials(frame, {k: (kin[k] if isinstance(kin, dict) else getattr(kin, k)) for k in KIN_FIELDS})


def fixed_kinematics(comp, frame, r_0=(0.0, 0.0, 0.0), R=None):
    """A frame at rest: position ``r_0``, orientation ``R`` (identity by default); a root of the tree."""
    Z = ca.SX.zeros(3)
    comp.define_potentials(frame, {"r_0": vec(r_0), "R": ca.SX.eye(3) if R is None else R,
                                   "v_0": Z, "w": Z, "a_0": Z, "z": Z})


def transmit_forces(comp, frame_a, frame_b, p, R_rel):
    """Massless rigid transmission: frame_a's cut force/torque from frame_b's (frame_b at ``p`` in a)."""
    fa = -R_rel.T @ frame_b.f
    comp.eq(frame_a.f, fa)
    comp.eq(frame_a.t, -R_rel.T @ frame_b.t + ca.cross(vec(p), fa))


# ------------------------------------------------------------ exact time derivatives (SX)
def frame_rates(*frames):
    """Symbols and their time derivatives for the given frames (for :func:`ddt`).

    For each frame: ``r_0 -> v_0``, ``R -> -skew(w) R``, ``v_0 -> a_0``, ``w -> z``. Accelerations
    are treated as the highest level (their derivatives are not available).
    """
    xs, xds = [], []
    for f in frames:
        R = f.R
        xs += [f.r_0, ca.vec(R), f.v_0, f.w]
        xds += [f.v_0, ca.vec(-skew(f.w) @ R), f.a_0, f.z]
    return xs, xds


def ddt(expr, frames=(), extra=()):
    """Exact time derivative of an expression of frame quantities (and ``extra`` (symbol, rate) pairs).

    Used by loop elements to write velocity and acceleration constraints and by components whose
    frame orientation is an expression of other frames (e.g. a rod frame), without asking the
    compile pipeline to differentiate anything.
    """
    xs, xds = frame_rates(*frames)
    for s, sd in extra:
        xs.append(s)
        xds.append(sd)
    X = ca.vertcat(*[ca.vec(x) for x in xs])
    Xd = ca.vertcat(*[ca.vec(x) for x in xds])
    shape = expr.shape
    d = ca.jtimes(ca.vec(expr), X, Xd)
    return ca.reshape(d, shape[0], shape[1])


def vex(W):
    """Vector of the skew-symmetric part of W: ``vex(skew(a)) = a``."""
    return 0.5 * ca.vertcat(W[2, 1] - W[1, 2], W[0, 2] - W[2, 0], W[1, 0] - W[0, 1])


def kinematics_of(r_0, R, frames=(), extra=()):
    """Full kinematic record of a point ``r_0`` with orientation ``R`` given as expressions of frames."""
    v_0 = ddt(r_0, frames, extra)
    w = vex(-ddt(R, frames, extra) @ R.T)
    return {"r_0": r_0, "R": R, "v_0": v_0, "w": w, "a_0": ddt(v_0, frames, extra), "z": ddt(w, frames, extra)}


QUATERNION_MODES = ("ode", "constraint")
QUATERNION_GAIN = 1.0   # 1/s, norm stabilization of the "ode" mode


def quaternion_kinematics(comp, Q, w, mode="ode"):
    """Write the kinematic equations of a quaternion state ``Q`` (Q[4] real) with body rate ``w``
    (resolved in the rotated frame) and return the transformation matrix to use.

    ``mode="ode"`` (default): ``der(Q) = 1/2 G(Q)' w + k (1 - Q'Q) Q``, four ODE states, index 1.
    ``|Q|`` is an exact invariant of the unstabilized equation (``G(Q) Q = 0``); the small gain
    ``k`` pulls the integration error of the norm back to 1, and the returned matrix is
    ``from_Q(Q) / |Q|^2``, orthogonal for any ``Q``, so a norm error never distorts the orientation.
    ``mode="constraint"``: ``w = 2 G(Q) der(Q)`` with ``Q'Q = 1`` kept exactly by index reduction
    (dummy derivatives, one quaternion element becomes a dummy and is re-selected dynamically).
    """
    if mode == "ode":
        nq = ca.dot(Q, Q)
        comp.eq(comp.der(Q), 0.5 * quaternion_rate_matrix(Q).T @ w + QUATERNION_GAIN * (1.0 - nq) * Q,
                "quaternion kinematics")
        q, q4 = Q[0:3], Q[3]
        return ((2 * q4 ** 2 - nq) * ca.SX.eye(3) + 2 * (q @ q.T) - 2 * q4 * skew(q)) / nq
    if mode == "constraint":
        comp.eq(w, 2 * quaternion_rate_matrix(Q) @ comp.der(Q), "quaternion kinematics")
        comp.eq(ca.dot(Q, Q), 1.0, "quaternion constraint")
        return from_Q(Q)
    raise ValueError(f"quaternion mode must be one of {QUATERNION_MODES}, got {mode!r}")
