"""Structural analysis: incidence, matching, balance diagnostics, Pantelides.

All algorithms work on integer incidence sets, never on numbers, and are
iterative (no recursion), so they scale to thousands of equations.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca

from .errors import StructuralError


def incidence(exprs, index: dict) -> list[set]:
    """For each expression, the set of indices (per ``index[name]``) of the symbols it contains."""
    out = []
    for e in exprs:
        out.append({index[s.name()] for s in ca.symvar(e) if s.name() in index})
    return out


def max_matching(inc: list[set], n_vars: int, allowed=None):
    """Maximum bipartite matching equations -> variables (augmenting paths, iterative DFS).

    Returns ``(eq_of_var, var_of_eq)`` with -1 for unmatched entries.
    """
    eq_of_var = [-1] * n_vars
    var_of_eq = [-1] * len(inc)
    adj = [sorted(j for j in s if allowed is None or allowed(j)) for s in inc]
    # cheap start: equations with few candidates first, each taking its least connected free unknown
    deg = [0] * n_vars
    for js in adj:
        for j in js:
            deg[j] += 1
    for i in sorted(range(len(adj)), key=lambda k: len(adj[k])):
        best = -1
        for j in adj[i]:
            if eq_of_var[j] < 0 and (best < 0 or deg[j] < deg[best]):
                best = j
        if best >= 0:
            eq_of_var[best] = i
            var_of_eq[i] = best
    for i in range(len(inc)):
        if var_of_eq[i] >= 0:
            continue
        augment(i, adj, eq_of_var, var_of_eq)
    return eq_of_var, var_of_eq


def augment(i0, adj, eq_of_var, var_of_eq, visited_v=None, visited_e=None, skip=None) -> bool:
    """Find an augmenting path from equation ``i0``; update the matching if one exists.

    ``skip(j)`` excludes variables (Pantelides: those that are not highest derivatives).
    """
    visited_v = set() if visited_v is None else visited_v
    if visited_e is not None:
        visited_e.add(i0)
    stack = [(i0, iter(adj[i0]))]
    path = []   # (eq, var) pairs along the current DFS path
    while stack:
        i, it = stack[-1]
        advanced = False
        for j in it:
            if j in visited_v or (skip is not None and skip(j)):
                continue
            visited_v.add(j)
            if eq_of_var[j] < 0:
                for (pi, pj) in path + [(i, j)]:
                    eq_of_var[pj] = pi
                    var_of_eq[pi] = pj
                return True
            nxt = eq_of_var[j]
            if visited_e is not None:
                visited_e.add(nxt)
            path.append((i, j))
            stack.append((nxt, iter(adj[nxt])))
            advanced = True
            break
        if not advanced:
            stack.pop()
            if path:
                path.pop()
    return False


def check_balance(eq_labels: list[str], var_labels: list[str], inc: list[set]):
    """Raise :class:`StructuralError` if the system is not square and structurally regular.

    ``inc`` uses lumped incidence (a variable and its derivatives count as one).
    """
    n_e, n_v = len(eq_labels), len(var_labels)
    eq_of_var, var_of_eq = max_matching(inc, n_v)
    un_e = [i for i in range(n_e) if var_of_eq[i] < 0]
    un_v = [j for j in range(n_v) if eq_of_var[j] < 0]
    if not un_e and not un_v:
        return eq_of_var, var_of_eq
    lines = [f"the model has {n_e} equations and {n_v} unknowns"]
    if n_e < n_v or (un_v and not un_e):
        lines[0] += " (under-determined)" if n_e < n_v else " (structurally singular)"
    elif n_e > n_v or un_e:
        lines[0] += " (over-determined)" if n_e > n_v else " (structurally singular)"
    # Dulmage-Mendelsohn: everything reachable by alternating paths from the unmatched nodes
    over = set(un_e)
    stack = list(un_e)
    while stack:
        i = stack.pop()
        for j in inc[i]:
            e = eq_of_var[j]
            if e >= 0 and e not in over:
                over.add(e)
                stack.append(e)
    var_eqs = {}
    for i, js in enumerate(inc):
        for j in js:
            var_eqs.setdefault(j, []).append(i)
    under = set(un_v)
    stack = list(un_v)
    while stack:
        j = stack.pop()
        for i in var_eqs.get(j, []):
            k = var_of_eq[i]
            if k >= 0 and k not in under:
                under.add(k)
                stack.append(k)
    if un_v:
        names = [var_labels[j] for j in sorted(under, key=lambda j: (j not in un_v, j))]
        lines.append(f"{len(un_v)} more unknown(s) than equations among: " +
                     ", ".join(names[:20]) + (" ..." if len(names) > 20 else ""))
    if un_e:
        names = [eq_labels[i] for i in sorted(over, key=lambda i: (i not in un_e, i))]
        lines.append(f"{len(un_e)} equation(s) too many (redundant or conflicting) among: " +
                     "; ".join(names[:20]) + (" ..." if len(names) > 20 else ""))
    if un_v:
        lines.append("hint: a port may be unconnected, an input unset, or a mass/inertia missing")
    raise StructuralError("\n  ".join(lines))


@dataclass
class PantelidesResult:
    """Pantelides output. Variables and equations are appended to the input lists."""

    var_deriv: list        # var index -> index of its derivative variable, or -1
    eq_deriv: list         # eq index -> index of its differentiated equation, or -1
    eq_parent: list        # eq index -> index of the equation it is the derivative of, or -1
    assign: list           # var index -> matched equation (highest derivatives only)
    n_differentiations: int


def pantelides(n_eq0: int, inc: list, var_deriv: list, differentiate_eq, new_var_deriv,
               eq_label=str, max_rounds: int = 1000) -> PantelidesResult:
    """Pantelides' algorithm (1988) on equations ``0..n_eq0-1``.

    ``inc[i]`` is the set of unknowns (all derivative levels) in equation i and
    ``var_deriv[j]`` the index of the derivative of unknown j (-1 if none).
    ``new_var_deriv(j)`` appends the derivative of unknown j (to ``var_deriv``
    too); ``differentiate_eq(i)`` appends the time derivative of equation i to
    ``inc``. Both lists grow in place.
    """
    eq_deriv = [-1] * len(inc)
    eq_parent = [-1] * len(inc)
    eq_of_var = [-1] * len(var_deriv)
    var_of_eq = [-1] * len(inc)
    skip = lambda j: var_deriv[j] >= 0   # noqa: E731 - only highest derivatives are unknowns
    for k in range(n_eq0):
        i = k
        rounds = 0
        while True:
            rounds += 1
            if rounds > max_rounds:
                raise StructuralError(f"index reduction does not terminate at equation {eq_label(k)}: "
                                      f"the model is structurally singular")
            vis_v, vis_e = set(), set()
            if augment(i, inc, eq_of_var, var_of_eq, vis_v, vis_e, skip):
                break
            if not inc[i]:
                raise StructuralError(f"equation {eq_label(k)} contains no unknown")
            for j in sorted(vis_v):
                new_var_deriv(j)
                eq_of_var.append(-1)
            for ell in sorted(vis_e):
                differentiate_eq(ell)
                eq_deriv[ell] = len(inc) - 1
                eq_deriv.append(-1)
                eq_parent.append(ell)
                var_of_eq.append(-1)
            for j in sorted(vis_v):
                e = eq_deriv[eq_of_var[j]]
                eq_of_var[var_deriv[j]] = e
                var_of_eq[e] = var_deriv[j]
            i = eq_deriv[i]
    return PantelidesResult(var_deriv, eq_deriv, eq_parent, eq_of_var,
                            sum(1 for p in eq_parent if p >= 0))
