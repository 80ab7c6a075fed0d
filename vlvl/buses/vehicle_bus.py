"""The vehicle output bus (paper §2.3-§2.4, package #5 "Bus").

Frames and sign conventions
---------------------------
* World frame ``F_W`` (the ``World`` environment of the vehicle): inertial, origin on the ground,
  ``z_W`` pointing up, gravity along ``-z_W``.
* Body-fixed structure frame ``F_S`` (``frame_struct`` of every subsystem, ``body.frame_a``):
  origin on the longitudinal axis in the aft plane of the vehicle (the base), ``z_S`` along the
  longitudinal axis towards the nose, ``x_S``, ``y_S`` lateral (right-handed). An upright vehicle
  at rest has ``F_S`` parallel to ``F_W``.
* ``R`` is MSL's transformation matrix from world to body, ``v_S = R v_W``; the quaternion ``Q``
  (``Q[4]`` real part) is the one of ``R`` (MSL ``Frames.Quaternions``).
* Euler angles 3-2-1 ``euler = {psi, theta, phi}``: ``R = R_x(phi) R_y(theta) R_z(psi)``, i.e. the
  body frame is reached from the world frame by a rotation ``psi`` about ``z``, then ``theta``
  about the new ``y``, then ``phi`` about the new ``x``. With ``z`` longitudinal, ``psi`` is the
  roll angle about the vehicle axis and ``theta``, ``phi`` are the two tilt angles; the sequence
  is singular only for a horizontal vehicle (``theta = +-90 deg``).

The vehicle connects its sensors to its own bus port, so the recorded names are
``bus.kinematics.r_0[1]`` ... for a vehicle at the root (``<vehicle path>.bus...`` when nested).

Every vector on the bus is resolved in ``F_S`` and refers to the origin of ``F_S``, except the
navigation pair ``r_0``/``v_0``, which is the position and velocity of that origin resolved in the
world frame (a position resolved in the body frame would not locate the vehicle).

Groups (``bus.<group>.<signal>``; a subsystem adds signals to its group by connecting to it, so
later subsystems extend the bus without rewiring):

``kinematics`` (:class:`KinematicsBus`)
    ``r_0`` [m, world], ``v_0`` [m/s, world], ``v`` [m/s], ``a`` [m/s2] (non-gravitational, "sensed"
    acceleration ``R (a_0 - g)`` of the F_S origin; ``a[3]`` is the longitudinal acceleration),
    ``Q`` [1], ``euler`` [rad] (psi, theta, phi), ``w`` [rad/s], ``z`` [rad/s2].
``mass`` (:class:`MassPropertiesBus`)
    ``m`` [kg] total mass, ``r_CM`` [m] centre of mass in F_S, ``I`` [kg.m2] inertia about the
    total centre of mass resolved in F_S, ``{I_11, I_22, I_33, I_21, I_31, I_32}``.
``tanks`` (:class:`TanksBus`)
    the tanks assembly's bus joined in (fill levels, pendulum angles about ``x_S``/``y_S``, slosh
    loads, per tank; ``vlvl/tanks/interfaces.py``); recorded as ``tanksAssembly.bus.<name>`` (and
    ``bus.tanks.<name>`` for scalars).
``tvc``, ``legs``, ``contact`` (:class:`TvcBus`, :class:`LegsBus`, :class:`ContactBus`)
    filled by the corresponding subsystem variants (empty for the ``No...`` variants).
"""
from __future__ import annotations

import casadi as ca

from ..core import Bus, Component, Parameter, Port, RealInput, RealOutput, SubBus
from ..core import Outer
from ..multibody.frames import Frame_a, to_Q_smooth
from ..multibody.world import World


class Group(SubBus):
    """A typed sub-bus declaration that is also a descriptor: ``bus.kinematics`` returns the nested
    bus instance (``vl.SubBus`` alone is a plain class attribute, so attribute lookup would return
    the declaration object instead of the nested bus)."""

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._entries[self.name]


class KinematicsBus(Bus):
    """Rigid motion of the structure frame F_S: ``r_0``, ``v_0`` (world); ``v``, ``a``, ``w``, ``z`` (F_S);
    ``Q``, ``euler`` (3-2-1, rad)."""


class MassPropertiesBus(Bus):
    """Total mass ``m``, centre of mass ``r_CM`` (F_S) and inertia ``I`` (6, about the CoM, F_S)."""


class TanksBus(Bus):
    """Tanks signals: fill levels, pendulum angles (about x_S and y_S), slosh loads; written by the
    tanks assembly variant (nothing for ``NoTanks``)."""


