"""Flattening: component tree -> :class:`~vlvl.core.flat.FlatDAE`.

Steps, each local to this module:

1. collect connection sets (union-find over connector elements, Modelica's
   inside/outside distinction; expandable buses merged by signal name);
2. create one CasADi SX symbol per scalar parameter, variable and connector field,
   named by its dotted path;
3. run every component's ``equations()`` with those symbols in place;
4. write the connection equations: potentials equal, flows sum to zero, each
   causal sink equal to its single source; unconnected flows are zero.

The component tree is left untouched, so a model can be flattened again.
"""
from __future__ import annotations

import numpy as np
import casadi as ca

from .component import Component
from .connectors import Bus, BusSignal, Connector, SignalConnector, SignalElement
from .declarations import Binding, Parameter, Ref, Start, Variable, element_names
from .errors import ConnectError, ModelDefinitionError, ParameterError, VlvlError
from .loops import Coordinate, find_loop_cuts
from .flat import DiscreteEq, FlatAssert, FlatDAE, FlatValidity, FlatEq, FlatParam, FlatVar, WhenClause

_COMPARISONS = (ca.OP_EQ, ca.OP_NE, ca.OP_LT, ca.OP_LE, ca.OP_AND, ca.OP_OR, ca.OP_NOT)


def _is_comparison(x) -> bool:
    """True for a Python/NumPy bool or an SX whose elements are comparisons or logic operations."""
    if isinstance(x, (bool, np.bool_)):
        return True
    if isinstance(x, np.ndarray) and x.dtype == bool:
        return True
    if isinstance(x, ca.SX) and x.numel():
        return any(any(e.is_op(op) for op in _COMPARISONS) for e in x.elements()
                   if not e.is_symbolic() and not e.is_constant())
    return False


def _user_code(comp, what: str, fn):
    """Run user code (``equations()``, a binding) turning a raw Python exception into a vlvl error."""
    try:
        return fn()
    except VlvlError:
        raise
    except Exception as exc:  # noqa: BLE001 - any user error gets the component path
        raise ModelDefinitionError(f"{comp._path_or_class()} ({type(comp).__name__}): {what} raised "
                                   f"{type(exc).__name__}: {exc}") from exc


def make_symbol(name: str, shape: tuple):
    """Scalar SX symbols for ``name`` and the SX value (scalar, column or matrix) they form."""
    names = element_names(name, shape)
    syms = [ca.SX.sym(n) for n in names]
    if shape == ():
        value = syms[0]
    elif len(shape) == 1:
        value = ca.vertcat(*syms)
    else:
        value = ca.reshape(ca.vertcat(*syms), shape[0], shape[1])
    return names, syms, value


def to_sx(x) -> ca.SX:
    if isinstance(x, ca.SX):
        return x
    if isinstance(x, (ca.MX, Ref, Connector, Component)):
        raise ModelDefinitionError(f"expected an expression of symbols and numbers, got {x!r}")
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0:
        return ca.SX(float(arr))
    return ca.SX(ca.DM(arr if arr.ndim == 2 else arr.reshape(-1, 1)))


# ------------------------------------------------------------------ sets
class _UF:
    def __init__(self):
        self.parent = {}
        self.order = {}

    def add(self, x):
        if x not in self.parent:
            self.parent[x] = x
            self.order[x] = len(self.order)

    def find(self, x):
        self.add(x)
        while self.parent[x] != x:
            self.parent[x] = self.parent[self.parent[x]]
            x = self.parent[x]
        return x

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            if self.order[ra] > self.order[rb]:
                ra, rb = rb, ra
            self.parent[rb] = ra

    def groups(self):
        out = {}
        for x in sorted(self.parent, key=lambda k: self.order[k]):
            out.setdefault(self.find(x), []).append(x)
        return list(out.values())


