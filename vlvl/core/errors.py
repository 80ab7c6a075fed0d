"""Exception hierarchy of vlvl.

Every error raised by vlvl derives from :class:`VlvlError`. Messages name the
component path (dotted, 1-based indices), the port or parameter concerned and
what is wrong, so that a user can find the offending declaration at once.
"""
from __future__ import annotations


class VlvlError(Exception):
    """Base class of every vlvl error."""


class ModelDefinitionError(VlvlError):
    """A component, port, parameter or variable is declared or used wrongly."""


class ConnectError(ModelDefinitionError):
    """A ``connect`` statement joins incompatible ports or breaks causality."""


class SlotError(ModelDefinitionError):
    """A slot (replaceable component) is filled with a variant that breaks its contract."""


class ParameterError(ModelDefinitionError):
    """A parameter value is missing, of the wrong shape or out of its bounds."""


class StructuralError(VlvlError):
    """The flattened system is under- or over-determined or structurally singular."""


class InitializationError(VlvlError):
    """No consistent initial point satisfies the equations and the fixed start values."""


class SimulationError(VlvlError):
    """Integration failed. ``time``, ``component`` and the partial ``result`` are attached."""

    def __init__(self, message: str, time: float | None = None,
                 component: str | None = None, result=None):
        super().__init__(message)
        self.time = time
        self.component = component
        self.result = result


class ZenoError(SimulationError):
    """Events accumulate (chattering): too many events in a vanishing time window."""
