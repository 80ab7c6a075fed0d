"""Exact switching instants of relations that depend on time alone (time events).

A relation whose indicator ``g`` depends on time, parameters, discrete variables and inputs but
on no continuous unknown switches at an instant that is known before integrating. Its instant
is the first floating-point time ``tau`` at which the relation evaluates (in floating point, as
the model does) to the other side: ``g(tau) > 0`` (strict) or ``g(tau) >= 0``. It is found to
the last bit whatever the algebraic form of the condition, so ``time >= k/f`` fires at
``fl(k/f)`` exactly, as ``time*f >= k`` does.

* Indicators affine in time (ramps, ``time >= t0``, ``time >= nextSample``) are solved in
  closed form, then the bracket is closed to adjacent floats by bisection on the bit pattern.
* Other indicators are sampled on the detection grid and the first sign change is bisected to
  adjacent floats.
* Instants of relations that do not depend on the chunk's input polynomials are computed once
  per discrete state (cached), not on every chunk.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .evaluation import Evaluator

_HYST = 1e-12      # hysteresis band of the simulator's relation update (vlvl.core.simulator)


class TimeRelations:
    """The time-only relations of one model and their next switching instants in a run."""

    def __init__(self, model):
        self.m = model
        self.rows = np.flatnonzero(model.relation_time_only)
        self.n = len(self.rows)
        self._cache = {}
        self.grid = None
        #: input-vector columns read by these relations (their instants come from the chunk's
        #: input polynomials, so such inputs stay chunked: InputSet.use_dae_tables)
        self.input_columns = frozenset()
        if not self.n:
            return
        L = model.layout
        g = model.f_ind(L.W, L.P, L.D, L.U, L.t)
        gt = ca.vertcat(*[g[int(i)] for i in self.rows])
        slope = ca.jacobian(gt, L.t)
        self.affine = np.array([not ca.depends_on(slope[j], L.t) for j in range(self.n)], dtype=bool)
        self.on_inputs = np.array([bool(L.uin) and ca.depends_on(gt[j], L.U) for j in range(self.n)],
                                  dtype=bool)
        if self.on_inputs.any():
            self.input_columns = frozenset(int(k) for k in ca.jacobian(gt, L.U).sparsity().get_col())
        jd = ca.jacobian(gt, L.D).sparsity() if L.nd else None
        nv = len(L.dv)
        rows_nz = np.asarray(jd.row(), dtype=np.int64) if jd is not None else np.zeros(0, np.int64)
        cols_nz = np.asarray(jd.get_col(), dtype=np.int64) if jd is not None else np.zeros(0, np.int64)
        self.d_deps = [np.union1d(cols_nz[rows_nz == j], [nv + int(self.rows[j])]).astype(np.int64)
                       for j in range(self.n)]
        fn = ca.Function("time_indicators", [L.P, L.D, L.U, L.t], [gt, slope], ["p", "d", "u", "t"],
                         ["g", "dg"])
        self._ev = Evaluator(fn)
        self.strict = model.relation_strict[self.rows]
        self.evaluations = 0

    @classmethod
    def of(cls, model) -> "TimeRelations":
        tr = model._integrators.get(("time_relations",))
        if tr is None:
            tr = cls(model)
            model._integrators[("time_relations",)] = tr
        return tr

    # ------------------------------------------------------------------ evaluation
    def _g(self, p, d, u, t):
        self.evaluations += 1
        g, dg = self._ev(p, d, u, np.array([t]))
        return g, dg

    def _switched(self, j, gv, r):
        s = gv > 0 if self.strict[j] else gv >= 0
        return bool(s) != bool(r)

    def _bisect(self, j, lo, hi, p, d, u, r, band):
        """Close [lo, hi] (predicate false at lo, true at hi) to adjacent floats; returns hi."""
        while True:
            mid = lo + 0.5 * (hi - lo)
            if mid <= lo or mid >= hi:
                return hi
            gv = self._g(p, d, u, mid)[0][j]
            if self._switched(j, gv, r) and (band == 0.0 or abs(gv) > band):
                hi = mid
            else:
                lo = mid

    def _first(self, j, t_from, t_to, p, d, u, r):
        """First float in (t_from, t_to] at which relation j leaves the value r, or None."""
        g0, dg0 = self._g(p, d, u, t_from)
        # a relation held against its indicator by the hysteresis band switches only outside it
        band = _HYST if self._switched(j, g0[j], r) else 0.0

        def pred(t):
            gv = self._g(p, d, u, t)[0][j]
            return self._switched(j, gv, r) and (band == 0.0 or abs(gv) > band)

        if self.affine[j]:
            if not pred(t_to):
                return None       # monotone between the two ends: no switch in the interval
            s = dg0[j]
            guess = t_from - g0[j] / s if s != 0 and np.isfinite(s) else t_to
            guess = min(max(guess, t_from), t_to)
            # the closed form is exact to rounding: the bracket starts one unit in the last place
            # of the guess wide and grows by 16x until the predicate differs at its ends (usually
            # at once; a guess at 0, instants at 0 exactly, starts from the smallest subnormal:
            # at most about 270 growths to any instant in double range)
            ulp = abs(float(np.spacing(guess)))
            if guess > t_from and pred(guess):
                hi, step = guess, ulp
                lo = guess - step
                while lo > t_from and pred(lo):
                    hi, step = lo, step * 16.0
                    lo = hi - step
                lo = max(lo, t_from)
            else:
                lo, step = guess, ulp
                hi = guess + step
                while hi < t_to and not pred(hi):
                    lo, step = hi, step * 16.0
                    hi = lo + step
                hi = min(hi, t_to)
            return self._bisect(j, lo, hi, p, d, u, r, band)
        ts = self.grid[(self.grid > t_from) & (self.grid < t_to)] if self.grid is not None else np.zeros(0)
        ts = np.concatenate([ts, np.linspace(t_from, t_to, 65)[1:]]) if len(ts) < 64 else np.append(ts, t_to)
        ts = np.unique(ts)
        lo = t_from
        for tk in ts:
            if pred(tk):
                return self._bisect(j, lo, tk, p, d, u, r, band)
            lo = tk
        return None

    # ------------------------------------------------------------------ public
    def start_run(self, detection_grid):
        """Reset the per-run cache; ``detection_grid`` is where non-affine indicators are sampled."""
        self._cache = {}
        self.grid = np.asarray(detection_grid, dtype=float)

    def next_event(self, t, t_chunk_end, t_run_end, p, d, u, r_all):
        """Earliest time event in (t, t_chunk_end]: ``(instant, {relation index: new value})`` or None.

        Relations that do not read the chunk's inputs are solved once up to the end of the run
        for the current discrete state ``d`` (cached); the others within the chunk.
        """
        if not self.n or t_chunk_end <= t:
            return None
        best, crossed = None, {}
        for j, i in enumerate(self.rows):
            r = r_all[i]
            if self.on_inputs[j]:
                tau = self._first(j, t, t_chunk_end, p, d, u, r)
            else:
                key = (j, d[self.d_deps[j]].tobytes())     # the discrete values it reads, its own value
                hit = self._cache.get(key)
                if hit is None or hit[0] > t or (hit[1] is not None and hit[1] <= t):
                    hit = (t, self._first(j, t, t_run_end, p, d, u, r))
                    self._cache[key] = hit
                tau = hit[1]
            if tau is None or tau > t_chunk_end:
                continue
            if best is None or tau < best:
                best, crossed = tau, {int(i): 1.0 - r}
            elif tau == best:
                crossed[int(i)] = 1.0 - r
        return None if best is None else (best, crossed)
