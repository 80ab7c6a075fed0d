"""The Component base class: hierarchy, ports, declarations, equations and connects.

A component is a Python class. Class attributes declare its ports
(:class:`~vlvl.core.connectors.Port`), parameters and variables
(:mod:`vlvl.core.declarations`) and slots (:class:`~vlvl.core.slots.Slot`).
``__init__`` creates sub-components by attribute assignment and writes
``connect`` statements; :meth:`Component.equations` writes the equations with
:meth:`eq`, :meth:`der`, :meth:`when`. Nothing numeric lives in a component:
the flattener turns the tree into a :class:`~vlvl.core.flat.FlatDAE`.
"""
from __future__ import annotations

from typing import Any, Iterator

from .connectors import BusSignal, Connector, Port, SignalConnector
from .declarations import Declaration, Parameter, Ref, Start, Variable, numeric_array
from .errors import ConnectError, MemberError, ModelDefinitionError, ParameterError


def _collect(cls, kind) -> dict:
    out = {}
    for klass in reversed(cls.__mro__):
        for key, val in vars(klass).items():
            if isinstance(val, kind):
                out[key] = val
    return out


def _similar(a: str, b: str) -> bool:
    """Cheap typo test: same length and one substitution, or one insertion/deletion."""
    if abs(len(a) - len(b)) > 1 or min(len(a), len(b)) < 2:
        return False
    if len(a) == len(b):
        return sum(x != y for x, y in zip(a, b)) == 1
    short, long_ = sorted((a, b), key=len)
    return any(long_[:k] + long_[k + 1:] == short for k in range(len(long_)))


class ComponentArray(list):
    """A list of sub-components named ``name[1]``, ``name[2]``, ... (1-based)."""


