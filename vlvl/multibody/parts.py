"""Rigid parts: Fixed, FixedTranslation, FixedRotation, Body, BodyShape, BodyBox, BodyCylinder,
CustomBody (mass properties from signals), Mounting1D (MSL ``MultiBody.Parts``)."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..core import Component, ModelDefinitionError, Outer, Parameter, Port, RealInput, Start, Variable
from ..mechanics.rotational import Flange as RotFlange
from .frames import (Frame_a, Frame_b, axes_rotations, fixed_kinematics, from_nxy, planar_rotation, propagate,
                     quaternion_kinematics, set_kinematics, to_Q_numeric, to_Q_smooth, transmit_forces)
from .world import World

ZERO3 = [0.0, 0.0, 0.0]


class Fixed(Component):
    """Frame fixed in the world frame at position ``r`` (MSL ``Parts.Fixed``).

    Ports
    -----
    frame_b : Frame
    Parameters
    ----------
    r : m
        Position vector from the world frame to frame_b, resolved in world.
    """

    frame_b = Port(Frame_b, "Coordinate system fixed in the world frame")
    r = Parameter(ZERO3, unit="m", description="Position vector from world frame to frame_b, resolved in world frame")

    def equations(self):
        fixed_kinematics(self, self.frame_b, self.r)


class FixedTranslation(Component):
    """Fixed translation of frame_b with respect to frame_a (massless rod).

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r : m
        Vector from frame_a to frame_b resolved in frame_a.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    r = Parameter(None, unit="m", shape=(3,), description="Vector from frame_a to frame_b resolved in frame_a")

    def equations(self):
        I3 = ca.SX.eye(3)
        Z = ca.SX.zeros(3)
        set_kinematics(self, self.frame_b, propagate(self.frame_a, self.r, Z, Z, I3, Z, Z))
        transmit_forces(self, self.frame_a, self.frame_b, self.r, I3)


