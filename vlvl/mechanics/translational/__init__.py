"""1-D translational mechanics: connector ``Flange(s, f)``.

Sign convention (MSL): ``f`` is the force acting on the component at the
flange, positive in the direction of ``s``; ``s_rel = flange_b.s - flange_a.s``.
"""
from .interfaces import Flange, PartialCompliant, PartialRigid, PartialTwoFlanges
from .components import Damper, Fixed, Mass, Spring, SpringDamper
from .sources import Force, Position
from .sensors import PositionSensor, SpeedSensor, ForceSensor
from .friction import Brake, MassWithStopAndFriction, SupportFriction, friction_logic, interp_linear
from .transmissions import IdealGearR2T, IdealScrew
from .relsensors import ConstantForce, RelPositionSensor, RelSpeedSensor
from .compliant import ElastoGap, PartialCompliantWithRelativeStates, PreloadedBacklash, Rod

__all__ = ["Flange", "PartialCompliant", "PartialRigid", "PartialTwoFlanges", "Damper", "Fixed",
           "Mass", "Spring", "SpringDamper", "Force", "Position", "PositionSensor", "SpeedSensor",
           "ForceSensor", "ElastoGap", "PartialCompliantWithRelativeStates", "PreloadedBacklash", "Rod", "MassWithStopAndFriction", "Brake", "SupportFriction", "friction_logic",
           "interp_linear", "IdealGearR2T", "IdealScrew", "ConstantForce", "RelPositionSensor",
           "RelSpeedSensor"]