def _merge_buses(comps):
    """Union-find over Bus objects joined by connect; nested sub-buses follow."""
    uf = _UF()
    buses = {}
    for comp in comps:
        for conns in comp._connections:
            bs = [c for c in conns if isinstance(c, Bus)]
            for b in bs:
                buses[id(b)] = b
                uf.add(id(b))
            for b in bs[1:]:
                uf.union(id(bs[0]), id(b))
    changed = True
    while changed:
        changed = False
        for group in uf.groups():
            members = [buses[i] for i in group]
            keys = {}
            for b in members:
                for k, e in b._entries.items():
                    if isinstance(e, Bus):
                        keys.setdefault(k, []).append(e)
            for k, subs in keys.items():
                for b in members:
                    if not isinstance(b._entries.get(k), Bus):
                        subs.append(b.sub(k))
                for s in subs:
                    if id(s) not in buses:
                        buses[id(s)] = s
                        uf.add(id(s))
                        changed = True
                for s in subs[1:]:
                    if uf.find(id(s)) != uf.find(id(subs[0])):
                        uf.union(id(subs[0]), id(s))
                        changed = True
    _merge_buses.buses = buses
    return uf


def _element(conn: Connector, writer: Component, bus_uf: _UF):
    if isinstance(conn, BusSignal):
        return ("bus", bus_uf.find(id(conn.bus)) if id(conn.bus) in bus_uf.parent else id(conn.bus),
                conn.name.rsplit(".", 1)[1])
    return ("conn", id(conn), conn.owner is not writer)   # third item: inside?


def _connection_sets(comps):
    bus_uf = _merge_buses(comps)
    uf = _UF()
    objs = {}
    writers = {}
    for comp in comps:
        for conns in comp._connections:
            elems = []
            for c in conns:
                if isinstance(c, Bus):
                    continue
                el = _element(c, comp, bus_uf)
                objs.setdefault(el, []).append(c)
                writers.setdefault(el, comp.path)
                uf.add(el)
                elems.append(el)
            for el in elems[1:]:
                uf.union(elems[0], el)
    members = {}
    for bid in bus_uf.parent:
        members.setdefault(bus_uf.find(bid), []).append(bid)
    _connection_sets.bus_members = members
    _connection_sets.writers = writers
    _connection_sets.bus_objs = _merge_buses.buses
    return uf.groups(), objs


