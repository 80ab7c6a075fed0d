"""Joints (MSL ``MultiBody.Joints``): Revolute, Prismatic, Universal, Spherical, FreeMotion, and the
closed-loop elements UniversalSpherical, JointSSP, JointUSP, JointRRP, CutJoint.

A joint computes the kinematics of frame_b (position, orientation, velocity and acceleration)
explicitly from frame_a and its generalized coordinates, and transmits the cut force and torque
back to frame_a; its coordinates are the states of the kinematic tree.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Component, Parameter, Port, Start, Variable
from ..mechanics import rotational as rot
from ..mechanics import translational as tra
from .frames import (Frame_a, Frame_b, Kin, axes_rotations, from_Q, planar_rotation, propagate,
                     quaternion_rate_matrix, set_kinematics, to_Q_numeric, transmit_forces, vec)

ZERO3 = [0.0, 0.0, 0.0]


def _unit(n):
    return n / ca.norm_2(n)


class Revolute(Component):
    """Revolute joint: frame_b rotates by ``phi`` about the axis ``n`` of frame_a (MSL ``Joints.Revolute``).

    Ports
    -----
    frame_a, frame_b : Frame
    axis, support : Rotational.Flange (only with ``useAxisFlange=True``)
        1-D drive flange (``axis.phi = phi``, ``axis.tau = tau``) and its housing, fixed to frame_a.
    Parameters
    ----------
    n : 1
        Axis of rotation resolved in frame_a (= same as in frame_b), normalized internally.
    useAxisFlange : bool (structural)
        Enable the axis and support flanges; otherwise the drive torque is zero.
    Variables
    ---------
    phi : rad
        Relative rotation angle from frame_a to frame_b. w : rad/s (= der(phi)). a : rad/s2 (= der(w)).
    tau : N.m
        Driving torque in direction of the axis of rotation.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    n = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis of rotation resolved in frame_a")
    useAxisFlange = Parameter(False, structural=True, description="Enable axis flange")  # noqa: N815
    phi = Variable(0.0, unit="rad", description="Relative rotation angle from frame_a to frame_b")
    w = Variable(0.0, unit="rad/s", description="First derivative of angle phi (relative angular velocity)")
    a = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi (relative angular acceleration)")
    tau = Variable(0.0, unit="N.m", description="Driving torque in direction of axis of rotation")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.useAxisFlange:
            self.axis = Port(rot.Flange, "1-dim. rotational flange that drives the joint")
            self.support = Port(rot.Flange, "1-dim. rotational flange of the drive support (fixed to frame_a)")

    def equations(self):
        n = _unit(self.n)
        R_rel = planar_rotation(n, self.phi)
        Z = ca.SX.zeros(3)
        self.eq(self.w, self.der(self.phi))
        self.eq(self.a, self.der(self.w))
        set_kinematics(self, self.frame_b, propagate(self.frame_a, Z, Z, Z, R_rel, n * self.w, n * self.a))
        transmit_forces(self, self.frame_a, self.frame_b, Z, R_rel)
        self.eq(self.tau, -ca.dot(n, self.frame_b.t))
        if self.useAxisFlange:
            self.eq(self.axis.phi, self.phi)
            self.eq(self.axis.tau, self.tau)
            self.eq(self.support.phi, 0.0)
        else:
            self.eq(self.tau, 0.0)


