"""Alias and trivial-equation elimination.

Connections write many equations of the forms ``a = b``, ``a = -b`` and
``a = <parameter expression>``. They are removed here: every alias class keeps
one representative (preferring inputs, differentiated variables, fixed start
values, then shorter names) and the other members become expressions of it.
Start attributes are merged; conflicting fixed starts raise
:class:`~vlvl.core.errors.InitializationError` naming both variables.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from .errors import InitializationError


@dataclass
class AliasResult:
    """Substitutions found: eliminated variable name -> SX expression of kept symbols."""

    substitutions: dict = field(default_factory=dict)
    removed_equations: int = 0


#: The offset of most aliases; compared by identity (``is _ZERO``: no SX arithmetic on it).
_ZERO = ca.SX(0.0)


def _classify(res: ca.SX, var_syms: dict, param_names: set):
    """Return ('alias', a, b, sign, offset) for a = sign*b + offset, ('bind', a, expr) for a = expr(params).

    ``offset`` and ``expr`` depend on parameters only; ``sign`` is +-1.
    """
    if res.is_op(ca.OP_SUB) or res.is_op(ca.OP_ADD):
        a, b = res.dep(0), res.dep(1)
        if a.is_symbolic() and b.is_symbolic() and a.name() in var_syms and b.name() in var_syms \
                and a.name() != b.name():
            # a - b or a + b, most connection equations: no Jacobian needed
            return ("alias", a.name(), b.name(), 1.0 if res.is_op(ca.OP_SUB) else -1.0, _ZERO)
    syms = ca.symvar(res)
    vs = [s for s in syms if s.name() in var_syms]
    others = [s for s in syms if s.name() not in var_syms]
    if any(s.name() not in param_names for s in others) or not vs or len(vs) > 2:
        return None
    v = ca.vertcat(*vs)
    jac = ca.jacobian(res, v)
    if not jac.is_constant():
        return None
    j = [float(x) for x in ca.DM(jac).full().ravel()]
    if j[0] == 0 or (len(vs) == 2 and abs(j[0]) != abs(j[1])):
        return None
    rest = ca.substitute(res, v, ca.DM.zeros(len(vs)))
    offset = ca.simplify(-rest / j[0])
    if len(vs) == 2:
        return ("alias", vs[0].name(), vs[1].name(), -j[1] / j[0], offset)
    return ("bind", vs[0].name(), offset)


def eliminate_aliases(flat, keep_names: set, known: set | None = None) -> AliasResult:
    """Remove alias and parameter-binding equations from ``flat`` in place.

    Alias relations are affine, ``a = +-b + offset(parameters)``, as written by
    connections and rigid offsets. ``keep_names`` must stay symbols.
    """
    result = AliasResult()
    param_names = {p.name for p in flat.parameters}
    # known signals (input coefficients, time) may define a variable that is never differentiated
    known = set(known or ())
    pvals = (ca.vertcat(*[p.sym for p in flat.parameters]), ca.DM([p.value for p in flat.parameters])) \
        if flat.parameters else None

    def numeric(expr):
        if expr.is_constant():
            return float(ca.DM(expr))
        e = ca.substitute(expr, pvals[0], pvals[1]) if pvals is not None else expr
        try:
            return float(ca.DM(ca.evalf(e)))
        except Exception:  # noqa: BLE001
            return 0.0

    zero = _ZERO
    while True:
        var_syms = {v.name: v.sym for v in flat.variables if v.kind == "continuous"}
        vmap = {v.name: v for v in flat.variables}
        parent: dict[str, tuple] = {}     # n -> (p, s, o): n = s*p + o

        def find(n):
            """Root of n's class with n = sign * root + off (zero offsets cost no SX arithmetic)."""
            sign, off = 1.0, zero
            while n in parent:
                p, s_, o = parent[n]
                if o is not zero:
                    off = sign * o + off
                sign *= s_
                n = p
            return n, sign, off

        def rank(n):
            v = vmap[n]
            return (n not in keep_names, n not in flat.der, not v.fixed, v.start is None,
                    n.count("."), len(n), n)

        binds: dict[str, ca.SX] = {}
        keep_eqs = []
        bind_cands = []
        changed = False
        for eq in flat.equations:
            if eq.origin == "loop":
                keep_eqs.append(eq)      # loop constraints are kept as written (core.loops)
                continue
            names = frozenset(x.name() for x in ca.symvar(eq.res))
            if getattr(eq, "_not_alias", None) == names:
                keep_eqs.append(eq)      # unchanged since it was last found not to be an alias
                continue
            c = _classify(eq.res, var_syms, param_names)
            if c is None and known and names & known:
                c = _classify(eq.res, var_syms, param_names | known)
                if c is not None and c[0] != "bind":
                    c = None     # time-varying offsets would break der(); keep as an equation
                elif c is not None:
                    c = c + (True,)    # time-varying binding: only if nothing in its class is differentiated
            if c is None:
                eq._not_alias = names
                keep_eqs.append(eq)
            elif c[0] == "alias":
                _, a, b, sign, off = c
                ra, sa, oa = find(a)
                rb, sb, ob = find(b)
                if ra == rb:
                    keep_eqs.append(eq)   # loop of aliases: left for the structural check
                    continue
                # sa*ra + oa = sign*(sb*rb + ob) + off  ->  ra = k*rb + q
                k = sign * sb / sa
                q = zero if ob is zero and oa is zero and off.is_zero() else (sign * ob + off - oa) / sa
                if rank(ra) <= rank(rb):
                    parent[rb] = (ra, 1.0 / k, zero if q is zero else -q / k)
                else:
                    parent[ra] = (rb, k, q)
                changed = True
            else:
                bind_cands.append((eq, c))
        for eq, cand in bind_cands:
            _, a, expr = cand[:3]
            ra, sa, oa = find(a)
            if ra in binds or ra in keep_names:
                keep_eqs.append(eq)
                continue
            if len(cand) > 3 and any(n in flat.der for n in [ra] + [m for m in parent if find(m)[0] == ra]):
                keep_eqs.append(eq)
                continue
            binds[ra] = (expr - oa) / sa
            changed = True
        if not changed:
            break
        members = {}
        for n in list(parent):
            r, s_, o = find(n)
            members.setdefault(r, []).append((n, s_, o))
        for r, lst in members.items():
            for n, s_, o in lst:
                if vmap[n].start is not None:
                    _merge_start(vmap[r], vmap[n], s_, numeric(o))
        subs_from, subs_to = [], []
        for r, lst in members.items():
            target = binds.get(r, var_syms[r])
            for n, s_, o in lst:
                subs_from.append(var_syms[n])
                subs_to.append(s_ * target + o)
        for r, expr in binds.items():
            subs_from.append(var_syms[r])
            subs_to.append(expr)
        der_from, der_to = [], []
        for r, lst in members.items():
            for n, s_, _ in lst:
                if n in flat.der:
                    if r in binds:
                        der_to.append(ca.SX(0.0))
                    else:
                        if r not in flat.der:
                            flat.der[r] = ca.SX.sym(f"der({r})")
                        der_to.append(s_ * flat.der[r])
                    der_from.append(flat.der.pop(n))
        for r in binds:
            if r in flat.der:
                der_from.append(flat.der.pop(r))
                der_to.append(ca.SX(0.0))
        src = ca.vertcat(*(subs_from + der_from))
        dst = ca.vertcat(*(subs_to + der_to))
        result.removed_equations += len(flat.equations) - len(keep_eqs)
        flat.equations = keep_eqs
        apply_substitution(flat, src, dst)
        if result.substitutions:
            names = list(result.substitutions)
            vals = ca.substitute([result.substitutions[n] for n in names], [src], [dst])
            result.substitutions = dict(zip(names, vals))
        for k in range(src.numel()):
            result.substitutions[src[k].name()] = dst[k]
        removed = set(result.substitutions)
        flat.variables = [v for v in flat.variables if v.name not in removed]
    return result


