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


def causalize(res: list, z: list, params: set) -> Causalization:
    """Find explicit solutions of ``res = 0`` for the unknowns ``z`` (lists of scalar SX).

    ``params`` holds the names of symbols whose values are constant during a run
    (parameters); coefficients may depend on them only.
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
            e = res[i]
            deps = [s for s in ca.symvar(e) if s.name() in zname and zname[s.name()] in solved]
            if deps:
                e = ca.substitute(e, ca.vertcat(*deps), ca.vertcat(*[solved[zname[s.name()]] for s in deps]))
            a = ca.jacobian(e, z[k])
            if all(s.name() in params for s in ca.symvar(a)) and not ca.depends_on(a, z[k]) and \
                    not (a.is_constant() and float(ca.DM(a)) == 0.0):
                expr = z[k] - e / a
                expr = ca.substitute(expr, z[k], ca.SX(0.0))
                solved[k] = expr
                explicit.append((k, expr))
                continue
        for i in block:
            rem_eq.append(i)
            rem_z.append(var_of_eq[i])
    return Causalization(explicit, rem_z, rem_eq)
