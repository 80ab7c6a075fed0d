"""Ground contact (paper §7): the ``Ground`` environment, ``GroundForce`` penalty contact points and the
``ContactPoints`` assembly that fills a vehicle's contact slot; contract ``ContactContract``, none
variant ``NoContact``."""
from .interfaces import ContactContract, NoContact
from .ground import Ground
from .ground_force import GroundBrake, GroundForce
from .assembly import ContactPoints, skirt_and_side_points

__all__ = ["ContactContract", "NoContact", "Ground", "GroundBrake", "GroundForce", "ContactPoints",
           "skirt_and_side_points"]
