"""Contract of the ground contact subsystem (paper §7): ``ContactContract`` and its none variant ``NoContact``.

A vehicle (:class:`~vlvl.vehicles.GenericVehicle`) declares ``contact = vl.Slot(ContactContract,
default=NoContact)`` and plugs in :class:`~vlvl.contact.ContactPoints` (penalty contact points on the
body and on the feet of the legs) or :class:`NoContact` (free flight).

Contract
--------
``frame_struct`` : multibody ``Frame``
    Structure frame F_S of the vehicle; body contact points are positioned in it by the variant's
    parameters.
``frame_ground`` : multibody ``Frame``
    The world frame in the vehicle (origin on the nominal ground, ``z`` up). The ground itself is
    the :class:`~vlvl.contact.Ground` environment, reached with ``vl.Outer(Ground)``; its motion is
    prescribed, so it absorbs the contact reactions and ``frame_ground`` carries no load.
``bus`` : ``vl.Bus``
    Contact signals (joined to ``bus.contact`` of the vehicle).

Foot ports (instance level, their number depends on the variant's structural ``nFeet``; the vehicle
connects them to the legs' foot frames ``frame_ground``): ``frame_foot1 .. frame_foot<nFeet>``,
listed by the variant's ``foot_ports()``.
"""
from __future__ import annotations

import casadi as ca

from ..core import Bus, Component, Port
from ..multibody.frames import Frame_a, Frame_b


class ContactContract(Component):
    """Contract of the ground contact (paper §7).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S (contact points are positioned by the variant).
    frame_ground : Frame
        The ground: in :class:`~vlvl.vehicles.GenericVehicle` it is the world frame (the origin of the
        world is on the ground, ``z`` up). A variant reaches the ``Ground`` environment with
        ``vl.Outer``.
    bus : Bus
        Contact signals (joined to ``bus.contact``).
    """

    partial = True
    frame_struct = Port(Frame_a, "Structure frame F_S")
    frame_ground = Port(Frame_b, "Ground frame (world)")
    bus = Port(Bus, "Contact signals")


class NoContact(ContactContract):
    """The none variant: no ground contact (free flight), nothing transmitted."""

    partial = False

    def equations(self):
        Z = ca.SX.zeros(3)
        for f in (self.frame_struct, self.frame_ground):
            self.eq(f.f, Z)
            self.eq(f.t, Z)
