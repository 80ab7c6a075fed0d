"""Joints (MSL ``MultiBody.Joints``): Revolute, Prismatic, Universal, Spherical, FreeMotion, and the
closed-loop elements UniversalSpherical, JointSSP, JointUSP, JointRRP, JointUSR, JointRRR, CutJoint.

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
from .frames import (Frame_a, Frame_b, Kin, axes_rotations, ddt, kinematics_of, planar_rotation, propagate,
                     quaternion_kinematics, set_kinematics, to_Q_numeric, transmit_forces)

ZERO3 = [0.0, 0.0, 0.0]


def _unit(n):
    return n / ca.sqrt(ca.dot(n, n) + 1e-24)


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
    dependent : bool (structural)
        The coordinate is determined by a loop-closing element (UniversalSpherical, CutJoint) or an
        assembly's analytic solution: ``w = der(phi)``, ``a = der(w)`` are then not written here
        (the loop element writes the position, velocity and acceleration constraints instead), so
        the coordinate is no state and the loop stays an index-1 DAE. Optional: in a loop without a
        hand-placed cut the compiler chooses the dependent coordinates itself (:mod:`vlvl.core.loops`)
        and takes this mark as a hint.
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
    dependent = Parameter(False, structural=True, description="Coordinate determined by a loop element")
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
        self.coordinate(self.phi, self.w, self.a, dependent=self.dependent, prefer_state=self.useAxisFlange)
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
    s_offset : m
        Offset: the distance between frame_a and frame_b is ``s + s_offset``.
    dependent : bool (structural)
        Coordinate determined by a loop element (see :class:`Revolute`).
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
    dependent = Parameter(False, structural=True, description="Coordinate determined by a loop element")
    s_offset = Parameter(0.0, unit="m",
                         description="Relative distance offset (distance between frame_a and frame_b = s_offset + s)")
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
        self.coordinate(self.s, self.v, self.a, dependent=self.dependent, prefer_state=self.useAxisFlange)
        p = n * (self.s + self.s_offset)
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
        self.coordinate(self.phi_a, self.w_a, self.a_a)
        self.coordinate(self.phi_b, self.w_b, self.a_b)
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

    States: the quaternion ``Q`` of frame_b relative to frame_a (Q[4] real part, see ``quaternions``)
    and ``w_rel`` (relative angular velocity resolved in frame_b). The joint transmits no torque.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    angles_start : rad (structural)
        Initial relative orientation as three rotation angles in ``sequence_start`` (default 1,2,3).
    w_rel_a_start : rad/s (structural)
        Initial relative angular velocity resolved in frame_a.
    quaternions : {"ode", "constraint"} (structural)
        Quaternion formulation, see :func:`~vlvl.multibody.frames.quaternion_kinematics`.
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
    quaternions = Parameter("ode", structural=True, description="Quaternion formulation: 'ode' or 'constraint'")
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
        R_rel = quaternion_kinematics(self, Q, self.w_rel, self.quaternions)
        self.eq(self.z_rel, self.der(self.w_rel))
        set_kinematics(self, self.frame_b, propagate(self.frame_a, Z, Z, Z, R_rel, self.w_rel, self.z_rel))
        self.eq(self.frame_b.t, Z)
        transmit_forces(self, self.frame_a, self.frame_b, Z, R_rel)


class FreeMotion(Component):
    """Joint with six degrees of freedom (MSL ``Joints.FreeMotion``, quaternion states).

    States: ``r_rel_a`` and ``v_rel_a`` (position and velocity of frame_b relative to frame_a,
    resolved in frame_a; the velocity is the derivative of the frame_a components), the relative
    quaternion ``Q`` (Q[4] real part; see ``quaternions``) and ``w_rel_b`` (relative
    angular velocity resolved in frame_b; ``w_rel_a`` is the same vector resolved in frame_a). It
    transmits no force or torque.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r_rel_a_start, v_rel_a_start : m, m/s (structural)
    angles_start : rad (structural), sequence_start
    w_rel_a_start : rad/s (structural)
        Initial relative angular velocity resolved in frame_a.
    quaternions : {"ode", "constraint"} (structural)
        Quaternion formulation, see :func:`~vlvl.multibody.frames.quaternion_kinematics`.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    r_rel_a_start = Parameter(ZERO3, structural=True)
    v_rel_a_start = Parameter(ZERO3, structural=True)
    angles_start = Parameter(ZERO3, structural=True)
    sequence_start = Parameter((1, 2, 3), structural=True)
    w_rel_a_start = Parameter(ZERO3, structural=True)
    quaternions = Parameter("ode", structural=True, description="Quaternion formulation: 'ode' or 'constraint'")
    r_rel_a = Variable(unit="m", shape=(3,), description="Position of frame_b relative to frame_a, in frame_a")
    v_rel_a = Variable(unit="m/s", shape=(3,), description="der(r_rel_a)")
    a_rel_a = Variable(unit="m/s2", shape=(3,), description="der(v_rel_a)")
    Q = Variable(unit="1", shape=(4,), description="Quaternion of frame_b relative to frame_a")
    w_rel_b = Variable(unit="rad/s", shape=(3,), description="Relative angular velocity resolved in frame_b")
    z_rel_b = Variable(unit="rad/s2", shape=(3,), description="der(w_rel_b)")
    w_rel_a = Variable(unit="rad/s", shape=(3,), description="Relative angular velocity resolved in frame_a")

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
        R_rel = quaternion_kinematics(self, Q, self.w_rel_b, self.quaternions)
        self.eq(self.z_rel_b, self.der(self.w_rel_b))
        self.eq(self.w_rel_a, R_rel.T @ self.w_rel_b)
        set_kinematics(self, self.frame_b, propagate(self.frame_a, self.r_rel_a, self.v_rel_a, self.a_rel_a,
                                                     R_rel, self.w_rel_b, self.z_rel_b))
        self.eq(self.frame_b.f, ca.SX.zeros(3))
        self.eq(self.frame_b.t, ca.SX.zeros(3))
        self.eq(self.frame_a.f, ca.SX.zeros(3))
        self.eq(self.frame_a.t, ca.SX.zeros(3))