# ------------------------------------------------------------------ context
class FlattenContext:
    """What ``eq``, ``der``, ``pre`` and ``when`` write into while flattening."""

    def __init__(self, flat: FlatDAE, varmap: dict, params: set):
        self.flat = flat
        self.t = flat.t
        self.varmap = varmap
        self.params = params
        self.definitions = []    # (component, port, {field: expression}): who computes overdetermined potentials
        self.coordinates = []    # loops.Coordinate: generalized coordinates of joints

    def _der_sym(self, s: ca.SX) -> ca.SX:
        name = s.name()
        if name == "time":
            return ca.SX(1.0)
        var = self.varmap.get(name)
        if var is None:
            if name in self.params:
                return ca.SX(0.0)
            raise ModelDefinitionError(f"der(): '{name}' is not a variable of this model")
        if var.kind == "discrete":
            return ca.SX(0.0)
        d = self.flat.der.get(name)
        if d is None:
            d = ca.SX.sym(f"der({name})")
            self.flat.der[name] = d
        return d

    def der(self, expr):
        expr = to_sx(expr)
        out = []
        for k in range(expr.numel()):
            e = expr[k]
            if e.is_constant():
                out.append(ca.SX(0.0))
            elif e.is_symbolic():
                out.append(self._der_sym(e))
            else:
                syms = ca.symvar(e)
                ds = [self._der_sym(s) for s in syms]
                out.append(ca.jtimes(e, ca.vertcat(*syms), ca.vertcat(*ds)))
        res = ca.vertcat(*out) if out else ca.SX(0, 1)
        return ca.reshape(res, expr.shape[0], expr.shape[1])

    def pre(self, expr):
        expr = to_sx(expr)
        syms = [s for s in ca.symvar(expr) if s.name() in self.flat.pre]
        if not syms:
            return expr
        return ca.substitute(expr, ca.vertcat(*syms), ca.vertcat(*[self.flat.pre[s.name()] for s in syms]))

    def edge(self, expr):
        expr = to_sx(expr)
        return ca.logic_and(expr, ca.logic_not(self.pre(expr)))

    def _target(self, comp, expr, what):
        expr = to_sx(expr)
        names = []
        for k in range(expr.numel()):
            e = expr[k]
            if not e.is_symbolic() or e.name() not in self.varmap:
                raise ModelDefinitionError(f"{comp._path_or_class()}: {what} target must be a variable, got {e}")
            names.append(e.name())
        return names

    def add_eq(self, comp, lhs, rhs, description, initial=False):
        path = comp.path
        if _is_comparison(lhs) or (isinstance(rhs, (bool, np.bool_)) and not isinstance(lhs, ca.SX)):
            raise ModelDefinitionError(
                f"{comp._path_or_class()}: eq() got a comparison ({lhs}) as its left side; an equation "
                f"is written eq(lhs, rhs), not eq(lhs == rhs)" + (f" ({description})" if description else ""))
        try:
            lhs, rhs = to_sx(lhs), to_sx(rhs)
        except ModelDefinitionError as exc:
            raise ModelDefinitionError(f"{comp._path_or_class()}: eq(): {exc}") from None
        except (TypeError, ValueError) as exc:
            raise ModelDefinitionError(f"{comp._path_or_class()}: eq() sides must be expressions of "
                                       f"symbols and numbers ({exc})") from None
        if rhs.numel() == 1 and lhs.numel() > 1:
            rhs = ca.repmat(rhs, lhs.shape[0], lhs.shape[1])
        if lhs.numel() == 1 and rhs.numel() > 1:
            lhs = ca.repmat(lhs, rhs.shape[0], rhs.shape[1])
        if lhs.shape != rhs.shape:
            raise ModelDefinitionError(
                f"{comp._path_or_class()}: eq() sides have shapes {lhs.shape} and {rhs.shape}"
                + (f" ({description})" if description else ""))
        for left, right in zip(lhs.elements(), rhs.elements()):      # column-major, as lhs[k]
            if initial:
                self.flat.initial_equations.append(FlatEq(left - right, path, description, "initial"))
                continue
            if left.is_symbolic() and left.name() in self.varmap and \
                    self.varmap[left.name()].kind == "discrete":
                self.flat.discrete_equations.append(DiscreteEq(left.name(), right, path, description))
            else:
                self.flat.equations.append(FlatEq(left - right, path, description))

    def add_definition(self, comp, port, values: dict):
        for fname, val in values.items():
            self.add_eq(comp, getattr(port, fname), val, f"{port.name}.{fname} (definition)")
        self.definitions.append((comp, port, dict(values)))

    def add_coordinate(self, comp, q, qd, qdd, dependent, prefer_state):
        q, qd = to_sx(q), to_sx(qd)
        qdd = None if qdd is None else to_sx(qdd)
        if q.numel() != 1 or not q.is_symbolic() or q.name() not in self.varmap:
            raise ModelDefinitionError(f"{comp._path_or_class()}: coordinate() needs a scalar variable, got {q}")
        i0 = len(self.flat.equations)
        if not dependent:
            self.add_eq(comp, qd, self.der(q), "coordinate rate")
            if qdd is not None:
                self.add_eq(comp, qdd, self.der(qd), "coordinate acceleration")
        self.coordinates.append(Coordinate(comp, q, qd, qdd, bool(dependent), bool(prefer_state),
                                           (i0, len(self.flat.equations))))

    def add_assert(self, comp, condition, message):
        cond = to_sx(condition)
        if cond.numel() != 1:
            raise ModelDefinitionError(f"{comp._path_or_class()}: assert_() condition must be scalar")
        bad = [s.name() for s in ca.symvar(cond) if s.name() not in self.params]
        if bad:
            raise ModelDefinitionError(f"{comp._path_or_class()}: assert_() condition may only use parameters, "
                                       f"it uses {', '.join(bad[:3])}")
        self.flat.assertions.append(FlatAssert(cond, str(message), comp.path))

    def add_validity(self, comp, member, lo, hi, message):
        where = comp._path_or_class()
        conn = comp._ports.get(member)
        decl = comp._decls.get(member)
        if conn is not None and isinstance(conn, SignalConnector) and conn.vtype == "real":
            shape = conn.shape
        elif isinstance(decl, Variable) and not decl.discrete:
            shape = decl.shape
        else:
            raise ModelDefinitionError(f"{where}: valid_range() needs a Real variable or signal of this component, "
                                       f"got '{member}'")
        if lo is None and hi is None:
            raise ModelDefinitionError(f"{where}: valid_range('{member}') needs a lower or an upper bound")
        names = element_names(f"{comp.path}.{member}" if comp.path else member, shape)
        self.flat.validity.append(FlatValidity(list(names), None if lo is None else float(lo),
                                               None if hi is None else float(hi), str(message), comp.path))

    def add_when(self, comp, condition, actions, description):
        cond = to_sx(condition)
        if cond.numel() != 1:
            raise ModelDefinitionError(f"{comp._path_or_class()}: when() condition must be scalar")
        acts = []
        for act in actions:
            if not (isinstance(act, tuple) and len(act) == 3 and act[0] in ("reinit", "assign")):
                raise ModelDefinitionError(
                    f"{comp._path_or_class()}: when() actions are self.reinit(x, expr) or self.assign(v, expr)")
            kind, target, expr = act
            names = self._target(comp, target, kind)
            expr = to_sx(expr)
            if expr.numel() == 1 and len(names) > 1:
                expr = ca.repmat(expr, len(names), 1)
            for k, nm in enumerate(names):
                var = self.varmap[nm]
                if kind == "reinit" and var.kind != "continuous":
                    raise ModelDefinitionError(f"{comp._path_or_class()}: reinit() needs a continuous state, "
                                               f"'{nm}' is {var.kind}")
                if kind == "assign" and var.kind != "discrete":
                    raise ModelDefinitionError(f"{comp._path_or_class()}: assign() needs a discrete variable, "
                                               f"'{nm}' is {var.kind}; use reinit() for states")
                acts.append((kind, nm, expr[k]))
        self.flat.whens.append(WhenClause(cond, acts, comp.path, description))


