"""Declarations of parameters and variables on component classes.

A component class declares its quantities as class attributes::

    class Mass(Component):
        m = Parameter(1.0, unit="kg", min=0.0, description="Mass of the sliding body")
        s = Variable(unit="m", description="Absolute position of the centre")

Declarations are descriptors. On an instance being flattened they return the
CasADi symbol (scalar, column vector or matrix); before flattening they return a
:class:`Ref` that can be passed to a sub-component (a Modelica modifier
binding) or used as a dotted path.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import ModelDefinitionError, ParameterError


def shape_tuple(shape) -> tuple:
    """Normalize a shape argument: ``()``, ``3`` or ``(3,)`` or ``(3, 3)``."""
    if shape is None or shape == ():
        return ()
    if isinstance(shape, int):
        return (shape,)
    return tuple(int(s) for s in shape)


def element_names(name: str, shape: tuple) -> list[str]:
    """Scalar element names with 1-based Modelica indices: ``r[1]``, ``R[1,2]``."""
    if shape == ():
        return [name]
    if len(shape) == 1:
        return [f"{name}[{i + 1}]" for i in range(shape[0])]
    if len(shape) == 2:
        # column-major order, matching CasADi's storage
        return [f"{name}[{i + 1},{j + 1}]" for j in range(shape[1]) for i in range(shape[0])]
    raise ModelDefinitionError(f"{name}: only scalars, vectors and matrices are supported, got shape {shape}")


def size_of(shape: tuple) -> int:
    return int(np.prod(shape)) if shape else 1


class Declaration:
    """Common base: name (set by ``__set_name__``), unit, description, shape."""

    kind = "declaration"

    def __init__(self, *, unit: str = "", description: str = "", shape=()):
        self.unit = unit
        self.description = description
        self.shape = shape_tuple(shape)
        self.name: str | None = None

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._resolve(self)

    def __set__(self, obj, value):
        raise ModelDefinitionError(
            f"{obj._path_or_class()}: '{self.name}' is a declared {self.kind}; "
            f"set its value through the constructor, e.g. {type(obj).__name__}({self.name}=...)")


class Parameter(Declaration):
    """A parameter: constant during a simulation run.

    Parameters
    ----------
    default : float, bool, int, array or None
        Default value. ``None`` makes the parameter required.
    unit : str
        Unit in SI notation (``"kg"``, ``"N.m/rad"``).
    min, max : float, optional
        Bounds, checked on construction and at every override (inclusive unless
        ``min_exclusive`` / ``max_exclusive``).
    min_exclusive, max_exclusive : bool
        Make a bound strict: quantities that physics makes strictly positive
        (a mass, a length, a radius, a specific impulse) are declared
        ``min=0.0, min_exclusive=True`` so that 0 is reported as the parameter's
        fault, not later as a singular system.
    structural : bool
        Structural parameters change the equations (e.g. ``nSloshModes``) and
        are fixed when the component is built. Others stay symbolic and are
        tunable at ``simulate`` time without recompiling.
    """

    kind = "parameter"

    def __init__(self, default: Any = None, *, unit: str = "", min: float | None = None,
                 max: float | None = None, description: str = "", structural: bool = False,
                 shape=None, min_exclusive: bool = False, max_exclusive: bool = False):
        if shape is None:
            shape = np.shape(default) if default is not None and not callable(default) \
                and not isinstance(default, Ref) else ()
        super().__init__(unit=unit, description=description, shape=shape)
        self.default = default
        self.min = min
        self.max = max
        self.min_exclusive = bool(min_exclusive)
        self.max_exclusive = bool(max_exclusive)
        self.structural = structural

    def check_value(self, value, path: str):
        """Check shape and bounds of a numeric value, raise :class:`ParameterError`."""
        if isinstance(value, (Ref, Binding)) or callable(value):
            return value
        if value is None:
            raise ParameterError(f"{path}: parameter has no value; pass {self.name}=... "
                                 f"({self.description or 'required'})")
        if self.structural:
            return value
        arr = numeric_array(value, path, ParameterError)
        if arr.shape != self.shape and not (self.shape == () and arr.size == 1):
            raise ParameterError(f"{path}: expected shape {self.shape or 'scalar'}, got {arr.shape} "
                                 f"(value {value!r})")
        if self.shape == ():
            arr = arr.reshape(())
        check_bounds(arr, path, self.min, self.max, self.unit, self.min_exclusive, self.max_exclusive)
        return arr if arr.shape else float(arr)


class Variable(Declaration):
    """A time-varying quantity. It becomes a state if ``der()`` is applied to it.

    Parameters
    ----------
    start : float or array, optional
        Start value; a guess unless ``fixed`` is true.
    fixed : bool
        If true the start value is an initial condition.
    nominal : float, optional
        Typical magnitude, used for scaling of error tests and Newton steps.
    min, max : float, optional
        Physical bounds, checked on the initial point.
    discrete : bool
        Discrete-time variable: changes only at events (``when`` clauses).
    vtype : {"real", "boolean", "integer"}
        Value type; booleans and integers are always discrete.
    """

    kind = "variable"

    def __init__(self, start: Any = None, *, unit: str = "", fixed: bool = False,
                 nominal: float | None = None, min: float | None = None, max: float | None = None,
                 description: str = "", shape=None, discrete: bool = False, vtype: str = "real"):
        if shape is None:
            shape = np.shape(start) if start is not None else ()
        super().__init__(unit=unit, description=description, shape=shape)
        self.start = start
        self.fixed = fixed
        self.nominal = nominal
        self.min = min
        self.max = max
        self.vtype = vtype
        self.discrete = discrete or vtype in ("boolean", "integer")


def Boolean(start: bool = False, **kw) -> Variable:  # noqa: N802 - mirrors Modelica's type name
    """A discrete Boolean variable (stored as 0.0/1.0)."""
    return Variable(float(bool(start)), vtype="boolean", **kw)


def Integer(start: int = 0, **kw) -> Variable:  # noqa: N802
    """A discrete Integer variable."""
    return Variable(float(start), vtype="integer", **kw)


@dataclass(frozen=True)
class Start:
    """Start specification of a variable given at construction.

    ``Mass(s=Start(1.0, fixed=True))`` is Modelica's ``mass(s(start=1, fixed=true))``.
    A plain number passed for a variable means ``Start(value, fixed=True)``.
    """

    value: Any
    fixed: bool = True


def Guess(value) -> Start:  # noqa: N802
    """A start value that is only a guess for the initialization (``fixed=False``)."""
    return Start(value, fixed=False)


class Ref:
    """A reference to a declared quantity of a component instance (outside flattening).

    Passing a Ref as a parameter value of a sub-component binds that parameter
    to the referenced one (a Modelica modifier ``spring(c=k)``): the child is no
    longer separately tunable, the parent's value is used.
    """

    def __init__(self, component, decl: Declaration):
        self.component = component
        self.decl = decl

    @property
    def path(self) -> str:
        base = self.component.path
        return f"{base}.{self.decl.name}" if base else self.decl.name

    def __repr__(self):
        return f"Ref({self.path})"


class Binding:
    """A parameter value computed from other parameters at flattening time.

    ``Spring(c=Binding(lambda: 2 * self.k))``: the callable runs while the
    model is flattened, when ``self.k`` is a symbol.
    """

    def __init__(self, fn):
        self.fn = fn


def is_number(x) -> bool:
    return isinstance(x, (int, float, np.floating, np.integer)) and not isinstance(x, bool) \
        or isinstance(x, bool)


def finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def numeric_array(value, path: str, error=ParameterError) -> np.ndarray:
    """``value`` as a float array; strings, ``None``, ragged lists and non-finite entries raise ``error``.

    ``path`` names the quantity in the message (a parameter, start value or input).
    """
    if value is None:
        raise error(f"{path}: got None, expected a number")
    if isinstance(value, (str, bytes)):
        raise error(f"{path}: got the string {value!r}, expected a number")
    if isinstance(value, dict):
        raise error(f"{path}: got a dict, expected a number or an array")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise error(f"{path}: {value!r} is not a number or a regular array of numbers ({exc})") from None
    if not np.all(np.isfinite(arr)):
        raise error(f"{path}: value {value!r} is not finite")
    return arr


def check_bounds(arr, path: str, lo, hi, unit: str = "", lo_exclusive: bool = False,
                 hi_exclusive: bool = False, error=ParameterError):
    """Raise ``error`` naming ``path`` if any element of ``arr`` is outside ``[lo, hi]`` (or the open bounds)."""
    arr = np.asarray(arr, dtype=float)
    u = f" {unit}" if unit else ""
    if lo is not None and np.any(arr < lo):
        raise error(f"{path} = {_show(arr)} is below its minimum {lo}{u}"
                    + (f" (it must be greater than {lo})" if lo_exclusive else ""))
    if lo is not None and lo_exclusive and np.any(arr == lo):
        raise error(f"{path} = {_show(arr)} must be greater than {lo}{u} (exclusive minimum)")
    if hi is not None and np.any(arr > hi):
        raise error(f"{path} = {_show(arr)} is above its maximum {hi}{u}"
                    + (f" (it must be less than {hi})" if hi_exclusive else ""))
    if hi is not None and hi_exclusive and np.any(arr == hi):
        raise error(f"{path} = {_show(arr)} must be less than {hi}{u} (exclusive maximum)")


def _show(arr):
    arr = np.asarray(arr)
    return repr(float(arr)) if arr.size == 1 else np.array2string(arr, precision=6)
