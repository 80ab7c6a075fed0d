"""Partial blocks of the causal signal library (MSL Modelica.Blocks.Interfaces).

Every block reads inputs and writes outputs; the equations are explicit in
the outputs (``y = f(u)``) or in the derivatives of the block states.
"""
from __future__ import annotations

import numpy as np

from ..core import (BooleanInput, BooleanOutput, Component, Parameter, RealInput, RealOutput,
                    Variable)
from ..core.errors import ModelDefinitionError

#: MSL ``Modelica.Blocks.Types.Init`` (and ``InitPID``) choices.
INIT_TYPES = ("NoInit", "SteadyState", "InitialState", "InitialOutput")
INIT_PID_TYPES = INIT_TYPES + ("DoNotUse_InitialIntegratorState",)


def check_choice(comp: Component, name: str, choices) -> str:
    """Check a structural enumeration parameter (``initType``, ``controllerType``)."""
    value = comp.parameter_value(name)
    if value not in choices:
        raise ModelDefinitionError(f"{comp._path_or_class(name)} = {value!r}; choose one of "
                                   f"{', '.join(choices)}")
    return value


def sized_parameter(comp: Component, name: str, value, *, unit: str = "", description: str = ""):
    """Declare, on this instance, a non-structural parameter whose shape is that of ``value``.

    Vector and matrix parameters of the MSL blocks (``TransferFunction.b``,
    ``StateSpace.A``) take their size from the value given at construction.
    The parameter stays tunable at ``simulate`` time (same shape).
    """
    arr = np.asarray(value, dtype=float)
    comp.__setattr__(name, Parameter(arr if arr.shape else float(arr), unit=unit,
                                     description=description))
    return arr


def sized_variable(comp: Component, name: str, shape, *, start=0.0, unit: str = "",
                   description: str = ""):
    """Declare, on this instance, a continuous variable of the given shape (start is a guess)."""
    shape = (shape,) if isinstance(shape, int) else tuple(shape)
    comp.__setattr__(name, Variable(np.broadcast_to(np.asarray(start, float), shape).copy(),
                                    unit=unit, description=description, shape=shape))


class Block(Component):
    """Base class of the signal blocks (MSL ``Interfaces.Block``).

    A subclass is concrete unless it sets ``partial = True`` itself (the partial blocks below).
    """

    partial = True

    def __init_subclass__(cls, **kw):
        super().__init_subclass__(**kw)
        if "partial" not in cls.__dict__:
            cls.partial = False


class SO(Block):
    """Single output: ``y`` (RealOutput)."""

    partial = True
    y = RealOutput(description="Connector of Real output signal")


class MO(Block):
    """Multiple outputs ``y[nout]``; ``nout`` is fixed when the block is built."""

    partial = True

    def __init__(self, nout: int = 1, **kw):
        super().__init__(**kw)
        self.nout = int(nout)
        self.y = RealOutput(shape=(self.nout,), description="Connector of Real output signals")


class SISO(Block):
    """Single input, single output: ``u`` (RealInput), ``y`` (RealOutput)."""

    partial = True
    u = RealInput(description="Connector of Real input signal")
    y = RealOutput(description="Connector of Real output signal")


class SI2SO(Block):
    """Two inputs ``u1``, ``u2``, one output ``y``."""

    partial = True
    u1 = RealInput(description="Connector of Real input signal 1")
    u2 = RealInput(description="Connector of Real input signal 2")
    y = RealOutput(description="Connector of Real output signal")


class MISO(Block):
    """Input vector ``u[nin]``, one output ``y``; ``nin`` is fixed when the block is built."""

    partial = True
    y = RealOutput(description="Connector of Real output signal")

    def __init__(self, nin: int = 1, **kw):
        super().__init__(**kw)
        self.nin = int(nin)
        self.u = RealInput(shape=(self.nin,), description="Connector of Real input signals")


class MIMO(Block):
    """Input vector ``u[nin]``, output vector ``y[nout]`` (sizes fixed when the block is built)."""

    partial = True

    def __init__(self, nin: int = 1, nout: int = 1, **kw):
        super().__init__(**kw)
        self.nin, self.nout = int(nin), int(nout)
        self.u = RealInput(shape=(self.nin,), description="Connector of Real input signals")
        self.y = RealOutput(shape=(self.nout,), description="Connector of Real output signals")


class SignalSource(SO):
    """Source with ``offset`` added to the output and a ``startTime`` before which only the offset holds."""

    partial = True
    offset = Parameter(0.0, description="Offset of output signal y")
    startTime = Parameter(0.0, unit="s", description="Output y = offset for time < startTime")


class BooleanSO(Block):
    """Single Boolean output ``y``."""

    partial = True
    y = BooleanOutput(description="Connector of Boolean output signal")


class BooleanSISO(Block):
    """Boolean input ``u``, Boolean output ``y``."""

    partial = True
    u = BooleanInput(description="Connector of Boolean input signal")
    y = BooleanOutput(description="Connector of Boolean output signal")


class BooleanSignalSource(BooleanSO):
    """Boolean source (MSL ``Interfaces.partialBooleanSource``)."""

    partial = True


class DiscreteBlock(Block):
    """Sampled block: ``samplePeriod`` and ``startTime`` of the first sample (MSL ``DiscreteBlock``)."""

    partial = True
    samplePeriod = Parameter(0.1, unit="s", min=0.0, min_exclusive=True, description="Sample period of component")
    startTime = Parameter(0.0, unit="s", description="First sample time instant")


class DiscreteSISO(DiscreteBlock):
    """Sampled block with ``u`` (RealInput) and ``y`` (RealOutput)."""

    partial = True
    u = RealInput(description="Continuous input signal")
    y = RealOutput(description="Continuous output signal")
