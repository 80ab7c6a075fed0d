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
    total centre of mass resolved in F_S, ``{I_11, I_22, I_33, I_21, I_31, I_32}``: the sum of every
    part the subsystems report (``mass_parts()``, see :mod:`vlvl.buses.mass_properties`).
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
from .mass_properties import MASS_SIGNALS, MassPropertiesAggregator, inertia_matrix, inertia_vector  # noqa: F401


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