def _merge_start(rep, alias, sign, offset=0.0):
    if alias.start is None:
        return
    val = (alias.start - offset) / sign
    if alias.fixed and rep.fixed and rep.start is not None and abs(rep.start - val) > 1e-12 * (1 + abs(val)):
        raise InitializationError(
            f"conflicting fixed start values for aliased variables {rep.name} (start={rep.start:g}) "
            f"and {alias.name} (start={alias.start:g}, {'equal' if sign > 0 else 'opposite'}); "
            f"fix only one of them")
    if alias.fixed and not rep.fixed:
        rep.start, rep.fixed = val, True
    elif rep.start is None or (rep.start == 0.0 and not rep.fixed and val != 0.0):
        rep.start = val
    if rep.nominal is None and alias.nominal is not None:
        rep.nominal = alias.nominal


def apply_substitution(flat, src: ca.SX, dst: ca.SX):
    """Substitute ``src -> dst`` in every expression held by a FlatDAE-like object."""
    if src.numel() == 0:
        return

    def sub(exprs):
        if not exprs:
            return exprs
        return ca.substitute(exprs, [src], [dst])

    res = sub([e.res for e in flat.equations])
    for e, r in zip(flat.equations, res):
        e.res = r
    res = sub([e.res for e in flat.initial_equations])
    for e, r in zip(flat.initial_equations, res):
        e.res = r
    res = sub([d.expr for d in flat.discrete_equations])
    for d, r in zip(flat.discrete_equations, res):
        d.expr = r
    for w in flat.whens:
        w.condition = sub([w.condition])[0]
        exprs = sub([a[2] for a in w.actions])
        w.actions = [(k, n, e) for (k, n, _), e in zip(w.actions, exprs)]
    rels = getattr(flat, "relations", None)
    if rels:
        ind = sub([r.indicator for r in rels])
        for r, g in zip(rels, ind):
            r.indicator = g


