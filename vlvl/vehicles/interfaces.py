"""Contracts of the vehicle subsystems held in slots of :class:`~vlvl.vehicles.GenericVehicle`, and
their ``none`` variants (paper §2.2: partial models defining the interfaces).

Every contract mounts on the structure frame F_S of the vehicle (``frame_struct``, or
``frame_mount`` for the TVC at the gimbal point) and carries a ``bus`` that the vehicle joins to
the matching group of its :class:`~vlvl.buses.VehicleBus` (``bus.tvc``, ``bus.legs``,
``bus.contact``). Frames and signs: ``vlvl/buses/vehicle_bus.py``.

``TvcContract`` and ``NoTvc`` live in :mod:`vlvl.tvc.interfaces` (the TVC subsystem package); they
are re-exported here so that ``from vlvl.vehicles.interfaces import TvcContract`` keeps working.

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
output ports, in F_S; protocol in :mod:`vlvl.buses.mass_properties`). The legs and contact
contracts raise a clear error when an implementation does not; the ``No...`` variants return
``[]``; a massless variant returns ``[]`` too. A TVC variant (:mod:`vlvl.tvc`) reports its moving
engine the same way; one without ``mass_parts()`` contributes nothing.
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanInput, Bus, Component, Port
from ..core.errors import ModelDefinitionError
from ..multibody.frames import Frame_a, Frame_b
from ..tvc.interfaces import NoTvc, TvcContract  # noqa: F401 - moved to vlvl.tvc, re-exported here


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
