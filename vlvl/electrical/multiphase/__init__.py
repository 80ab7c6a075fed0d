"""Polyphase circuits (MSL Modelica.Electrical.Polyphase): connector ``Plug(v[m], i[m])``.

A plug is one connector with vector fields (see :mod:`.interfaces` for the choice). Components
take the structural number of phases ``m`` (default 3); per-phase parameters accept a scalar
(used for every phase) or m values. Sign conventions are those of the analog library, per phase.
"""
from .interfaces import MultiPhaseComponent, OnePort, Plug, plug_port
from .basic import (CurrentSensor, Delta, PlugToPin_n, PlugToPin_p, PlugToPins_n, PlugToPins_p,
                    PotentialSensor, Resistor, Star, VoltageSensor)
from .sources import SignalCurrent, SignalVoltage, SineVoltage, symmetric_orientation
from .ideal import DiodeBridge2mPulse, IdealDiode, IdealGTOThyristor

__all__ = ["Plug", "plug_port", "MultiPhaseComponent", "OnePort", "Star", "Delta", "PlugToPin_p",
           "PlugToPin_n", "PlugToPins_p", "PlugToPins_n", "Resistor", "PotentialSensor", "VoltageSensor",
           "CurrentSensor", "SignalVoltage", "SignalCurrent", "SineVoltage", "symmetric_orientation",
           "IdealDiode", "IdealGTOThyristor", "DiodeBridge2mPulse"]
