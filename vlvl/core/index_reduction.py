"""Index reduction: derivative aliases, Pantelides, dummy derivatives.

Input: the continuous equations after alias elimination. Output: a
:class:`ReducedDAE` holding every unknown at every derivative level, the
original and differentiated equations, and (after :func:`select_dummies`) the
partition into differential states and algebraic unknowns of an index-1 DAE.
The original constraints stay in the system, so they hold to solver tolerance
without drift (Mattsson-Söderlind dummy derivatives). The selection of dummy
derivatives is numerical (pivoted QR of the constraint Jacobians at the
initial point) and is re-checked by the simulator during integration.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg
import casadi as ca

from .errors import StructuralError
from .flat import FlatEq
from .structure import check_balance, incidence, pantelides


@dataclass
class Unknown:
    """One unknown of the reduced system: variable ``base`` differentiated ``level`` times."""

    name: str
    base: str
    level: int
    sym: ca.SX
    start: float | None = None
    fixed: bool = False
    nominal: float | None = None
    component: str = ""
    aliases: list = field(default_factory=list)   # user-visible names equal to this unknown


def der_name(base: str, level: int) -> str:
    name = base
    for _ in range(level):
        name = f"der({name})"
    return name


@dataclass
class ReducedDAE:
    """Equations and unknowns after Pantelides; partition after dummy derivative selection."""

    unknowns: list[Unknown]
    equations: list[FlatEq]
    var_deriv: list[int]
    var_parent: list[int]
    eq_deriv: list[int]
    eq_parent: list[int]
    inc: list[set]
    dummies: frozenset = frozenset()
    warnings: list = field(default_factory=list)

    @property
    def n_differentiated(self) -> int:
        return sum(1 for p in self.eq_parent if p >= 0)

    @property
    def index_reduced(self) -> bool:
        return self.n_differentiated > 0

    def states(self, dummies=None) -> list[int]:
        d = self.dummies if dummies is None else dummies
        return [j for j, k in enumerate(self.var_deriv) if k >= 0 and k not in d]

    def algebraics(self, dummies=None) -> list[int]:
        st = set(self.states(dummies))
        return [j for j in range(len(self.unknowns)) if j not in st]

    def dd_levels(self):
        """Dummy-derivative stages: list of (equation indices H_i, candidate unknowns z_i)."""
        H = [i for i in range(len(self.equations)) if self.eq_deriv[i] < 0 and self.eq_parent[i] >= 0]
        return H


def build_levels(flat, t: ca.SX, input_slopes: dict) -> tuple[list[Unknown], dict]:
    """Unknowns from the FlatDAE's continuous variables and their derivative symbols."""
    unknowns = []
    index = {}
    for v in flat.variables:
        if v.kind != "continuous":
            continue
        lv = flat.levels.get(v.name, [v.sym])
        for level, sym in enumerate(lv):
            info = flat.level_info.get((v.name, level), {})
            aliases = list(info.get("aliases", []))
            same = info.get("same", [])
            prefix = v.name.rsplit(".", 1)[0] if "." in v.name else ""
            own = [a for a in same if (a.rsplit(".", 1)[0] if "." in a else "") == prefix]
            display = (own or same or [der_name(v.name, level)])[0] if level > 0 else v.name
            u = Unknown(display, v.name, level, sym,
                        start=v.start if level == 0 else info.get("start"),
                        fixed=v.fixed if level == 0 else info.get("fixed", False),
                        nominal=v.nominal if level == 0 else info.get("nominal"),
                        component=v.component, aliases=aliases)
            index[sym.name()] = len(unknowns)
            unknowns.append(u)
    return unknowns, index


def reduce_index(flat, t: ca.SX, input_syms: dict) -> ReducedDAE:
    """Run the structural check and Pantelides on ``flat`` (after alias elimination).

    ``input_syms`` maps input symbol names to their time-derivative expression.
    """
    unknowns, index = build_levels(flat, t, input_syms)
    eqs = list(flat.equations)
    # lumped balance check first: gives the clearest message for modelling errors
    bases = {}
    for j, u in enumerate(unknowns):
        bases.setdefault(u.base, len(bases))
    lumped = [{bases[unknowns[j].base] for j in s} for s in incidence([e.res for e in eqs], index)]
    base_names = list(bases)
    comp_of = {u.base: u.component for u in unknowns}
    check_balance([e.label() for e in eqs],
                  [f"{b} ({comp_of[b] or 'root'})" for b in base_names], lumped)

    inc = incidence([e.res for e in eqs], index)
    var_deriv = [-1] * len(unknowns)
    var_parent = [-1] * len(unknowns)
    for j, u in enumerate(unknowns):
        if j + 1 < len(unknowns) and unknowns[j + 1].base == u.base and unknowns[j + 1].level == u.level + 1:
            var_deriv[j] = j + 1
            var_parent[j + 1] = j

    def new_var_deriv(j):
        u = unknowns[j]
        sym = ca.SX.sym(der_name(u.base, u.level + 1))
        unknowns.append(Unknown(sym.name(), u.base, u.level + 1, sym, component=u.component))
        index[sym.name()] = len(unknowns) - 1
        var_deriv[j] = len(unknowns) - 1
        var_deriv.append(-1)
        var_parent.append(j)

    def differentiate_eq(i):
        e = eqs[i]
        syms = ca.symvar(e.res)
        vs, ds = [], []
        for s in syms:
            n = s.name()
            if n in index:
                k = var_deriv[index[n]]
                if k < 0:
                    raise StructuralError(f"internal: {n} has no derivative while differentiating {e.label()}")
                vs.append(s)
                ds.append(unknowns[k].sym)
            elif n == t.name():
                vs.append(s)
                ds.append(ca.SX(1.0))
            elif n in input_syms:
                vs.append(s)
                ds.append(input_syms[n])
        d = ca.jtimes(e.res, ca.vertcat(*vs), ca.vertcat(*ds)) if vs else ca.SX(0.0)
        eqs.append(FlatEq(d, e.component, f"d/dt[{e.description or e.res}]", "differentiated"))
        inc.append({index[s.name()] for s in ca.symvar(d) if s.name() in index})

    n0 = len(eqs)
    res = pantelides(n0, inc, var_deriv, differentiate_eq, new_var_deriv, eq_label=lambda k: eqs[k].label())
    return ReducedDAE(unknowns, eqs, var_deriv, var_parent, res.eq_deriv, res.eq_parent, inc)


