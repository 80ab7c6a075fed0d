"""Output buses (paper package #5): the typed vehicle bus and the components that fill it."""
from .vehicle_bus import (KINEMATICS_SIGNALS, MASS_SIGNALS, ContactBus, Group, KinematicsBus, LegsBus,
                          MassPropertiesAggregator, MassPropertiesBus, TanksBus, TvcBus, VehicleBus,
                          VehicleStateSensor, euler321, inertia_matrix, inertia_vector)

__all__ = ["KINEMATICS_SIGNALS", "MASS_SIGNALS", "ContactBus", "Group", "KinematicsBus", "LegsBus",
           "MassPropertiesAggregator", "MassPropertiesBus", "TanksBus", "TvcBus", "VehicleBus",
           "VehicleStateSensor", "euler321", "inertia_matrix", "inertia_vector"]