# ------------------------------------------------------------------------------ loops
def _constraint_levels(comp, g, frames, description):
    """Write ``g = 0``, ``der(g) = 0`` and ``der(der(g)) = 0`` with exact derivatives from the frames."""
    gd = ddt(g, frames)
    comp.eq(g, 0.0, description)
    comp.eq(gd, 0.0, "d/dt " + description)
    comp.eq(ddt(gd, frames), 0.0, "d2/dt2 " + description)


class UniversalSpherical(Component):
    """Universal joint at frame_a and spherical joint at frame_b connected by a massless rod
    (MSL ``Joints.UniversalSpherical``).

    The rod keeps the origins of frame_a and frame_b at the distance ``rodLength``. It is a
    loop-closing element: it writes the position constraint together with its exact first and
    second time derivatives (computed from the frames' velocities and accelerations), so one joint
    coordinate of the loop must be marked ``dependent=True`` (it loses its derivative relations);
    the loop is then an index-1 DAE whose constraint holds exactly, with no index reduction and no
    stabilization. With ``constraint=False`` the enclosing assembly solves the loop analytically.

    frame_ia is the rod frame at the origin of frame_a: rotated about ``n1_a`` (fixed in frame_a)
    and about the second universal axis ``e2 = n1_a x rod`` (normalized) so that ``rRod_ia`` points
    along the rod. Bodies and loads may be attached at frame_ia: the massless rod is then in
    equilibrium under the load ``(f_ia, t_ia)`` at frame_ia, the spherical force at frame_b and the
    universal joint's reaction at frame_a, which transmits no torque about its two axes ``n1_a`` and
    ``e2``. With ``e`` the rod direction, ``e3 = e x e2`` and ``L`` the rod length (all in world), the
    force of the rod on what is attached at frame_b is ``f_rod e + f2 e2 + f3 e3`` with
    ``f3 = -(e2 . t_ia) / L`` and ``f2 = (n1 . t_ia) / (L n1 . e3)`` (``f_lat = {f2, f3}``); the
    remaining reactions follow from the force and torque balance of the rod. Singular when the rod
    is parallel to ``n1_a``.

    Ports
    -----
    frame_a, frame_b : Frame
    frame_ia : Frame
        Rod frame at the origin of frame_a (bodies and loads may be attached).
    Parameters
    ----------
    rRod_ia : m
        Vector from frame_a to frame_b resolved in frame_ia (rod direction in the reference
        configuration); its length is the default ``rodLength``.
    n1_a : 1
        Axis 1 of the universal joint, fixed and resolved in frame_a.
    rodLength : m
        Distance between the origins of frame_a and frame_b.
    constraint : bool (structural)
        Write the loop constraint (default); False inside analytic assemblies.
    Variables
    ---------
    f_rod : N
        Rod force, positive when the rod is pressed (it pushes frame_b away from frame_a).
    f_lat : N (2)
        Lateral force of the rod on what is attached at frame_b, along e2 and e3 (zero without
        a frame_ia load).
    rRod_0 : m
        Position vector from frame_a to frame_b, resolved in world.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_ia = Port(Frame_a, "Coordinate system at the origin of frame_a fixed at the rod")
    rRod_ia = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                        description="Vector from origin of frame_a to origin of frame_b, resolved in frame_ia")
    n1_a = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis 1 of universal joint resolved in frame_a")
    rodLength = Parameter(None, unit="m",  # noqa: N815
                          description="Distance between the origins of frame_a and frame_b")
    constraint = Parameter(True, structural=True, description="Write the loop constraint")
    f_rod = Variable(0.0, unit="N",
                     description="Constraint force in direction of the rod (positive, if rod is pressed)")
    rRod_0 = Variable(unit="m", shape=(3,),  # noqa: N815
                      description="Position vector from frame_a to frame_b resolved in world frame")
    f_lat = Variable(0.0, unit="N", shape=(2,),
                     description="Force of the rod on frame_b along e2 and e3 (balances the frame_ia torque)")

    def __init__(self, **kw):
        if kw.get("rodLength") is None:
            kw["rodLength"] = float(np.linalg.norm(np.asarray(kw.get("rRod_ia", [1.0, 0.0, 0.0]), float)))
        super().__init__(**kw)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        rod = fb.r_0 - fa.r_0
        self.eq(self.rRod_0, rod)
        if self.constraint:
            _constraint_levels(self, ca.dot(rod, rod) - self.rodLength ** 2, (fa, fb), "rod length constraint")
        L = self.rodLength
        e0 = rod / L
        # rod frame: basis (rod, second universal axis, third) expressed in frame_ia and in world
        e_rod_ia = _unit(self.rRod_ia)
        e2_ia = _unit(ca.cross(self.n1_a, e_rod_ia))
        B_ia = ca.horzcat(e_rod_ia, e2_ia, ca.cross(e_rod_ia, e2_ia))
        n1_0 = fa.R.T @ _unit(self.n1_a)
        e2_0 = _unit(ca.cross(n1_0, e0))
        e3_0 = ca.cross(e0, e2_0)
        B_0 = ca.horzcat(e0, e2_0, e3_0)
        R_ia = B_ia @ B_0.T
        set_kinematics(self, self.frame_ia, kinematics_of(fa.r_0, R_ia, (fa, fb)))
        # loads at frame_ia (flows: force/torque on the rod, resolved in frame_ia) -> world
        fia = self.frame_ia
        f_ia = R_ia.T @ fia.f
        t_ia = R_ia.T @ fia.t
        # lateral spherical force that balances the torque of the frame_ia load about the two
        # universal axes (no torque is transmitted about n1 and e2)
        # (implicit in f_lat, so that no division by an unknown appears at zero initial guesses)
        f2, f3 = self.f_lat[0], self.f_lat[1]
        self.eq(L * f3, -ca.dot(e2_0, t_ia), "torque balance of the rod about e2")
        self.eq(L * ca.dot(n1_0, e3_0) * f2, ca.dot(n1_0, t_ia), "torque balance of the rod about n1")
        F_b = -(self.f_rod * e0 + f2 * e2_0 + f3 * e3_0)     # on the rod at frame_b (world)
        # the pressed rod pushes frame_b along +e0 (flows: force on the joint)
        self.eq(fb.f, fb.R @ F_b)
        self.eq(fb.t, ca.SX.zeros(3))
        self.eq(fa.f, fa.R @ (-(F_b + f_ia)))
        self.eq(fa.t, fa.R @ (-(t_ia + L * ca.cross(e0, F_b))))


def _closest_root(a, b, c, positive):
    """Root of ``a s^2 + 2 b s + c = 0`` on the chosen branch."""
    disc = ca.sqrt(b * b - a * c)
    return (-b + disc) / a if positive else (-b - disc) / a


class JointUSP(Component):
    """Universal - spherical - prismatic aggregation with an analytic loop solution (MSL
    ``Joints.Assemblies.JointUSP``): no constraint equations, no states.

    frame_a -- universal (axis ``n1_a``) -- rod1 -- spherical at frame_im -- rod2 (``rRod2_ib``) --
    frame_ib -- prismatic (axis ``n_b``, distance ``s + s_offset``) -- frame_b. Given the motion of
    frame_a and frame_b, the prismatic coordinate follows from ``|r_im - r_a| = |rRod1_ia|`` in
    closed form (quadratic; ``positiveBranch`` selects the assembly mode), and its velocity and
    acceleration from exact derivatives of that expression.

    Bodies and loads may be attached at every frame (frame_ia: rod 1; frame_im, frame_ib: rod 2 and
    the moving side of the prismatic joint). The rod force is what makes the prismatic joint's axial
    force balance hold: the prismatic joint transmits, along its axis, only the force of the
    ``axis``/``bearing`` flanges (zero when they are not connected).

    Ports
    -----
    frame_a, frame_b, frame_ia, frame_im, frame_ib : Frame
    axis, bearing : Translational.Flange
        1-D flanges of the prismatic joint: ``axis.s = s`` (relative distance, the joint's
        coordinate) and ``bearing.s = 0`` (the housing, fixed to frame_b). A force element between
        ``bearing`` and ``axis`` acts along the prismatic axis between frame_b and frame_ib: a
        positive drive force ``f`` (= ``axis.f``) pushes frame_ib along ``+n_b``. Unconnected, they
        transmit nothing.
    Parameters
    ----------
    n1_a : 1
        Axis 1 of the universal joint resolved in frame_a.
    n_b : 1
        Axis of the prismatic joint resolved in frame_b.
    rRod1_ia : m
        Vector from frame_a to the spherical joint, resolved in frame_ia.
    rRod2_ib : m
        Vector from frame_ib to the spherical joint, resolved in frame_ib (parallel to frame_b).
    s_offset : m
        Distance between the prismatic frames is ``s + s_offset``.
    positiveBranch : bool (structural)
        Root of the quadratic (MSL selects it at initialization from ``s_guess``; here it is given).
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_ia = Port(Frame_a, "Coordinate system at origin of frame_a fixed at rod 1")
    frame_im = Port(Frame_b, "Coordinate system at origin of the spherical joint fixed at rod 2")
    frame_ib = Port(Frame_b, "Coordinate system at origin of frame_b fixed at rod 2")
    axis = Port(tra.Flange, "1-dim. translational flange that drives the prismatic joint")
    bearing = Port(tra.Flange, "1-dim. translational flange of the drive bearing of the prismatic joint")
    n1_a = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis 1 of universal joint resolved in frame_a")
    n_b = Parameter([1.0, 0.0, 0.0], unit="1", description="Axis of prismatic joint fixed and resolved in frame_b")
    rRod1_ia = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_a to spherical joint, resolved in frame_ia")
    rRod2_ib = Parameter([-1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_ib to spherical joint, resolved in frame_ib")
    s_offset = Parameter(0.0, unit="m", description="Relative distance offset of prismatic joint")
    positiveBranch = Parameter(True, structural=True, description="Branch of the analytic solution")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        from ..blocks import Constant
        self.prismatic = Prismatic(n=self.n_b, s_offset=self.s_offset, dependent=True, useAxisFlange=True)
        self.rod1 = UniversalSpherical(n1_a=self.n1_a, rRod_ia=self.rRod1_ia, constraint=False,
                                       rodLength=float(np.linalg.norm(np.asarray(self.parameter_value("rRod1_ia"), float))))
        self.rod2 = _FixedTranslation(r=self.rRod2_ib)
        self.relativePosition = _RelativePosition()
        rr2 = np.asarray(self.parameter_value("rRod2_ib"), float)
        self.position_b = [Constant(k=float(v)) for v in rr2]
        self.connect(self.frame_b, self.prismatic.frame_a, self.relativePosition.frame_a)
        self.connect(self.prismatic.frame_b, self.rod2.frame_a, self.frame_ib)
        self.connect(self.rod2.frame_b, self.rod1.frame_b, self.frame_im)
        self.connect(self.frame_a, self.rod1.frame_a, self.relativePosition.frame_b)
        self.connect(self.rod1.frame_ia, self.frame_ia)
        self.connect(self.prismatic.axis, self.axis)
        self.connect(self.prismatic.support, self.bearing)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        n0 = fb.R.T @ _unit(self.n_b)
        L = self.rod1.rodLength
        # r_im = r_b + R_b'(rRod2_ib) + n0*(s + s_offset)
        d = fb.r_0 + fb.R.T @ self.rRod2_ib - fa.r_0
        s_tot = _closest_root(1.0, ca.dot(n0, d), ca.dot(d, d) - L ** 2, self.positiveBranch)
        s = s_tot - self.s_offset
        sd = ddt(s, (fa, fb))
        pr = self.prismatic
        self.eq(pr.s, s, "analytic loop solution")
        self.eq(pr.v, sd)
        self.eq(pr.a, ddt(sd, (fa, fb)))


class JointRRP(Component):
    """Planar revolute - revolute - prismatic aggregation with an analytic loop solution (MSL
    ``Joints.Assemblies.JointRRP``): internally a :class:`JointUSP`; no constraints, no states.

    frame_a -- revolute (axis ``n_a``) -- rod 1 (``rRod1_ia``, frame_ia) -- revolute in the middle
    (frame_im) -- rod 2 (``rRod2_ib``) -- frame_ib -- prismatic (axis ``n_b``, distance
    ``s + s_offset``, driven through ``axis``/``bearing``) -- frame_b. frame_ib and frame_im are
    parallel to frame_b. Bodies and loads may be attached at frame_ia, frame_im and frame_ib; a
    force element between ``bearing`` and ``axis`` acts along the prismatic joint (e.g. a strut).
    The joint coordinate is ``jointUSP.prismatic.s``.

    Ports
    -----
    frame_a, frame_b, frame_ia, frame_im, frame_ib : Frame
    axis, bearing : Translational.Flange
        ``axis.s = s`` and ``bearing.s = 0`` (see :class:`JointUSP`).
    Parameters
    ----------
    n_a : 1
        Axes of the two revolute joints resolved in frame_a (parallel).
    n_b : 1
        Axis of the prismatic joint resolved in frame_b (orthogonal to n_a).
    rRod1_ia, rRod2_ib : m
        Rod vectors (see :class:`JointUSP`).
    s_offset : m
    positiveBranch : bool (structural)
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_ia = Port(Frame_a, "Coordinate system at origin of frame_a fixed at connecting rod of revolute joints")
    frame_im = Port(Frame_b, "Coordinate system at origin of revolute joint in the middle")
    frame_ib = Port(Frame_b, "Coordinate system at origin of frame_b fixed at connecting rod of revolute and prismatic joint")
    axis = Port(tra.Flange, "1-dim. translational flange that drives the prismatic joint")
    bearing = Port(tra.Flange, "1-dim. translational flange of the drive bearing of the prismatic joint")
    n_a = Parameter([0.0, 0.0, 1.0], unit="1", description="Axes of the two revolute joints resolved in frame_a")
    n_b = Parameter([-1.0, 0.0, 0.0], unit="1", description="Axis of prismatic joint fixed and resolved in frame_b")
    rRod1_ia = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_a to revolute joint in the middle, resolved in frame_ia")
    rRod2_ib = Parameter([-1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_ib to revolute joint in the middle, resolved in frame_ib")
    s_offset = Parameter(0.0, unit="m", description="Relative distance offset of prismatic joint")
    positiveBranch = Parameter(False, structural=True, description="Branch of the analytic solution")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        self.jointUSP = JointUSP(n1_a=self.n_a, n_b=self.n_b, rRod1_ia=self.parameter_value("rRod1_ia"),
                                 rRod2_ib=self.parameter_value("rRod2_ib"), s_offset=self.s_offset,
                                 positiveBranch=self.positiveBranch)
        self.connect(self.jointUSP.frame_a, self.frame_a)
        self.connect(self.jointUSP.frame_b, self.frame_b)
        self.connect(self.jointUSP.frame_ia, self.frame_ia)
        self.connect(self.jointUSP.frame_im, self.frame_im)
        self.connect(self.jointUSP.frame_ib, self.frame_ib)
        self.connect(self.jointUSP.axis, self.axis)
        self.connect(self.jointUSP.bearing, self.bearing)

    @property
    def s(self):
        """The prismatic coordinate (``jointUSP.prismatic.s``, m)."""
        return self.jointUSP.prismatic.s


class JointUSR(Component):
    """Universal - spherical - revolute aggregation with an analytic loop solution (MSL
    ``Joints.Assemblies.JointUSR``): no constraint equations, no states.

    frame_a -- universal (axis ``n1_a``) -- rod 1 (``rRod1_ia``, frame_ia) -- spherical at frame_im
    -- rod 2 (``rRod2_ib``) -- frame_ib -- revolute (axis ``n_b``, angle ``phi``) -- frame_b. Given
    the motion of frame_a and frame_b, the revolute angle follows from ``|r_im - r_a| = |rRod1_ia|``:
    with ``d = r_b - r_a``, the axis ``n`` and ``u = rRod2_ib`` in world at ``phi = 0``, the constraint
    is ``A cos(phi) + B sin(phi) = C`` with ``A = d.(u - n (n.u))``, ``B = d.(n x u)``,
    ``C = (L1^2 - |d|^2 - |u|^2)/2 - (d.n)(n.u)``, so ``phi = atan2(B, A) +- acos(C / sqrt(A^2 + B^2))``
    (``positiveBranch`` selects the sign); its rates are exact derivatives of that expression. The
    angle lies in ``(-pi, pi]`` around ``atan2(B, A)``: a motion that carries ``atan2(B, A)``
    through ``+-pi`` wraps it (choose frame_b so that this does not happen in the range of motion).
    Singular where ``|C| = sqrt(A^2 + B^2)`` (stretched or folded rods).

    Ports
    -----
    frame_a, frame_b, frame_ia, frame_im, frame_ib : Frame
    axis, bearing : Rotational.Flange
        1-D flanges of the revolute joint: ``axis.phi = phi``, ``bearing.phi = 0`` (fixed to
        frame_b); a positive drive torque (``axis.tau``) turns frame_ib about ``+n_b``.
    Parameters
    ----------
    n1_a : 1
        Axis 1 of the universal joint resolved in frame_a.
    n_b : 1
        Axis of the revolute joint fixed and resolved in frame_b.
    rRod1_ia : m
        Vector from frame_a to the spherical joint, resolved in frame_ia.
    rRod2_ib : m
        Vector from frame_ib to the spherical joint, resolved in frame_ib.
    positiveBranch : bool (structural)
        Sign of the ``acos`` term (assembly mode).
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_ia = Port(Frame_a, "Coordinate system at origin of frame_a fixed at rod 1")
    frame_im = Port(Frame_b, "Coordinate system at origin of the spherical joint fixed at rod 2")
    frame_ib = Port(Frame_b, "Coordinate system at origin of frame_b fixed at rod 2")
    axis = Port(rot.Flange, "1-dim. rotational flange that drives the revolute joint")
    bearing = Port(rot.Flange, "1-dim. rotational flange of the drive bearing of the revolute joint")
    n1_a = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis 1 of universal joint resolved in frame_a")
    n_b = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis of revolute joint fixed and resolved in frame_b")
    rRod1_ia = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_a to spherical joint, resolved in frame_ia")
    rRod2_ib = Parameter([-1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_ib to spherical joint, resolved in frame_ib")
    positiveBranch = Parameter(True, structural=True, description="Branch of the analytic solution")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        self.revolute = Revolute(n=self.n_b, dependent=True, useAxisFlange=True)
        self.rod1 = UniversalSpherical(n1_a=self.n1_a, rRod_ia=self.rRod1_ia, constraint=False,
                                       rodLength=float(np.linalg.norm(np.asarray(self.parameter_value("rRod1_ia"), float))))
        self.rod2 = _FixedTranslation(r=self.rRod2_ib)
        self.connect(self.frame_b, self.revolute.frame_a)
        self.connect(self.revolute.frame_b, self.rod2.frame_a, self.frame_ib)
        self.connect(self.rod2.frame_b, self.rod1.frame_b, self.frame_im)
        self.connect(self.frame_a, self.rod1.frame_a)
        self.connect(self.rod1.frame_ia, self.frame_ia)
        self.connect(self.revolute.axis, self.axis)
        self.connect(self.revolute.support, self.bearing)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        n = fb.R.T @ _unit(self.n_b)
        u = fb.R.T @ self.rRod2_ib
        d = fb.r_0 - fa.r_0
        L1 = self.rod1.rodLength
        nu = ca.dot(n, u)
        A = ca.dot(d, u - n * nu)
        B = ca.dot(d, ca.cross(n, u))
        C = 0.5 * (L1 ** 2 - ca.dot(d, d) - ca.dot(u, u)) - ca.dot(d, n) * nu
        beta = ca.acos(C / ca.sqrt(A * A + B * B))
        phi = ca.atan2(B, A) + (beta if self.positiveBranch else -beta)
        w = ddt(phi, (fa, fb))
        rv = self.revolute
        self.eq(rv.phi, phi, "analytic loop solution")
        self.eq(rv.w, w)
        self.eq(rv.a, ddt(w, (fa, fb)))


class JointRRR(Component):
    """Planar revolute - revolute - revolute aggregation with an analytic loop solution (MSL
    ``Joints.Assemblies.JointRRR``): internally a :class:`JointUSR`; no constraints, no states.

    frame_a -- revolute (axis ``n_a``) -- rod 1 (``rRod1_ia``, frame_ia) -- revolute in the middle
    (frame_im) -- rod 2 (``rRod2_ib``) -- frame_ib -- revolute (axis ``n_b``, driven through
    ``axis``/``bearing``) -- frame_b. All three axes must be parallel in the mechanism (``n_a``
    resolved in frame_a, ``n_b`` resolved in frame_b) and orthogonal to the rods. Bodies and loads
    may be attached at frame_ia, frame_im and frame_ib. The angle of the revolute joint at frame_b
    is ``jointUSR.revolute.phi`` (see :class:`JointUSR` for its range).

    Ports
    -----
    frame_a, frame_b, frame_ia, frame_im, frame_ib : Frame
    axis, bearing : Rotational.Flange
        ``axis.phi = phi``, ``bearing.phi = 0`` of the revolute joint at frame_b.
    Parameters
    ----------
    n_a : 1
        Axes of the revolute joints resolved in frame_a.
    n_b : 1
        Axis of the revolute joint at frame_b, resolved in frame_b.
    rRod1_ia, rRod2_ib : m
        Rod vectors (see :class:`JointUSR`).
    positiveBranch : bool (structural)
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_ia = Port(Frame_a, "Coordinate system at origin of frame_a fixed at connecting rod of left and middle revolute joint")
    frame_im = Port(Frame_b, "Coordinate system at origin of revolute joint in the middle fixed at connecting rod of middle and right revolute joint")
    frame_ib = Port(Frame_b, "Coordinate system at origin of frame_b fixed at connecting rod of middle and right revolute joint")
    axis = Port(rot.Flange, "1-dim. rotational flange that drives the right revolute joint at frame_b")
    bearing = Port(rot.Flange, "1-dim. rotational flange of the drive bearing of the right revolute joint at frame_b")
    n_a = Parameter([0.0, 0.0, 1.0], unit="1", description="Axes of revolute joints resolved in frame_a")
    n_b = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis of revolute joint fixed and resolved in frame_b")
    rRod1_ia = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_a to revolute joint in the middle, resolved in frame_ia")
    rRod2_ib = Parameter([-1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_ib to revolute joint in the middle, resolved in frame_ib")
    positiveBranch = Parameter(True, structural=True, description="Branch of the analytic solution")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        self.jointUSR = JointUSR(n1_a=self.n_a, n_b=self.n_b, rRod1_ia=self.parameter_value("rRod1_ia"),
                                 rRod2_ib=self.parameter_value("rRod2_ib"), positiveBranch=self.positiveBranch)
        self.connect(self.jointUSR.frame_a, self.frame_a)
        self.connect(self.jointUSR.frame_b, self.frame_b)
        self.connect(self.jointUSR.frame_ia, self.frame_ia)
        self.connect(self.jointUSR.frame_im, self.frame_im)
        self.connect(self.jointUSR.frame_ib, self.frame_ib)
        self.connect(self.jointUSR.axis, self.axis)
        self.connect(self.jointUSR.bearing, self.bearing)


class JointSSP(Component):
    """Spherical - spherical - prismatic aggregation with an analytic loop solution (MSL
    ``Joints.Assemblies.JointSSP``): no constraints, no states.

    frame_a -- spherical -- massless rod (``rod1Length``) -- spherical at frame_im -- rod2
    (``rRod2_ib``) -- frame_ib -- prismatic (``n_b``, distance ``s + s_offset``) -- frame_b.

    Ports
    -----
    frame_a, frame_b, frame_im, frame_ib : Frame
    Parameters
    ----------
    rod1Length : m
    n_b : 1
    rRod2_ib : m
    s_offset : m
    positiveBranch : bool (structural)
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_im = Port(Frame_b, "Coordinate system at the origin of spherical joint in the middle fixed at rod 2")
    frame_ib = Port(Frame_b, "Coordinate system at origin of frame_b fixed at rod 2")
    rod1Length = Parameter(None, unit="m", structural=True,  # noqa: N815
                           description="Distance between the origins of the two spherical joints")
    n_b = Parameter([0.0, 0.0, 1.0], unit="1", description="Axis of prismatic joint fixed and resolved in frame_b")
    rRod2_ib = Parameter([1.0, 0.0, 0.0], unit="m",  # noqa: N815
                         description="Vector from origin of frame_ib to spherical joint in the middle, resolved in frame_ib")
    s_offset = Parameter(0.0, unit="m", description="Relative distance offset of prismatic joint")
    positiveBranch = Parameter(True, structural=True, description="Branch of the analytic solution")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        self.prismatic = Prismatic(n=self.n_b, s_offset=self.s_offset, dependent=True)
        self.rod1 = UniversalSpherical(rRod_ia=[float(self.rod1Length), 0.0, 0.0], constraint=False)
        self.rod2 = _FixedTranslation(r=self.rRod2_ib)
        self.connect(self.frame_b, self.prismatic.frame_a)
        self.connect(self.prismatic.frame_b, self.rod2.frame_a, self.frame_ib)
        self.connect(self.rod2.frame_b, self.rod1.frame_b, self.frame_im)
        self.connect(self.frame_a, self.rod1.frame_a)

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        n0 = fb.R.T @ _unit(self.n_b)
        d = fb.r_0 + fb.R.T @ self.rRod2_ib - fa.r_0
        s_tot = _closest_root(1.0, ca.dot(n0, d), ca.dot(d, d) - float(self.rod1Length) ** 2, self.positiveBranch)
        s = s_tot - self.s_offset
        sd = ddt(s, (fa, fb))
        pr = self.prismatic
        self.eq(pr.s, s, "analytic loop solution")
        self.eq(pr.v, sd)
        self.eq(pr.a, ddt(sd, (fa, fb)))


class CutJoint(Component):
    """Loop-closing cut placed by hand: frame_b coincides with frame_a (six constraints), or with
    ``orientation=False`` only their origins coincide (a spherical cut, three constraints).

    The compiler cuts closed loops itself (:mod:`vlvl.core.loops`: spanning tree, rank-selected
    constraints, dependent coordinates); a CutJoint is the manual alternative, e.g. to choose where a
    loop is cut. Writes the position constraints (the relative position resolved in frame_a and, with
    ``orientation``, the skew part of ``R_b R_a'``; :mod:`vlvl.multibody.loops`), their exact first and
    second time derivatives, and transmits the constraint force ``f_c`` (and torque ``t_c``), resolved
    in frame_a. As many joint coordinates of the loop as there are constraints must be marked
    ``dependent=True``; the loop is then an index-1 DAE with the constraints holding exactly. A planar
    loop has only three independent constraints of the six: use a spherical cut, a rod, an analytic
    assembly (:class:`JointRRP`) or the automatic cut there.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    orientation : bool (structural)
        Also constrain the relative orientation (default); False gives a spherical cut.
    Variables
    ---------
    f_c : N
        Constraint force on frame_a's side, resolved in frame_a.
    t_c : N.m
        Constraint torque on frame_a's side, resolved in frame_a (zero for a spherical cut).
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    orientation = Parameter(True, structural=True, description="Constrain the relative orientation too")
    f_c = Variable(unit="N", shape=(3,), description="Constraint force resolved in frame_a")
    t_c = Variable(unit="N.m", shape=(3,), description="Constraint torque resolved in frame_a")

    def equations(self):
        from .loops import FRAME_LOOP_CLOSURE
        fa, fb = self.frame_a, self.frame_b
        fields = ("r_0", "R", "v_0", "w", "a_0", "z")
        a = {f: getattr(fa, f) for f in fields}
        b = {f: getattr(fb, f) for f in fields}
        active = range(6) if self.orientation else range(3)
        eqs, flows_a, flows_b = FRAME_LOOP_CLOSURE.equations(a, b, list(active), {"f_c": self.f_c, "t_c": self.t_c})
        for res, desc, _ in eqs:
            self.eq(res, 0.0, desc)
        self.eq(fa.f, flows_a["f"])
        self.eq(fa.t, flows_a["t"])
        self.eq(fb.f, flows_b["f"])
        self.eq(fb.t, flows_b["t"])


def _FixedTranslation(**kw):  # noqa: N802 - local import to avoid a cycle parts -> joints
    from .parts import FixedTranslation
    return FixedTranslation(**kw)


def _RelativePosition(**kw):  # noqa: N802
    from .sensors import RelativePosition
    return RelativePosition(**kw)
