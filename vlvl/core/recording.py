"""Recorded rows of a run and the lazy evaluation of every recorded name from them.

The simulator records, per output row, only the raw vectors ``(t, w, d, u)``. Most recorded
names are copies of an unknown, a discrete variable or a sign-flipped alias (``-x``): those
columns are NumPy slices of the raw rows. The remaining names (alias expressions, inputs,
derived quantities) are evaluated together, on first access, by one CasADi map call per block
of :data:`BLOCK` rows through :class:`~vlvl.core.evaluation.Evaluator` (no DM round trip).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from .evaluation import Evaluator

#: Rows per map call when the computed names are evaluated.
BLOCK = 256


class OutputPlan:
    """For every recorded name: where its value comes from (built once per model, cached).

    ``kinds[k]`` is 0 (unknown ``w[src[k]] * scale[k]``), 1 (discrete ``d[src[k]]``), 2 (a
    constant ``scale[k]``) or 3 (computed: row ``src[k]`` of :attr:`f_computed`).
    """

    def __init__(self, model):
        L = model.layout
        out = model._out_expr
        w_index = {s.name(): k for k, s in enumerate(L.w)}
        d_index = {s.name(): k for k, s in enumerate(L.dv)}
        n = out.numel()
        self.kinds = np.zeros(n, dtype=np.int8)
        self.src = np.zeros(n, dtype=np.int64)
        self.scale = np.ones(n)
        computed = []
        for k in range(n):
            e = out[k]
            sym, sign = e, 1.0
            if not e.is_symbolic() and e.n_dep() == 1 and e.is_op(ca.OP_NEG) and e.dep(0).is_symbolic():
                sym, sign = e.dep(0), -1.0
            if sym.is_symbolic() and sym.name() in w_index:
                self.kinds[k], self.src[k], self.scale[k] = 0, w_index[sym.name()], sign
            elif sym.is_symbolic() and sign > 0 and sym.name() in d_index:
                self.kinds[k], self.src[k] = 1, d_index[sym.name()]
            elif e.is_constant():
                self.kinds[k], self.scale[k] = 2, float(ca.DM(e))
            else:
                self.kinds[k], self.src[k] = 3, len(computed)
                computed.append(e)
        self.n_computed = len(computed)
        self.f_computed = ca.Function("outputs_computed", [L.W, L.P, L.D, L.U, L.t],
                                      [ca.vertcat(*computed) if computed else ca.SX(0, 1)],
                                      ["w", "p", "d", "u", "t"], ["y"])
        self._evaluator = None

    @classmethod
    def of(cls, model) -> "OutputPlan":
        plan = model._integrators.get(("output_plan",))
        if plan is None:
            plan = cls(model)
            model._integrators[("output_plan",)] = plan
        return plan

    def evaluate_computed(self, T, Wm, p, Dm, Um) -> np.ndarray:
        """Computed names on every row: (n_computed, n_rows), one map call per :data:`BLOCK` rows."""
        n = len(T)
        if self.n_computed == 0 or n == 0:
            return np.zeros((self.n_computed, n))
        if self._evaluator is None:
            self._evaluator = Evaluator(self.f_computed, BLOCK, [True, False, True, True, True])
        ev = self._evaluator
        out = np.empty((self.n_computed, n))
        for a in range(0, n, BLOCK):
            b = min(a + BLOCK, n)
            pad = BLOCK - (b - a)
            cols = [np.pad(M[:, a:b], ((0, 0), (0, pad)), mode="edge") for M in (Wm, Dm, Um)]
            tt = np.pad(T[a:b], (0, pad), mode="edge")
            out[:, a:b] = ev.first(cols[0], p, cols[1], cols[2], tt)[:, :b - a]
        return out


class RecordedTable:
    """Values of every recorded name on the recorded rows, computed lazily from the raw rows.

    Behaves like the ``(n_rows, n_names)`` value matrix of a :class:`~vlvl.core.result.Result`:
    :meth:`column` returns one name, :meth:`matrix` all of them.
    """

    def __init__(self, plan: OutputPlan, T, Wm, p, Dm, Um):
        self.plan = plan
        self.T, self.Wm, self.p, self.Dm, self.Um = T, Wm, np.asarray(p, dtype=float), Dm, Um
        self.n_rows = len(T)
        self._computed = None

    def _comp(self):
        if self._computed is None:
            self._computed = self.plan.evaluate_computed(self.T, self.Wm, self.p, self.Dm, self.Um)
        return self._computed

    def column(self, k: int) -> np.ndarray:
        kind, src, sc = self.plan.kinds[k], self.plan.src[k], self.plan.scale[k]
        if kind == 0:
            return self.Wm[src] * sc if sc != 1.0 else self.Wm[src].copy()
        if kind == 1:
            return self.Dm[src].copy()
        if kind == 2:
            return np.full(self.n_rows, sc)
        return self._comp()[src].copy()

    def matrix(self) -> np.ndarray:
        plan = self.plan
        Y = np.empty((self.n_rows, len(plan.kinds)))
        for kind in (0, 1, 2, 3):
            cols = np.flatnonzero(plan.kinds == kind)
            if not cols.size:
                continue
            if kind == 0:
                Y[:, cols] = (self.Wm[plan.src[cols]] * plan.scale[cols, None]).T
            elif kind == 1:
                Y[:, cols] = self.Dm[plan.src[cols]].T
            elif kind == 2:
                Y[:, cols] = plan.scale[cols][None, :]
            else:
                Y[:, cols] = self._comp()[plan.src[cols]].T
        return Y
