"""Consistent implicit algebraic unknowns at interpolated output points.

Between its steps IDAS interpolates its history; at an output point that is not a step the
interpolated algebraic unknowns then satisfy their equations only to the integration tolerance (a
tank's mass-moment balance to 3e-8 where it holds to 1e-16 at the steps). :func:`project`
re-solves the implicit algebraic unknowns left to IDAS (``zrem`` of the state selection) for the
interpolated states at every point of a chunk, so identities hold at the outputs as at the steps.

Two ways, by the size of the implicit system:

* up to ``DENSE_PROJECTION`` unknowns, one exact Newton step per point, batched dense LU in NumPy
  (the Jacobian of every point; quadratic convergence from an error of the tolerance's size);
* above, a simplified Newton iteration (``NEWTON_ITERATIONS`` steps) with the Jacobian of the
  chunk's middle point for every point, built as one CasADi function per chunk length: the
  residual of all points (the compiled DAE function where code generation built it), a sparse factorization
  (``LINSOL``) and the solves for every point run in one call, without Python in between. The last
  iterate's residual is not evaluated: a point is kept where the residual before the last step
  has fallen and the last step is no longer than the one before (the iteration contracts).

A point whose residual the projection does not reduce (or makes non-finite) keeps its
interpolated value.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

#: Implicit systems up to this size are projected with an exact, batched dense Newton step.
DENSE_PROJECTION = 32
#: Simplified Newton steps of the sparse projection.
NEWTON_ITERATIONS = 3
#: Points of a chunk that share one Jacobian (that of their middle point) in the sparse projection:
#: over a segment the states move little, and each step reduces the interpolation error by orders
#: (one Jacobian for a chunk of 256 points reduced it by 6 per step on a ring of cubic equations).
SEGMENT = 8
#: CasADi linear solver plugin of the sparse projection (sparse QR: the fastest factorization of
#: the ones built into CasADi for these systems).
LINSOL = "qr"


def projector(model, dummies):
    """Residual of the implicit algebraic unknowns left to IDAS and its Jacobian with respect to
    them, functions of ``(x, z, p, d, u, t)`` for one state selection, with the Jacobian's
    structure ``(rows, cols)`` (cached on the model)."""
    key = ("projector", dummies)
    fn = model._integrators.get(key)
    if fn is None:
        L = model.layout
        info = model.partition_info(dummies)
        x = ca.vertcat(*[L.w[j] for j in info["states"]]) if info["states"] else ca.SX.sym("no_state", 0)
        z = ca.vertcat(*[L.w[j] for j in info["zrem"]])
        args = [x, z, L.P, L.D, L.U, L.t]
        jac = ca.Function("z_jacobian", args, [ca.jacobian(info["res"], z)])
        sp_j = jac.sparsity_out(0)
        fn = (ca.Function("z_residual", args, [info["res"]]), jac,
              (np.asarray(sp_j.row()), np.asarray(sp_j.get_col())))
        model._integrators[key] = fn
    return fn


def _segments(n):
    """``(start, stop, middle)`` of the segments of ``n`` points that share one Jacobian."""
    out = []
    for a in range(0, n, SEGMENT):
        b = min(n, a + SEGMENT)
        out.append((a, b, a + (b - a) // 2))
    return out


def _newton_function(model, dummies, n, dae, um):
    """The simplified Newton iteration over ``n`` points as one CasADi function (cached).

    Inputs ``(X, Z, p, d, u, t, pd, jac)``: states and interpolated unknowns ``(rows, n)``, the
    parameter and discrete vectors, the inputs at the points (``(nu, n)`` when ``um``, else one
    column), the times ``(1, n)``, the DAE's parameter vector ``[p, d, u_chunk]`` (read when
    ``dae`` is the compiled DAE function) and the structural nonzeros of the Jacobian at the
    middle of each segment (:func:`_segments`), one column each. Outputs the iterate, the
    residual before and after.
    """
    key = ("projection_newton", dummies, int(n), dae is not None, bool(um))
    fn = model._integrators.get(key)
    if fn is not None:
        return fn
    f_res, f_jac, _ = projector(model, dummies)
    nx, nz = f_res.size1_in(0), f_res.size1_in(1)
    X = ca.MX.sym("x", nx, n)
    Z = ca.MX.sym("z", nz, n)
    P = ca.MX.sym("p", f_res.size1_in(2))
    D = ca.MX.sym("d", f_res.size1_in(3))
    U = ca.MX.sym("u", f_res.size1_in(4), n if um else 1)
    T = ca.MX.sym("t", 1, n)
    sp_j = f_jac.sparsity_out(0)
    segs = _segments(n)
    jnz = ca.MX.sym("jac", sp_j.nnz(), len(segs))
    if dae is not None:
        # the compiled DAE's "alg" output at tau = 0 with the map t = c = t_k (dt = 1)
        PD = ca.MX.sym("pd", dae.size1_in(3))
        dae_m = dae.map(f"{dae.name()}_alg{n}", "serial", n, [0, 3], [])
        XD = X if nx else ca.MX.zeros(dae.size1_in(1), n)
        UU = ca.vertcat(ca.MX.ones(1, n), T)

        def resid(Zc):
            return dae_m.call([ca.MX(0.0), XD, Zc, PD, UU])[1]
    else:
        PD = ca.MX.sym("pd", 0)
        res_m = f_res.map(f"z_residual_map{n}", "serial", n, [2, 3] + ([] if um else [4]), [])

        def resid(Zc):
            return res_m.call([X, Zc, P, D, U, T])[0]

    linsol = ca.Linsol("z_projection_lu", LINSOL, sp_j)
    Js = [ca.MX(sp_j, jnz[:, s]) for s in range(len(segs))]
    R0 = resid(Z)
    Zk, Rk = Z, R0
    steps = []
    for it in range(NEWTON_ITERATIONS):
        steps.append(ca.horzcat(*[linsol.solve(J, Rk[:, a:b]) for J, (a, b, _) in zip(Js, segs)]))
        Zk = Zk - steps[-1]
        if it < NEWTON_ITERATIONS - 1:
            Rk = resid(Zk)        # the last iterate's residual is not evaluated (see project)
    prev = steps[-2] if len(steps) > 1 else ca.MX.inf(nz, n)
    fn = ca.Function(f"z_projection{n}", [X, Z, P, D, U, T, PD, jnz], [Zk, R0, Rk, prev, steps[-1]],
                     ["x", "z", "p", "d", "u", "t", "pd", "jac"], ["z_new", "r0", "r_last", "step_prev", "step_last"])
    model._integrators[key] = fn
    return fn


def project(model, dummies, ev, X, Z, p, d, uc, um, tt, dae=None, pd=None):
    """The implicit algebraic unknowns ``Z`` (``(nz, n)``) at the times ``tt``, re-solved for
    the states ``X`` there.

    Parameters
    ----------
    model : Model
        The compiled model.
    dummies : tuple
        The state selection.
    ev : EvaluatorCache
        The run's evaluators.
    X, Z : numpy.ndarray
        States ``(nx, n)`` and interpolated implicit algebraic unknowns ``(nz, n)``.
    p, d : numpy.ndarray
        Parameter and discrete vectors.
    uc, um
        Inputs at the points and whether they vary by point (``Simulation._u_cols``).
    tt : numpy.ndarray
        Model times of the points.
    dae : casadi.Function, optional
        The compiled DAE function (its residual is used where given), with ``pd`` its parameter
        vector ``[p, d, u_chunk]``.

    Returns
    -------
    numpy.ndarray
        The projected unknowns ``(nz, n)``; points not improved keep their value in ``Z``.
    """
    n = X.shape[1]
    nz = Z.shape[0]
    f_res, f_jac, (rows, cols) = projector(model, dummies)
    mapped = (True, True, False, False, um, True)
    with np.errstate(all="ignore"):
        if nz <= DENSE_PROJECTION:
            R = ev.get(f_res, n, mapped)(X, Z, p, d, uc, tt)[0].reshape(-1, n)
            if not np.any(R):
                return Z
            NZ = ev.get(f_jac, n, mapped).nonzeros_first(X, Z, p, d, uc, tt).reshape(n, -1)
            A = np.zeros((n, nz, nz))
            A[:, rows, cols] = NZ
            try:
                S = np.linalg.solve(A, -R.T[:, :, None])[:, :, 0]
            except np.linalg.LinAlgError:
                # one singular point fails the batch: solve point by point, keep the singular ones
                S = np.full((n, nz), np.nan)
                for k in range(n):
                    try:
                        S[k] = np.linalg.solve(A[k], -R[:, k])
                    except np.linalg.LinAlgError:
                        pass
            Zn = Z + S.T
            R1 = ev.get(f_res, n, mapped)(X, Zn, p, d, uc, tt)[0].reshape(-1, n)
        else:
            ks = [k for _, _, k in _segments(n)]
            u_k = uc[:, ks] if um else uc
            jac = ev.get(f_jac, len(ks), mapped).nonzeros_first(X[:, ks], Z[:, ks], p, d, u_k, tt[ks])
            jac = jac.reshape(len(ks), -1).T
            good = np.flatnonzero(np.isfinite(jac).all(axis=0))
            if not good.size:
                return Z
            if good.size < len(ks):
                # a segment whose middle is not finite borrows the nearest finite Jacobian (a
                # chord step; its points are kept unless their residual falls)
                near = good[np.abs(good[None, :] - np.arange(len(ks))[:, None]).argmin(axis=1)]
                jac = jac[:, near]
            fn = _newton_function(model, dummies, n, dae, um)
            try:
                Zn, R, R1, S1, S2 = ev.get(fn)(X, Z, p, d, uc, tt.reshape(1, -1),
                                               pd if dae is not None else np.zeros(0), jac)
            except RuntimeError:           # a singular Jacobian (CSparse refuses to factorize)
                return Z
            Zn, R, R1, S1, S2 = (a.reshape(nz, n) for a in (Zn, R, R1, S1, S2))
            # kept where the residual before the last step has fallen and the steps contract (an
            # iteration that converges): the last iterate's residual is not evaluated, one
            # residual evaluation of every point less (a quarter of the projection); a last step
            # at round-off (1e-12 of the unknowns) passes whatever the one before
            with np.errstate(invalid="ignore"):
                floor = 1e-12 * (1.0 + np.abs(Zn).max(axis=0))
                contracts = np.abs(S2).max(axis=0) <= np.maximum(np.abs(S1).max(axis=0), floor)
            ok = np.isfinite(Zn).all(axis=0) & contracts & (np.abs(R1).max(axis=0) <= np.abs(R).max(axis=0))
            return np.where(ok[None, :], Zn, Z)
        ok = np.isfinite(Zn).all(axis=0) & (np.abs(R1).max(axis=0) <= np.abs(R).max(axis=0))
    return np.where(ok[None, :], Zn, Z)
