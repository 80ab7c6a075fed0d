"""Simulation results: time series of every recorded variable, events and solver statistics."""
from __future__ import annotations

import csv
import re

import numpy as np

from .errors import VlvlError


class Result:
    """Time series of one run.

    Attributes
    ----------
    t : ndarray
        Time (s). Event instants appear twice (left and right limits).
    events : list of (float, str)
        Time and description of every event.
    stats : dict
        Solver statistics: steps, residual evaluations, Jacobians, events, wall time.
    """

    def __init__(self, model_name, t, names, values, events, stats, params=None, units=None):
        self.model_name = model_name
        self.t = np.asarray(t, dtype=float)
        self._names = list(names)
        self._index = {n: k for k, n in enumerate(self._names)}
        self._values = np.asarray(values, dtype=float).reshape(len(self.t), len(self._names))
        self.events = list(events)
        self.stats = dict(stats)
        self.params = dict(params or {})
        self.units = dict(units or {})

    def names(self) -> list[str]:
        """Every recorded name (dotted paths, 1-based indices)."""
        return list(self._names)

    def __contains__(self, name):
        return name in self._index or name in self.params or bool(self._elements(name))

    def _elements(self, name):
        pat = re.compile(re.escape(name) + r"\[(\d+)(?:,(\d+))?\]$")
        out = []
        for n in self._names:
            m = pat.match(n)
            if m:
                out.append((n, int(m.group(1)), int(m.group(2)) if m.group(2) else None))
        return out

    def __getitem__(self, name: str) -> np.ndarray:
        """Values over ``t``. A vector name without index returns an (n, dim) array."""
        if name == "time":
            return self.t.copy()
        k = self._index.get(name)
        if k is not None:
            return self._values[:, k].copy()
        if name in self.params:
            return np.full(self.t.shape, self.params[name])
        elems = self._elements(name)
        if elems:
            if elems[0][2] is None:
                elems.sort(key=lambda e: e[1])
                return np.stack([self._values[:, self._index[n]] for n, _, _ in elems], axis=1)
            rows = max(e[1] for e in elems)
            cols = max(e[2] for e in elems)
            out = np.zeros((len(self.t), rows, cols))
            for n, i, j in elems:
                out[:, i - 1, j - 1] = self._values[:, self._index[n]]
            return out
        close = [n for n in self._names if name.rsplit(".", 1)[-1] in n][:8]
        raise VlvlError(f"'{name}' is not recorded in this result" +
                        (f"; similar names: {', '.join(close)}" if close else ""))

    def final(self, name: str):
        """Value at the end of the run."""
        return self[name][-1]

    def at(self, name, t: float | None = None):
        """Value of ``name`` at time ``t`` (linear interpolation; right limit at events).

        ``res.at(t)`` with a time alone gives a :class:`~vlvl.core.linearize.Snapshot` of every
        recorded value, for ``model.linearize(at=res.at(t))`` or ``model.operating_point(...)``.
        """
        if t is None and not isinstance(name, str):
            from .linearize import Snapshot
            tq = float(name)
            return Snapshot(tq, {n: self.at(n, tq) for n in self._names}, dict(self.params), self.model_name)
        tt = self.t
        y = self[name]
        k = np.searchsorted(tt, t, side="right")
        if k <= 0:
            return float(y[0])
        if k >= len(tt):
            return float(y[-1])
        t0, t1 = tt[k - 1], tt[k]
        if t1 == t0:
            return float(y[k])
        return float(y[k - 1] + (y[k] - y[k - 1]) * (t - t0) / (t1 - t0))

    def to_csv(self, path, names=None):
        """Write ``time`` and the chosen variables (default: all) to a CSV file."""
        names = list(names) if names is not None else self._names
        cols = [self[n] for n in names]
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["time"] + names)
            for k in range(len(self.t)):
                w.writerow([repr(float(self.t[k]))] + [repr(float(c[k])) for c in cols])
        return path

    def to_mcap(self, path, **kw):
        """Write a Foxglove-readable MCAP log (see :mod:`vlvl.apps.mcap_log`)."""
        from ..apps.mcap_log import write_mcap
        return write_mcap(self, path, **kw)

    def __repr__(self):
        return (f"<Result {self.model_name}: {len(self.t)} rows, {len(self._names)} variables, "
                f"{len(self.events)} events, t={self.t[0] if len(self.t) else 0:g}..{self.t[-1] if len(self.t) else 0:g}>")