class Prismatic(Component):
    """Prismatic joint: frame_b translates by ``s`` along the axis ``n`` of frame_a (MSL ``Joints.Prismatic``).

    Ports
    -----
    frame_a, frame_b : Frame
    axis, support : Translational.Flange (only with ``useAxisFlange=True``)
        1-D drive flange (``axis.s = s``, ``axis.f = f``) and its housing, fixed to frame_a.
    Parameters
    ----------
    n : 1
        Axis of translation resolved in frame_a (= same as in frame_b), normalized internally.
    Variables
    ---------
    s : m
        Relative distance between frame_a and frame_b. v : m/s (= der(s)). a : m/s2 (= der(v)).
    f : N
        Actuation force in direction of the joint axis.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    n = Parameter([1.0, 0.0, 0.0], unit="1", description="Axis of translation resolved in frame_a")
    useAxisFlange = Parameter(False, structural=True, description="Enable axis flange")  # noqa: N815
    s = Variable(0.0, unit="m", description="Relative distance between frame_a and frame_b")
    v = Variable(0.0, unit="m/s", description="First derivative of s (relative velocity)")
    a = Variable(0.0, unit="m/s2", description="Second derivative of s (relative acceleration)")
    f = Variable(0.0, unit="N", description="Actuation force in direction of joint axis")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.useAxisFlange:
            self.axis = Port(tra.Flange, "1-dim. translational flange that drives the joint")
            self.support = Port(tra.Flange, "1-dim. translational flange of the drive support (fixed to frame_a)")

    def equations(self):
        n = _unit(self.n)
        I3 = ca.SX.eye(3)
        Z = ca.SX.zeros(3)
        self.eq(self.v, self.der(self.s))
        self.eq(self.a, self.der(self.v))
        p = n * self.s
        set_kinematics(self, self.frame_b, propagate(self.frame_a, p, n * self.v, n * self.a, I3, Z, Z))
        transmit_forces(self, self.frame_a, self.frame_b, p, I3)
        self.eq(self.f, -ca.dot(n, self.frame_b.f))
        if self.useAxisFlange:
            self.eq(self.axis.s, self.s)
            self.eq(self.axis.f, self.f)
            self.eq(self.support.s, 0.0)
        else:
            self.eq(self.f, 0.0)


class Universal(Component):
    """Universal joint: rotation ``phi_a`` about ``n_a``, then ``phi_b`` about ``n_b`` (MSL ``Joints.Universal``).

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    n_a : 1
        Axis of revolute joint 1 resolved in frame_a.
    n_b : 1
        Axis of revolute joint 2 resolved in frame_b.
    Variables
    ---------
    phi_a, phi_b : rad
        Relative rotation angles of the two revolute joints. w_a, w_b : rad/s; a_a, a_b : rad/s2.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    n_a = Parameter([1.0, 0.0, 0.0], unit="1", description="Axis of revolute joint 1 resolved in frame_a")
    n_b = Parameter([0.0, 1.0, 0.0], unit="1", description="Axis of revolute joint 2 resolved in frame_b")
    phi_a = Variable(0.0, unit="rad", description="Relative rotation angle from frame_a to intermediate frame")
    phi_b = Variable(0.0, unit="rad", description="Relative rotation angle from intermediate frame to frame_b")
    w_a = Variable(0.0, unit="rad/s", description="First derivative of angle phi_a")
    w_b = Variable(0.0, unit="rad/s", description="First derivative of angle phi_b")
    a_a = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi_a")
    a_b = Variable(0.0, unit="rad/s2", description="Second derivative of angle phi_b")

    def equations(self):
        na, nb = _unit(self.n_a), _unit(self.n_b)
        Z = ca.SX.zeros(3)
        self.eq(self.w_a, self.der(self.phi_a))
        self.eq(self.w_b, self.der(self.phi_b))
        self.eq(self.a_a, self.der(self.w_a))
        self.eq(self.a_b, self.der(self.w_b))
        Ra = planar_rotation(na, self.phi_a)
        Rb = planar_rotation(nb, self.phi_b)
        mid = Kin.of(propagate(self.frame_a, Z, Z, Z, Ra, na * self.w_a, na * self.a_a))
        set_kinematics(self, self.frame_b, propagate(mid, Z, Z, Z, Rb, nb * self.w_b, nb * self.a_b))
        R_rel = Rb @ Ra
        transmit_forces(self, self.frame_a, self.frame_b, Z, R_rel)
        # no torque about the two axes
        self.eq(ca.dot(nb, self.frame_b.t), 0.0)
        self.eq(ca.dot(na, Rb.T @ self.frame_b.t), 0.0)


def _Q_start(angles, sequence):  # noqa: N802
    return to_Q_numeric(np.array(ca.DM(axes_rotations(sequence, angles))))


