"""Per-run metrics of a campaign and pass criteria.

A metric is either a callable ``f(result) -> float`` or a string ``"OP:NAME"`` with ``OP`` one of
``final``, ``max``, ``min``, ``maxabs``, ``mean`` (over the recorded series ``NAME``; a vector name
without index reduces over all its elements), ``tmax`` (time of the maximum) or ``event`` (1.0 if any
event description contains ``NAME``, else 0.0). Strings travel to Dask workers and fit campaign files.

A criterion ``{"metric": ("<=", 2.0)}`` makes the run pass when it holds; the table gets a ``pass``
column and the summary a pass rate with its Wilson 95 % confidence interval.
"""
from __future__ import annotations

import math
import operator

import numpy as np

from ..core.errors import VlvlError

_OPS = {"final", "max", "min", "maxabs", "mean", "tmax", "event"}
_CMP = {"<": operator.lt, "<=": operator.le, ">": operator.gt, ">=": operator.ge}


class MetricError(VlvlError):
    """A metric or criterion is malformed or names a signal the result does not have."""


def check_metric(name, spec):
    if callable(spec):
        return
    if not isinstance(spec, str) or ":" not in spec or spec.split(":", 1)[0] not in _OPS:
        raise MetricError(f"metric '{name}': {spec!r} is neither a callable nor 'OP:NAME' with OP in "
                          f"{', '.join(sorted(_OPS))}")


def evaluate(spec, res) -> float:
    """Value of one metric on a result."""
    if callable(spec):
        return float(spec(res))
    op, name = spec.split(":", 1)
    if op == "event":
        return float(any(name in d for _, d in res.events))
    y = np.asarray(res[name], dtype=float)
    if y.ndim > 1:
        y = y.reshape(len(res.t), -1)
    if op == "final":
        return float(np.max(y[-1])) if y.ndim > 1 else float(y[-1])
    if op == "max":
        return float(np.max(y))
    if op == "min":
        return float(np.min(y))
    if op == "maxabs":
        return float(np.max(np.abs(y)))
    if op == "mean":
        return float(np.mean(y))
    if op == "tmax":
        k = int(np.argmax(y if y.ndim == 1 else np.max(y, axis=1)))
        return float(res.t[k])
    raise MetricError(f"unknown metric operator '{op}'")


def check_criteria(criteria, metrics):
    out = {}
    for name, crit in (criteria or {}).items():
        if name not in metrics:
            raise MetricError(f"criterion on '{name}': no such metric (metrics: {', '.join(metrics) or 'none'})")
        if isinstance(crit, str):
            parts = crit.split()
            crit = (parts[0], parts[1]) if len(parts) == 2 else crit
        if not (isinstance(crit, (tuple, list)) and len(crit) == 2 and crit[0] in _CMP):
            raise MetricError(f"criterion on '{name}': expected (op, value) with op in {', '.join(_CMP)}, "
                              f"got {crit!r}")
        out[name] = (crit[0], float(crit[1]))
    return out


def passes(row, criteria) -> bool:
    for name, (op, val) in criteria.items():
        v = row.get(name)
        if v is None or not isinstance(v, float) or math.isnan(v) or not _CMP[op](v, val):
            return False
    return True


def wilson(k: int, n: int, z: float = 1.959963984540054):
    """Wilson score interval of a binomial proportion k/n (default 95 %)."""
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    den = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (max(0.0, centre - half), min(1.0, centre + half))
