"""Top-level input signals: constants, callables of t, and (t, values) tables.

On each integration chunk ``[ta, tb]`` a Real input enters the DAE as a
polynomial of degree ``DEGREE`` in ``s = (2t - ta - tb) / (tb - ta)``; its
coefficients are parameters of the IDAS call, so the input is smooth inside
a chunk and IDAS is not restarted. Tables are linear between breakpoints, and
every breakpoint is a time event (a chunk boundary), so they are represented
exactly. Callables are interpolated at Chebyshev nodes; the simulator checks
the interpolation error and shortens the chunk until it is below tolerance.
Boolean and Integer inputs are piecewise constant; their switching instants
(table times, or bisected for callables) are time events.
"""
from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev as _cheb

from .errors import VlvlError

DEGREE = 5
_NODES = np.cos(np.pi * (np.arange(DEGREE + 1) + 0.5) / (DEGREE + 1))    # Chebyshev nodes on [-1, 1]
_CHECK = np.cos(np.pi * np.arange(DEGREE + 2) / (DEGREE + 1))            # extrema, for the error check
#: A Real table with more interior breakpoints than this is evaluated inside the DAE (each
#: breakpoint of a chunked table ends an IDAS call: a 3,001-row table cost 3x a callable input).
DENSE_TABLE = 16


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
        """Polynomial coefficients in s on [ta, tb] (Real), or the value (discrete); and an error estimate."""
        raise NotImplementedError


