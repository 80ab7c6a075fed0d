"""Closed kinematic loops of overdetermined connectors: spanning tree, cuts and dependent coordinates.

Some connectors carry potentials that one component computes and every connection only equates: a
multibody ``Frame`` (pose and motion) is given by its *definer* (the world, a joint's ``frame_b``, a
fixed translation), the MSL ``Connections.root`` / ``Connections.branch`` structure. A component says
so with :meth:`~vlvl.core.component.Component.define_potentials`. In a tree every connection set has
one definer; a closed loop shows as a connection set with two, and its potentials would be written twice
(over-determined, with too few cut forces).

``find_loop_cuts`` is called by :func:`~vlvl.core.flatten.flatten` after the components' equations and
before the connection equations. It

1. builds the spanning tree breadth first from the roots (definers that depend on no other connection
   set): the first definer that reaches a connection set keeps it; every further definer of the same set
   is *cut*, its port is detached from the set;
2. asks the connector type's ``loop_closure`` for the cut's position-level constraint between the
   detached port and the set (for a frame: relative position and orientation, six rows resolved in the
   detached frame) and expresses it through the tree as a function of the joints' generalized
   coordinates (declared by :meth:`~vlvl.core.component.Component.coordinate`);
3. selects the independent constraint rows by a rank-revealing QR of their Jacobian (sampled at the
   start and at perturbed configurations, so that only structural redundancy counts: a planar loop keeps
   three of the six rows, the others get a zero reaction);
4. closes the loop at the start (damped least squares from the start guesses, then Newton) and chooses as
   many dependent coordinates as there are active rows, greedily over the closed configuration's
   Jacobian columns in order of preference (a matroid greedy: each choice must raise the rank): user
   marks (``dependent=True``) first, then free coordinates far from the roots before near ones, then
   driven joints, coordinates with fixed starts last (they stay independent); a dependent coordinate loses its
   derivative equations (it is an algebraic unknown fixed by the cut's position, velocity and acceleration
   constraints, so the loop stays an index-1 DAE);
5. writes the cut's constraint equations and its reaction unknowns (component ``loopCut<k>``) and hands
   the flows to the connection equations.

The choice is reported in ``flat.loops`` and ``model.summary()``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np
import scipy.linalg
import scipy.optimize

from .errors import ConnectError, StructuralError
from .flat import FlatEq, FlatVar

RANK_RTOL = 1e-8           # singular-value ratio below which a constraint direction is redundant
ZERO_ROW_RTOL = 1e-10      # a Jacobian row this small against the largest entry is structurally zero
CLOSE_TOL = 1e-10          # closure residual accepted at the start (scaled rows)
INACTIVE_TOL = 1e-7        # a redundant row must hold to this once the active rows are closed
N_SAMPLES = 3              # configurations at which the rank is taken (start + perturbed)


@dataclass
class Definition:
    """A component computes the potentials of ``port`` (``values``: field -> expression)."""
    comp: object
    port: object
    values: dict


@dataclass
class Coordinate:
    """A generalized coordinate ``q`` with its rates, declared by a joint."""
    comp: object
    q: ca.SX
    qd: ca.SX
    qdd: ca.SX | None
    dependent: bool
    prefer_state: bool
    eq_range: tuple = (0, 0)        # indices of its derivative equations in flat.equations

    @property
    def names(self):
        return [self.q[k].name() for k in range(self.q.numel())]


@dataclass
class LoopCut:
    """A cut connection: ``port_a`` (detached from its set) is constrained to ``port_b`` (in the set)."""
    name: str
    element: tuple                  # connection-set element of port_a
    port_a: object
    port_b: object
    group: int
    flows_a: dict = field(default_factory=dict)   # flows the cut applies on port_a's side
    flows_b: dict = field(default_factory=dict)   # flows the cut applies in port_b's connection set


def _sym_names(expr) -> list[str]:
    return [s.name() for s in ca.symvar(ca.SX(expr))]


def _elems(x) -> list:
    x = ca.SX(x)
    return [x[k] for k in range(x.numel())]


def _port_values(syms, port, fields):
    d = syms[id(port.owner)]
    return {f: d[f"{port.name}.{f}"] for f in fields}


def find_loop_cuts(ctx, flat, groups, objs, syms, varmap, comps) -> list[LoopCut]:
    """Find the closed loops of overdetermined connection sets and cut them (see the module docstring)."""
    defs = [Definition(*d) for d in ctx.definitions]
    if not defs:
        return []
    el2g = {el: gi for gi, group in enumerate(groups) for el in group}
    # a connector seen from inside and from outside sits in two connection sets that share its
    # potentials: the nodes of the kinematic graph are the classes of sets joined that way
    parent = list(range(len(groups)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for el, gi in el2g.items():
        if el[0] == "conn" and el[2]:
            other = el2g.get(("conn", el[1], False))
            if other is not None:
                parent[find(other)] = find(gi)
    members = {}
    for gi in range(len(groups)):
        members.setdefault(find(gi), []).append(gi)

    def group_of(port):
        for inside in (True, False):
            el = ("conn", id(port), inside)
            if el in el2g:
                return el2g[el], el
        return None, None

    dgroup, delem, dnode = [], [], []
    for d in defs:
        g, el = group_of(d.port)
        dgroup.append(g)
        delem.append(el)
        dnode.append(None if g is None else find(g))
    counts = {}
    for nd in dnode:
        if nd is not None:
            counts[nd] = counts.get(nd, 0) + 1
    loops_present = any(n > 1 for n in counts.values())

    def node_ports(nd):
        for gi in members[nd]:
            for el in groups[gi]:
                if el[0] == "conn":
                    yield from objs[el]

    def potentials(c):
        d = syms[id(c.owner)]
        return [ca.vec(d[f"{c.name}.{f}"]) for f, fd in type(c).fields().items()
                if not fd.is_flow and f"{c.name}.{f}" in d]

    # which defined nodes a definition depends on: the definer writes its values from its own ports
    deps = []
    for i, d in enumerate(defs):
        vals = None
        ds = set()
        for comp in d.comp.walk():
            for c in comp._ports.values():
                if c is d.port or not hasattr(type(c), "fields"):
                    continue
                g, _ = group_of(c)
                nd = None if g is None else find(g)
                if nd is None or nd not in counts or nd == dnode[i] or nd in ds:
                    continue
                pots_c = potentials(c)
                if vals is None:
                    vals = ca.vertcat(*[ca.vec(v if isinstance(v, ca.SX) else ca.SX(v)) for v in d.values.values()])
                if pots_c and ca.depends_on(vals, ca.vertcat(*pots_c)):
                    ds.add(nd)
        deps.append(ds)

    # spanning tree, breadth first from the roots
    kept, cuts_idx, reached = {}, [], set()
    level = {}                       # definer path -> depth in the tree (breadth-first level)
    remaining = [i for i in range(len(defs)) if dnode[i] is not None]
    depth = 0
    while remaining:
        avail = [i for i in remaining if deps[i] <= reached]
        if not avail:
            break
        depth += 1
        for i in avail:
            level.setdefault(defs[i].comp.path, depth)
            if dnode[i] in kept:
                cuts_idx.append(i)
            else:
                kept[dnode[i]] = i
        reached |= {dnode[i] for i in avail}
        taken_now = set(avail)
        remaining = [i for i in remaining if i not in taken_now]
    if remaining:
        names = sorted({defs[i].comp.path for i in remaining})
        raise ConnectError(
            "kinematic loop without a root: the motion of " + ", ".join(names[:8])
            + (" ..." if len(names) > 8 else "")
            + " is defined only through each other (no world, fixed frame or free body starts the chain); "
              "connect the loop to the world or to a free body")
    if not cuts_idx or not loops_present:
        return []

    # ---------------------------------------------------------------- the cuts' constraints
    taken = set(flat.components)
    cut_list, closures, residuals, pots, assembly = [], [], [], [], []
    k = 0
    for i in cuts_idx:
        d = defs[i]
        gi = dgroup[i]
        kd = defs[kept[dnode[i]]]
        X, Y = d.port, kd.port
        hook = getattr(type(X), "loop_closure", None)
        closure = hook() if callable(hook) else None
        if closure is None or getattr(type(Y), "loop_closure", None) is None:
            raise ConnectError(
                f"connection set of {X.path} and {Y.path} is given by two components ({d.comp.path}, "
                f"{kd.comp.path}) and {type(X).__name__} connectors cannot be cut automatically")
        k += 1
        name = f"loopCut{k}"
        while name in taken:
            k += 1
            name = f"loopCut{k}"
        taken.add(name)
        fields = [f for f, fd in type(X).fields().items() if not fd.is_flow]
        a, b = _port_values(syms, X, fields), _port_values(syms, Y, fields)
        cut_list.append(LoopCut(name, delem[i], X, Y, gi))
        closures.append(closure)
        pots.append((a, b))
        residuals.append(ca.SX(closure.residual(a, b)))
        asm = getattr(closure, "assembly_residual", None)
        assembly.append(ca.SX(asm(a, b) if asm is not None else closure.residual(a, b)))

    # every defined potential (position level) -> its definer's expression, through the tree
    S, E = [], []
    cut_ports = {id(c.port_a) for c in cut_list}
    for nd, i in kept.items():
        d = defs[i]
        for c in node_ports(nd):
            if id(c) in cut_ports:
                continue
            for f, val in d.values.items():
                key = f"{c.name}.{f}"
                if key in syms[id(c.owner)]:
                    S.extend(_elems(syms[id(c.owner)][key]))
                    E.extend(_elems(val))
    for c, i in zip(cut_list, cuts_idx):
        for f, val in defs[i].values.items():
            S.extend(_elems(syms[id(c.port_a.owner)][f"{c.port_a.name}.{f}"]))
            E.extend(_elems(val))
    pairs = {}
    for s, e in zip(S, E):
        if s.is_symbolic():
            pairs.setdefault(s.name(), (s, e))
    Sv = ca.vertcat(*[p[0] for p in pairs.values()])
    Ev = ca.densify(ca.vertcat(*[ca.densify(p[1]) for p in pairs.values()]))
    n_g = sum(r.numel() for r in residuals)
    GA = ca.vertcat(*residuals, *assembly)
    for _ in range(len(groups) + 2):
        if not any(n in pairs for n in _sym_names(GA)):
            break
        GA = ca.substitute(GA, Sv, Ev)
    else:
        raise StructuralError("kinematic loops: the cut constraints could not be expressed through the tree")
    G, GA = GA[:n_g], GA[n_g:]

    row_names, row_cut = [], []
    for ci, (c, cl) in enumerate(zip(cut_list, closures)):
        row_names += [f"{c.name}.{n}" for n in cl.row_names]
        row_cut += [ci] * len(cl.row_names)
    row_cut = np.array(row_cut)

    # ---------------------------------------------------------------- coordinates in the loops
    in_g = set(_sym_names(ca.vertcat(G, GA)))
    coords = [co for co in ctx.coordinates if any(n in in_g for n in co.names)]
    qnames, qco = [], []
    for co in coords:
        for n in co.names:
            qnames.append(n)
            qco.append(co)
    qsyms = [varmap[n].sym for n in qnames]
    qset = set(qnames)
    other = sorted(n for n in in_g if n not in qset)
    other_syms = [varmap[n].sym if n in varmap else _param_sym(flat, n, flat.t) for n in other]
    allx = ca.vertcat(*qsyms, *other_syms)
    qv = ca.vertcat(*qsyms) if qsyms else ca.SX(0, 1)
    Jq = ca.jacobian(G, qv)
    stateful = [j for j, n in enumerate(other) if n in varmap and n in flat.der]
    Jo = ca.jacobian(G, ca.vertcat(*[other_syms[j] for j in stateful])) if stateful else ca.SX(G.numel(), 0)
    fun = ca.Function("loop_closure", [allx], [G, Jq, Jo, GA])
    pvals = {p.name: p.value for p in flat.parameters}

    def start_of(n):
        if n in varmap:
            v = varmap[n].start
            return 0.0 if v is None else float(v)
        return float(pvals.get(n, 0.0))

    q0 = np.array([start_of(n) for n in qnames])
    xo = np.array([start_of(n) for n in other])

    def ev(q):
        g, jq, jo, _ = fun(np.r_[q, xo])
        return np.array(g).ravel(), np.array(jq), np.array(jo)

    def ev_assembly(q):
        return np.array(fun(np.r_[q, xo])[3]).ravel()

    where = "; ".join(f"{c.name} between {c.port_a.path} and {c.port_b.path}" for c in cut_list)
    g0, J0, Jo0 = ev(q0)
    if not np.all(np.isfinite(g0)) or not np.all(np.isfinite(J0)):
        raise StructuralError(f"kinematic loop ({where}): the loop constraints are not finite at the start values")
    if not qnames:
        raise StructuralError(f"kinematic loop ({where}) contains no joint coordinate that could close it; "
                              f"two components fix the same frame")
    rng = np.random.default_rng(20261223)
    samples = [J0] + [ev(q0 + 0.3 * (1.0 + np.abs(q0)) * rng.standard_normal(len(q0)))[1]
                      for _ in range(N_SAMPLES - 1)]
    scale = max(float(np.max(np.abs(s))) for s in samples) or 1.0
    live = [r for r in range(G.numel()) if max(float(np.max(np.abs(s[r]))) for s in samples) > ZERO_ROW_RTOL * scale]
    rscale = np.array([1.0 / max(float(np.max(np.abs(s[r]))) for s in samples) for r in live])
    M = np.vstack([(s[live] * rscale[:, None]).T for s in samples])
    _, Rm, piv = scipy.linalg.qr(M, pivoting=True, mode="economic")
    diag = np.abs(np.diag(Rm))
    rank = int(np.sum(diag > RANK_RTOL * diag[0])) if diag.size else 0
    active = sorted(live[j] for j in piv[:rank])
    wscale = np.zeros(G.numel())
    for j, r in enumerate(live):
        wscale[r] = rscale[j]
    if Jo0.size and np.max(np.abs(Jo0[active])) > 1e-9 * scale:
        bad = [other[stateful[j]] for j in range(Jo0.shape[1]) if np.max(np.abs(Jo0[active, j])) > 1e-9 * scale]
        raise StructuralError(
            f"kinematic loop ({where}) moves with coordinates that cannot be made dependent "
            f"({', '.join(bad[:6])}): close this loop by hand, e.g. replace a spherical joint in it by "
            f"CutJoint(orientation=False) or use an analytic assembly")

    # ---------------------------------------------------------------- close the loop at the start
    def fixed_start(n):
        v = varmap.get(n)
        return v is not None and v.fixed and v.start is not None

    forced = [j for j, co in enumerate(qco) if co.dependent]
    free = [j for j, n in enumerate(qnames) if not fixed_start(n) or qco[j].dependent]
    if len(forced) > rank:
        raise StructuralError(
            f"kinematic loop ({where}): {len(forced)} coordinates are marked dependent "
            f"({', '.join(qnames[j] for j in forced)}) but the loop has only {rank} independent constraints")
    if len(free) < rank:
        raise StructuralError(
            f"kinematic loop ({where}) has {rank} independent constraints but only {len(free)} of its "
            f"coordinates have free starts ({', '.join(qnames[j] for j in free) or 'none'}); the others "
            f"({', '.join(n for j, n in enumerate(qnames) if j not in free)}) have fixed starts, "
            f"make some of them guesses (vlvl.Guess)")
    w_act = wscale[active]

    def gact(q):
        return ev(q)[0][active] * w_act

    # assemble with the residual that vanishes only where the cut frames coincide (not at a relative
    # rotation by 180 deg), from the start guesses and then from perturbed ones
    best = None
    for attempt in range(8):
        x0 = q0[free] if attempt == 0 else q0[free] + 0.5 * (1.0 + np.abs(q0[free])) * rng.standard_normal(len(free))

        def resid(x, reg=1e-4):
            qq = q0.copy()
            qq[free] = x
            return np.r_[ev_assembly(qq), reg * (x - q0[free])]

        sol = scipy.optimize.least_squares(resid, x0, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15,
                                           max_nfev=200 * (len(free) + 1))
        qq = q0.copy()
        qq[free] = sol.x
        err = float(np.max(np.abs(ev_assembly(qq))))
        if best is None or err < best[0]:
            best = (err, qq)
        if err < 1e-6:
            break
    q = best[1]

    # dependent coordinates, from the closed configuration's Jacobian
    _, J, _ = ev(q)
    Ja = J[active] * w_act[:, None]
    # preference (matroid greedy over the Jacobian's columns): user marks are dependent first; then
    # free coordinates far from the roots before near ones (a crank next to the ground stays the
    # state, the coupler and rocker follow it); driven joints and coordinates with fixed starts (the
    # user's initial state) stay independent where the rank allows
    norms = np.linalg.norm(Ja, axis=0)
    Jn = Ja / np.where(norms > 0, norms, 1.0)[None, :]

    def preference(j):
        co = qco[j]
        if co.dependent:
            tier = 3
        elif fixed_start(qnames[j]) or fixed_start(co.qd[0].name() if co.qd.numel() else ""):
            tier = 0
        elif co.prefer_state:
            tier = 1
        else:
            tier = 2
        return (tier, level.get(co.comp.path, 0), norms[j])

    order = sorted((j for j in range(len(qnames)) if j in free and norms[j] > 0), key=preference, reverse=True)
    dep = []
    for tol in (1e-3, 1e-8):
        dep = []
        for j in order:
            if len(dep) == rank:
                break
            sv = np.linalg.svd(Jn[:, dep + [j]], compute_uv=False)
            if sv[-1] > tol * sv[0]:
                dep.append(j)
        if len(dep) == rank:
            break
    dep = sorted(dep)
    if rank and (len(dep) < rank or set(forced) - set(dep) or np.linalg.cond(Ja[:, dep]) > 1e10):
        raise StructuralError(
            f"kinematic loop ({where}): no set of {rank} coordinates among {', '.join(qnames)} determines the "
            f"loop at the start (its constraint Jacobian is singular there"
            + (f", or the dependent marks on {', '.join(qnames[j] for j in forced)} are not independent" if forced else "")
            + "); start the loop away from a singular configuration or close it by hand")
    # Newton on the dependent coordinates with the others held
    for _ in range(30):
        g, J, _ = ev(q)
        r = g[active] * w_act
        if np.max(np.abs(r), initial=0.0) < 1e-14:
            break
        q[dep] -= np.linalg.solve(J[active][:, dep] * w_act[:, None], r)
    g, _, _ = ev(q)
    err = float(np.max(np.abs(g[active] * w_act), initial=0.0))
    inactive = [r for r in range(G.numel()) if r not in active]
    bad = [r for r in inactive if abs(g[r]) > INACTIVE_TOL * max(1.0, scale)]
    if err <= CLOSE_TOL and bad:
        raise StructuralError(
            f"kinematic loop ({where}) cannot close: the constraint(s) "
            + ", ".join(f"{row_names[r]} = {g[r]:.3g}" for r in bad)
            + " do not depend on any joint coordinate of the loop and are not zero (a planar loop out of "
              "its plane, or parallel joint axes that cannot meet)")
    err_asm = float(np.max(np.abs(ev_assembly(q))))
    if err > CLOSE_TOL or err_asm > 1e-6:
        raise StructuralError(
            f"kinematic loop ({where}) cannot be closed at the start from the given start values: the "
            f"constraint residual stays at {max(err, err_asm):.3g} (fixed starts: "
            f"{', '.join(n for j, n in enumerate(qnames) if j not in free) or 'none'}); the geometry cannot "
            f"close or the fixed starts contradict it")

    # ---------------------------------------------------------------- write the choice into the model
    drop = set()
    for j in dep:
        co = qco[j]
        n = qnames[j]
        if not co.dependent:
            drop.update(range(*co.eq_range))
        for nm in [n, co.qd[0].name() if co.qd.numel() else None]:
            v = varmap.get(nm)
            if v is not None and v.fixed:
                v.fixed = False
                flat.warnings.append(f"{nm}: its start is fixed but the loop {cut_list[row_cut[active[0]]].name} "
                                     f"determines it; the start is used as a guess")
    # dependent coordinates of joints with several (a universal joint) keep the others' derivatives
    if drop:
        flat.equations[:] = [e for i, e in enumerate(flat.equations) if i not in drop]
        # a derivative symbol no equation uses any more would make the coordinate look like a state
        used = {s.name() for s in ca.symvar(ca.vertcat(*[e.res for e in flat.equations]))}
        for j in dep:
            for sym in (qco[j].q, qco[j].qd):
                n = sym[0].name() if sym.numel() else None
                d = flat.der.get(n)
                if d is not None and d.name() not in used:
                    del flat.der[n]
    for j in free:
        varmap[qnames[j]].start = float(q[j])

    loops = []
    for ci, (c, cl, (a, b)) in enumerate(zip(cut_list, closures, pots)):
        rows = [r for r in range(G.numel()) if row_cut[r] == ci]
        act_local = [rows.index(r) for r in active if row_cut[r] == ci]
        reactions = {}
        for rname, size, unit, desc in cl.reactions:
            elems = []
            for m in range(size):
                nm = f"{c.name}.{rname}[{m + 1}]"
                s = ca.SX.sym(nm)
                elems.append(s)
                fv = FlatVar(nm, s, unit=unit, description=desc, start=0.0, component=c.name)
                flat.variables.append(fv)
                varmap[nm] = fv
            reactions[rname] = ca.vertcat(*elems)
        eqs, c.flows_a, c.flows_b = cl.equations(a, b, act_local, reactions)
        for res, desc, is_constraint in eqs:
            res = ca.SX(res)
            for m in range(res.numel()):
                # constraints stay equations (an alias elimination of a position-level row would take
                # an unknown away from the tree's own definitions)
                flat.equations.append(FlatEq(res[m], c.name, desc, "loop" if is_constraint else "equation"))
        flat.components[c.name] = "LoopCut"
        loop_q = [qnames[j] for j in range(len(qnames))
                  if np.max(np.abs(J0[rows][:, j]), initial=0.0) > ZERO_ROW_RTOL * scale]
        loops.append({
            "name": c.name,
            "cut": (c.port_a.path, c.port_b.path),
            "definers": (defs[cuts_idx[ci]].comp.path, defs[kept[dnode[cuts_idx[ci]]]].comp.path),
            "constraints": [cl.row_names[m] for m in act_local],
            "redundant": [cl.row_names[m] for m in range(len(rows)) if m not in act_local],
            "coordinates": loop_q,
        })
    dep_names = [qnames[j] for j in dep]
    for lp in loops:
        lp["dependent"] = [n for n in dep_names if n in lp["coordinates"]]
        lp["independent"] = [n for n in lp["coordinates"] if n not in dep_names]
        lp["closure_residual"] = err
    flat.loops = loops
    return cut_list


def _param_sym(flat, name, t):
    if name == "time":
        return t
    for p in flat.parameters:
        if p.name == name:
            return p.sym
    raise StructuralError(f"kinematic loops: '{name}' is neither a variable nor a parameter")


def summary_lines(loops) -> list[str]:
    """Lines for ``model.summary()`` describing the automatically cut loops."""
    if not loops:
        return []
    out = [f"  kinematic loops ({len(loops)}), cut automatically:"]
    for lp in loops:
        out.append(f"    {lp['name']}: {lp['cut'][0]} ~ {lp['cut'][1]} (defined by {lp['definers'][0]} and "
                   f"{lp['definers'][1]}); constraints {', '.join(lp['constraints']) or 'none'}"
                   + (f" (redundant: {', '.join(lp['redundant'])})" if lp["redundant"] else ""))
        out.append(f"      dependent: {', '.join(lp['dependent']) or 'none'}; "
                   f"independent: {', '.join(lp['independent']) or 'none'}")
    return out