class Spherical(Component):
    """Spherical joint with relative-orientation states (MSL ``Joints.Spherical`` with
    ``enforceStates=true, useQuaternions=true``).

    States: the quaternion ``Q`` of frame_b relative to frame_a (Q[4] real part, constraint
    ``Q'Q = 1`` kept exactly by index reduction) and ``w_rel`` (relative angular velocity resolved in
    frame_b). The joint transmits no torque.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    angles_start : rad (structural)
        Initial relative orientation as three rotation angles in ``sequence_start`` (default 1,2,3).
    w_rel_a_start : rad/s (structural)
        Initial relative angular velocity resolved in frame_a.
    Variables
    ---------
    Q : 1
        Relative quaternion. w_rel : rad/s. z_rel : rad/s2.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    angles_start = Parameter(ZERO3, structural=True, description="Initial relative rotation angles")
    sequence_start = Parameter((1, 2, 3), structural=True, description="Sequence of angles_start")
    w_rel_a_start = Parameter(ZERO3, structural=True, description="Initial relative angular velocity in frame_a")
    Q = Variable(unit="1", shape=(4,), description="Quaternion of frame_b relative to frame_a")
    w_rel = Variable(unit="rad/s", shape=(3,), description="Relative angular velocity resolved in frame_b")
    z_rel = Variable(unit="rad/s2", shape=(3,), description="Relative angular acceleration resolved in frame_b")

    def __init__(self, **kw):
        super().__init__(**kw)
        R0 = np.array(ca.DM(axes_rotations(self.sequence_start, self.angles_start)))
        self._starts.setdefault("Q", Start(to_Q_numeric(R0), fixed=True))
        self._starts.setdefault("w_rel", Start(R0 @ np.asarray(self.w_rel_a_start, float), fixed=True))

    def equations(self):
        Q = self.Q
        Z = ca.SX.zeros(3)
        self.eq(self.w_rel, 2 * quaternion_rate_matrix(Q) @ self.der(Q))
        self.eq(ca.dot(Q, Q), 1.0, "quaternion constraint")
        self.eq(self.z_rel, self.der(self.w_rel))
        R_rel = from_Q(Q)
        set_kinematics(self, self.frame_b, propagate(self.frame_a, Z, Z, Z, R_rel, self.w_rel, self.z_rel))
        self.eq(self.frame_b.t, Z)
        transmit_forces(self, self.frame_a, self.frame_b, Z, R_rel)


class FreeMotion(Component):
    """Joint with six degrees of freedom (MSL ``Joints.FreeMotion``, quaternion states).

    States: ``r_rel_a`` and ``v_rel_a`` (position and velocity of frame_b relative to frame_a,
    resolved in frame_a; the velocity is the derivative of the frame_a components), the relative
    quaternion ``Q`` (Q[4] real part; ``Q'Q = 1`` kept by index reduction) and ``w_rel_b`` (relative
    angular velocity resolved in frame_b). It transmits no force or torque.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r_rel_a_start, v_rel_a_start : m, m/s (structural)
    angles_start : rad (structural), sequence_start
    w_rel_a_start : rad/s (structural)
        Initial relative angular velocity resolved in frame_a.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    r_rel_a_start = Parameter(ZERO3, structural=True)
    v_rel_a_start = Parameter(ZERO3, structural=True)
    angles_start = Parameter(ZERO3, structural=True)
    sequence_start = Parameter((1, 2, 3), structural=True)
    w_rel_a_start = Parameter(ZERO3, structural=True)
    r_rel_a = Variable(unit="m", shape=(3,), description="Position of frame_b relative to frame_a, in frame_a")
    v_rel_a = Variable(unit="m/s", shape=(3,), description="der(r_rel_a)")
    a_rel_a = Variable(unit="m/s2", shape=(3,), description="der(v_rel_a)")
    Q = Variable(unit="1", shape=(4,), description="Quaternion of frame_b relative to frame_a")
    w_rel_b = Variable(unit="rad/s", shape=(3,), description="Relative angular velocity resolved in frame_b")
    z_rel_b = Variable(unit="rad/s2", shape=(3,), description="der(w_rel_b)")

    def __init__(self, **kw):
        super().__init__(**kw)
        R0 = np.array(ca.DM(axes_rotations(self.sequence_start, self.angles_start)))
        self._starts.setdefault("r_rel_a", Start(np.asarray(self.r_rel_a_start, float), fixed=True))
        self._starts.setdefault("v_rel_a", Start(np.asarray(self.v_rel_a_start, float), fixed=True))
        self._starts.setdefault("Q", Start(to_Q_numeric(R0), fixed=True))
        self._starts.setdefault("w_rel_b", Start(R0 @ np.asarray(self.w_rel_a_start, float), fixed=True))

    def equations(self):
        Q = self.Q
        self.eq(self.v_rel_a, self.der(self.r_rel_a))
        self.eq(self.a_rel_a, self.der(self.v_rel_a))
        self.eq(self.w_rel_b, 2 * quaternion_rate_matrix(Q) @ self.der(Q))
        self.eq(ca.dot(Q, Q), 1.0, "quaternion constraint")
        self.eq(self.z_rel_b, self.der(self.w_rel_b))
        R_rel = from_Q(Q)
        set_kinematics(self, self.frame_b, propagate(self.frame_a, self.r_rel_a, self.v_rel_a, self.a_rel_a,
                                                     R_rel, self.w_rel_b, self.z_rel_b))
        self.eq(self.frame_b.f, ca.SX.zeros(3))
        self.eq(self.frame_b.t, ca.SX.zeros(3))
        self.eq(self.frame_a.f, ca.SX.zeros(3))
        self.eq(self.frame_a.t, ca.SX.zeros(3))