class _Const(_Signal):
    def __init__(self, name, vtype, value):
        super().__init__(name, vtype)
        self.value = float(value)

    def coeffs(self, ta, tb):
        c = np.zeros(DEGREE + 1)
        c[0] = self.value
        return (c if self.vtype == "real" else self.value), 0.0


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
        self.in_dae = False         # evaluated inside the DAE (InputSet.use_dae_tables)

    def breakpoints(self, t0, t1):
        if self.in_dae:
            return []
        return [float(x) for x in self.tt if t0 < x < t1]

    def local(self, t):
        """Value and slope (right side at a breakpoint; zero slope outside the table) at times t."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        tt, vv = self.tt, self.vv
        val = np.interp(t, tt, vv)
        k = np.clip(np.searchsorted(tt, t, side="right") - 1, 0, len(tt) - 2) if len(tt) > 1 else None
        if k is None:
            return val, np.zeros_like(t)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = (vv[k + 1] - vv[k]) / (tt[k + 1] - tt[k])
        slope = np.where((t < tt[0]) | (t >= tt[-1]) | ~np.isfinite(slope), 0.0, slope)
        return val, slope

    def steps(self, t0, t1):
        """Times listed twice (a jump of the value)."""
        rep = self.tt[1:][np.diff(self.tt) == 0]
        return [float(x) for x in rep if t0 < x < t1]

    def value(self, t, side="right"):
        """Table value at t; at a repeated time (a step) the right or left limit."""
        tt, vv = self.tt, self.vv
        if self.vtype != "real":
            k = np.searchsorted(tt, t, side="right") - 1
            return float(vv[max(k, 0)])
        if t <= tt[0]:
            return float(vv[0])
        if t >= tt[-1]:
            return float(vv[-1]) if side == "right" or t > tt[-1] else \
                float(vv[np.searchsorted(tt, t, side="left")])
        if side == "right":
            k = np.searchsorted(tt, t, side="right") - 1
            if tt[k] == t:
                return float(vv[k])
        else:
            k = np.searchsorted(tt, t, side="left")
            if tt[k] == t:
                return float(vv[k])
            k -= 1
        return float(vv[k] + (vv[k + 1] - vv[k]) * (t - tt[k]) / (tt[k + 1] - tt[k]))

    def coeffs(self, ta, tb):
        tm = 0.5 * (ta + tb)
        if self.vtype != "real":
            return self.value(tm), 0.0
        if self.in_dae:             # the local linear piece at ta; the DAE and patch() use the exact one
            return _local_coeffs(*self.local(ta), np.array([ta]), ta, tb)[:, 0], 0.0
        # linear between breakpoints; chunks never straddle a breakpoint
        va, vb = self.value(ta, "right"), self.value(tb, "left")
        c = np.zeros(DEGREE + 1)
        c[0], c[1] = 0.5 * (va + vb), 0.5 * (vb - va)
        return c, 0.0


def _local_coeffs(val, slope, t, ta, tb):
    """Coefficients (DEGREE + 1, n) of the polynomial in s on [ta, tb] that has the given value and
    slope at each time t (the tangent line: exact for a linear table piece)."""
    half = 0.5 * (tb - ta)
    s = (2.0 * t - ta - tb) / (tb - ta)
    c = np.zeros((DEGREE + 1, len(t)))
    c[1] = slope * half
    c[0] = val - c[1] * s
    return c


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
            return self.value(0.5 * (ta + tb)), 0.0
        half, mid = 0.5 * (tb - ta), 0.5 * (ta + tb)
        vals = np.array([self.value(mid + half * x) for x in _NODES])
        c = _cheb.cheb2poly(_cheb.chebfit(_NODES, vals, DEGREE))
        c = np.pad(c, (0, DEGREE + 1 - c.size))
        chk = np.array([self.value(mid + half * x) for x in _CHECK])
        err = float(np.max(np.abs(np.polynomial.polynomial.polyval(_CHECK, c) - chk)))
        scale = max(1.0, float(np.max(np.abs(vals))))
        return c, err / scale


class InputSet:
    """All inputs of one run, evaluated per integration interval."""

    def __init__(self, layout, inputs: dict | None, t0, t1, strict: bool = False):
        inputs = dict(inputs or {})
        self.layout = layout
        self.signals = []   # aligned with layout.inputs
        self.defaulted = []  # inputs that took their declared default (0 / false)
        names = [n for n, *_ in layout.inputs]
        used = set()
        for name, vtype, ia, ib in layout.inputs:
            spec, elem, key = self._lookup(inputs, name)
            if key is None:
                if strict:
                    raise InputError(f"input '{name}' is not given (strict_inputs=True); pass "
                                     f"inputs={{'{name.split('[')[0]}': ...}} (a constant, a callable of t or "
                                     f"a (t, values) table). Model inputs: {', '.join(names)}")
                self.defaulted.append(name)
                self.signals.append(_Const(name, vtype, 0.0))
                continue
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
        """Every instant in (t0, t1) where an input piece ends (chunk boundaries)."""
        out = set()
        for s in self.signals:
            out.update(s.breakpoints(t0, t1))
        return sorted(out)

    def event_breakpoints(self, t0, t1):
        """The breakpoints that need an event iteration: switches of Boolean/Integer inputs and
        steps (repeated times) of Real tables. Kinks of a linear table only end a chunk."""
        out = set()
        for s in self.signals:
            if s.vtype != "real" or not isinstance(s, _Table):
                out.update(s.breakpoints(t0, t1))
            else:
                out.update(s.steps(t0, t1))
        return sorted(out)

    def use_dae_tables(self, blocked_columns=()):
        """Evaluate every dense Real table inside the DAE: more than ``DENSE_TABLE`` interior
        breakpoints, no steps (repeated times stay chunk boundaries with an event iteration), and
        none of its coefficient columns in ``blocked_columns`` (inputs read by relations on time
        alone, whose instants are found from the chunk's polynomial). Returns the key of the
        integrator these tables need: ``((ia, n_rows), ...)``."""
        blocked = set(int(k) for k in blocked_columns)
        self.dae_tables = []
        for sig, (_, vtype, ia, ib) in zip(self.signals, self.layout.inputs):
            if not isinstance(sig, _Table) or vtype != "real" or sig.tt.size < 2:
                continue
            if len(sig.steps(self.t0, self.t1)) or np.any(np.diff(sig.tt) <= 0):
                continue
            if np.count_nonzero((sig.tt > self.t0) & (sig.tt < self.t1)) <= DENSE_TABLE:
                continue
            if blocked & set(range(ia, ia + DEGREE + 1)):
                continue
            sig.in_dae = True
            self.dae_tables.append((ia, sig))
        return self.table_key

    @property
    def table_key(self) -> tuple:
        return tuple((ia, int(sig.tt.size)) for ia, sig in getattr(self, "dae_tables", ()))

    def table_data(self) -> np.ndarray:
        """Breakpoint times and values of the tables inside the DAE, in ``table_key`` order."""
        parts = [np.concatenate([sig.tt, sig.vv]) for _, sig in getattr(self, "dae_tables", ())]
        return np.concatenate(parts) if parts else np.zeros(0)

    def patch(self, u, t):
        """``u`` (a chunk vector) with the coefficients of the tables inside the DAE set to their
        exact local piece at time ``t``: what the DAE itself evaluates there. ``t`` scalar gives a
        vector, an array of times a matrix with one column per time."""
        tables = getattr(self, "dae_tables", ())
        scalar = np.ndim(t) == 0
        if not tables:
            return u if scalar else np.repeat(np.asarray(u)[:, None], np.size(t), axis=1)
        ts = np.atleast_1d(np.asarray(t, dtype=float))
        U = np.repeat(np.asarray(u, dtype=float)[:, None], ts.size, axis=1)
        ta, tb = float(u[0]), float(u[1])
        for ia, sig in tables:
            U[ia:ia + DEGREE + 1, :] = _local_coeffs(*sig.local(ts), ts, ta, tb)
        return U[:, 0] if scalar else U

    @property
    def time_varying(self) -> bool:
        return any(not isinstance(s, _Const) for s in self.signals)

    def vector(self, ta, tb, with_error: bool = False):
        """Input parameter vector ``[ta, tb, coefficients..., discrete values]`` for chunk [ta, tb]."""
        if tb <= ta:
            tb = ta + 1e-6 * max(1.0, abs(ta))
        u = np.zeros(len(self.layout.uin))
        err = 0.0
        if len(u):
            u[0], u[1] = ta, tb
        for sig, (_, vtype, ia, ib) in zip(self.signals, self.layout.inputs):
            c, e = sig.coeffs(ta, tb)
            err = max(err, e)
            if vtype == "real":
                u[ia:ia + DEGREE + 1] = c
            else:
                u[ia] = c
        return (u, err) if with_error else u