class FixedRotation(Component):
    """Fixed translation ``r`` followed by a fixed rotation by ``angle`` about ``n`` (MSL
    ``Parts.FixedRotation``, rotationType = RotationAxis).

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r : m
        Vector from frame_a to frame_b resolved in frame_a.
    n : 1
        Axis of rotation, resolved in frame_a (= same as in frame_b).
    angle : deg
        Angle of the rotation of frame_b relative to frame_a (degrees, as in MSL).
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    r = Parameter(ZERO3, unit="m", description="Vector from frame_a to frame_b resolved in frame_a")
    n = Parameter([1.0, 0.0, 0.0], unit="1", description="Axis of rotation in frame_a")
    angle = Parameter(0.0, unit="deg", description="Angle to rotate frame_a around axis n into frame_b")

    def equations(self):
        R_rel = planar_rotation(self.n / ca.norm_2(self.n), self.angle * math.pi / 180.0)
        Z = ca.SX.zeros(3)
        set_kinematics(self, self.frame_b, propagate(self.frame_a, self.r, Z, Z, R_rel, Z, Z))
        transmit_forces(self, self.frame_a, self.frame_b, self.r, R_rel)


def _inertia(c):
    return ca.vertcat(ca.horzcat(c.I_11, c.I_21, c.I_31),
                      ca.horzcat(c.I_21, c.I_22, c.I_32),
                      ca.horzcat(c.I_31, c.I_32, c.I_33))


def inertia_admissible(I, rtol: float = 1e-9):
    """Condition (an SX/DM Boolean expression) that ``I`` is the inertia tensor of a mass distribution.

    A tensor about the centre of mass is realizable iff ``S = tr(I)/2 * E - I`` (the second moment
    ``int r r^T dm``) is positive semi-definite: then every principal moment is non-negative and the
    principal moments satisfy the triangle inequality ``I_a + I_b >= I_c``. Checked by the principal
    minors of ``S`` with a relative tolerance ``rtol`` (a thin rod, a flat plate and a point mass are
    admissible limits).
    """
    tr = I[0, 0] + I[1, 1] + I[2, 2]
    S = 0.5 * tr * ca.DM.eye(3) - I
    scale = ca.fmax(tr, 1e-300)
    c = [S[k, k] >= -rtol * scale for k in range(3)]                 # 1x1 principal minors ~ tr
    for i, j in ((0, 1), (0, 2), (1, 2)):                               # 2x2 ~ tr^2
        c.append(S[i, i] * S[j, j] - S[i, j] * S[j, i] >= -rtol * scale ** 2)
    c.append(ca.det(S) >= -rtol * scale ** 3)                           # 3x3 ~ tr^3
    ok = c[0]
    for ci in c[1:]:
        ok = ca.logic_and(ok, ci)
    return ok


def newton_euler(comp, frame, m, r_CM, I, g_0, a_0, w, z):
    """Cut force and torque of a rigid body at ``frame`` (the frame's origin, resolved in the frame)."""
    R = frame.R
    f = m * (R @ (a_0 - g_0) + ca.cross(z, r_CM) + ca.cross(w, ca.cross(w, r_CM)))
    comp.eq(frame.f, f)
    comp.eq(frame.t, I @ z + ca.cross(w, I @ w) + ca.cross(r_CM, f))


class Body(Component):
    """Rigid body with mass and inertia tensor (MSL ``Parts.Body``).

    The body is attached to frame_a. By default its motion is defined by what frame_a is connected to
    (a joint); with ``free=True`` it is a root of the kinematic tree and carries its own states:
    ``r_0``, ``v_0``, the quaternion ``Q`` (Q[4] real part; formulation ``quaternions``, see
    :func:`~vlvl.multibody.frames.quaternion_kinematics`) and ``w_a``. ``r_0_start``, ``v_0_start``, ``angles_start``
    (sequence ``sequence_start``) and ``w_0_start`` (resolved in world) set its initial state.

    Ports
    -----
    frame_a : Frame
        Coordinate system fixed at the body.
    Parameters
    ----------
    m : kg
        Mass of the rigid body.
    r_CM : m
        Vector from frame_a to the centre of mass, resolved in frame_a.
    I_11, I_22, I_33, I_21, I_31, I_32 : kg.m2
        Elements of the inertia tensor at the centre of mass, resolved in frame_a.
    free : bool (structural)
        Body is a root with its own position, quaternion and velocity states.
    quaternion_output : bool (structural)
        For a non-free body, also compute ``Q`` from ``frame_a.R`` (trace formula, valid below 180 deg).
    Variables
    ---------
    r_0 : m
        Position of frame_a (world). v_0 : m/s velocity (world). a_0 : m/s2 acceleration (world).
    w_a : rad/s
        Angular velocity resolved in frame_a. z_a : rad/s2 angular acceleration resolved in frame_a.
    Q : 1
        Quaternion of frame_a's orientation (free bodies, or ``quaternion_output=True``).
    """

    world = Outer(World)
    frame_a = Port(Frame_a, "Coordinate system fixed at body")
    m = Parameter(1.0, unit="kg", min=0.0, description="Mass of rigid body")
    r_CM = Parameter(None, unit="m", shape=(3,),
                     description="Vector from frame_a to center of mass, resolved in frame_a")
    I_11 = Parameter(0.001, unit="kg.m2", min=0.0, description="Element (1,1) of inertia tensor")
    I_22 = Parameter(0.001, unit="kg.m2", min=0.0, description="Element (2,2) of inertia tensor")
    I_33 = Parameter(0.001, unit="kg.m2", min=0.0, description="Element (3,3) of inertia tensor")
    I_21 = Parameter(0.0, unit="kg.m2", description="Element (2,1) of inertia tensor")
    I_31 = Parameter(0.0, unit="kg.m2", description="Element (3,1) of inertia tensor")
    I_32 = Parameter(0.0, unit="kg.m2", description="Element (3,2) of inertia tensor")
    free = Parameter(False, structural=True, description="Body is a root with its own states")
    quaternion_output = Parameter(False, structural=True, description="Compute Q of a non-free body")
    r_0_start = Parameter(ZERO3, structural=True, description="Initial position of frame_a (free body)")
    v_0_start = Parameter(ZERO3, structural=True, description="Initial velocity of frame_a (free body)")
    angles_start = Parameter(ZERO3, structural=True, description="Initial orientation angles (free body)")
    sequence_start = Parameter((1, 2, 3), structural=True, description="Axis sequence of angles_start")
    w_0_start = Parameter(ZERO3, structural=True, description="Initial angular velocity resolved in world")
    quaternions = Parameter("ode", structural=True,
                            description="Quaternion formulation of a free body: 'ode' or 'constraint'")

    r_0 = Variable(unit="m", shape=(3,), description="Position vector from origin of world frame to origin of frame_a")
    v_0 = Variable(unit="m/s", shape=(3,), description="Absolute velocity of frame_a, resolved in world frame")
    a_0 = Variable(unit="m/s2", shape=(3,), description="Absolute acceleration of frame_a resolved in world frame")
    w_a = Variable(unit="rad/s", shape=(3,), description="Absolute angular velocity of frame_a resolved in frame_a")
    z_a = Variable(unit="rad/s2", shape=(3,),
                   description="Absolute angular acceleration of frame_a resolved in frame_a")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.free or self.quaternion_output:
            self.Q = Variable(unit="1", shape=(4,), description="Quaternion of frame_a (Q[4] real part)")
        if self.free:
            R0 = np.array(ca.DM(axes_rotations(self.sequence_start, self.angles_start)))
            Q0 = to_Q_numeric(R0)
            w0 = R0 @ np.asarray(self.w_0_start, float)
            self._set_start("r_0", np.asarray(self.r_0_start, float))
            self._set_start("v_0", np.asarray(self.v_0_start, float))
            self._set_start("Q", Q0)
            self._set_start("w_a", w0)

    def _set_start(self, name, value):
        if name not in self._starts:
            self._starts[name] = Start(value, fixed=True)

    def inertia(self):
        return _inertia(self)

    def equations(self):
        fa = self.frame_a
        if self.free:
            Q = self.Q
            self.eq(self.v_0, self.der(self.r_0))
            self.eq(self.a_0, self.der(self.v_0))
            R = quaternion_kinematics(self, Q, self.w_a, self.quaternions)
            self.eq(self.z_a, self.der(self.w_a))
            # a free body is a root of the kinematic tree: it defines frame_a's motion
            set_kinematics(self, fa, {"r_0": self.r_0, "R": R, "v_0": self.v_0, "w": self.w_a,
                                      "a_0": self.a_0, "z": self.z_a})
        else:
            self.eq(self.r_0, fa.r_0)
            self.eq(self.v_0, fa.v_0)
            self.eq(self.a_0, fa.a_0)
            self.eq(self.w_a, fa.w)
            self.eq(self.z_a, fa.z)
            if self.quaternion_output:
                self.eq(self.Q, to_Q_smooth(fa.R))
        I = self.inertia()
        self.assert_(inertia_admissible(I),
                     "inertia tensor (I_11, I_22, I_33, I_21, I_31, I_32) is not that of a mass distribution: "
                     "it must be positive semi-definite with principal moments satisfying the triangle "
                     "inequality I_a + I_b >= I_c")
        newton_euler(self, fa, self.m, self.r_CM, I, self.world.gravity_acceleration(),
                     self.a_0, self.w_a, self.z_a)


class _Shaped(Component):
    """Body at frame_a with a fixed translation ``r`` to frame_b (MSL ``BodyShape`` family)."""

    partial = True
    frame_a = Port(Frame_a, "Coordinate system fixed to the component with one cut-force and cut-torque")
    frame_b = Port(Frame_b, "Coordinate system fixed to the component with one cut-force and cut-torque")
    r = Parameter(None, unit="m", shape=(3,), description="Vector from frame_a to frame_b resolved in frame_a")

    def _build(self, body_kw):
        self.frameTranslation = FixedTranslation(r=self.r)
        self.body = Body(**body_kw)
        self.connect(self.frame_a, self.frameTranslation.frame_a, self.body.frame_a)
        self.connect(self.frameTranslation.frame_b, self.frame_b)


class BodyShape(_Shaped):
    """Rigid body with two frames: Body (m, r_CM, I) at frame_a, frame_b at ``r`` (MSL ``Parts.BodyShape``).

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r : m
        Vector from frame_a to frame_b resolved in frame_a.
    m, r_CM, I_11 ... I_32
        As :class:`Body`.
    """

    partial = False

    def __init__(self, r, m=1.0, r_CM=None, **kw):
        body_kw = {k: kw.pop(k) for k in list(kw) if k.startswith("I_") or k in ("free",)}
        super().__init__(r=r, **kw)
        self._build(dict(m=m, r_CM=r_CM if r_CM is not None else ZERO3, **body_kw))


def _box_properties(r, r_shape, length_direction, width_direction, length, width, height,
                    density, inner_width, inner_height):
    r = np.asarray(r, float)
    r_shape = np.asarray(r_shape, float)
    ld = np.asarray(length_direction if length_direction is not None else r - r_shape, float)
    wd = np.asarray(width_direction, float)
    L = float(np.linalg.norm(r - r_shape)) if length is None else float(length)
    W = L / 20.0 if width is None else float(width)
    H = W if height is None else float(height)
    mo = density * L * W * H
    mi = density * L * inner_width * inner_height
    m = mo - mi
    R = np.array(ca.DM(from_nxy(ld, wd)))
    r_CM = r_shape + 0.5 * L * R[0, :]
    I_box = np.diag([mo * (W ** 2 + H ** 2) - mi * (inner_width ** 2 + inner_height ** 2),
                     mo * (L ** 2 + H ** 2) - mi * (L ** 2 + inner_height ** 2),
                     mo * (L ** 2 + W ** 2) - mi * (L ** 2 + inner_width ** 2)]) / 12.0
    return m, r_CM, R.T @ I_box @ R


def _cylinder_properties(r, r_shape, length_direction, length, diameter, inner_diameter, density):
    r = np.asarray(r, float)
    r_shape = np.asarray(r_shape, float)
    ld = np.asarray(length_direction if length_direction is not None else r - r_shape, float)
    e = ld / np.linalg.norm(ld)
    L = float(np.linalg.norm(r - r_shape)) if length is None else float(length)
    D = L / 20.0 if diameter is None else float(diameter)
    ro, ri = D / 2.0, inner_diameter / 2.0
    mo = density * math.pi * L * ro ** 2
    mi = density * math.pi * L * ri ** 2
    m = mo - mi
    I22 = (mo * (L ** 2 + 3 * ro ** 2) - mi * (L ** 2 + 3 * ri ** 2)) / 12.0
    I11 = (mo * ro ** 2 - mi * ri ** 2) / 2.0
    I = I22 * np.eye(3) + (I11 - I22) * np.outer(e, e)
    return m, r_shape + 0.5 * L * e, I


def _inertia_kw(I):
    return dict(I_11=float(I[0, 0]), I_22=float(I[1, 1]), I_33=float(I[2, 2]),
                I_21=float(I[1, 0]), I_31=float(I[2, 0]), I_32=float(I[2, 1]))


class BodyBox(_Shaped):
    """Rigid box between frame_a and frame_b (MSL ``Parts.BodyBox``).

    Mass and inertia follow from the geometry: length ``|r - r_shape|``, ``width`` (default
    length/20), ``height`` (default width), ``density`` (default 7700 kg/m3, steel), optional inner
    box; the box's length direction is ``r - r_shape`` and its width direction ``widthDirection``.
    Geometry is structural (it fixes mass and inertia when the component is built).

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r : m
        Vector from frame_a to frame_b resolved in frame_a.
    """

    partial = False

    def __init__(self, r, r_shape=ZERO3, lengthDirection=None, widthDirection=(0.0, 1.0, 0.0),  # noqa: N803
                 length=None, width=None, height=None, innerWidth=0.0, innerHeight=0.0,  # noqa: N803
                 density=7700.0, **kw):
        super().__init__(r=r, **kw)
        m, r_CM, I = _box_properties(r, r_shape, lengthDirection, widthDirection, length, width, height,
                                     density, innerWidth, innerHeight)
        self.mass = m
        self._build(dict(m=m, r_CM=r_CM, **_inertia_kw(I)))


class BodyCylinder(_Shaped):
    """Rigid cylinder between frame_a and frame_b (MSL ``Parts.BodyCylinder``).

    Length ``|r - r_shape|``, ``diameter`` (default length/20), optional ``innerDiameter``,
    ``density`` (default 7700 kg/m3). Geometry is structural.

    Ports
    -----
    frame_a, frame_b : Frame
    Parameters
    ----------
    r : m
        Vector from frame_a to frame_b resolved in frame_a.
    """

    partial = False

    def __init__(self, r, r_shape=ZERO3, lengthDirection=None, length=None, diameter=None,  # noqa: N803
                 innerDiameter=0.0, density=7700.0, **kw):  # noqa: N803
        super().__init__(r=r, **kw)
        m, r_CM, I = _cylinder_properties(r, r_shape, lengthDirection, length, diameter, innerDiameter,
                                          density)
        self.mass = m
        self._build(dict(m=m, r_CM=r_CM, **_inertia_kw(I)))


class CustomBody(Component):
    """Rigid body whose mass, centre of mass and inertia are signals (draining propellant).

    Newton-Euler for a body of variable mass: the material that leaves the body is assumed to leave
    with the velocity of the body point where it is (no relative velocity). Its momentum and angular
    momentum leave with it, so the equations keep the rigid-body form with the instantaneous mass
    properties: ``f = m*(R*(a_0 - g) + z x r_CM + w x (w x r_CM))``,
    ``t = I*z + w x (I*w) + r_CM x f``, with no ``der(m)``, ``der(r_CM)`` or ``der(I)`` terms
    (those would be the momentum flux of a jet, which an engine model applies as an external force
    with its exit velocity). The inertia ``I`` is about the centre of mass, resolved in frame_a.

    Ports
    -----
    frame_a : Frame
    m : RealInput (kg)
        Mass.
    r_CM : RealInput (m, 3)
        Centre of mass, resolved in frame_a.
    I : RealInput (kg.m2, 6)
        ``{I_11, I_22, I_33, I_21, I_31, I_32}`` at the centre of mass, resolved in frame_a.
    """

    world = Outer(World)
    frame_a = Port(Frame_a)
    m = RealInput(unit="kg", description="Mass")
    r_CM = RealInput(shape=(3,), unit="m", description="Centre of mass resolved in frame_a")
    I = RealInput(shape=(6,), unit="kg.m2", description="I_11, I_22, I_33, I_21, I_31, I_32")

    def equations(self):
        i = self.I
        It = ca.vertcat(ca.horzcat(i[0], i[3], i[4]), ca.horzcat(i[3], i[1], i[5]),
                        ca.horzcat(i[4], i[5], i[2]))
        fa = self.frame_a
        newton_euler(self, fa, self.m, self.r_CM, It, self.world.gravity_acceleration(),
                     fa.a_0, fa.w, fa.z)


class Mounting1D(Component):
    """Propagate a 1-D support torque to the 3-D system (MSL ``Parts.Mounting1D``).

    The 1-D housing flange ``flange_b`` is fixed at the angle ``phi0``; the reaction of the torque
    the 1-D drive train exerts on its housing acts on the body at ``frame_a`` as the cut torque
    ``frame_a.t = -n * flange_b.tau`` (no force). Mount a motor's ``support`` (or an ``IdealGear``'s)
    here to feel its reaction torque on the vehicle structure. As in MSL, the 1-D angles stay
    relative to the housing (the rotation of frame_a is not added to them).

    Ports
    -----
    flange_b : rotational Flange
        Flange fixed in the housing.
    frame_a : Frame
        Frame in which the housing is fixed.
    Parameters
    ----------
    phi0 : rad
        Fixed offset angle of the housing.
    n : structural, 3-vector
        Axis of rotation = axis of the support torque, resolved in frame_a (normalized here).
    """

    flange_b = Port(RotFlange, "(right) flange fixed in housing")
    frame_a = Port(Frame_a, "Frame in which housing is fixed")
    phi0 = Parameter(0.0, unit="rad", description="Fixed offset angle of housing")
    n = Parameter([1.0, 0.0, 0.0], structural=True, description="Axis of rotation = axis of support torque (frame_a)")

    def __init__(self, **kw):
        super().__init__(**kw)
        n = np.asarray(self.n, dtype=float).ravel()
        if n.shape != (3,) or not np.all(np.isfinite(n)) or np.linalg.norm(n) < 1e-12:
            raise ModelDefinitionError(f"{self._path_or_class('n')} = {self.n!r} must be a non-zero 3-vector")
        self.e = n / np.linalg.norm(n)

    def equations(self):
        self.eq(self.flange_b.phi, self.phi0)
        self.eq(self.frame_a.f, ca.DM.zeros(3))
        self.eq(self.frame_a.t, -ca.DM(self.e) * self.flange_b.tau)