class TvcBus(Bus):
    """TVC signals (gimbal angles, actuator states), written by the TVC variant."""


class LegsBus(Bus):
    """Landing legs signals (deployment angles, latch states), written by the legs variant."""


class ContactBus(Bus):
    """Ground contact signals (contact flags, contact forces), written by the contact variant."""


class VehicleBus(Bus):
    """Typed vehicle output bus; see the module docstring for frames, signs and signals."""

    kinematics = Group(KinematicsBus, "Motion of the structure frame F_S")
    mass = Group(MassPropertiesBus, "Total mass properties in F_S")
    tanks = Group(TanksBus, "Tanks assembly signals")
    tvc = Group(TvcBus, "Thrust vector control signals")
    legs = Group(LegsBus, "Landing legs signals")
    contact = Group(ContactBus, "Ground contact signals")


#: signals of the kinematics group: name -> (shape, unit, description)
KINEMATICS_SIGNALS = {
    "r_0": ((3,), "m", "Position of the F_S origin, resolved in world"),
    "v_0": ((3,), "m/s", "Velocity of the F_S origin, resolved in world"),
    "v": ((3,), "m/s", "Velocity of the F_S origin, resolved in F_S"),
    "a": ((3,), "m/s2", "Non-gravitational acceleration R*(a_0 - g) of the F_S origin, resolved in F_S"),
    "Q": ((4,), "1", "Quaternion of R (world to F_S), Q[4] real part"),
    "euler": ((3,), "rad", "Euler angles 3-2-1 {psi, theta, phi}: R = R_x(phi) R_y(theta) R_z(psi)"),
    "w": ((3,), "rad/s", "Absolute angular velocity of F_S, resolved in F_S"),
    "z": ((3,), "rad/s2", "Absolute angular acceleration of F_S, resolved in F_S"),
}
#: signals of the mass group
MASS_SIGNALS = {
    "m": ((), "kg", "Total mass"),
    "r_CM": ((3,), "m", "Total centre of mass, resolved in F_S"),
    "I": ((6,), "kg.m2", "Inertia about the total CoM, resolved in F_S: I_11, I_22, I_33, I_21, I_31, I_32"),
}


def euler321(R):
    """Euler angles 3-2-1 ``{psi, theta, phi}`` of a world-to-body matrix ``R = R_x(phi) R_y(theta) R_z(psi)``
    (SX or numpy)."""
    if isinstance(R, (ca.SX, ca.MX, ca.DM)):
        psi = ca.atan2(R[0, 1], R[0, 0])
        theta = ca.atan2(-R[0, 2], ca.sqrt(R[0, 0] ** 2 + R[0, 1] ** 2))
        phi = ca.atan2(R[1, 2], R[2, 2])
        return ca.vertcat(psi, theta, phi)
    import numpy as np
    R = np.asarray(R, float)
    return np.array([np.arctan2(R[0, 1], R[0, 0]), np.arctan2(-R[0, 2], np.hypot(R[0, 0], R[0, 1])),
                     np.arctan2(R[1, 2], R[2, 2])])


def inertia_matrix(i):
    """3x3 matrix from ``{I_11, I_22, I_33, I_21, I_31, I_32}``."""
    return ca.vertcat(ca.horzcat(i[0], i[3], i[4]), ca.horzcat(i[3], i[1], i[5]), ca.horzcat(i[4], i[5], i[2]))


def inertia_vector(M):
    """``{I_11, I_22, I_33, I_21, I_31, I_32}`` of a symmetric 3x3 matrix."""
    return ca.vertcat(M[0, 0], M[1, 1], M[2, 2], M[1, 0], M[2, 0], M[2, 1])


