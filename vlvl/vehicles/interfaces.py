"""Contracts of the vehicle subsystems held in slots of :class:`~vlvl.vehicles.GenericVehicle`, and
their ``none`` variants (paper §2.2: partial models defining the interfaces).

Every contract mounts on the structure frame F_S of the vehicle (``frame_struct``, or
``frame_mount`` for the TVC at the gimbal point) and carries a ``bus`` that the vehicle joins to
the matching group of its :class:`~vlvl.buses.VehicleBus` (``bus.tvc``, ``bus.legs``,
``bus.contact``). Frames and signs: ``vlvl/buses/vehicle_bus.py``.

The contracts live in their subsystem packages and are re-exported here, so that
``from vlvl.vehicles.interfaces import TvcContract, LegsContract, ContactContract`` keeps working:
``TvcContract``/``NoTvc`` in :mod:`vlvl.tvc.interfaces`, ``LegsContract``/``NoLegs`` in
:mod:`vlvl.legs.interfaces`, ``ContactContract``/``NoContact`` in :mod:`vlvl.contact.interfaces`.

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
output ports, in F_S; protocol in :mod:`vlvl.buses.mass_properties`). A variant without
``mass_parts()`` contributes nothing through it; :class:`~vlvl.vehicles.GenericVehicle` adds the legs
from their bus totals (``m_legs``, ``r_CM_legs``, ``I_legs``, zero for ``NoLegs``) and the gimballed
engine of a TVC that moves it (:meth:`~vlvl.vehicles.GenericVehicle.mass_parts`).
"""
from __future__ import annotations

from ..contact.interfaces import ContactContract, NoContact  # noqa: F401 - re-exported
from ..legs.interfaces import LegsContract, NoLegs  # noqa: F401 - re-exported
from ..tvc.interfaces import NoTvc, TvcContract  # noqa: F401 - re-exported

__all__ = ["ContactContract", "LegsContract", "NoContact", "NoLegs", "NoTvc", "TvcContract"]
