"""Analog circuits (MSL Modelica.Electrical.Analog): connector ``Pin(v, i)``.

Sign convention (MSL): ``i`` is the current flowing into the component at the
pin; for a two-pin component ``v = p.v - n.v`` and ``i = p.i = -n.i`` is the
current from p to n through it, so ``v * i`` is the power it absorbs.
"""
from .interfaces import OnePort, Pin
from .basic import Capacitor, Ground, Inductor, Resistor
from .sources import ConstantCurrent, ConstantVoltage, SignalCurrent, SignalVoltage, SineVoltage
from .sensors import CurrentSensor, VoltageSensor

__all__ = ["Pin", "OnePort", "Ground", "Resistor", "Capacitor", "Inductor", "ConstantVoltage",
           "SignalVoltage", "ConstantCurrent", "SignalCurrent", "SineVoltage", "VoltageSensor",
           "CurrentSensor"]
from .ideal import (IdealClosingSwitch, IdealDiode, IdealGTOThyristor, IdealOpeningSwitch,  # noqa: E402
                    IdealSwitch, VariableResistor)
__all__ += ["IdealDiode", "IdealGTOThyristor", "IdealSwitch", "IdealOpeningSwitch", "IdealClosingSwitch", "VariableResistor"]
