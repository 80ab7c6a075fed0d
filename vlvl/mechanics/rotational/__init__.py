"""1-D rotational mechanics: connector ``Flange(phi, tau)`` (MSL Mechanics.Rotational).

Sign convention (MSL): ``tau`` is the cut torque acting on the component at the flange, positive
about the axis of rotation; ``phi_rel = flange_b.phi - flange_a.phi``.
"""
from .interfaces import Flange, PartialCompliant, PartialCompliantWithRelativeStates, PartialTwoFlanges
from .components import Damper, Fixed, Inertia, Spring, SpringDamper
from .backlash import ElastoBacklash
from .sources import (ConstantTorque, PartialSupport, PartialTorque, Position, QuadraticSpeedDependentTorque,
                      Torque)
from .sensors import (AccSensor, AngleSensor, MultiSensor, RelAngleSensor, RelSpeedSensor, SpeedSensor,
                      TorqueSensor)
from .gears import IdealGear
from .friction import BearingFriction, Brake, Clutch
from .losses import SpeedDependentFrictionLoss

__all__ = ["Flange", "PartialCompliant", "PartialCompliantWithRelativeStates", "PartialTwoFlanges",
           "Damper", "Fixed", "Inertia", "Spring", "SpringDamper", "ElastoBacklash",
           "ConstantTorque", "PartialSupport", "PartialTorque", "Position", "QuadraticSpeedDependentTorque", "Torque",
           "AccSensor", "AngleSensor", "MultiSensor", "RelAngleSensor", "RelSpeedSensor", "SpeedSensor",
           "TorqueSensor", "IdealGear", "BearingFriction", "Brake", "Clutch", "SpeedDependentFrictionLoss"]