class Component:
    """Base class of every vlvl model component.

    Keyword arguments of the constructor set parameter values (``Mass(m=2.0)``),
    start values of variables (``Mass(s=Start(0.5, fixed=True))`` or a plain
    number, meaning a fixed start) and fill slots (``Vehicle(tanks=MyTanks())``).

    Attributes
    ----------
    partial : bool
        True for contracts (interface classes): they declare ports and
        parameters but cannot be simulated on their own.
    """

    partial = False

    def __init__(self, **kwargs):
        d = self.__dict__
        d["_name"] = None
        d["_parent"] = None
        d["_children"] = {}
        d["_ports"] = {}
        d["_decls"] = dict(_collect(type(self), Declaration))
        d["_param_values"] = {}
        d["_starts"] = {}
        d["_connections"] = []
        d["_syms"] = None
        d["_ctx"] = None
        d["_init_kwargs"] = dict(kwargs)
        for name, port in _collect(type(self), Port).items():
            self._ports[name] = port.make(self, name)
        from .slots import Slot, fill_slot  # local: slots imports this module
        slots = _collect(type(self), Slot)
        for key, value in kwargs.items():
            if key in slots:
                fill_slot(self, slots[key], value)
            elif key in self._decls:
                self._set_decl_value(self._decls[key], value)
            else:
                known = sorted(set(self._decls) | set(slots))
                raise ModelDefinitionError(
                    f"{type(self).__name__}: unknown argument '{key}'. "
                    f"Parameters, variables and slots are: {', '.join(known) or '(none)'}")
        for key, slot in slots.items():
            if key not in kwargs:
                fill_slot(self, slot, None)
        for key, decl in self._decls.items():
            if isinstance(decl, Parameter) and key not in self._param_values:
                self._param_values[key] = decl.check_value(decl.default, self._path_or_class(key)) \
                    if decl.default is not None else None

    # ------------------------------------------------------------------ tree
    @property
    def name(self) -> str | None:
        return self._name

    @property
    def parent(self) -> "Component | None":
        return self._parent

    @property
    def path(self) -> str:
        """Dotted instance path from the root (empty for the root)."""
        parts = []
        node = self
        while node is not None and node._name is not None:
            parts.append(node._name)
            node = node._parent
        return ".".join(reversed(parts))

    def _path_or_class(self, member: str | None = None) -> str:
        base = self.path or type(self).__name__
        return f"{base}.{member}" if member else base

    def children(self) -> Iterator["Component"]:
        """Direct sub-components, array elements included, in declaration order."""
        yield from self._children.values()

    def walk(self) -> Iterator["Component"]:
        """This component and every component below it, depth first."""
        yield self
        for child in self._children.values():
            yield from child.walk()

    def root(self) -> "Component":
        node = self
        while node._parent is not None:
            node = node._parent
        return node

    def _attach(self, name: str, child: "Component"):
        if child._parent is not None:
            raise ModelDefinitionError(
                f"{self._path_or_class(name)}: this component instance is already used as "
                f"'{child.path}'; create a new instance for each use")
        if child is self or child in self._ancestors():
            raise ModelDefinitionError(f"{self._path_or_class(name)}: a component cannot contain itself")
        old = self._children.get(name)
        if old is not None and old is not child:
            raise ModelDefinitionError(
                f"{self._path_or_class(name)}: duplicate sub-component name '{name}' (already a "
                f"{type(old).__name__}, now a {type(child).__name__}); give each sub-component its own name")
        if name in self._ports or name in self._decls:
            what = "port" if name in self._ports else f"declared {self._decls[name].kind}"
            raise ModelDefinitionError(
                f"{self._path_or_class(name)}: the sub-component name '{name}' is already a {what} of "
                f"{type(self).__name__}; choose another name")
        child.__dict__["_parent"] = self
        child.__dict__["_name"] = name
        self._children[name] = child

    def _ancestors(self):
        node = self._parent
        while node is not None:
            yield node
            node = node._parent

    def __setattr__(self, key, value):
        if key.startswith("_"):
            self.__dict__[key] = value
            return
        if key in self._decls and not isinstance(value, Declaration):
            raise ModelDefinitionError(
                f"{self._path_or_class(key)} is a declared {self._decls[key].kind}; pass its value "
                f"to the constructor instead of assigning it")
        if isinstance(value, Component):
            self._attach(key, value)
            self.__dict__[key] = value
        elif isinstance(value, (list, tuple)) and value and all(isinstance(v, Component) for v in value):
            arr = ComponentArray(value)
            for i, comp in enumerate(arr):
                self._attach(f"{key}[{i + 1}]", comp)
            self.__dict__[key] = arr
        elif isinstance(value, Port):
            value.name = key
            self._ports[key] = value.make(self, key)
        elif isinstance(value, Declaration):
            value.name = key
            self._decls[key] = value
            if isinstance(value, Parameter):
                self._param_values[key] = value.check_value(value.default, self._path_or_class(key)) \
                    if value.default is not None else None
        else:
            object.__setattr__(self, key, value)

    def __getattr__(self, key):
        # only called when normal lookup fails: instance-level declarations and ports
        d = self.__dict__
        if key.startswith("_"):
            raise AttributeError(key)
        if key in d.get("_decls", {}):
            return self._resolve(d["_decls"][key])
        if key in d.get("_ports", {}):
            return self._port_value(key)
        known = sorted(set(d.get("_decls", {})) | set(d.get("_ports", {})) | set(d.get("_children", {})))
        close = [k for k in known if k.lower() == key.lower() or _similar(k, key)][:4]
        raise MemberError(f"{self._path_or_class()} ({type(self).__name__}) has no member '{key}'"
                          + (f"; did you mean {', '.join(close)}?" if close else ""))

    # ----------------------------------------------------------- declarations
    def _set_decl_value(self, decl: Declaration, value: Any):
        path = self._path_or_class(decl.name)
        if isinstance(decl, Parameter):
            self._param_values[decl.name] = decl.check_value(value, path)
        elif isinstance(decl, Variable):
            st = value if isinstance(value, Start) else Start(value, fixed=True)
            arr = numeric_array(st.value, f"{path} (start value)", ModelDefinitionError)
            if arr.size != 1 and arr.shape != decl.shape:
                raise ModelDefinitionError(f"{path}: start value of shape {arr.shape} for a variable of "
                                           f"shape {decl.shape or 'scalar'}")
            self._starts[decl.name] = st
        else:
            raise ModelDefinitionError(f"{path}: cannot set a value for a {decl.kind}")

    def _resolve(self, decl: Declaration):
        if isinstance(decl, Parameter) and decl.structural:
            return self._param_values.get(decl.name, decl.default)
        if self._syms is None:
            return Ref(self, decl)
        return self._syms[decl.name]

    def _port_value(self, name: str):
        conn = self._ports[name]
        if self._syms is not None and isinstance(conn, SignalConnector):
            return self._syms[name]
        return conn

    def ports(self) -> dict[str, Connector]:
        """Ports of this component by name."""
        return dict(self._ports)

    def declarations(self) -> dict[str, Declaration]:
        """Parameters and variables declared on this component (class and instance level)."""
        return dict(self._decls)

    def parameter_value(self, name: str):
        """Current value (default or construction override) of a parameter."""
        if name not in self._param_values:
            raise ParameterError(f"{self._path_or_class()} has no parameter '{name}'")
        return self._param_values[name]

    # ------------------------------------------------------------- structure
    def connect(self, *ports: Connector):
        """Connect two or more ports: potentials equal, flows sum to zero.

        Every port must belong to this component or to a component below it.
        Types and causality are checked here and when the model is flattened.
        """
        if len(ports) < 2:
            raise ConnectError(f"{self._path_or_class()}: connect() needs at least two ports")
        for p in ports:
            if not isinstance(p, Connector):
                got = f"a {type(p).__name__}"
                if isinstance(p, Ref):
                    got = f"the {p.decl.kind} '{p.path}'"
                raise ConnectError(f"{self._path_or_class()}: connect() takes ports, got {got}")
            owner = p.owner
            if owner is not self and self not in list(owner._ancestors()):
                raise ConnectError(
                    f"{self._path_or_class()}: cannot connect {p.path}: its component is not part "
                    f"of {self._path_or_class()} (attach it as a sub-component first)")
        seen = {}
        for p in ports:
            if id(p) in seen:
                raise ConnectError(f"{self._path_or_class()}: connect() lists {p.path} twice; a port "
                                   f"cannot be connected to itself")
            seen[id(p)] = p
        first = ports[0]
        for p in ports[1:]:
            if not (first.compatible_with(p) and p.compatible_with(first)):
                raise ConnectError(
                    f"{self._path_or_class()}: connector type mismatch in connect({first.path}, {p.path}): "
                    f"{first.type_name()} cannot be connected to {p.type_name()}")
        for p in ports:
            if isinstance(p, BusSignal):
                p.used = True
        self._connections.append(tuple(ports))

    def replace(self, **slots) -> "Component":
        """Return a new instance with the same arguments and the given slots refilled."""
        kwargs = dict(self._init_kwargs)
        kwargs.update(slots)
        return type(self)(**kwargs)

    # ------------------------------------------------------------- equations
    def equations(self):
        """Write this component's equations. Override in subclasses."""

    def _require_ctx(self):
        if self._ctx is None:
            raise ModelDefinitionError(
                f"{self._path_or_class()}: eq/der/when can only be used inside equations()")
        return self._ctx

    def eq(self, lhs, rhs=0.0, description: str = ""):
        """Add the equation ``lhs = rhs`` (element-wise for vectors and matrices)."""
        self._require_ctx().add_eq(self, lhs, rhs, description)

    def initial_eq(self, lhs, rhs=0.0, description: str = ""):
        """Add an equation that holds at the initial time only (Modelica ``initial equation``)."""
        self._require_ctx().add_eq(self, lhs, rhs, description, initial=True)

    def define_potentials(self, port, values: dict):
        """Write ``port.<field> = value`` for each entry of ``values`` and declare this component the
        one that computes those potentials of ``port`` (MSL ``Connections.root`` / ``branch``).

        Used for connectors whose potentials one component defines and connections only equate (a
        multibody frame's pose and motion, written by the world, a joint, a fixed translation). Two
        such definitions in one connection set mean a closed loop: the compiler cuts it (see
        :mod:`vlvl.core.loops`) instead of writing the potentials twice.
        """
        self._require_ctx().add_definition(self, port, values)

    def coordinate(self, q, qd, qdd=None, dependent: bool = False, prefer_state: bool = False):
        """Declare the generalized coordinate ``q`` (a scalar variable) with its rate ``qd`` and,
        optionally, its acceleration ``qdd``: writes ``qd = der(q)`` and ``qdd = der(qd)``.

        In a closed kinematic loop the compiler may make the coordinate *dependent* (the two
        equations are then dropped and the loop's constraints determine ``q``, ``qd``, ``qdd``);
        ``dependent=True`` asks for that (a user hint, the equations are not written), and
        ``prefer_state=True`` (a driven joint) keeps it independent where the loop allows.
        """
        self._require_ctx().add_coordinate(self, q, qd, qdd, dependent, prefer_state)

    def assert_(self, condition, message: str):
        """Require ``condition`` (an expression of parameters) for every run: Modelica's ``assert``.

        Checked on the parameter values of each run (defaults at compile time, overrides at
        ``simulate``); a false condition raises :class:`~vlvl.core.errors.ParameterError` naming
        this component and ``message``. Use it for conditions that involve several parameters
        (an inertia tensor's triangle inequality, ``r_inner < r_outer``); single-parameter bounds
        belong in the declaration (``min``, ``max``, ``min_exclusive``).
        """
        self._require_ctx().add_assert(self, condition, message)

    def valid_range(self, member: str, lo=None, hi=None, message: str = ""):
        """Declare the range in which this component's model is valid for the Real variable or signal
        ``member`` (every element): ``lo <= value <= hi`` (either bound may be ``None``).

        Not a constraint and not an error: after each run the recorded values are checked and every
        excursion is reported in ``res.metadata["validity"]`` (name, component, bound, worst value,
        first time) and as a :class:`~vlvl.core.errors.ValidityWarning`, so a result computed outside
        a model's validity (a slosh pendulum beyond its analog's angle limit) is never silent.
        """
        self._require_ctx().add_validity(self, member, lo, hi, message)

    def der(self, expr):
        """Time derivative of a variable or expression."""
        return self._require_ctx().der(expr)

    def pre(self, expr):
        """Left limit at an event: the value before the event (for discrete variables)."""
        return self._require_ctx().pre(expr)

    def when(self, condition, *actions, description: str = ""):
        """Run ``actions`` (``reinit`` / ``assign``) when ``condition`` becomes true."""
        self._require_ctx().add_when(self, condition, actions, description)

    def reinit(self, state, expr):
        """Action for :meth:`when`: set a continuous state to ``expr`` at the event."""
        return ("reinit", state, expr)

    def assign(self, var, expr):
        """Action for :meth:`when`: assign a discrete variable at the event."""
        return ("assign", var, expr)

    def edge(self, expr):
        """True at the instant ``expr`` becomes true (``expr and not pre(expr)``)."""
        return self._require_ctx().edge(expr)

    @property
    def time(self):
        """Simulation time symbol (s)."""
        return self._require_ctx().t

    def __repr__(self):
        return f"<{type(self).__name__} {self.path or '(root)'}>"

    # ------------------------------------------------------------- dotted access
    def find(self, path: str):
        """The sub-component, port, bus signal or declaration at the dotted ``path`` below this
        component, with the 1-based indices of the recorded names: ``vehicle.find("tanksAssembly.tank[2]")``,
        ``find("tanksAssembly.tank[2].pendulum1")``, ``find("bus.kinematics.r_0")``, ``find("Thrust[3]")``
        (an element of a vector port). A declaration gives its :class:`~vlvl.core.declarations.Ref`
        (``.decl`` for unit, description); a structural parameter its value. Unknown names raise
        :class:`~vlvl.core.errors.ModelDefinitionError` naming the first segment that does not
        exist and the members that do."""
        return find_member(self, path)

    def __getitem__(self, path: str):
        """``component["tanksAssembly.tank[2]"]``: same as :meth:`find`."""
        if not isinstance(path, str):
            raise ModelDefinitionError(f"{self._path_or_class()}[{path!r}]: index a component by its dotted "
                                       f"path string (1-based, e.g. 'tank[2]')")
        return find_member(self, path)