# ------------------------------------------------------------------ main
def flatten(root: Component) -> FlatDAE:
    """Flatten a component tree into a :class:`FlatDAE`."""
    if not isinstance(root, Component):
        raise ModelDefinitionError(f"flatten() needs a Component, got {type(root).__name__}")
    comps = list(root.walk())
    for c in comps:
        if c.partial:
            raise ModelDefinitionError(
                f"{c._path_or_class()}: {type(c).__name__} is a partial contract and cannot be "
                f"simulated; use a variant that implements it")
    flat = FlatDAE(name=type(root).__name__, t=ca.SX.sym("time"))
    flat.components = {c.path: type(c).__name__ for c in comps}
    flat.warnings = []
    flat.extra_names = {}
    # output buses (FMU outputs, CSV and MCAP channels by default): the root's bus ports and every
    # typed bus with groups (a vehicle's VehicleBus, also when the vehicle sits in a scenario)
    from .connectors import _subbus_decls
    flat.bus_ports = [conn.path for c in comps for conn in c._ports.values()
                      if isinstance(conn, Bus) and (c is root or _subbus_decls(type(conn)))]
    # visual shapes the components declare (``visuals()``), for 3-D playback: (component path, declaration)
    flat.visuals = [(c.path, v) for c in comps if callable(getattr(type(c), "visuals", None)) for v in c.visuals()]
    groups, objs = _connection_sets(comps)

    varmap: dict[str, FlatVar] = {}
    param_names: set[str] = set()
    syms: dict[int, dict] = {id(c): {} for c in comps}

    def add_var(comp, key, name, shape, **kw):
        names, elems, value = make_symbol(name, shape)
        start = kw.pop("start", None)
        starts = np.broadcast_to(np.asarray(start, dtype=float), shape).reshape(-1, order="F") \
            if start is not None else [None] * len(names)
        for n, s, st in zip(names, elems, starts):
            fv = FlatVar(n, s, start=None if st is None else float(st), component=comp.path, **kw)
            flat.variables.append(fv)
            varmap[n] = fv
        syms[id(comp)][key] = value
        return value

    # parameters (free ones first, then bindings)
    pending = []
    for comp in comps:
        for key, decl in comp._decls.items():
            if not isinstance(decl, Parameter) or decl.structural:
                continue
            val = comp._param_values.get(key)
            path = _qual(comp, key)
            if val is None:
                raise ParameterError(f"{path}: required parameter has no value"
                                     + (f" ({decl.description})" if decl.description else ""))
            if isinstance(val, (Ref, Binding)) or callable(val):
                pending.append((comp, key, val))
                continue
            names, elems, value = make_symbol(path, decl.shape)
            vals = np.broadcast_to(np.asarray(val, dtype=float), decl.shape).reshape(-1, order="F")
            for n, s, v in zip(names, elems, vals):
                flat.parameters.append(FlatParam(n, s, float(v), decl.unit, decl.description,
                                                 decl.min, decl.max, comp.path,
                                                 decl.min_exclusive, decl.max_exclusive))
                param_names.add(n)
            syms[id(comp)][key] = value

    # variables
    for comp in comps:
        for key, decl in comp._decls.items():
            if not isinstance(decl, Variable):
                continue
            st = comp._starts.get(key)
            start = st.value if isinstance(st, Start) else decl.start
            fixed = st.fixed if isinstance(st, Start) else decl.fixed
            add_var(comp, key, _qual(comp, key), decl.shape,
                    kind="discrete" if decl.discrete else "continuous", vtype=decl.vtype,
                    unit=decl.unit, description=decl.description, start=start, fixed=fixed,
                    nominal=decl.nominal, min=decl.min, max=decl.max)
        for pname, conn in comp._ports.items():
            if isinstance(conn, SignalConnector):
                is_input = comp is root and conn.causality == "input"
                add_var(comp, pname, conn.path, conn.shape,
                        kind="input" if is_input else ("discrete" if conn.vtype != "real" else "continuous"),
                        vtype=conn.vtype, unit=conn.unit, description=conn.description, start=conn.start)
                if comp is root and conn.causality == "output":
                    flat.outputs.extend(element_names(conn.path, conn.shape))
            elif isinstance(conn, Bus):
                continue
            else:
                for fname, fdecl in type(conn).fields().items():
                    add_var(comp, f"{pname}.{fname}", f"{conn.path}.{fname}", fdecl.shape,
                            unit=fdecl.unit, description=fdecl.description, nominal=fdecl.nominal,
                            start=fdecl.start)

    # bus signal nodes: one variable per (bus group, signal name), shaped like its source
    bus_values = {}
    for group in groups:
        buses = [el for el in group if el[0] == "bus"]
        if not buses:
            continue
        sigs = [c for el in group if el[0] == "conn" for c in objs[el]]
        entries = [c for el in buses for c in objs[el]]
        if not sigs:
            raise ConnectError(f"bus signal '{entries[0].path}' is connected to nothing but buses; "
                               f"connect it to an output")
        ref = sigs[0]
        name = entries[0].path
        value = add_var(entries[0].owner, entries[0].name, name, ref.shape,
                        kind="discrete" if ref.vtype != "real" else "continuous", vtype=ref.vtype,
                        unit=ref.unit, description=f"bus signal ({ref.path})")
        for el in buses:
            bus_values[el] = value
            for e in objs[el]:
                syms[id(e.owner)][e.name] = value
            # every bus of the group sees the signal (expandable connector semantics)
            for bid in _connection_sets.bus_members.get(el[1], []):
                b = _connection_sets.bus_objs[bid]
                syms[id(b.owner)].setdefault(f"{b.name}.{el[2]}", value)
                alias = f"{b.owner.path}.{b.name}.{el[2]}" if b.owner.path else f"{b.name}.{el[2]}"
                if alias != name:
                    for a_el, n_el in zip(element_names(alias, ref.shape), element_names(name, ref.shape)):
                        flat.extra_names[a_el] = n_el

    # bindings
    def resolve_binding(comp, key, val, depth=0):
        if depth > 50:
            raise ParameterError(f"{comp._path_or_class(key)}: circular parameter binding")
        if isinstance(val, Ref):
            tgt, tkey = val.component, val.decl.name
            if tkey in syms[id(tgt)]:
                return syms[id(tgt)][tkey]
            tval = tgt._param_values.get(tkey)
            if isinstance(tval, (Ref, Binding)) or callable(tval):
                out = resolve_binding(tgt, tkey, tval, depth + 1)
                syms[id(tgt)][tkey] = out
                return out
            raise ParameterError(f"{comp._path_or_class(key)}: bound to {val.path}, which is not a "
                                 f"parameter of this model")
        fn = val.fn if isinstance(val, Binding) else val
        for c in comps:
            c.__dict__["_syms"] = syms[id(c)]
        try:
            return to_sx(_user_code(comp, f"the binding of parameter '{key}'", fn))
        finally:
            for c in comps:
                c.__dict__["_syms"] = None

    for comp, key, val in pending:
        expr = resolve_binding(comp, key, val)
        syms[id(comp)][key] = expr
        flat.bound_parameters[_qual(comp, key)] = expr

    # equations
    ctx = FlattenContext(flat, varmap, param_names)
    for name, var in varmap.items():
        if var.kind == "discrete":
            flat.pre[name] = ca.SX.sym(f"pre({name})")
    for c in comps:
        c.__dict__["_syms"] = syms[id(c)]
    try:
        for c in comps:
            c.__dict__["_ctx"] = ctx
            try:
                _user_code(c, "equations()", c.equations)
            finally:
                c.__dict__["_ctx"] = None
        cuts = find_loop_cuts(ctx, flat, groups, objs, syms, varmap, comps)
        _connection_equations(root, comps, groups, objs, bus_values, flat, syms, cuts)
    finally:
        for c in comps:
            c.__dict__["_syms"] = None
    return flat


