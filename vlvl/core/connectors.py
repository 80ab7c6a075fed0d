"""Connectors: typed ports with potential and flow fields, causal signals and buses.

One connector class per physical domain, with fixed field names (MSL names):
translational ``Flange(s, f)``, rotational ``Flange(phi, tau)``, electrical
``Pin(v, i)``, multibody ``Frame(r_0, R, f, t)`` are defined in the domain
libraries on top of this module. Causal signals are ``RealInput`` /
``RealOutput`` (and Boolean, Integer); buses are :class:`Bus`.

Connection semantics (Modelica): within a connection set all potentials are
equal and the flows sum to zero, counted positive into inside connectors and
negative into the outside connectors of the assembly that writes the connect.
"""
from __future__ import annotations

from .declarations import Declaration, shape_tuple
from .errors import ConnectError, ModelDefinitionError


class Field(Declaration):
    """A field of a connector. Subclasses: :class:`Potential`, :class:`Flow`."""

    kind = "connector field"
    is_flow = False

    def __init__(self, *, unit: str = "", description: str = "", shape=(),
                 nominal: float | None = None, start=None):
        super().__init__(unit=unit, description=description, shape=shape)
        self.nominal = nominal
        self.start = start

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._field_value(self.name)


class Potential(Field):
    """Across variable: equal in every connector of a connection set."""


class Flow(Field):
    """Through variable: sums to zero over a connection set."""

    is_flow = True


class Connector:
    """Base class of all connector types.

    A connector instance belongs to one component (its ``owner``) under a port
    name. Outside flattening, field access returns the connector itself so that
    ``connect(a.flange_b, b.flange_a)`` works with objects, never strings.
    """

    causality: str | None = None   # None (acausal), "input" or "output"
    vtype = "real"
    domain: str | None = None      # optional grouping name used in error messages

    def __init__(self, owner=None, name: str | None = None, description: str = ""):
        self.owner = owner
        self.name = name
        self.description = description

    # -- introspection -------------------------------------------------------
    @classmethod
    def fields(cls) -> dict[str, Field]:
        out: dict[str, Field] = {}
        for klass in reversed(cls.__mro__):
            for key, val in vars(klass).items():
                if isinstance(val, Field):
                    out[key] = val
        return out

    @property
    def path(self) -> str:
        base = self.owner.path if self.owner is not None else ""
        return f"{base}.{self.name}" if base else (self.name or "?")

    def type_name(self) -> str:
        return type(self).__qualname__ if self.domain is None else f"{self.domain}.{type(self).__name__}"

    def compatible_with(self, other: "Connector") -> bool:
        return type(self).fields().keys() == type(other).fields().keys() and \
            _base_type(self) is _base_type(other)

    def _field_value(self, fname: str):
        syms = self.owner._syms if self.owner is not None else None
        if syms is None:
            return self
        return syms[f"{self.name}.{fname}"]

    def __repr__(self):
        return f"<{type(self).__name__} {self.path}>"


def _base_type(conn: Connector) -> type:
    """Connector classes compare by their first class below Connector.

    ``Flange_a`` and ``Flange_b`` (if defined as subclasses of ``Flange``) are
    the same type for connection purposes, as in MSL.
    """
    for klass in type(conn).__mro__:
        if Connector in klass.__bases__ or klass in (SignalConnector, Bus):
            return klass
    return type(conn)


class SignalConnector(Connector):
    """A causal signal (no flow). Its value is the port itself in equations."""

    def __init__(self, owner=None, name=None, description="", *, shape=(), unit="",
                 causality=None, vtype="real", start=None):
        super().__init__(owner, name, description)
        self.shape = shape_tuple(shape)
        self.unit = unit
        self.causality = causality
        self.vtype = vtype
        self.start = start

    def type_name(self) -> str:
        kind = {"real": "Real", "boolean": "Boolean", "integer": "Integer"}[self.vtype]
        return f"{kind}{'Input' if self.causality == 'input' else 'Output' if self.causality == 'output' else 'Signal'}"

    def compatible_with(self, other: Connector) -> bool:
        if isinstance(other, BusSignal):
            return True
        return isinstance(other, SignalConnector) and other.vtype == self.vtype and \
            (other.shape == self.shape)

    def _field_value(self, fname):
        raise AttributeError(fname)

    def __getitem__(self, index: int) -> "SignalElement":
        """Element ``index`` (0-based, as numpy) of a vector signal, as a scalar port for ``connect``.

        ``connect(gain.y, mux.u[0])`` is Modelica's ``connect(gain.y, mux.u[1])``; the element
        is recorded under the 1-based name ``mux.u[1]``.
        """
        if len(self.shape) != 1:
            raise ConnectError(f"{self.path}: only vector signals have elements (shape {self.shape or 'scalar'})")
        n = self.shape[0]
        if not isinstance(index, int) or not -n <= index < n:
            raise ConnectError(f"{self.path}[{index}]: index out of range for a signal of size {n} (0-based)")
        index %= n
        cache = self.__dict__.setdefault("_elements", {})
        if index not in cache:
            cache[index] = SignalElement(self, index)
        return cache[index]


class SignalElement(SignalConnector):
    """A scalar element of a vector signal port (see :meth:`SignalConnector.__getitem__`)."""

    def __init__(self, parent: SignalConnector, index: int):
        super().__init__(parent.owner, f"{parent.name}[{index + 1}]", parent.description, shape=(),
                         unit=parent.unit, causality=parent.causality, vtype=parent.vtype)
        self.parent = parent
        self.index = index


