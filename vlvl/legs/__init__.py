"""Landing legs (paper §6): contracts, geometry, gas spring, hinge laws, LegSimple, LegsAssembly."""
from .interfaces import LegContract, LegsContract, NoLegs
from .geometry import LegGeometry, assembly_mass_properties
from .gas_spring import GasSpring
from .hinge import DeploymentLock, PushOffSpring
from .leg import LegSimple
from .assembly import LegsAssembly

__all__ = ["LegContract", "LegsContract", "NoLegs", "LegGeometry", "assembly_mass_properties", "GasSpring",
           "DeploymentLock", "PushOffSpring", "LegSimple", "LegsAssembly"]
