"""Propellant tanks with pendulum slosh analogs (paper §4): parameters, Pendulum, Tank, TanksAssembly."""
from .slosh_parameters import (CylinderSlosh, SloshMode, cylinder_slosh, cylinder_tank_table,
                               check_static_properties, derive_rigid_part)

__all__ = ["CylinderSlosh", "SloshMode", "cylinder_slosh", "cylinder_tank_table", "check_static_properties",
           "derive_rigid_part"]