def _split_path(path: str) -> list[str]:
    """``"a.b[2].c"`` -> ``["a", "b[2]", "c"]`` (dots inside brackets do not split)."""
    out, depth, cur = [], 0, ""
    for ch in path:
        if ch == "[":
            depth += 1
        elif ch == "]":
            depth -= 1
        if ch == "." and depth == 0:
            out.append(cur)
            cur = ""
        else:
            cur += ch
    out.append(cur)
    return out


def _members(node) -> list[str]:
    if isinstance(node, Component):
        return list(node._children) + list(node._ports) + list(node._decls)
    from .connectors import Bus
    if isinstance(node, Bus):
        return list(node._entries)
    return []


def find_member(root: Component, path: str):
    """Resolve the dotted ``path`` below ``root`` (see :meth:`Component.find`)."""
    import re
    from .connectors import Bus
    if not isinstance(path, str) or not path.strip():
        raise ModelDefinitionError(f"{root._path_or_class()}: empty path")
    node = root
    done = []
    for seg in _split_path(path.strip()):
        m = re.fullmatch(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\s*-?\d+\s*(?:,\s*-?\d+\s*)*\])?)", seg)
        where = ".".join(done) or "(root)"
        if m is None:
            raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': malformed segment '{seg}' after {where}")
        base, index = m.group(1), m.group(2)
        nxt = None
        if isinstance(node, Component):
            if seg in node._children:
                nxt = node._children[seg]
            elif base in node._children or (index and base in node.__dict__ and
                                            isinstance(node.__dict__[base], ComponentArray)):
                arr = node.__dict__.get(base)
                n = len(arr) if isinstance(arr, ComponentArray) else 0
                raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': {where}.{base} has elements "
                                           f"{base}[1] .. {base}[{n}] (1-based), not {seg}")
            elif base in node._ports:
                nxt = node._port_value(base)
            elif base in node._decls:
                nxt = node._resolve(node._decls[base])
                if index:
                    raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': {seg}: index a "
                                               f"declaration's value, not its path")
                index = ""
            elif base in node.__dict__ and isinstance(node.__dict__[base], ComponentArray):
                nxt = node.__dict__[base]
        elif isinstance(node, Bus):
            if base in node._entries:
                nxt = node._entries[base]
        if nxt is None:
            raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': {where} has no member '{base}'; "
                                       f"it has: {', '.join(_members(node)) or '(nothing)'}")
        if index and not isinstance(nxt, Component):
            idx = [int(i) for i in index[1:-1].split(",")]
            shape = getattr(nxt, "shape", None)
            if shape is None or len(idx) != 1 or len(shape) != 1:
                raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': {where}.{base} is not a vector "
                                           f"port; {seg} cannot index it")
            if not 1 <= idx[0] <= shape[0]:
                raise ModelDefinitionError(f"{root._path_or_class()}: '{path}': index {idx[0]} out of 1..{shape[0]} "
                                           f"(1-based) for {where}.{base}")
            nxt = nxt[idx[0] - 1]
        node = nxt
        done.append(seg)
    return node


class Environment(Component):
    """Base class of environment components (Modelica ``inner``).

    An environment instance placed in an assembly is visible, through
    :class:`Outer`, to every component below that assembly.
    """


class Outer:
    """Declares a reference to an enclosing environment: ``world = Outer(World)``.

    The lookup walks up the tree and returns the nearest environment of the
    given class that is a direct sub-component of an ancestor (or the ancestor
    itself). There are no globals: a model without one fails with a hint.
    """

    def __init__(self, env_type: type, description: str = ""):
        self.env_type = env_type
        self.description = description
        self.name = None

    def __set_name__(self, owner, name):
        self.name = name

    def __get__(self, obj, objtype=None):
        if obj is None:
            return self
        return find_inner(obj, self.env_type)


def find_inner(comp: Component, env_type: type) -> Component:
    """Nearest environment of ``env_type`` visible from ``comp``."""
    node = comp._parent
    while node is not None:
        if isinstance(node, env_type):
            return node
        for child in node._children.values():
            if isinstance(child, env_type) and child is not comp:
                return child
        node = node._parent
    raise ModelDefinitionError(
        f"{comp._path_or_class()} needs an environment {env_type.__name__} in an enclosing "
        f"assembly; add one, e.g. self.world = {env_type.__name__}()")
