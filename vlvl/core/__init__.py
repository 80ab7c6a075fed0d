"""vlvl core: declarations, connectors, components, slots, flattening and the compile pipeline."""
from .errors import (VlvlError, ModelDefinitionError, MemberError, ConnectError, SlotError, ParameterError,
                     ArgumentError, OutputPathError, StructuralError, InitializationError, SimulationError,
                     ZenoError, ValidityWarning)
from .inputs import InputError
from .declarations import Parameter, Variable, Boolean, Integer, Start, Guess, Ref, Binding
from .connectors import (Connector, Potential, Flow, Port, Bus, SubBus, RealInput, RealOutput,
                         BooleanInput, BooleanOutput, IntegerInput, IntegerOutput, SignalConnector)
from .component import Component, ComponentArray, Environment, Outer
from .slots import Slot
from .flatten import flatten
from .flat import FlatDAE
from .pipeline import compile  # noqa: A004
from .model import Model, VariableInfo
from .result import Result

__all__ = [n for n in dir() if not n.startswith("_")]
