"""Polyphase connector ``Plug`` and the machinery for m-phase components.

Design choice: a plug is **one connector with vector fields** ``v[m]`` and ``i[m]`` (not a
container of m :class:`~vlvl.electrical.analog.Pin` objects, which vlvl connectors cannot hold).
``connect(a.plug_p, b.plug_n)`` therefore equates all m potentials and sums all m currents
element-wise, exactly like MSL's ``connect`` of two ``Plug``\\ s. Single phases are reached with
:class:`PlugToPin_p` / :class:`PlugToPin_n` (one pin, index ``k``) or :class:`PlugToPins_p` /
:class:`PlugToPins_n` (all m pins, ``pin_p[1] .. pin_p[m]``).

The number of phases is part of the connector type: ``Plug.of(m)`` returns the (cached) plug
class with m phases; plugs with different m cannot be connected. ``Plug`` itself has m = 3.
"""
from __future__ import annotations

import numpy as np

from ...core import Component, Connector, Flow, Parameter, Port, Potential, Variable
from ...core.declarations import Start
from ...core.errors import ModelDefinitionError


class Plug(Connector):
    """Polyphase electrical plug with m phases (default m = 3).

    Variables
    ---------
    v[m] : V
        Potentials of the m pins.
    i[m] : A
        Currents flowing into the m pins (into the component).
    """

    domain = "Electrical"
    m = 3
    v = Potential(unit="V", shape=(3,), description="Potentials of the pins")
    i = Flow(unit="A", shape=(3,), description="Currents flowing into the pins")
    _cache: dict = {}

    @classmethod
    def of(cls, m: int) -> type:
        """Plug class with ``m`` phases (cached; ``Plug.of(3) is Plug``)."""
        m = int(m)
        if m < 1:
            raise ModelDefinitionError(f"Plug: number of phases must be >= 1, got {m}")
        if m == 3:
            return Plug
        if m not in Plug._cache:
            Plug._cache[m] = type(f"Plug{m}", (Plug,), {
                "m": m, "__module__": __name__,
                "__doc__": f"Polyphase electrical plug with {m} phases.",
                "v": Potential(unit="V", shape=(m,), description="Potentials of the pins"),
                "i": Flow(unit="A", shape=(m,), description="Currents flowing into the pins")})
        return Plug._cache[m]

    def compatible_with(self, other) -> bool:
        return isinstance(other, Plug) and other.m == self.m

    def type_name(self) -> str:
        return f"Electrical.Plug(m={self.m})"


def plug_port(m: int, description: str = "") -> Port:
    """A port declaration for a plug with ``m`` phases."""
    return Port(Plug.of(m), description)


def vector(value, m: int, name: str) -> np.ndarray:
    """Broadcast a scalar to ``m`` phases, check the length of a vector."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        return np.full(m, float(arr))
    if arr.shape != (m,):
        raise ModelDefinitionError(f"{name}: expected a scalar or {m} values, got shape {arr.shape}")
    return arr


class MultiPhaseComponent(Component):
    """Base of m-phase components: structural ``m``, plugs and per-phase declarations sized by m.

    Subclasses list their per-phase parameters and variables in ``_per_phase`` as
    ``name -> (kind, default, unit, description)`` with kind ``"parameter"`` or ``"variable"``;
    they are created with shape ``(m,)`` at construction. Scalars passed for them are
    broadcast to all phases (``Resistor(m=3, R=0.1)``). Every ``Plug`` port is resized to m.
    Per-phase causal signals are listed in ``_per_phase_signals`` as ``name -> factory(m)``.
    """

    partial = True
    m = Parameter(3, structural=True, description="Number of phases")
    _per_phase: dict = {}
    _per_phase_signals: dict = {}

    def __init__(self, **kwargs):
        m = int(kwargs.get("m", type(self).m.default))
        given = {k: kwargs.pop(k) for k in list(kwargs) if k in self._per_phase}
        super().__init__(**kwargs)
        for pname, conn in list(self._ports.items()):
            if isinstance(conn, Plug) and conn.m != m:
                setattr(self, pname, Port(Plug.of(m), conn.description))
        for sname, factory in self._per_phase_signals.items():
            setattr(self, sname, factory(m))
        for name, (kind, default, unit, desc) in self._per_phase.items():
            path = self._path_or_class(name)
            if kind == "parameter":
                val = given.get(name, default)
                setattr(self, name, Parameter(vector(val, m, path), unit=unit, description=desc))
            else:
                start = None if default is None else vector(default, m, path)
                setattr(self, name, Variable(start, unit=unit, description=desc, shape=(m,)))
                if name in given:
                    st = given[name]
                    if isinstance(st, Start):
                        st = Start(vector(st.value, m, path), st.fixed)
                    else:
                        st = Start(vector(st, m, path), True)
                    self._starts[name] = st


class OnePort(MultiPhaseComponent):
    """m one-ports between ``plug_p`` and ``plug_n``: ``v = plug_p.v - plug_n.v``, ``i = plug_p.i = -plug_n.i``.

    Ports
    -----
    plug_p, plug_n : Plug
    Parameters
    ----------
    m : int
        Number of phases (structural).
    Variables
    ---------
    v[m] : V
        Voltage drops between the two plugs.
    i[m] : A
        Currents flowing from plug_p to plug_n.
    """

    partial = True
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _per_phase = {"v": ("variable", None, "V", "Voltage drops of the two plugs"),
                  "i": ("variable", None, "A", "Currents flowing into positive plug")}

    def equations(self):
        self.eq(self.v, self.plug_p.v - self.plug_n.v)
        self.eq(self.plug_p.i + self.plug_n.i, 0.0)
        self.eq(self.i, self.plug_p.i)
