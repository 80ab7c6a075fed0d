"""Output buses (paper package #5): the typed vehicle bus and the components that fill it."""
from .mass_properties import (MASS_SIGNALS, MassPart, MassPropertiesAggregator, collect_mass_parts,
                              inertia_matrix, inertia_vector, point_inertia)
from .visuals import Shape, VisualFrame
from .vehicle_bus import (KINEMATICS_SIGNALS, ContactBus, Group, KinematicsBus, LegsBus, MassPropertiesBus,
                          TanksBus, TvcBus, VehicleBus, VehicleStateSensor, euler321)

__all__ = ["KINEMATICS_SIGNALS", "MASS_SIGNALS", "ContactBus", "Group", "KinematicsBus", "LegsBus", "MassPart",
           "MassPropertiesAggregator", "MassPropertiesBus", "TanksBus", "TvcBus", "VehicleBus",
           "VehicleStateSensor", "collect_mass_parts", "euler321", "inertia_matrix", "inertia_vector",
           "point_inertia", "Shape", "VisualFrame"]