class VehicleStateSensor(Component):
    """Writes the kinematics group of the vehicle bus from the structure frame F_S (a sensor: no loads).

    Ports
    -----
    frame_struct : Frame
        The structure frame F_S.
    r_0, v_0, v, a, Q, euler, w, z : RealOutput
        See :data:`KINEMATICS_SIGNALS`; :meth:`connect_to` connects each to ``bus.kinematics.<name>``.
    """

    world = Outer(World)
    frame_struct = Port(Frame_a, "Structure frame F_S")
    r_0 = RealOutput(shape=(3,), unit="m", description=KINEMATICS_SIGNALS["r_0"][2])
    v_0 = RealOutput(shape=(3,), unit="m/s", description=KINEMATICS_SIGNALS["v_0"][2])
    v = RealOutput(shape=(3,), unit="m/s", description=KINEMATICS_SIGNALS["v"][2])
    a = RealOutput(shape=(3,), unit="m/s2", description=KINEMATICS_SIGNALS["a"][2])
    Q = RealOutput(shape=(4,), unit="1", description=KINEMATICS_SIGNALS["Q"][2])
    euler = RealOutput(shape=(3,), unit="rad", description=KINEMATICS_SIGNALS["euler"][2])
    w = RealOutput(shape=(3,), unit="rad/s", description=KINEMATICS_SIGNALS["w"][2])
    z = RealOutput(shape=(3,), unit="rad/s2", description=KINEMATICS_SIGNALS["z"][2])
    quaternionFromFrame = Parameter(True, structural=True,
                                    description="Compute Q from frame_struct.R (trace formula, valid below "
                                                "180 deg); False: the enclosing vehicle writes Q from the "
                                                "free body's quaternion state")

    def connect_to(self, owner: Component, bus: "VehicleBus"):
        """Connect every output to ``bus.kinematics.<name>`` (``owner`` holds both)."""
        for name in KINEMATICS_SIGNALS:
            owner.connect(getattr(self, name), getattr(bus.kinematics, name))

    def equations(self):
        f = self.frame_struct
        R = f.R
        self.eq(f.f, ca.SX.zeros(3))
        self.eq(f.t, ca.SX.zeros(3))
        self.eq(self.r_0, f.r_0)
        self.eq(self.v_0, f.v_0)
        self.eq(self.v, R @ f.v_0)
        self.eq(self.a, R @ (f.a_0 - self.world.gravity_acceleration()))
        if self.quaternionFromFrame:
            self.eq(self.Q, to_Q_smooth(R))
        self.eq(self.euler, euler321(R))
        self.eq(self.w, f.w)
        self.eq(self.z, f.z)


class MassPropertiesAggregator(Component):
    """Total mass, centre of mass and inertia of ``nParts`` rigid contributions (all in F_S).

    ``I = sum_k [I_k + m_k (|d_k|^2 E - d_k d_k')]`` with ``d_k = r_CM_k - r_CM`` (parallel axes).
    A part of zero total mass is not allowed (the CoM would be undefined).

    Ports
    -----
    m_<k>, r_CM_<k>, I_<k> : RealInput, k = 1..nParts
        Mass [kg], centre of mass [m, F_S] and inertia about its own CoM [kg.m2, F_S, 6] of part k.
    m, r_CM, I : RealOutput
        :meth:`connect_to` connects them to ``bus.mass.m``, ``bus.mass.r_CM``, ``bus.mass.I``.
    """

    nParts = Parameter(1, structural=True, description="Number of mass contributions")  # noqa: N815
    m = RealOutput(unit="kg", description=MASS_SIGNALS["m"][2])
    r_CM = RealOutput(shape=(3,), unit="m", description=MASS_SIGNALS["r_CM"][2])
    I = RealOutput(shape=(6,), unit="kg.m2", description=MASS_SIGNALS["I"][2])  # noqa: E741

    def __init__(self, **kw):
        super().__init__(**kw)
        for k in range(1, int(self.nParts) + 1):
            setattr(self, f"m_{k}", RealInput(unit="kg", description=f"Mass of part {k}"))
            setattr(self, f"r_CM_{k}", RealInput(shape=(3,), unit="m", description=f"CoM of part {k} in F_S"))
            setattr(self, f"I_{k}", RealInput(shape=(6,), unit="kg.m2",
                                              description=f"Inertia of part {k} about its CoM, F_S"))

    def connect_to(self, owner: Component, bus: "VehicleBus"):
        """Connect ``m``, ``r_CM``, ``I`` to ``bus.mass.<name>`` (``owner`` holds both)."""
        for name in MASS_SIGNALS:
            owner.connect(getattr(self, name), getattr(bus.mass, name))

    def equations(self):
        n = int(self.nParts)
        ms = [getattr(self, f"m_{k}") for k in range(1, n + 1)]
        rs = [getattr(self, f"r_CM_{k}") for k in range(1, n + 1)]
        Is = [getattr(self, f"I_{k}") for k in range(1, n + 1)]
        mt = sum(ms[1:], ms[0])
        first = sum((mk * rk for mk, rk in zip(ms[1:], rs[1:])), ms[0] * rs[0])
        r = self.r_CM
        E = ca.SX.eye(3)
        It = ca.SX.zeros(3, 3)
        for mk, rk, ik in zip(ms, rs, Is):
            d = rk - r
            It = It + inertia_matrix(ik) + mk * (ca.dot(d, d) * E - d @ d.T)
        self.eq(self.m, mt)
        # multiplied form: no division by an unknown (a zero guess of m would give NaN)
        self.eq(mt * r, first, "centre of mass")
        self.eq(self.I, inertia_vector(It))
