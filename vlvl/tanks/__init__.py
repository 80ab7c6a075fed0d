"""Propellant tanks with pendulum slosh analogs (paper §4): parameters, Pendulum, Tank, TanksAssembly."""
from .slosh_parameters import (CylinderSlosh, SloshMode, cylinder_slosh, cylinder_tank_table,
                               check_static_properties, derive_rigid_part)
from .axisymmetric_slosh import (AxisymmetricSlosh, axisymmetric_slosh, axisymmetric_tank_table,
                                 domed_cylinder_contour, sphere_contour)
from .interfaces import NoTanks, TankContract, TanksAssemblyContract
from .pendulum import Pendulum
from .tank import Tank
from .assembly import TanksAssembly

__all__ = ["CylinderSlosh", "SloshMode", "cylinder_slosh", "cylinder_tank_table", "check_static_properties",
           "derive_rigid_part", "NoTanks", "TankContract", "TanksAssemblyContract", "Pendulum", "Tank",
           "TanksAssembly", "AxisymmetricSlosh", "axisymmetric_slosh", "axisymmetric_tank_table",
           "domed_cylinder_contour", "sphere_contour"]