def _qual(comp, key):
    """Dotted name of a member: ``path.key``, or just ``key`` on the root."""
    return f"{comp.path}.{key}" if comp.path else key


def _value(conn, syms, key=None):
    if isinstance(conn, SignalElement):
        return syms[id(conn.owner)][conn.parent.name][conn.index]
    d = syms[id(conn.owner)]
    return d[conn.name if key is None else f"{conn.name}.{key}"]


def _connection_equations(root, comps, groups, objs, bus_values, flat, syms, cuts=()):
    in_set = set()
    detached = {c.element: c for c in cuts}
    for cut in cuts:
        # the detached port meets only the cut: its flows balance the cut's reaction on its side
        c, inside = cut.port_a, cut.element[2]
        in_set.add((id(c), inside))
        for fname, fdecl in type(c).fields().items():
            if fdecl.is_flow:
                v = to_sx(_value(c, syms, fname))
                total = to_sx((v if inside else -v) + cut.flows_a[fname])
                for k in range(total.numel()):
                    flat.equations.append(FlatEq(total[k], cut.name, f"sum of flows {fname} at the cut "
                                                 f"{c.path}", "connect"))
    for gi, group in enumerate(groups):
        members = []   # (connector, inside) for conn elements
        for el in group:
            if el in detached:
                continue
            if el[0] == "conn":
                for c in objs[el]:
                    members.append((c, el[2]))
                    in_set.add((id(c), el[2]))
                    break
        buses = [el for el in group if el[0] == "bus"]
        if not members:
            continue
        first = members[0][0]
        where = _connection_sets.writers.get(group[0], first.owner.path)
        if isinstance(first, SignalConnector):
            _causal_set(members, buses, bus_values, flat, syms, where)
        else:
            for fname, fdecl in type(first).fields().items():
                vals = [(_value(c, syms, fname), inside) for c, inside in members]
                if fdecl.is_flow:
                    total = sum(v if inside else -v for v, inside in vals)
                    for cut in cuts:
                        if cut.group == gi:
                            total = total + cut.flows_b[fname]
                    total = to_sx(total)
                    for k in range(total.numel()):
                        flat.equations.append(FlatEq(total[k], where, f"sum of flows {fname} in "
                                                     f"connect({', '.join(c.path for c, _ in members)})",
                                                     "connect"))
                else:
                    v0 = vals[0][0]
                    for (v, _), (c, _) in zip(vals[1:], members[1:]):
                        r = to_sx(v0 - v)
                        for k in range(r.numel()):
                            flat.equations.append(FlatEq(r[k], where, f"{first.path}.{fname} = {c.path}.{fname}",
                                                         "connect"))
    # unconnected connectors
    for comp in comps:
        for pname, conn in comp._ports.items():
            inside_connected = (id(conn), True) in in_set
            if isinstance(conn, SignalConnector) and not inside_connected and conn.shape:
                elems = getattr(conn, "_elements", {})
                missing = [k for k in range(conn.shape[0])
                           if k not in elems or (id(elems[k]), True) not in in_set]
                if elems and missing and conn.causality == "input" and comp is not root:
                    raise ConnectError(
                        f"unconnected input element(s) {', '.join(f'{conn.path}[{k + 1}]' for k in missing)}: "
                        f"connect every element of a vector input, or the whole port")
                inside_connected = bool(elems) and not missing
            if isinstance(conn, SignalConnector):
                if conn.causality == "input" and comp is not root and not inside_connected:
                    raise ConnectError(
                        f"unconnected input '{conn.path}' ({conn.type_name()}): connect it to an output "
                        f"or declare it as an input of the top-level model")
                continue
            if isinstance(conn, Bus):
                continue
            if not inside_connected:
                if comp is not root and (id(conn), False) not in in_set:
                    flat.warnings.append(f"port {conn.path} is not connected (its flows are zero)")
                for fname, fdecl in type(conn).fields().items():
                    if fdecl.is_flow:
                        v = to_sx(_value(conn, syms, fname))
                        for k in range(v.numel()):
                            flat.equations.append(FlatEq(v[k], comp.path, f"unconnected {conn.path}.{fname} = 0",
                                                         "unconnected"))


