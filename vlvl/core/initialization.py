"""Consistent initialization of the index-reduced DAE.

Unknowns: every variable at every derivative level. Equations: the original
and differentiated equations, the initial equations, and the fixed start
values. Free degrees of freedom are resolved by a weighted minimum-norm Newton
iteration starting at the start values: state candidates keep their start
values wherever the equations allow (Modelica's use of start values for
under-specified states); purely algebraic unknowns move freely. Relations and
discrete equations are iterated with the continuous solution until they agree.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .declarations import numeric_array
from .errors import InitializationError



def _norm(x) -> float:
    """Euclidean norm that returns inf (no overflow warning) for a residual too large to square."""
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.linalg.norm(x))


class _NewtonStructure:
    """Sparsity of the initialization Newton step, built once per model and fixed-flag pattern.

    The stacked Jacobian ``[d res/dw; d init/dw]`` always has the same structural nonzeros, so
    its CSC arrays, the selection of the free columns and the CSC order of the augmented (KKT)
    matrix ``[I Jn'; Jn -delta I]`` are computed here once; each Newton iteration then only
    fills value arrays (scaling, row equilibration and the KKT matrix without a SciPy
    construction per step).
    """

    def __init__(self, model, fixed):
        from .evaluation import EvaluatorCache
        self.ev = EvaluatorCache()
        self.f_res, self.f_init = self.ev.get(model.f_res), self.ev.get(model.f_init_eq)
        self.j_res, self.j_init = self.ev.get(model.f_jac), self.ev.get(model.f_init_jac)
        s1, s2 = model.f_jac.sparsity_out(0), model.f_init_jac.sparsity_out(0)
        n = s1.size2()
        self.n_res, self.n_rows = s1.size1(), s1.size1() + s2.size1()
        r1, c1 = (np.asarray(a, dtype=np.int64) for a in s1.get_triplet())
        r2, c2 = (np.asarray(a, dtype=np.int64) for a in s2.get_triplet())
        rows, cols = np.concatenate([r1, r2 + self.n_res]), np.concatenate([c1, c2])
        order = np.lexsort((rows, cols))            # CSC order of the stacked matrix
        self.perm, self.row, self.col = order, rows[order], cols[order]
        self.indptr = np.searchsorted(self.col, np.arange(n + 1)).astype(np.int32)
        self.indices = self.row.astype(np.int32)
        self.shape = (self.n_rows, n)
        free = np.flatnonzero(~fixed)
        new_col = np.full(n, -1, dtype=np.int64)
        new_col[free] = np.arange(free.size)
        self.keep = new_col[self.col] >= 0           # entries in free columns (CSC order kept)
        self.frow, self.fcol = self.row[self.keep], new_col[self.col[self.keep]]
        nf, ne = free.size, self.n_rows
        self.nf, self.ne = nf, ne
        nk = self.frow.size
        # KKT entries in a fixed list: I (nf), Jn' (nk), Jn (nk), -delta I (ne, only if delta != 0)
        kr = np.concatenate([np.arange(nf), self.fcol, nf + self.frow, nf + np.arange(ne)])
        kc = np.concatenate([np.arange(nf), nf + self.frow, self.fcol, nf + np.arange(ne)])
        self._kkt = {}
        for with_diag in (False, True):     # delta = 0: no diagonal block (COLAMD sees the pattern of Jn)
            m = kr.size if with_diag else kr.size - ne
            o = np.lexsort((kr[:m], kc[:m]))
            self._kkt[with_diag] = (o, kr[:m][o].astype(np.int32), kc[:m][o])

    def residual(self, w, p, d, u, t0):
        return np.concatenate([self.f_res.first(w, p, d, u, t0), self.f_init.first(w, p, d, u, t0)])

    def jacobian_values(self, w, p, d, u, t0):
        """Nonzeros of the stacked Jacobian in CSC order (:attr:`row`, :attr:`col`)."""
        return np.concatenate([self.j_res.nonzeros_first(w, p, d, u, t0),
                               self.j_init.nonzeros_first(w, p, d, u, t0)])[self.perm]

    def row_max(self, rows, vals):
        out = np.zeros(self.n_rows)
        np.maximum.at(out, rows, vals)
        return out

    def kkt(self, jn, delta):
        """``[I Jn'; Jn -delta I]`` from the nonzeros ``jn`` of the scaled free-column Jacobian.

        Entries of ``Jn`` that are zero at this point are left out of the pattern (as a SciPy
        product would drop them): the LU's fill and pivots follow the numeric pattern."""
        o, indices, cols = self._kkt[delta != 0.0]
        n = self.nf + self.ne
        nz = jn != 0.0
        vals = np.concatenate([np.ones(self.nf), jn, jn] + ([np.full(self.ne, -delta)] if delta else []))[o]
        keep = np.concatenate([np.ones(self.nf, dtype=bool), nz, nz]
                              + ([np.ones(self.ne, dtype=bool)] if delta else []))[o]
        indptr = np.zeros(n + 1, dtype=np.int32)
        np.cumsum(np.bincount(cols[keep], minlength=n), out=indptr[1:])
        return sp.csc_matrix((vals[keep], indices[keep], indptr), shape=(n, n))


def _newton_structure(model, fixed) -> _NewtonStructure:
    key = ("initial_newton", fixed.tobytes())
    hit = model._integrators.get(key)
    if hit is None:
        hit = model._integrators[key] = _NewtonStructure(model, fixed)
    return hit


def start_vector(model, start: dict | None):
    """Start values and fixed flags of all unknowns, with overrides by dotted path."""
    red = model.reduced
    n = len(red.unknowns)
    w0 = np.zeros(n)
    fixed = np.zeros(n, dtype=bool)
    index = {u.name: k for k, u in enumerate(red.unknowns)}
    for k, u in enumerate(red.unknowns):
        if u.start is not None:
            w0[k] = u.start
        fixed[k] = bool(u.fixed)
    if start is not None and not hasattr(start, "items"):
        raise InitializationError(f"start must be a dict of dotted variable paths to values, got "
                                  f"{type(start).__name__}")
    for key, val in (start or {}).items():
        if not isinstance(key, str):
            raise InitializationError(f"start: keys are dotted variable paths (str), got {key!r}")
        targets = _start_targets(model, key, index)
        vals = np.ravel(numeric_array(val, f"start['{key}']", InitializationError), order="F")
        if vals.size not in (1, len(targets)):
            raise InitializationError(f"start['{key}']: expected {len(targets)} values, got {vals.size}")
        for (k, scale), v in zip(targets, np.broadcast_to(vals, (len(targets),))):
            if not np.isfinite(v):
                raise InitializationError(f"start['{key}'] = {v} is not finite")
            w0[k] = v / scale
            if red.var_deriv[k] >= 0:
                fixed[k] = True
    return w0, fixed


def _start_targets(model, key, index):
    import casadi as ca
    if key in index:
        return [(index[key], 1.0)]
    subs = model._aliases.substitutions
    if key in subs:
        expr = subs[key]
        syms = ca.symvar(expr)
        if len(syms) == 1 and syms[0].name() in index:
            return [(index[syms[0].name()], float(ca.DM(ca.jacobian(expr, syms[0]))))]
        raise InitializationError(f"start['{key}']: this variable is determined by parameters ({expr}) "
                                  f"and has no start value to set")
    elems = [n for n in list(index) + list(subs) if n.startswith(key + "[")]
    if elems:
        out = []
        for n in sorted(elems, key=lambda s: [int(x) for x in s[len(key) + 1:-1].split(",")]):
            out += _start_targets(model, n, index)
        return out
    raise InitializationError(f"start['{key}']: no such variable in model {model.name}")


def solve_initial(model, p, d, u, t0, w_start, fixed, max_iter=60, tol=1e-10):
    """Weighted minimum-norm Newton for F(w)=0 with fixed unknowns held; returns w."""
    red = model.reduced
    free = np.flatnonzero(~fixed)
    w = w_start.copy()
    nominal = np.array([abs(u.nominal) if u.nominal else 1.0 for u in red.unknowns])
    # state candidates keep their start values if they can; other unknowns move freely
    weight = np.where(np.array(red.var_deriv) >= 0, 1.0, 1e4) * nominal
    s = weight[free]
    scale_rows = np.ones(0)
    last_full = None
    st = _newton_structure(model, fixed)
    row, col = st.row, st.col
    for it in range(max_iter):
        F = st.residual(w, p, d, u, t0)
        if not np.all(np.isfinite(F)):
            bad = np.flatnonzero(~np.isfinite(F))[:5]
            raise InitializationError("initial equations evaluate to NaN/inf: " + "; ".join(
                _eq_label(model, i) for i in bad))
        data = st.jacobian_values(w, p, d, u, t0)
        bad_jac = ~np.isfinite(data)
        if bad_jac.any():
            # a derivative undefined at this point (a kink or cusp the equations pass through):
            # take the zero subgradient instead of letting NaN poison the Newton step
            nonfinite_rows = sorted(set(row[bad_jac].tolist()))
            data[bad_jac] = 0.0
        else:
            nonfinite_rows = []
        # each residual is measured against the size of its terms: |J_ij| * max(|w_j|, nominal_j)
        mag = np.maximum(np.abs(w), nominal)
        scale_rows = st.row_max(row, np.abs(data) * mag[col]) if w.size else np.ones(F.size)
        scale_rows = np.maximum(scale_rows, 1e-300)
        err = np.max(np.abs(F) / np.maximum(scale_rows, 1.0)) if F.size else 0.0
        if err < 1e-13 or (np.max(np.abs(F) / scale_rows) < 1e-13 if F.size else True):
            return w
        js = data[st.keep] * s[st.fcol]
        # equilibrate rows: stiff contact laws and unit constraints differ by many orders of magnitude
        rs = st.row_max(st.frow, np.abs(js)) if st.nf else np.ones(F.size)
        rs = np.where(rs > 0, rs, 1.0)
        jn = js * (1.0 / rs)[st.frow]      # as diag(1/rs) @ Js: the same rounding as a SciPy product
        Fn = F / rs
        nf, ne = st.nf, st.ne
        # minimum-norm step from the augmented (KKT) system [I Jn'; Jn -delta I] [y; lam] = [0; -Fn]:
        # conditioned like Jn, not like Jn Jn' (stiff contacts next to kinematic constraints)
        rhs = np.concatenate([np.zeros(nf), -Fn])
        y = None
        for delta in (0.0, 1e-14, 1e-10):    # regularize only if the system is singular
            K = st.kkt(jn, delta)
            try:
                sol = spla.splu(K).solve(rhs)
            except RuntimeError:
                continue
            if not np.all(np.isfinite(sol)):
                continue
            kkt_res = _norm(K @ sol - rhs)
            big = nf > 0 and np.max(np.abs(sol[:nf])) > 1e8 * max(1.0, np.max(np.abs(Fn)) if Fn.size else 1.0)
            if kkt_res <= 1e-8 * max(1.0, _norm(rhs)) and not big:
                y = sol[:nf]
                break
        if y is None:
            y = spla.lsqr(sp.csc_matrix((jn, (st.frow, st.fcol)), shape=(ne, nf)), -Fn)[0]
        dw = s * y
        # damped step on the scaled residual norm
        step = 1.0
        base = _norm(F / scale_rows)
        w_full = w.copy()
        w_full[free] += dw
        last_full = w_full
        for _ in range(12):
            wt = w.copy()
            wt[free] += step * dw
            Ft = st.residual(wt, p, d, u, t0)
            if np.all(np.isfinite(Ft)) and _norm(Ft / scale_rows) < (1 - 1e-4 * step) * base + 1e-300:
                break
            step *= 0.5
        if not np.all(np.isfinite(Ft)):
            # never step to a point where the equations are not defined: report where that happens
            bad = np.flatnonzero(~np.isfinite(Ft))[:5]
            moved = [red.unknowns[k].name for k in free[np.argsort(-np.abs(dw))[:5]]] if dw.size else []
            raise InitializationError(
                "no consistent initial point: every Newton step leads to equations that evaluate to NaN/inf: "
                + "; ".join(_eq_label(model, i) for i in bad)
                + (f"\n  derivatives undefined at the start point in: "
                   + "; ".join(_eq_label(model, i) for i in nonfinite_rows[:5]) if nonfinite_rows else "")
                + (f"\n  unknowns moved most by the step: {', '.join(moved)}" if moved else "")
                + "\n  hint: check start values and parameters that make a square root, a division or a "
                  "logarithm undefined")
        w = wt
    F = st.residual(w, p, d, u, t0)
    if F.size == 0 or np.max(np.abs(F) / np.maximum(scale_rows, 1.0)) < 1e-9:
        return w   # converged as far as rounding allows
    worst = np.argsort(-np.abs(F))[:5]
    fixed_names = [red.unknowns[k].name for k in np.flatnonzero(fixed)][:12]
    raise _stalled(last_full,
        "no consistent initial point: the equations and the fixed start values conflict.\n  largest residuals: "
        + "; ".join(f"{_eq_label(model, i)} = {F[i]:.3g}" for i in worst if abs(F[i]) > tol)
        + ("\n  fixed start values: " + ", ".join(fixed_names) if fixed_names else "")
        + "\n  hint: fix fewer start values (set fixed=False) or make them consistent")


def _stalled(trial, message):
    err = InitializationError(message)
    err.trial = trial       # the last full Newton step: the caller may re-evaluate relations there
    return err


def _eq_label(model, i):
    """The equation's label, plus the parameters in it that are 0 (the usual cause of a division by zero)."""
    import casadi as ca
    n = len(model.reduced.equations)
    eq = model.reduced.equations[i] if i < n else model.flat.initial_equations[i - n]
    values = dict(zip(model.layout.p_names, model.layout.p_values))
    zero = [s.name() for s in ca.symvar(eq.res) if values.get(s.name(), None) == 0.0][:3]
    return eq.label() + (" (parameters at 0: " + ", ".join(zero) + ")" if zero else "")
