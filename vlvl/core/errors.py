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


class MemberError(ModelDefinitionError, AttributeError):
    """A component has no member of that name (a typo in ``__init__`` or ``equations()``).

    Also an :class:`AttributeError`, so ``hasattr``/``getattr(obj, name, default)`` keep working.
    """


class ConnectError(ModelDefinitionError):
    """A ``connect`` statement joins incompatible ports or breaks causality."""


class SlotError(ModelDefinitionError):
    """A slot (replaceable component) is filled with a variant that breaks its contract."""


class ParameterError(ModelDefinitionError):
    """A parameter value is missing, of the wrong shape or out of its bounds."""


class ArgumentError(VlvlError, ValueError):
    """An argument of an entry point (``simulate``, ``compile``, exports) is of the wrong type or value."""


class OutputPathError(VlvlError, OSError):
    """An output file (CSV, MCAP, FMU, plots) cannot be written where asked."""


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


class ValidityWarning(UserWarning):
    """A run left the declared validity range of a component's model (``Component.valid_range``): the
    result is computed but outside what the model is made for. Listed in ``res.metadata["validity"]``."""


def output_path(path, what: str = "output file"):
    """``path`` as a :class:`pathlib.Path`; anything that is not a path raises :class:`OutputPathError`."""
    import os
    from pathlib import Path
    try:
        return Path(os.fspath(path))
    except TypeError:
        raise OutputPathError(f"the {what} path must be a str or path-like, got {type(path).__name__} "
                              f"{path!r:.40}") from None


def open_output(path, mode: str = "w", *, what: str = "output file", **kw):
    """``open(path, mode)`` for writing; an unwritable path raises :class:`OutputPathError` naming it."""
    from pathlib import Path
    target = output_path(path, what)
    if target.is_dir():
        raise OutputPathError(f"cannot write the {what} '{target}': it is a directory")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputPathError(f"cannot write the {what} '{target}': folder '{parent}' does not exist")
    try:
        return open(target, mode, **kw)  # noqa: SIM115 - returned to the caller's with-block
    except OSError as exc:
        raise OutputPathError(f"cannot write the {what} '{target}': {exc.strerror or exc}") from exc


def check_writable(path, *, what: str = "output file", folder: bool = False):
    """Raise :class:`OutputPathError` unless ``path`` (a file, or a folder if ``folder``) can be written."""
    import os
    from pathlib import Path
    target = output_path(path, what)
    if folder:
        probe = target
        while not probe.exists() and probe != probe.parent:
            probe = probe.parent
        if probe.exists() and not probe.is_dir():
            raise OutputPathError(f"cannot write the {what} '{target}': '{probe}' is a file, not a folder")
        if not os.access(probe, os.W_OK | os.X_OK):
            raise OutputPathError(f"cannot write the {what} '{target}': '{probe}' is not writable")
        return
    if target.is_dir():
        raise OutputPathError(f"cannot write the {what} '{target}': it is a directory")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise OutputPathError(f"cannot write the {what} '{target}': folder '{parent}' does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (target.exists() and not os.access(target, os.W_OK)):
        raise OutputPathError(f"cannot write the {what} '{target}': permission denied")