def _causal_set(members, buses, bus_values, flat, syms, where):
    sources = [c for c, inside in members
               if (inside and c.causality == "output") or (not inside and c.causality == "input")]
    names = ", ".join(c.path for c, _ in members)
    if len(sources) > 1:
        raise ConnectError(f"connection set ({names}) has {len(sources)} sources: "
                           f"{', '.join(s.path + ' (' + s.type_name() + ')' for s in sources)}; "
                           f"exactly one output may drive a signal")
    if not sources:
        # an own output driven by the component's equations and put on a bus or fanned out inside
        sources = [c for c, inside in members if not inside and c.causality == "output"][:1]
    if not sources:
        sinks = [c.path for c, inside in members if c.causality == "input"]
        raise ConnectError(f"input {', '.join(sinks) or names} is connected to no output "
                           f"(connection set: {names})")
    src = sources[0]
    sval = to_sx(_value(src, syms))
    targets = [to_sx(_value(c, syms)) for c, _ in members if c is not src]
    targets += [to_sx(bus_values[b]) for b in buses]
    seen = set()
    for tv in targets:
        if tv.shape != sval.shape:
            raise ConnectError(f"signal shapes differ in connection set ({names}): {tv.shape} vs {sval.shape}")
        for k in range(tv.numel()):
            key = tv[k].name() if tv[k].is_symbolic() else str(tv[k])
            if key in seen:
                continue
            seen.add(key)
            if src.vtype != "real":
                flat.discrete_equations.append(DiscreteEq(tv[k].name(), sval[k], where,
                                                          f"connect from {src.path}"))
            else:
                flat.equations.append(FlatEq(tv[k] - sval[k], where, f"connect from {src.path}",
                                             "connect"))