def eliminate_derivative_aliases(flat, result: AliasResult, keep_names: set):
    """Replace variables defined as derivatives (``v = der(s)``) by derivative levels of ``s``.

    Afterwards ``flat.levels[base]`` lists the symbols of ``base`` and its derivatives and
    ``flat.level_info[(base, level)]`` carries start attributes and the eliminated names.
    """
    flat.levels = {v.name: [v.sym] + ([flat.der[v.name]] if v.name in flat.der else [])
                   for v in flat.variables if v.kind == "continuous"}
    flat.level_info = {}
    while True:
        vmap = {v.name: v for v in flat.variables if v.kind == "continuous"}
        der_of = {}
        for base, lv in flat.levels.items():
            for level, sym in enumerate(lv[1:], start=1):
                der_of[sym.name()] = (base, level)
        eliminated = {}
        used_bases = set()
        for k, eq in enumerate(flat.equations):
            syms = ca.symvar(eq.res)
            if len(syms) != 2:
                continue
            vs = [s for s in syms if s.name() in vmap and s.name() not in keep_names]
            ds = [s for s in syms if s.name() in der_of]
            if len(vs) != 1 or len(ds) != 1:
                continue
            v, d = vs[0], ds[0]
            base, level = der_of[d.name()]
            if base == v.name() or v.name() in eliminated or base in eliminated or v.name() in used_bases:
                continue
            pair = ca.vertcat(v, d)
            jac = ca.jacobian(eq.res, pair)
            if not jac.is_constant():
                continue
            j = [float(ca.DM(jac[0, i])) for i in range(2)]
            if j[0] == 0 or abs(j[0]) != abs(j[1]):
                continue
            rest = ca.substitute(eq.res, pair, ca.DM.zeros(2))
            if not (rest.is_constant() and float(ca.DM(rest)) == 0.0):
                continue
            eliminated[v.name()] = (base, level, -j[1] / j[0], k)
            used_bases.add(base)
        if not eliminated:
            break
        src, dst = [], []
        drop = set()
        for vname, (base, level, sign, k) in eliminated.items():
            drop.add(k)
            v = vmap[vname]
            vlev = flat.levels.pop(vname)
            blev = flat.levels[base]
            for m, sym in enumerate(vlev):
                tgt_level = level + m
                while len(blev) <= tgt_level:
                    blev.append(ca.SX.sym(f"der({blev[-1].name()})"))
                src.append(sym)
                dst.append(sign * blev[tgt_level])
                info = flat.level_info.setdefault((base, tgt_level), {"aliases": [], "same": []})
                info["aliases"].append("der(" * m + vname + ")" * m)
                if sign > 0 and m == 0:
                    info.setdefault("same", []).append(vname)
                old = flat.level_info.pop((vname, m), None)
                if old:
                    info["aliases"].extend(old.get("aliases", []))
                if m == 0 and v.start is not None:
                    if v.fixed or "start" not in info:
                        if info.get("fixed") and v.fixed and abs(info["start"] - sign * v.start) > 1e-12:
                            raise InitializationError(
                                f"conflicting fixed start values for {vname} and another alias of "
                                f"{'der(' * tgt_level}{base}{')' * tgt_level}")
                        info["start"] = sign * v.start
                        info["fixed"] = info.get("fixed", False) or v.fixed
                    if v.nominal is not None:
                        info.setdefault("nominal", v.nominal)
                elif old and "start" in old and "start" not in info:
                    info["start"] = sign * old["start"]
                    info["fixed"] = old.get("fixed", False)
        flat.equations = [e for k, e in enumerate(flat.equations) if k not in drop]
        result.removed_equations += len(drop)
        S, D = ca.vertcat(*src), ca.vertcat(*dst)
        apply_substitution(flat, S, D)
        if result.substitutions:
            names = list(result.substitutions)
            vals = ca.substitute([result.substitutions[n] for n in names], [S], [D])
            result.substitutions = dict(zip(names, vals))
        for k in range(S.numel()):
            result.substitutions[S[k].name()] = D[k]
        flat.variables = [v for v in flat.variables if v.name not in eliminated]
    return result


