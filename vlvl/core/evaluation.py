"""Fast numeric evaluation of CasADi functions on NumPy arrays.

A plain ``fn(*args)`` call from Python converts every argument to a ``DM`` and returns ``DM``
results; converting a large ``DM`` back to NumPy costs about 0.2 us per entry, more than the
evaluation itself for the output map of a large model. :class:`Evaluator` uses CasADi's
function buffers instead (``Function.buffer()``): arguments and results are bound to NumPy
memory, the call copies nothing, and its fixed cost is about 1 us.

Column evaluation (one call for ``n`` points) uses ``fn.map(n)`` with the arguments that are
the same for every column passed once (``reduce_in``), so a parameter vector is not repeated.
"""
from __future__ import annotations

import casadi as ca
import numpy as np


class Evaluator:
    """Evaluate ``fn`` (or its ``n``-column map) on float64 NumPy arrays, results dense.

    Parameters
    ----------
    fn : casadi.Function
        Function to evaluate; every input is a column vector (or scalar).
    n : int
        Number of columns; ``n > 1`` builds ``fn.map(n)``.
    mapped : sequence of bool, optional
        Per input: whether it varies by column (shape ``(size, n)``) or is shared (a vector).
        Default: every input is mapped.
    """

    def __init__(self, fn: ca.Function, n: int = 1, mapped=None):
        self.n = int(n)
        n_in = fn.n_in()
        mapped = [True] * n_in if mapped is None else [bool(x) for x in mapped]
        if self.n > 1:
            shared = [k for k in range(n_in) if not mapped[k]]
            fn = fn.map(f"{fn.name()}_map{self.n}", "serial", self.n, shared, [])
        self.fn = fn
        self.mapped = mapped
        self.sizes_in = [fn.nnz_in(k) for k in range(n_in)]
        for k in range(n_in):
            if not fn.sparsity_in(k).is_dense():
                raise ValueError(f"Evaluator: input {k} of {fn.name()} is not dense")
        self.buf, self._eval = fn.buffer()
        # one persistent input array per argument, bound once: a call copies its values in (a copy
        # costs far less than rebinding memory through SWIG on every call)
        self._in = [np.zeros(size) for size in self.sizes_in]
        for k, a in enumerate(self._in):
            self.buf.set_arg(k, memoryview(a))
        self.outs = []
        self._scatter = []
        for k in range(fn.n_out()):
            sp = fn.sparsity_out(k)
            nz = np.zeros(fn.nnz_out(k))
            self.outs.append(nz)
            self.buf.set_res(k, memoryview(nz))
            rows, cols = sp.size1(), sp.size2()
            if sp.is_dense():
                self._scatter.append((rows, cols, None))
            else:
                idx = np.asarray(sp.get_col(), dtype=np.int64) * rows + np.asarray(sp.row(), dtype=np.int64)
                self._scatter.append((rows, cols, idx))

    def _bind(self, k, a):
        buf = self._in[k]
        if type(a) is np.ndarray:
            if a.ndim <= 1:
                if a.size != buf.size:
                    self._size_error(k, a.size)
                buf[:] = a.reshape(-1) if a.ndim == 0 else a
                return
            if a.ndim == 2:
                # CasADi stores a (rows, n) matrix column by column: the C order of its transpose
                if a.size != buf.size:
                    self._size_error(k, a.size)
                buf.reshape(a.shape[1], a.shape[0])[...] = a.T
                return
        elif type(a) is float and buf.size == 1:
            buf[0] = a
            return
        arr = np.asarray(a, dtype=float)
        if arr.ndim == 2:
            arr = arr.T
        arr = arr.ravel()
        if arr.size != buf.size:
            self._size_error(k, arr.size)
        buf[:] = arr

    def _size_error(self, k, n):
        raise ValueError(f"Evaluator({self.fn.name()}): input {k} has {n} values, expected {self.sizes_in[k]}")

    def __call__(self, *args):
        """Evaluate; returns a list of dense arrays, ``(rows, n)`` for maps, ``(rows,)`` otherwise."""
        for k, a in enumerate(args):
            self._bind(k, a)
        self._eval()
        out = []
        for nz, (rows, cols, idx) in zip(self.outs, self._scatter):
            if idx is None:
                dense = nz.copy()
            else:
                dense = np.zeros(rows * cols)
                dense[idx] = nz
            out.append(dense.reshape(cols, rows).T if cols > 1 else dense)
        return out

    def first(self, *args) -> np.ndarray:
        """Only the first output."""
        return self(*args)[0]

    def nonzeros_first(self, *args) -> np.ndarray:
        """Structural nonzeros of the first output (CasADi's column-major order), a copy."""
        for k, a in enumerate(args):
            self._bind(k, a)
        self._eval()
        return self.outs[0].copy()

    def sparse_first(self, *args):
        """First output as a SciPy CSC matrix (structural nonzeros only; no dense intermediate)."""
        import scipy.sparse as sp
        for k, a in enumerate(args):
            self._bind(k, a)
        self._eval()
        spo = self.fn.sparsity_out(0)
        if not hasattr(self, "_csc"):
            self._csc = (np.asarray(spo.row(), dtype=np.int32), np.asarray(spo.colind(), dtype=np.int32))
        rows, colind = self._csc
        return sp.csc_matrix((self.outs[0].copy(), rows, colind), shape=(spo.size1(), spo.size2()))


class EvaluatorCache:
    """Evaluators of one model, keyed by function, column count and mapped pattern."""

    def __init__(self):
        self._cache = {}

    def get(self, fn: ca.Function, n: int = 1, mapped=None) -> Evaluator:
        key = (id(fn), int(n), None if mapped is None else tuple(bool(x) for x in mapped))
        hit = self._cache.get(key)
        if hit is None:
            hit = (Evaluator(fn, n, mapped), fn)     # holding fn keeps its id() unique
            self._cache[key] = hit
        return hit[0]

    def __call__(self, fn, n, mapped, *args):
        return self.get(fn, n, mapped)(*args)
