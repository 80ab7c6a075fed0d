"""Output projection: the implicit algebraic unknowns at interpolated output points are re-solved
for the states there, so the model's equations hold at every output row as at IDAS's steps.

The model: one state driving a ring of ``N`` cubic equations (one strongly connected block that
the causalization leaves to IDAS as ``N`` implicit unknowns),

    y_i + 0.1 y_i^3 + 0.1 y_{i+1 mod N} = (1 + 0.01 i) x,      x' = -0.5 x + cos(3 t).

Interpolated between IDAS steps the ring's residual is of the integration tolerance's size; after
the projection it is round-off. ``N = 8`` takes the exact dense Newton step, ``N = 48`` the
simplified sparse Newton of one CasADi function per chunk.
"""
from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.core import projection


class CubicRing(vl.Component):
    """x' = -0.5 x + cos(3 t) with a ring of N cubic algebraic equations in y driven by x."""

    def __init__(self, n=8, **kw):
        super().__init__(**kw)
        self.x = vl.Variable(1.0, fixed=True)
        self.y = vl.Variable([0.8] * n)
        self._n = n

    def equations(self):
        n = self._n
        self.eq(self.der(self.x), -0.5 * self.x + ca.cos(3.0 * self.time))
        for i in range(n):
            yi = self.y[i]
            self.eq(yi + 0.1 * yi ** 3 + 0.1 * self.y[(i + 1) % n], (1.0 + 0.01 * i) * self.x)


def ring_residual(res, n):
    x = res["x"]
    y = np.array([res[f"y[{i + 1}]"] for i in range(n)])
    r = y + 0.1 * y ** 3 + 0.1 * np.roll(y, -1, axis=0) - (1.0 + 0.01 * np.arange(n))[:, None] * x[None, :]
    return np.max(np.abs(r))


@pytest.mark.parametrize("n", [8, 48])
def test_ring_equations_hold_to_round_off_at_every_output(n, monkeypatch):
    model = vl.compile(CubicRing(n))
    zrem = model.partition_info(model.default_dummies)["zrem"]
    assert len(zrem) == n                            # all of y is implicit, left to IDAS
    assert (n <= projection.DENSE_PROJECTION) == (n == 8)
    res = model.simulate(t_end=4.0, dt_out=0.01)
    assert len(res.t) == 401
    assert ring_residual(res, n) < 1e-12
    # the solution itself: x against the closed form of the linear ODE
    t = res.t
    exact = (np.exp(-0.5 * t) * (1.0 - 0.5 / 9.25) + (0.5 * np.cos(3 * t) + 3.0 * np.sin(3 * t)) / 9.25)
    assert np.max(np.abs(res["x"] - exact)) < 1e-6
    # without the projection the interpolated ring misses its equations by far more
    monkeypatch.setattr("vlvl.core.simulator.project", lambda m, dm, ev, X, Z, *a: Z)
    raw = vl.compile(CubicRing(n)).simulate(t_end=4.0, dt_out=0.01)
    assert ring_residual(raw, n) > 1e-10


def _projection_args(model):
    """State selection, evaluator cache and the parameter, discrete and input vectors of a model."""
    from vlvl.core.evaluation import EvaluatorCache
    L = model.layout
    return (model.default_dummies, EvaluatorCache(), model.parameter_vector(None), np.zeros(L.nd),
            np.zeros(L.U.numel()))


def test_projection_keeps_points_it_cannot_improve():
    """Non-finite interpolated values (or a Jacobian CSparse refuses) leave the points as they
    are: the projection never turns a value into NaN, nor raises."""
    model = vl.compile(CubicRing(48))
    dummies, ev, p, d, u = _projection_args(model)
    n = 5
    tt = np.linspace(0.0, 1.0, n)
    X = np.ones((1, n))
    Z = np.full((48, n), np.nan)
    assert np.all(np.isnan(projection.project(model, dummies, ev, X, Z, p, d, u, False, tt)))
    # a good guess is improved, a bad column (NaN, the middle of its 8-point segment) is kept
    # beside it; its segment borrows the other segment's Jacobian
    n = 16
    X, tt = np.ones((1, n)), np.linspace(0.0, 1.0, n)
    Z = np.full((48, n), 0.8)
    Z[:, 4] = np.nan
    out = projection.project(model, dummies, ev, X, Z, p, d, u, False, tt)
    assert np.all(np.isnan(out[:, 4])) and np.all(np.isfinite(np.delete(out, 4, axis=1)))
    f_res = projection.projector(model, dummies)[0]
    for k in (0, 3, 5, 7, 8, 15):
        r0 = np.abs(np.asarray(f_res(X[:, k], Z[:, k], p, d, u, tt[k]))).max()
        r = np.abs(np.asarray(f_res(X[:, k], out[:, k], p, d, u, tt[k]))).max()
        assert r < 1e-2 * r0, (k, r, r0)       # three chord steps from far (0.54): improved


class ProductRing(CubicRing):
    """A ring whose Jacobian vanishes at y = 0: y_i^3 + 0.1 y_i y_{i+1} = (1 + 0.01 i) x."""

    def equations(self):
        n = self._n
        self.eq(self.der(self.x), -0.5 * self.x + ca.cos(3.0 * self.time))
        for i in range(n):
            yi = self.y[i]
            self.eq(yi ** 3 + 0.1 * yi * self.y[(i + 1) % n], (1.0 + 0.01 * i) * self.x)


def test_dense_projection_keeps_a_singular_point_and_improves_the_others():
    """Up to 32 unknowns the Newton step is one batched dense solve; a point whose Jacobian is
    exactly singular (here y = 0, where every entry vanishes) is kept as it is and the other
    points of the chunk are still improved (one singular matrix used to fail the whole batch)."""
    model = vl.compile(ProductRing(8))
    dummies, ev, p, d, u = _projection_args(model)
    n = 6
    tt = np.linspace(0.0, 1.0, n)
    X = np.ones((1, n))
    Z = np.full((8, n), 0.95)
    Z[:, 2] = 0.0
    out = projection.project(model, dummies, ev, X, Z, p, d, u, False, tt)
    assert np.array_equal(out[:, 2], Z[:, 2])
    f_res = projection.projector(model, dummies)[0]
    for k in (0, 1, 3, 4, 5):
        r0 = np.abs(np.asarray(f_res(X[:, k], Z[:, k], p, d, u, tt[k]))).max()
        r = np.abs(np.asarray(f_res(X[:, k], out[:, k], p, d, u, tt[k]))).max()
        assert r < 0.2 * r0, (k, r, r0)       # one exact Newton step from 0.95 (root near 0.96)