def select_dummies(red: ReducedDAE, jac_at_point) -> frozenset:
    """Mattsson-Söderlind dummy derivative selection.

    ``jac_at_point(rows, cols) -> ndarray`` returns the numerical Jacobian of the
    given equations with respect to the given unknowns at the initial point.
    Among candidates, the best-conditioned square block is chosen by QR with
    column pivoting, scaled by the unknowns' nominal values.
    """
    H = [i for i in range(len(red.equations)) if red.eq_deriv[i] < 0 and red.eq_parent[i] >= 0]
    if not H:
        return frozenset()
    z = sorted({j for i in H for j in red.inc[i] if red.var_deriv[j] < 0})
    dummies: set[int] = set()
    while H:
        if len(z) < len(H):
            raise StructuralError("dummy derivative selection failed: fewer candidates than constraints in "
                                  + "; ".join(red.equations[i].label() for i in H))
        G = np.atleast_2d(jac_at_point(H, z))
        scale = np.array([red.unknowns[j].nominal or 1.0 for j in z])
        Gs = G * scale[None, :]
        if len(H) == len(z):
            chosen = list(range(len(z)))
            rank_ok = abs(np.linalg.det(Gs)) > 0 if Gs.size else True
        else:
            _, R, piv = scipy.linalg.qr(Gs, pivoting=True, mode="economic")
            chosen = sorted(piv[:len(H)])
            d = np.abs(np.diag(R))[:len(H)]
            rank_ok = d.size == 0 or d[-1] > 1e-10 * max(1.0, d[0])
        if not rank_ok:
            raise StructuralError(
                "the constraint Jacobian is singular at the initial point (no valid state selection): "
                + "; ".join(red.equations[i].label() for i in H))
        M = [z[c] for c in chosen]
        dummies.update(M)
        H = [red.eq_parent[i] for i in H if red.eq_parent[red.eq_parent[i]] >= 0]
        z = [red.var_parent[j] for j in M]
    return frozenset(dummies)


def selection_has_choice(red: ReducedDAE, dummies: frozenset) -> bool:
    """True if some dummy-derivative stage had more candidates than constraints (so a choice to monitor)."""
    H = [i for i in range(len(red.equations)) if red.eq_deriv[i] < 0 and red.eq_parent[i] >= 0]
    z = sorted({j for i in H for j in red.inc[i] if red.var_deriv[j] < 0})
    while H:
        if len(z) > len(H):
            return True
        M = [j for j in z if j in dummies]
        H = [red.eq_parent[i] for i in H if red.eq_parent[red.eq_parent[i]] >= 0]
        z = [red.var_parent[j] for j in M]
    return False


def selection_stages(red: ReducedDAE, dummies: frozenset) -> list:
    """The ``(H, z)`` blocks (constraint equations, candidate unknowns) that
    :func:`selection_quality` reads for this selection, in its order (they depend on the selection
    only, not on the point)."""
    H = [i for i in range(len(red.equations)) if red.eq_deriv[i] < 0 and red.eq_parent[i] >= 0]
    z = sorted({j for i in H for j in red.inc[i] if red.var_deriv[j] < 0})
    out = []
    while H:
        out.append((H, z))
        M = [j for j in z if j in dummies]
        if len(M) != len(H):
            break
        H = [red.eq_parent[i] for i in H if red.eq_parent[red.eq_parent[i]] >= 0]
        z = [red.var_parent[j] for j in M]
    return out


def selection_quality(red: ReducedDAE, dummies: frozenset, jac_at_point, stages=None) -> float:
    """Ratio (<= 1) of the chosen blocks' conditioning to the best available; small means re-select.

    ``jac_at_point(H, z)`` gives the Jacobian block of the equations ``H`` with respect to the
    unknowns ``z`` at the point; ``stages`` are :func:`selection_stages` of this selection (computed
    here when not given: a caller judging many points passes them once)."""
    stages = selection_stages(red, dummies) if stages is None else stages
    worst = 1.0
    for H, z in stages:
        cols = [c for c, j in enumerate(z) if j in dummies]
        if len(cols) != len(H):
            return 0.0
        if len(z) > len(H):
            G = np.atleast_2d(jac_at_point(H, z))
            scale = np.array([red.unknowns[j].nominal or 1.0 for j in z])
            Gs = G * scale[None, :]
            R, _ = scipy.linalg.qr(Gs, pivoting=True, mode="r", check_finite=False)
            best = np.abs(np.prod(np.diag(R)[:len(H)]))
            sub = Gs[:, cols]
            have = abs(np.linalg.det(sub)) if sub.shape[0] == sub.shape[1] else 0.0
            if best > 0:
                worst = min(worst, have / best)
    return worst
