"""The CasADi functions an FMU is generated from, for one state selection of a compiled model.

All functions take dense column vectors and return dense outputs, except the Jacobians of
``vlvl_jacx``, which keep their CasADi sparsity (compressed columns) and are scattered in C.

``x``: continuous states, ``z``: implicit algebraic unknowns left after causalization (``zrem``),
``p``: parameters, ``d``: [discrete variables, relations, when-pre conditions], ``u``: input
vector of the model layout (``[ta, tb, c0..c5 per Real input, discrete input values]``),
``t``: time.

=============  ====================================  ==========================================
name           inputs                                outputs
=============  ====================================  ==========================================
vlvl_deriv     x, z, p, d, u, t                      xdot
vlvl_res       x, z, p, d, u, t                      res (implicit algebraic residuals)
vlvl_jacx      x, z, p, d, u, t                      d xdot/dx, d xdot/dz, d res/dx, d res/dz (sparse)
vlvl_jvp       x, z, p, d, u, t, dx, dz, dv          dF, dR: forward derivatives of F = [xdot; y], res
vlvl_wfull     x, z, p, d, u, t                      w (every unknown at every derivative level)
vlvl_ind       w, p, d, u, t                         g (relation indicators)
vlvl_event     w, p, d, u, t                         dv, cond, fire, w_new (event update)
vlvl_out       w, p, d, u, t                         y (every recorded variable)
vlvl_init      x, z, p, d, u, t                      initial equations, their Jacobians on x and z
=============  ====================================  ==========================================

``v`` is the vector of the Real input values (the ``c0`` entries of ``u``).
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np


def _vcat(xs):
    return ca.vertcat(*xs) if len(xs) else ca.SX(0, 1)


def _dense(e):
    return ca.densify(e)


@dataclass
class FmuFunctions:
    """The CasADi functions code-generated into an FMU and the index sets they work on."""

    functions: list           # ca.Function, in the order of the table above
    states: list              # indices into w
    zrem: list
    elim: list
    real_input_u: list        # index in u of c0 of each Real input
    sp_x: np.ndarray          # structural dependency of F = [xdot; y] on x (bool, nF x nx), z eliminated
    sp_v: np.ndarray          # ... on the Real input values (nF x nv)
    n_u: int
    z_columns: list = None    # fill-reducing column order of d res / d z for the FMU's sparse LU


def z_column_order(sparsity) -> list:
    """Fill-reducing column order of ``d res / d z`` (COLAMD through SciPy's SuperLU).

    The FMU factorizes ``d res / d z`` with its columns in this order and its rows by partial
    pivoting; on Callisto the factors hold about 35 % fewer nonzeros than in the natural order, and
    every solve and refactorization costs in proportion. Column ``j`` of the ordered matrix is column
    ``order[j]`` of ``d res / d z``. The order depends on the structure only (random values make the
    numeric factorization that SciPy performs alongside regular); the natural order is the fallback.
    """
    n = sparsity.size1()
    if n == 0:
        return []
    import scipy.sparse as sps
    from scipy.sparse.linalg import splu
    rows, cols = sparsity.get_triplet()
    vals = np.random.default_rng(0).uniform(1.0, 2.0, len(rows))
    try:
        lu = splu(sps.csc_matrix((vals, (rows, cols)), shape=(n, n)), permc_spec="COLAMD")
    except RuntimeError:            # numerically singular with these values: keep the natural order
        return list(range(n))
    return [int(j) for j in np.argsort(lu.perm_c)]


def build_functions(model, dummies) -> FmuFunctions:
    L = model.layout
    info = model.partition_info(dummies)
    states, zrem, elim = list(info["states"]), list(info["zrem"]), list(info["elim"])
    x = _vcat([L.w[j] for j in states])
    z = _vcat([L.w[j] for j in zrem])
    P, D, U, t = L.P, L.D, L.U, L.t
    xdot = info["xdot"] if states else ca.SX(0, 1)
    res = info["res"]
    w_elim = info["reconstruct"](x, z, P, D, U, t) if elim else ca.SX(0, 1)
    wl = [ca.SX(0.0)] * len(L.w)
    for k, j in enumerate(states):
        wl[j] = x[k]
    for k, j in enumerate(zrem):
        wl[j] = z[k]
    for k, j in enumerate(elim):
        wl[j] = w_elim[k]
    wfull = _vcat(wl)
    args = [x, z, P, D, U, t]
    names = ["x", "z", "p", "d", "u", "t"]
    W = L.W
    wargs = [W, P, D, U, t]
    wnames = ["w", "p", "d", "u", "t"]
    y_w = model.f_out(W, P, D, U, t)
    ie_w = model.f_init_eq(W, P, D, U, t)
    ie = ca.substitute(ie_w, W, wfull) if W.numel() and ie_w.numel() else ie_w
    y = ca.substitute(y_w, W, wfull) if W.numel() else y_w
    F = ca.vertcat(xdot, y)
    real_u = [idx for (_n, vt, idx, _b) in L.inputs if vt == "real"]
    v = _vcat([L.uin[i] for i in real_u])

    def jac(a, b):
        if a.numel() == 0 or b.numel() == 0:
            return ca.SX(a.numel(), b.numel())
        return ca.jacobian(a, b)

    dx, dz, dv = ca.SX.sym("dx", x.numel()), ca.SX.sym("dz", z.numel()), ca.SX.sym("dv", v.numel())
    xzv, dxzv = ca.vertcat(x, z, v), ca.vertcat(dx, dz, dv)

    def jtimes(e):
        if e.numel() == 0 or xzv.numel() == 0:
            return ca.SX(e.numel(), 1)
        return ca.jtimes(e, xzv, dxzv)

    fns = [
        ca.Function("vlvl_deriv", args, [_dense(xdot)], names, ["xdot"]),
        ca.Function("vlvl_res", args, [_dense(res)], names, ["res"]),
        ca.Function("vlvl_jacx", args, [jac(xdot, x), jac(xdot, z), jac(res, x), jac(res, z)], names,
                    ["fx", "fz", "rx", "rz"]),
        ca.Function("vlvl_jvp", args + [dx, dz, dv], [_dense(jtimes(F)), _dense(jtimes(res))],
                    names + ["dx", "dz", "dv"], ["dF", "dR"]),
        ca.Function("vlvl_wfull", args, [_dense(wfull)], names, ["w"]),
        ca.Function("vlvl_ind", wargs, [_dense(model.f_ind(*wargs))], wnames, ["g"]),
        ca.Function("vlvl_event", wargs, [_dense(e) for e in model.f_event(*wargs)], wnames,
                    ["dv", "cond", "fire", "w_new"]),
        ca.Function("vlvl_out", wargs, [_dense(y_w)], wnames, ["y"]),
        ca.Function("vlvl_init", args, [_dense(ie), _dense(jac(ie, x)), _dense(jac(ie, z))], names,
                    ["ie", "iex", "iez"]),
    ]
    for f in fns:
        if f.has_free():
            raise RuntimeError(f"FMU export: function {f.name()} has free symbols {f.get_free()}")
    _check_input_derivatives(model, ca.vertcat(F, res), args)
    # structural dependencies of F on x and v with the implicit unknowns eliminated
    nF = F.numel()

    def spy(e):
        return np.array(ca.DM(e.sparsity(), 1).full(), dtype=bool).reshape(e.shape) if e.numel() else \
            np.zeros(e.shape, dtype=bool)

    Fx, Fz, Fv = spy(jac(F, x)), spy(jac(F, z)), spy(jac(F, v))
    Rx, Rv = spy(jac(res, x)), spy(jac(res, v))
    if len(zrem):
        zx = np.ones((len(zrem), len(zrem)), dtype=int) @ Rx.astype(int) > 0
        zv = np.ones((len(zrem), len(zrem)), dtype=int) @ Rv.astype(int) > 0
        Fx = Fx | ((Fz.astype(int) @ zx.astype(int)) > 0)
        Fv = Fv | ((Fz.astype(int) @ zv.astype(int)) > 0)
    Fx = Fx.reshape(nF, len(states))
    Fv = Fv.reshape(nF, len(real_u))
    return FmuFunctions(fns, states, zrem, elim, real_u, Fx, Fv, int(U.numel()),
                        z_column_order(jac(res, z).sparsity()))


def _check_input_derivatives(model, expr, args):
    """Refuse models that differentiate a Real input (index-raising inputs such as a Position source).

    In the FMU a Real input is the constant ``c0`` of its polynomial, so its time derivatives would
    silently be zero. A derivative shows as a nonzero sensitivity to ``c1`` at the midpoint of the
    input window, where the polynomial value itself does not depend on ``c1``.
    """
    L = model.layout
    real = [(n, idx) for (n, vt, idx, _b) in L.inputs if vt == "real"]
    if not real or expr.numel() == 0:
        return
    U = L.U
    c1 = ca.vertcat(*[L.uin[idx + 1] for _n, idx in real])
    f = ca.Function("input_derivatives", args, [ca.jacobian(expr, c1)])
    rng = np.random.default_rng(1)
    vals = []
    for a in args[:-1]:
        vals.append(rng.uniform(0.5, 1.5, a.numel()))
    vals[2] = np.asarray(L.p_values, dtype=float)          # parameters: defaults
    u = rng.uniform(0.5, 1.5, U.numel())
    u[0], u[1] = 0.0, 1.0                                   # window [0, 1]; midpoint t = 0.5
    vals[4] = u
    J = np.asarray(ca.DM(f(*vals, 0.5)).full())
    bad = [n for k, (n, _i) in enumerate(real) if np.any(np.abs(J[:, k]) > 1e-12)]
    if bad:
        from .build import FmuExportError
        raise FmuExportError(
            f"model {model.name} differentiates the input(s) {', '.join(bad)} (index reduction through an "
            "input, e.g. a Position source): FMI 2.0 inputs carry no time derivatives, so the FMU would use "
            "zero. Filter the input through states in the model (e.g. a second-order reference filter) "
            "before exporting.")