class Bus(Connector):
    """An expandable bus: a named group of causal signals (paper §2.4).

    Signals appear on a bus when something is connected to them::

        self.connect(self.sensor.y, self.bus.tanks.lox.fill)

    Accessing an undeclared attribute creates a signal entry or, when that
    entry is itself used as a bus, a nested sub-bus. Bus-to-bus connections
    join every signal of the same name. Subclasses may declare sub-buses as
    class attributes with :class:`SubBus`.
    """

    def __init__(self, owner=None, name=None, description="", parent: "Bus | None" = None):
        super().__init__(owner, name, description)
        self._parent_bus = parent
        self._entries: dict[str, Connector] = {}
        for key, val in _subbus_decls(type(self)).items():
            self._entries[key] = val.bus_type(owner, f"{name}.{key}", val.description, parent=self)

    def __getattr__(self, item):
        if item.startswith("_"):
            raise AttributeError(item)
        entries = self.__dict__.get("_entries")
        if entries is None:
            raise AttributeError(item)
        if item not in entries:
            entries[item] = BusSignal(self.owner, f"{self.name}.{item}", bus=self)
        entry = entries[item]
        if isinstance(entry, BusSignal) and self.owner is not None and self.owner._syms is not None:
            val = self.owner._syms.get(entry.name)
            if val is None:
                raise ConnectError(f"bus signal '{entry.path}' is read but nothing connected to the bus "
                                   f"provides it")
            return val
        return entry

    def sub(self, item: str) -> "Bus":
        """Return (creating it if needed) the nested sub-bus ``item``."""
        entry = self._entries.get(item)
        if entry is None or (isinstance(entry, BusSignal) and not entry.used):
            entry = Bus(self.owner, f"{self.name}.{item}", parent=self)
            self._entries[item] = entry
        if not isinstance(entry, Bus):
            raise ConnectError(f"{self.path}.{item} is a signal, not a sub-bus")
        return entry

    def type_name(self) -> str:
        return type(self).__name__

    def compatible_with(self, other: Connector) -> bool:
        return isinstance(other, Bus)


class SubBus:
    """Declares a nested, typed sub-bus on a :class:`Bus` subclass: ``tanks = SubBus(TanksBus)``."""

    def __init__(self, bus_type: type = Bus, description: str = ""):
        self.bus_type = bus_type
        self.description = description
        self.name = None

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._entries[self.name]


def _subbus_decls(cls) -> dict[str, SubBus]:
    out = {}
    for klass in reversed(cls.__mro__):
        for key, val in vars(klass).items():
            if isinstance(val, SubBus):
                out[key] = val
    return out


class BusSignal(Connector):
    """A signal entry of a bus; its causality comes from what it is connected to."""

    def __init__(self, owner, name, bus: Bus):
        super().__init__(owner, name)
        self.bus = bus
        self.used = False

    def __getattr__(self, item):
        if item.startswith("_"):
            raise AttributeError(item)
        # an entry used as a bus becomes a nested sub-bus of its parent bus
        return getattr(self.bus.sub(self.name.rsplit(".", 1)[1]), item)

    def type_name(self) -> str:
        return "BusSignal"

    def compatible_with(self, other: Connector) -> bool:
        return isinstance(other, (SignalConnector, BusSignal))


class Port:
    """Declares a port of a component class: ``flange_a = Port(Flange)``.

    Keyword arguments are passed to the connector's constructor (e.g. the
    shape and unit of a causal signal). A Port may also be assigned in
    ``__init__`` to create a conditional port.
    """

    def __init__(self, connector: type, description: str = "", **kwargs):
        if not (isinstance(connector, type) and issubclass(connector, Connector)):
            raise ModelDefinitionError(f"Port() needs a Connector class, got {connector!r}")
        self.connector = connector
        self.description = description
        self.kwargs = kwargs
        self.name: str | None = None

    def __set_name__(self, owner, name):
        self.name = name

    def make(self, owner, name):
        return self.connector(owner, name, self.description, **self.kwargs)

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._port_value(self.name)


def RealInput(shape=(), unit: str = "", description: str = "", start=None) -> Port:  # noqa: N802
    """Causal Real input port (MSL ``RealInput``)."""
    return Port(SignalConnector, description, shape=shape, unit=unit, causality="input", start=start)


def RealOutput(shape=(), unit: str = "", description: str = "", start=None) -> Port:  # noqa: N802
    """Causal Real output port (MSL ``RealOutput``)."""
    return Port(SignalConnector, description, shape=shape, unit=unit, causality="output", start=start)


def BooleanInput(shape=(), description: str = "") -> Port:  # noqa: N802
    """Causal Boolean input port (values 0/1)."""
    return Port(SignalConnector, description, shape=shape, causality="input", vtype="boolean")


def BooleanOutput(shape=(), description: str = "") -> Port:  # noqa: N802
    """Causal Boolean output port (values 0/1)."""
    return Port(SignalConnector, description, shape=shape, causality="output", vtype="boolean")


def IntegerInput(shape=(), description: str = "") -> Port:  # noqa: N802
    return Port(SignalConnector, description, shape=shape, causality="input", vtype="integer")


def IntegerOutput(shape=(), description: str = "") -> Port:  # noqa: N802
    return Port(SignalConnector, description, shape=shape, causality="output", vtype="integer")
