"""Architecture slots: Modelica's ``replaceable ... constrainedby ...``.

An architecture declares typed slots::

    class TvcArchitecture(Component):
        actuator = Slot(ActuatorContract, default=IdealActuator)

Filling a slot (``TvcArchitecture(actuator=MyActuator())``) checks that the
variant is plug-compatible with the contract: every port of the contract
exists on the variant with the same connector type, causality and shape, and
every parameter of the contract is declared with the same unit. A variant that
breaks the contract is rejected at construction with the slot path, the
contract and each missing or mismatched member.
"""
from __future__ import annotations

from .component import Component, _collect
from .connectors import Port, SignalConnector
from .declarations import Parameter
from .errors import SlotError


class Slot:
    """A typed slot holding one sub-component that satisfies ``contract``.

    Parameters
    ----------
    contract : type
        The constraining class (usually a ``partial`` Component declaring
        ports and parameters only).
    default : type or callable, optional
        Variant used when the slot is not filled; ``None`` makes it required.
    """

    def __init__(self, contract: type, default=None, description: str = ""):
        if not (isinstance(contract, type) and issubclass(contract, Component)):
            raise SlotError(f"Slot contract must be a Component class, got {contract!r}")
        self.contract = contract
        self.default = default
        self.description = description
        self.name = None

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return obj._children[self.name]


def _port_signature(port_decl: Port, conn=None):
    conn = conn if conn is not None else port_decl.make(None, port_decl.name)
    if isinstance(conn, SignalConnector):
        return (SignalConnector, conn.causality, conn.vtype, conn.shape)
    return (type(conn).__mro__[0],)


def contract_problems(variant: Component, contract: type) -> list[str]:
    """Everything that keeps ``variant`` from being plug-compatible with ``contract``."""
    problems = []
    for name, pdecl in _collect(contract, Port).items():
        want = _port_signature(pdecl)
        have_conn = variant._ports.get(name)
        if have_conn is None:
            problems.append(f"missing port '{name}' ({pdecl.make(None, name).type_name()})")
            continue
        have = _port_signature(None, have_conn) if isinstance(have_conn, SignalConnector) \
            else (type(have_conn),)
        if isinstance(have_conn, SignalConnector) != (want[0] is SignalConnector):
            problems.append(f"port '{name}' is a {have_conn.type_name()}, the contract needs "
                            f"{pdecl.make(None, name).type_name()}")
        elif isinstance(have_conn, SignalConnector):
            if have != want:
                problems.append(f"port '{name}' is {have_conn.type_name()} of shape {have[3] or 'scalar'}, "
                                f"the contract needs {pdecl.make(None, name).type_name()} of shape "
                                f"{want[3] or 'scalar'}")
        elif not issubclass(type(have_conn), pdecl.connector) and \
                not issubclass(pdecl.connector, type(have_conn)):
            problems.append(f"port '{name}' is a {have_conn.type_name()}, the contract needs "
                            f"{pdecl.make(None, name).type_name()}")
    for name, decl in _collect(contract, Parameter).items():
        have = variant._decls.get(name)
        if not isinstance(have, Parameter):
            problems.append(f"missing parameter '{name}'" + (f" [{decl.unit}]" if decl.unit else ""))
        elif have.unit != decl.unit:
            problems.append(f"parameter '{name}' has unit '{have.unit}', the contract says '{decl.unit}'")
        elif have.structural != decl.structural:
            problems.append(f"parameter '{name}' must {'' if decl.structural else 'not '}be structural")
    return problems


def fill_slot(owner: Component, slot: Slot, value):
    """Put a variant into ``owner``'s slot, instantiating classes and checking the contract."""
    path = owner._path_or_class(slot.name)
    if value is None:
        value = slot.default
        if value is None:
            raise SlotError(f"{path}: slot (contract {slot.contract.__name__}) has no default; "
                            f"pass {slot.name}=<variant>")
    if isinstance(value, type) or (callable(value) and not isinstance(value, Component)):
        value = value()
    if not isinstance(value, Component):
        raise SlotError(f"{path}: slot needs a component implementing {slot.contract.__name__}, "
                        f"got {type(value).__name__}")
    if value.partial:
        raise SlotError(f"{path}: {type(value).__name__} is a partial contract; fill the slot with "
                        f"a variant that implements it")
    problems = contract_problems(value, slot.contract)
    if problems:
        raise SlotError(
            f"{path}: {type(value).__name__} is not plug-compatible with contract "
            f"{slot.contract.__name__}: " + "; ".join(problems))
    owner._attach(slot.name, value)
