"""Top-level input signals: constants, callables of t, and (t, values) tables.

Real inputs enter the DAE as ``a + b*t`` on each integration interval
(piecewise linear), Boolean and Integer inputs as piecewise constants. Table
breakpoints and Boolean switching instants are time events: the integrator
stops exactly there. Real callables are sampled on the detection grid and
interpolated linearly; Boolean callables are bisected to locate each switch.
"""
from __future__ import annotations

import numpy as np

from .errors import VlvlError


class InputError(VlvlError):
    """An input is missing, unknown or malformed."""


class _Signal:
    kind = "const"

    def __init__(self, name, vtype):
        self.name = name
        self.vtype = vtype

    def breakpoints(self, t0, t1):
        return []

    def coeffs(self, ta, tb):
        """(a, b) for Real or (v, None) for discrete on interval [ta, tb]."""
        raise NotImplementedError


class _Const(_Signal):
    def __init__(self, name, vtype, value):
        super().__init__(name, vtype)
        self.value = float(value)

    def coeffs(self, ta, tb):
        return self.value, 0.0


class _Table(_Signal):
    kind = "table"

    def __init__(self, name, vtype, tt, vv):
        super().__init__(name, vtype)
        tt = np.asarray(tt, dtype=float).ravel()
        vv = np.asarray(vv, dtype=float).ravel()
        if tt.size != vv.size or tt.size == 0:
            raise InputError(f"input '{name}': table times and values differ in length ({tt.size} vs {vv.size})")
        if np.any(np.diff(tt) < 0):
            raise InputError(f"input '{name}': table times must be non-decreasing")
        if not (np.all(np.isfinite(tt)) and np.all(np.isfinite(vv))):
            raise InputError(f"input '{name}': table contains NaN or inf")
        self.tt, self.vv = tt, vv

    def breakpoints(self, t0, t1):
        return [float(x) for x in self.tt if t0 < x < t1]

    def value(self, t):
        if self.vtype == "real":
            return float(np.interp(t, self.tt, self.vv))
        k = np.searchsorted(self.tt, t, side="right") - 1
        return float(self.vv[max(k, 0)])

    def coeffs(self, ta, tb):
        if self.vtype != "real":
            return self.value(0.5 * (ta + tb)), None
        tm = 0.5 * (ta + tb)
        va, vb = self.value(ta), self.value(tb)
        if tb - ta <= 0:
            return va, 0.0
        b = (vb - va) / (tb - ta)
        return float(self.value(tm) - b * tm), float(b)


class _Callable(_Signal):
    kind = "callable"

    def __init__(self, name, vtype, fn, element=None):
        super().__init__(name, vtype)
        self.fn = fn
        self.element = element
        self._switches = None

    def value(self, t):
        try:
            v = self.fn(t)
        except Exception as exc:  # noqa: BLE001 - report any user error with the input name
            raise InputError(f"input '{self.name}': the callable raised {type(exc).__name__}: {exc} at t={t}") \
                from exc
        v = np.asarray(v, dtype=float)
        if self.element is not None:
            if v.ndim == 0 or v.size <= self.element:
                raise InputError(f"input '{self.name}': the callable must return a vector with at least "
                                 f"{self.element + 1} elements")
            v = v.ravel()[self.element]
        if v.size != 1 or not np.isfinite(v):
            raise InputError(f"input '{self.name}': the callable returned {v!r} at t={t}; expected a finite scalar")
        return float(v)

    def prepare(self, grid):
        """Locate switching instants of a discrete callable on the grid by bisection."""
        if self.vtype == "real":
            return
        sw = []
        vals = [self.value(t) for t in grid]
        for k in range(len(grid) - 1):
            if vals[k] != vals[k + 1]:
                a, b = grid[k], grid[k + 1]
                va = vals[k]
                for _ in range(60):
                    m = 0.5 * (a + b)
                    if self.value(m) == va:
                        a = m
                    else:
                        b = m
                    if b - a < 1e-13 * max(1.0, abs(b)):
                        break
                sw.append(b)
        self._switches = sw

    def breakpoints(self, t0, t1):
        return [t for t in (self._switches or []) if t0 < t < t1]

    def coeffs(self, ta, tb):
        if self.vtype != "real":
            return self.value(0.5 * (ta + tb)), None
        va, vb = self.value(ta), self.value(tb)
        if tb - ta <= 0:
            return va, 0.0
        b = (vb - va) / (tb - ta)
        return va - b * ta, b


class InputSet:
    """All inputs of one run, evaluated per integration interval."""

    def __init__(self, layout, inputs: dict | None, t0, t1):
        inputs = dict(inputs or {})
        self.layout = layout
        self.signals = []   # aligned with layout.inputs
        names = [n for n, *_ in layout.inputs]
        used = set()
        for name, vtype, ia, ib in layout.inputs:
            spec, elem, key = self._lookup(inputs, name)
            if key is None:
                raise InputError(f"input '{name}' is not given; pass inputs={{'{name.split('[')[0]}': ...}} "
                                 f"(a constant, a callable of t or a (t, values) table). Model inputs: "
                                 f"{', '.join(names)}")
            used.add(key)
            self.signals.append(self._make(name, vtype, spec, elem))
        unknown = set(inputs) - used
        if unknown:
            raise InputError(f"unknown input(s) {', '.join(sorted(unknown))}; model inputs are "
                             f"{', '.join(names) or '(none)'}")
        self.t0, self.t1 = t0, t1

    @staticmethod
    def _lookup(inputs, name):
        if name in inputs:
            return inputs[name], None, name
        if "[" in name:
            base, idx = name.split("[", 1)
            idx = idx.rstrip("]")
            if base in inputs and "," not in idx:
                return inputs[base], int(idx) - 1, base
        return None, None, None

    @staticmethod
    def _make(name, vtype, spec, elem):
        if callable(spec):
            return _Callable(name, vtype, spec, elem)
        if isinstance(spec, tuple) and len(spec) == 2:
            tt, vv = spec
            vv = np.asarray(vv, dtype=float)
            if elem is not None:
                if vv.ndim != 2:
                    raise InputError(f"input '{name}': a table for a vector input needs values of shape (n, dim)")
                vv = vv[:, elem]
            return _Table(name, vtype, tt, vv)
        arr = np.asarray(spec, dtype=float)
        if elem is not None:
            if arr.ndim != 1 or arr.size <= elem:
                raise InputError(f"input '{name}': expected a vector with at least {elem + 1} elements")
            arr = arr[elem]
        if arr.size != 1 or not np.isfinite(arr):
            raise InputError(f"input '{name}': value {spec!r} is not a finite number")
        return _Const(name, vtype, float(arr))

    def prepare(self, grid):
        for s in self.signals:
            if isinstance(s, _Callable):
                s.prepare(grid)

    def breakpoints(self, t0, t1):
        out = set()
        for s in self.signals:
            out.update(s.breakpoints(t0, t1))
        return sorted(out)

    @property
    def time_varying(self) -> bool:
        return any(not isinstance(s, _Const) for s in self.signals)

    def vector(self, ta, tb) -> np.ndarray:
        u = np.zeros(len(self.layout.uin))
        for s, (_, vtype, ia, ib) in zip(self.signals, self.layout.inputs):
            a, b = s.coeffs(ta, tb)
            u[ia] = a
            if ib is not None:
                u[ib] = b
        return u