def expose_linear_constraints(flat, known: set | None = None, tol: float = 1e-10) -> int:
    """Make constraints on differentiated variables that hide in linear equations explicit.

    A combination of linear equations with constant coefficients can eliminate every algebraic
    unknown and leave a relation among differentiated variables only; the structural analysis
    cannot see it (each equation alone still contains algebraic unknowns), so such a variable
    would stay a state although it is constrained. Example: a three-phase machine with its star
    point left open has ``i0 = (i1 + i2 + i3)/3`` and, from the star connection, ``i1 + i2 + i3 = 0``,
    while ``i0`` is differentiated (``v0 = L0 der(i0)``): together they say ``i0 = 0``.

    Gaussian elimination over the algebraic unknowns of the linear equations (those whose
    coefficients are numbers and which contain no derivative symbol) finds these combinations;
    each one replaces the equation it was formed from (an invertible row operation, so the
    system is unchanged), with the algebraic terms dropped exactly. The index reduction then
    differentiates the exposed constraint like any other. Returns the number of constraints exposed.
    """
    import numpy as np

    known = set(known or ())
    levels = getattr(flat, "levels", {}) or {}
    bases = {v.name for v in flat.variables if v.kind == "continuous"}
    diffd = {n for n, lv in levels.items() if len(lv) > 1}
    der_syms = {s.name() for lv in levels.values() for s in lv[1:]}
    allowed = bases | {p.name for p in flat.parameters} | known
    cands = []
    for k, eq in enumerate(flat.equations):
        syms = ca.symvar(eq.res)
        if not syms or len(syms) > 64:
            continue
        names = [s.name() for s in syms]
        if any(n in der_syms or n not in allowed for n in names):
            continue
        vs = [s for s in syms if s.name() in bases]
        if not vs:
            continue
        jac = ca.jacobian(eq.res, ca.vertcat(*vs))
        if not jac.is_constant():
            continue
        cands.append((k, vs, np.array(ca.DM(jac)).ravel()))
    if len(cands) < 2 or not any(s.name() in diffd for _, vs, _ in cands for s in vs):
        return 0
    col_of, syms_of = {}, {}
    for _, vs, _ in cands:
        for s in vs:
            if s.name() not in col_of:
                col_of[s.name()] = len(col_of)
                syms_of[s.name()] = s
    names = list(col_of)
    alg_cols = [col_of[n] for n in names if n not in diffd]
    dif_cols = [col_of[n] for n in names if n in diffd]
    A = np.zeros((len(cands), len(names)))
    for r, (_, vs, coef) in enumerate(cands):
        for s, c in zip(vs, coef):
            A[r, col_of[s.name()]] = c
    scale = np.max(np.abs(A), axis=1)
    T = np.eye(len(cands))
    free = np.ones(len(cands), dtype=bool)
    for c in alg_cols:
        rows = np.flatnonzero(free & (np.abs(A[:, c]) > tol * scale))
        if not rows.size:
            continue
        p = rows[np.argmax(np.abs(A[rows, c]))]
        free[p] = False
        others = np.flatnonzero(np.abs(A[:, c]) > 0)
        others = others[others != p]
        f = A[others, c] / A[p, c]
        A[others] -= f[:, None] * A[p]
        T[others] -= f[:, None] * T[p]
        A[others, c] = 0.0
    exposed = 0
    for r in np.flatnonzero(free):
        if np.any(np.abs(A[r, alg_cols]) > tol * scale[r]) if alg_cols else False:
            continue
        dif = [(names[c], A[r, c]) for c in dif_cols if abs(A[r, c]) > tol * scale[r]]
        if not dif:
            continue        # a redundant equation: left to the structural check
        zero = {s.name(): 0.0 for _, vs, _ in cands for s in vs}
        offset = ca.SX(0.0)
        for i in np.flatnonzero(np.abs(T[r]) > 0):
            k, vs, _ = cands[i]
            offset = offset + T[r, i] * ca.substitute(flat.equations[k].res, ca.vertcat(*vs),
                                                      ca.DM([zero[s.name()] for s in vs]))
        res = offset
        for n, c in dif:
            res = res + c * syms_of[n]
        k = cands[r][0]
        old = flat.equations[k]
        flat.equations[k] = type(old)(res, old.component,
                                      f"linear constraint on {', '.join(n for n, _ in dif)} "
                                      f"(combination of linear equations, replaces: {old.label()})",
                                      old.origin)
        exposed += 1
    return exposed
