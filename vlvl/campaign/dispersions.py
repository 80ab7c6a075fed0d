"""Dispersions: the random laws of a Monte-Carlo campaign, and their text form.

Every law draws from a NumPy ``Generator`` that the campaign derives from ``(seed, run index)``
alone, so a run's sample does not depend on the number of workers, their order, or the other runs:
run ``k`` can be reproduced alone with :meth:`vlvl.campaign.Campaign.sample`.

Text form (command line ``--set PATH=DIST``, campaign files, scenario definitions)::

    normal(mean, std)            uniform(low, high)          tnormal(mean, std, low, high)
    choice(v1, v2, ...)          const(value)
    correlated(m1, m2, ...; s1, s2, ...; rho)    (a group under a tuple of targets: means, standard
                                                  deviations, one correlation coefficient for every pair)
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..core.errors import VlvlError


class DispersionError(VlvlError):
    """A dispersion is malformed (unknown law, bad arguments, unknown target)."""


class Dispersion:
    """Base class: ``draw(rng)`` returns one value (float or array for a group)."""

    def draw(self, rng: np.random.Generator):
        raise NotImplementedError


def _num(x, what):
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise DispersionError(f"{what}: {x!r} is not a number") from None
    if not np.isfinite(v):
        raise DispersionError(f"{what}: {v} is not finite")
    return v


@dataclass(frozen=True)
class Normal(Dispersion):
    """Normal law N(mean, std²)."""
    mean: float
    std: float

    def __post_init__(self):
        if _num(self.std, "normal std") < 0:
            raise DispersionError(f"normal({self.mean}, {self.std}): std must be >= 0")

    def draw(self, rng):
        return float(rng.normal(self.mean, self.std))


@dataclass(frozen=True)
class Uniform(Dispersion):
    """Uniform law on [low, high]."""
    low: float
    high: float

    def __post_init__(self):
        if not _num(self.low, "uniform low") <= _num(self.high, "uniform high"):
            raise DispersionError(f"uniform({self.low}, {self.high}): low must be <= high")

    def draw(self, rng):
        return float(rng.uniform(self.low, self.high))


@dataclass(frozen=True)
class TruncatedNormal(Dispersion):
    """Normal law N(mean, std²) restricted to [low, high] (inverse-CDF sampling, exact)."""
    mean: float
    std: float
    low: float
    high: float

    def __post_init__(self):
        if _num(self.std, "tnormal std") <= 0 or not _num(self.low, "tnormal low") < _num(self.high, "tnormal high"):
            raise DispersionError(f"tnormal({self.mean}, {self.std}, {self.low}, {self.high}): needs std > 0 "
                                  f"and low < high")

    def draw(self, rng):
        from scipy.stats import truncnorm
        a, b = (self.low - self.mean) / self.std, (self.high - self.mean) / self.std
        return float(truncnorm.ppf(rng.uniform(), a, b, loc=self.mean, scale=self.std))


@dataclass(frozen=True)
class Choice(Dispersion):
    """Discrete choice among ``values`` with probabilities ``p`` (default equal)."""
    values: tuple
    p: tuple | None = None

    def __post_init__(self):
        if not self.values:
            raise DispersionError("choice(): needs at least one value")
        if self.p is not None:
            p = np.asarray(self.p, dtype=float)
            if len(p) != len(self.values) or np.any(p < 0) or abs(p.sum() - 1.0) > 1e-9:
                raise DispersionError(f"choice: probabilities {self.p} must be >= 0, one per value, sum 1")

    def draw(self, rng):
        k = int(rng.choice(len(self.values), p=None if self.p is None else np.asarray(self.p, dtype=float)))
        return self.values[k]


@dataclass(frozen=True)
class Const(Dispersion):
    """A fixed value (handy to override a scenario's dispersion without removing it)."""
    value: float

    def draw(self, rng):
        return self.value


@dataclass(frozen=True)
class Correlated(Dispersion):
    """Correlated normal group: one multivariate normal draw for several targets.

    Use it under a tuple key: ``{("dryBody.m", "dryBody.r_CM[3]"): Correlated([m, z], cov)}``.
    """
    mean: tuple
    cov: tuple

    def __post_init__(self):
        mu = np.asarray(self.mean, dtype=float)
        C = np.asarray(self.cov, dtype=float)
        if C.shape != (mu.size, mu.size) or not np.allclose(C, C.T):
            raise DispersionError(f"correlated: cov must be a symmetric {mu.size}x{mu.size} matrix")
        if np.min(np.linalg.eigvalsh(C)) < -1e-12 * max(1.0, np.abs(C).max()):
            raise DispersionError("correlated: cov must be positive semi-definite")

    def draw(self, rng):
        return rng.multivariate_normal(np.asarray(self.mean, float), np.asarray(self.cov, float),
                                       method="eigh")


_LAWS = {"normal": (Normal, 2), "uniform": (Uniform, 2), "tnormal": (TruncatedNormal, 4),
         "choice": (Choice, None), "const": (Const, 1)}


def _correlated_text(text, body):
    parts = [p.strip() for p in body.split(";")]
    if len(parts) != 3:
        raise DispersionError(f"dispersion '{text}': correlated takes 'means; stds; rho' (three parts "
                              f"separated by ';'), got {len(parts)}")
    mu, sd = ([_num(a, f"dispersion '{text}'") for a in part.split(",") if a.strip()] for part in parts[:2])
    rho = _num(parts[2], f"dispersion '{text}' rho")
    if len(mu) < 2 or len(sd) != len(mu):
        raise DispersionError(f"dispersion '{text}': correlated needs as many stds as means (two or more), "
                              f"got {len(mu)} means and {len(sd)} stds")
    if min(sd) < 0 or not -1.0 <= rho <= 1.0:
        raise DispersionError(f"dispersion '{text}': stds must be >= 0 and rho within [-1, 1]")
    n = len(mu)
    corr = np.full((n, n), rho) + (1.0 - rho) * np.eye(n)
    if np.min(np.linalg.eigvalsh(corr)) < -1e-12:
        raise DispersionError(f"dispersion '{text}': rho = {rho:g} gives no valid correlation matrix for "
                              f"{n} targets (needs rho >= {-1.0 / (n - 1):.4g})")
    cov = corr * np.outer(sd, sd)
    return Correlated(tuple(mu), tuple(map(tuple, cov)))


def parse(text) -> Dispersion:
    """A dispersion from its text form (``normal(2700, 30)``), or a Dispersion / number unchanged."""
    if isinstance(text, Dispersion):
        return text
    if isinstance(text, (int, float)) and not isinstance(text, bool):
        return Const(float(text))
    if not isinstance(text, str):
        raise DispersionError(f"dispersion {text!r}: expected a law such as normal(mean, std)")
    m = re.fullmatch(r"\s*([a-z]+)\s*\((.*)\)\s*", text)
    if not m or (m.group(1) not in _LAWS and m.group(1) != "correlated"):
        raise DispersionError(f"dispersion '{text}': expected one of " +
                              ", ".join(f"{k}(...)" for k in (*_LAWS, "correlated")))
    if m.group(1) == "correlated":
        return _correlated_text(text, m.group(2))
    law, nargs = _LAWS[m.group(1)]
    args = [a.strip() for a in m.group(2).split(",") if a.strip()]
    if nargs is not None and len(args) != nargs:
        raise DispersionError(f"dispersion '{text}': {m.group(1)} takes {nargs} numbers, got {len(args)}")
    if law is Choice:
        return Choice(tuple(_num(a, f"dispersion '{text}'") for a in args))
    return law(*[_num(a, f"dispersion '{text}'") for a in args])
