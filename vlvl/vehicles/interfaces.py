"""Contracts of the vehicle subsystems held in slots of :class:`~vlvl.vehicles.GenericVehicle`, and
their ``none`` variants (paper §2.2: partial models defining the interfaces).

Every contract mounts on the structure frame F_S of the vehicle (``frame_struct``, or
``frame_mount`` for the TVC at the gimbal point) and carries a ``bus`` that the vehicle joins to
the matching group of its :class:`~vlvl.buses.VehicleBus` (``bus.tvc``, ``bus.legs``,
``bus.contact``). Frames and signs: ``vlvl/buses/vehicle_bus.py``.

=================  ===================================================================  ============
contract           ports                                                                none variant
=================  ===================================================================  ============
``TvcContract``    ``frame_mount`` (structure at the gimbal point), ``frame_engine``      ``NoTvc``
                   (engine frame, where the thrust acts), ``beta1``, ``beta2`` (rad,
                   gimbal commands), ``bus``
``LegsContract``   ``frame_struct``, ``deployCmd`` (Boolean), ``bus``                    ``NoLegs``
``ContactContract`` ``frame_struct``, ``frame_ground`` (the ground frame: the world's     ``NoContact``
                   frame in the vehicle), ``bus``
=================  ===================================================================  ============

A later implementation (``TvcSystemV1``, ``LegsAssembly``, ``GroundForce``) extends the contract,
keeps these ports and may add its own; the slot check rejects a variant that misses one.

Mass properties: every variant says what it adds to the vehicle's ``bus.mass`` by overriding
``mass_parts()`` (a list of :class:`~vlvl.buses.MassPart` ``(label, m, r_CM, I)`` made of its own
output ports, in F_S; protocol in :mod:`vlvl.buses.mass_properties`). The contracts raise a clear
error when an implementation does not; the ``No...`` variants return ``[]``; a massless variant
returns ``[]`` too.
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanInput, Bus, Component, Port, RealInput
from ..core.errors import ModelDefinitionError
from ..multibody.frames import Frame_a, Frame_b, propagate, set_kinematics, transmit_forces


class MassContributor:
    """Mixin of the subsystem contracts: ``mass_parts()`` must be overridden by every variant."""

    def mass_parts(self) -> list:
        """The mass parts this subsystem adds to ``bus.mass`` (see :mod:`vlvl.buses.mass_properties`)."""
        raise ModelDefinitionError(f"{self._path_or_class()} ({type(self).__name__}) must implement mass_parts(): "
                                   f"the list of MassPart (label, m, r_CM, I) it adds to the vehicle's bus.mass, "
                                   f"[] if massless (see vlvl.buses.mass_properties)")


class NoMass:
    """Mixin of the none variants: no mass parts."""

    def mass_parts(self) -> list:
        """Nothing: the none variant carries no mass."""
        return []


class TvcContract(MassContributor, Component):
    """Contract of the thrust vector control system (paper §5).

    Ports
    -----
    frame_mount : Frame
        Structure frame at the engine gimbal point (parallel to F_S).
    frame_engine : Frame
        Engine frame: origin at the gimbal point, ``z`` along the engine axis towards the vehicle
        nose (thrust direction for an undeflected engine). The vehicle applies ``Thrust`` here,
        resolved in this frame.
    beta1, beta2 : RealInput (rad)
        Gimbal angle commands of the two actuators (about the engine frame's ``x`` and ``y`` axes).
    bus : Bus
        TVC signals (joined to ``bus.tvc`` of the vehicle).
    """

    partial = True
    frame_mount = Port(Frame_a, "Structure frame at the gimbal point")
    frame_engine = Port(Frame_b, "Engine frame (thrust acts here)")
    beta1 = RealInput(unit="rad", description="Gimbal angle command 1 (about x)")
    beta2 = RealInput(unit="rad", description="Gimbal angle command 2 (about y)")
    bus = Port(Bus, "TVC signals")


class NoTvc(NoMass, TvcContract):
    """The none variant: the engine is rigidly fixed, ``frame_engine`` coincides with ``frame_mount``;
    ``beta1``/``beta2`` are ignored; no bus signals."""

    partial = False

    def equations(self):
        Z = ca.SX.zeros(3)
        I3 = ca.SX.eye(3)
        set_kinematics(self, self.frame_engine, propagate(self.frame_mount, Z, Z, Z, I3, Z, Z))
        transmit_forces(self, self.frame_mount, self.frame_engine, Z, I3)


class LegsContract(MassContributor, Component):
    """Contract of the landing legs assembly (paper §6).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S (legs hinge points are positioned by the variant's parameters).
    deployCmd : BooleanInput
        Deployment command (latched by the variant).
    bus : Bus
        Legs signals (joined to ``bus.legs``).
    """

    partial = True
    frame_struct = Port(Frame_a, "Structure frame F_S")
    deployCmd = BooleanInput(description="Legs deployment command")  # noqa: N815
    bus = Port(Bus, "Legs signals")


class NoLegs(NoMass, LegsContract):
    """The none variant: no legs, nothing transmitted to the structure; ``deployCmd`` is ignored."""

    partial = False

    def equations(self):
        self.eq(self.frame_struct.f, ca.SX.zeros(3))
        self.eq(self.frame_struct.t, ca.SX.zeros(3))


class ContactContract(MassContributor, Component):
    """Contract of the ground contact (paper §7).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S (contact points are positioned by the variant).
    frame_ground : Frame
        The ground: in :class:`~vlvl.vehicles.GenericVehicle` it is the world frame (the origin of the
        world is on the ground, ``z`` up). A variant may in addition reach a ``Ground``
        environment with ``vl.Outer``.
    bus : Bus
        Contact signals (joined to ``bus.contact``).
    """

    partial = True
    frame_struct = Port(Frame_a, "Structure frame F_S")
    frame_ground = Port(Frame_b, "Ground frame (world)")
    bus = Port(Bus, "Contact signals")


class NoContact(NoMass, ContactContract):
    """The none variant: no ground contact (free flight), nothing transmitted."""

    partial = False

    def equations(self):
        Z = ca.SX.zeros(3)
        for f in (self.frame_struct, self.frame_ground):
            self.eq(f.f, Z)
            self.eq(f.t, Z)
