"""Causalization: solve what can be solved explicitly before IDAS sees the system.

Given the index-1 system ``F(x, z) = 0`` for one state selection, the equations
are matched to the algebraic unknowns and sorted into strongly connected
blocks (BLT form, Tarjan). A scalar block whose equation is linear in its
unknown with a coefficient that depends on parameters only (never on states or
other unknowns, so it cannot vanish during a run) is solved explicitly and
substituted forward. Algebraic loops and nonlinear blocks stay implicit for
IDAS. Mechanical accelerations (``m*a = f``), forces (``f = c*s``) and most
connection equations become explicit; the DAE shrinks towards an ODE.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .structure import max_matching


@dataclass
class Causalization:
    """Explicit solutions ``z[k] = expr`` (in dependency order) and the implicit remainder."""

    explicit: list          # (index into z, expression in x, remaining z, parameters, ...)
    remaining_z: list       # indices into z that stay implicit
    remaining_eq: list      # indices into the equations that stay implicit


def _tarjan(n, succ):
    """Strongly connected components in reverse topological order of ``succ`` (iterative)."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = 0
    for root in range(n):
        if root in index:
            continue
        work = [(root, iter(succ[root]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, iter(succ[w])))
                    advanced = True
                    break
                if w in on:
                    low[v] = min(low[v], index[w])
            if advanced:
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out


def _substituted(e, zname, solved):
    """``e`` with the unknowns already solved (z index -> expression) substituted."""
    deps = [s for s in ca.symvar(e) if zname.get(s.name()) in solved]
    if not deps:
        return e
    return ca.substitute(e, ca.vertcat(*deps), ca.vertcat(*[solved[zname[s.name()]] for s in deps]))


def _solvable(e, zk, params, values=None):
    """``zk`` from ``e = 0`` if ``e`` is linear in ``zk`` with a coefficient of parameters only that is
    not zero: structurally, or with ``values`` (name -> value) also at the parameters' values (a zero
    inertia of a point mass, say). ``None`` otherwise."""
    a = ca.jacobian(e, zk)
    syms = ca.symvar(a)
    if not all(s.name() in params for s in syms) or ca.depends_on(a, zk):
        return None
    if values is None:
        if a.is_constant() and float(ca.DM(a)) == 0.0:
            return None
    else:
        a_num = a if not syms else ca.substitute(a, ca.vertcat(*syms),
                                                 ca.vertcat(*[values.get(s.name(), float("nan")) for s in syms]))
        if not (abs(float(ca.evalf(a_num))) > 1e-12):
            return None
    return ca.substitute(zk - e / a, zk, ca.SX(0.0))


def _tear(block, var_of_eq, inc, res, z, zname, solved, params, values):
    """Tear an algebraic loop: explicit solutions for most of its unknowns given a few tear variables.

    Greedy (Cellier's heuristic): while some equation of the loop has exactly one unknown left that it
    determines explicitly (linear, coefficient of parameters only, see ``_solvable``), solve it;
    otherwise declare as tear variable the unknown that appears in most of the unused equations. The
    unused equations are the loop's residuals in the tear variables (as many as there are tear
    variables). Returns ``(explicit, tear_vars, residual_eqs)`` or ``None`` when tearing does not
    shrink the loop by at least half.
    """
    bvars = {var_of_eq[i] for i in block}
    unused = list(block)
    known, tears, explicit = set(), [], []
    here = dict(solved)          # and the loop's own explicit solutions as they come
    while len(known) < len(bvars):
        progress = True
        while progress:
            progress = False
            for i in list(unused):
                left = (inc[i] & bvars) - known
                if len(left) != 1:
                    continue
                k = next(iter(left))
                expr = _solvable(_substituted(res[i], zname, here), z[k], params, values)
                if expr is None:
                    continue
                here[k] = expr
                explicit.append((k, expr))
                known.add(k)
                unused.remove(i)
                progress = True
        if len(known) == len(bvars):
            break
        count = {}
        for i in unused:
            for k in (inc[i] & bvars) - known:
                count[k] = count.get(k, 0) + 1
        k = max(sorted(count), key=lambda v: count[v])
        tears.append(k)
        known.add(k)
    if len(unused) != len(tears) or 2 * len(tears) > len(bvars):
        return None
    return explicit, tears, unused


def causalize(res: list, z: list, params: set, *, tearing: bool = False, values: dict | None = None) -> Causalization:
    """Find explicit solutions of ``res = 0`` for the unknowns ``z`` (lists of scalar SX).

    ``params`` holds the names of symbols whose values are constant during a run
    (parameters); coefficients may depend on them only. ``tearing``: algebraic loops are torn
    (``_tear``): their explicitly solvable unknowns are eliminated as well, and only the tear
    variables and the loop's residual equations stay implicit; a tear step divides only by
    coefficients that are nonzero at the parameter ``values`` (name -> value).
    """
    zname = {s.name(): k for k, s in enumerate(z)}
    inc = [{zname[s.name()] for s in ca.symvar(e) if s.name() in zname} for e in res]
    eq_of_var, var_of_eq = max_matching(inc, len(z))
    if any(e < 0 for e in eq_of_var) or any(v < 0 for v in var_of_eq):
        return Causalization([], list(range(len(z))), list(range(len(res))))
    # eq i depends on eq j if eq i uses the unknown matched to eq j
    succ = [[eq_of_var[v] for v in inc[i] if eq_of_var[v] != i] for i in range(len(res))]
    blocks = _tarjan(len(res), succ)          # dependencies first
    solved: dict[int, ca.SX] = {}              # z index -> expression
    explicit, rem_z, rem_eq = [], [], []
    for block in blocks:
        if len(block) == 1:
            i = block[0]
            k = var_of_eq[i]
            expr = _solvable(_substituted(res[i], zname, solved), z[k], params)
            if expr is not None:
                solved[k] = expr
                explicit.append((k, expr))
                continue
        if tearing and len(block) > 1:
            torn = _tear(block, var_of_eq, inc, res, z, zname, solved, params, values or {})
            if torn is not None:
                expl, tears, rest = torn
                for k, expr in expl:
                    solved[k] = expr
                    explicit.append((k, expr))
                rem_eq.extend(rest)
                rem_z.extend(tears)
                continue
        for i in block:
            rem_eq.append(i)
            rem_z.append(var_of_eq[i])
    return Causalization(explicit, rem_z, rem_eq)
