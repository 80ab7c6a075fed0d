"""The simulation loop: IDAS on continuous segments, exact event handling in between.

Mechanism (owned by vlvl; CasADi's experimental integrator events are not used):

* The index-1 DAE is integrated in scaled time: each output interval is one
  unit of ``tau`` and ``t = c_k + dt_k * tau``, so one CasADi IDAS integrator
  serves every grid without rebuilding; uniform intervals do not restart IDAS.
* After each chunk every zero-crossing indicator is checked at every
  detection point, in both directions, against the current relation values.
  A cubic Hermite test on indicator values and rates also catches a pair of
  crossings inside one detection interval.
* A crossing is localized by re-integrating its bracket on a sub-grid until
  the bracket is below ``event_tol``; the state right after the crossing is
  kept, relations are updated and the event iteration (``when`` clauses,
  ``reinit``, discrete equations, ``pre``) runs until nothing changes.
  Chattering raises :class:`~vlvl.core.errors.ZenoError`.
* Time events (input breakpoints, Boolean input switches) end a chunk exactly.
* Any failure raises :class:`~vlvl.core.errors.SimulationError` with the
  time, the component and the partial :class:`~vlvl.core.result.Result`.
"""
from __future__ import annotations

import os
import re
import sys
import tempfile
import time as _time

import casadi as ca
import numpy as np

from .errors import InitializationError, SimulationError, VlvlError, ZenoError
from .index_reduction import select_dummies, selection_has_choice, selection_quality
from .initialization import solve_initial, start_vector
from .inputs import InputSet
from .result import Result

_LEVELS = (1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024)


def _diag(v):
    import scipy.sparse as sp
    return sp.diags(np.asarray(v, dtype=float))


class _captured_stderr:
    """Capture what SUNDIALS prints on file descriptor 2 during a call (kept for error messages)."""

    def __init__(self, sink: list):
        self.sink = sink

    def __enter__(self):
        try:
            sys.stderr.flush()
            self.saved = os.dup(2)
            self.tmp = tempfile.TemporaryFile(mode="w+b")
            os.dup2(self.tmp.fileno(), 2)
        except OSError:
            self.saved = None
        return self

    def __exit__(self, *exc):
        if self.saved is None:
            return False
        os.dup2(self.saved, 2)
        os.close(self.saved)
        self.tmp.seek(0)
        text = self.tmp.read().decode(errors="replace").strip()
        self.tmp.close()
        if text:
            self.sink.append(text)
            del self.sink[:-20]
        return False


class _Progress:
    def __init__(self, enabled, t0, t1):
        self.enabled = enabled
        self.t0, self.t1 = t0, t1
        self.start = _time.perf_counter()
        self.last = 0.0
        self.shown = False

    def update(self, t):
        if not self.enabled:
            return
        now = _time.perf_counter()
        if now - self.start < 1.0 or now - self.last < 0.2:
            return
        self.last = now
        frac = (t - self.t0) / (self.t1 - self.t0) if self.t1 > self.t0 else 1.0
        bar = "#" * int(30 * frac)
        sys.stderr.write(f"\r  [{bar:<30}] {100 * frac:5.1f}%  t = {t:.3f} s  wall {now - self.start:.1f} s")
        sys.stderr.flush()
        self.shown = True

    def close(self):
        if self.shown:
            sys.stderr.write("\n")
            sys.stderr.flush()


class Simulation:
    """One run of a compiled model. Holds all numeric state; the model stays immutable."""

    def __init__(self, model, *, t_start, t_end, dt_out, inputs, params, start, rtol, atol, progress,
                 max_events, event_rows, detect_dt, chunk):
        if not (np.isfinite(t_start) and np.isfinite(t_end)) or t_end <= t_start:
            raise VlvlError(f"simulate(): t_end ({t_end}) must be finite and greater than t_start ({t_start})")
        self.m = model
        self.t0, self.t1 = float(t_start), float(t_end)
        span = self.t1 - self.t0
        self.dt_out = float(dt_out) if dt_out else span / 500.0
        if self.dt_out <= 0:
            raise VlvlError("simulate(): dt_out must be positive")
        self.detect_dt = float(detect_dt) if detect_dt else min(self.dt_out, span / 100.0)
        self.rtol, self.atol = float(rtol), float(atol)
        self.params_in = params
        self.p = model.parameter_vector(params)
        self.start = start
        self.inputs = InputSet(model.layout, inputs, self.t0, self.t1)
        self.progress = _Progress(progress, self.t0, self.t1)
        self.max_events = max_events
        self.event_rows = event_rows
        self.chunk = max(1, min(int(chunk), _LEVELS[-1]))
        self.event_tol = 1e-10
        self.opts_key = (("abstol", self.atol), ("reltol", self.rtol), ("max_num_steps", 20000),
                         ("calc_ic", True), ("disable_internal_warnings", True),
                         ("show_eval_warnings", False))
        # fallbacks, tried in order when a call fails: (1) skip IDACalcIC (every restart is already
        # consistent; CalcIC's line search can fail spuriously on states near zero), (2) keep algebraic
        # unknowns out of the error test (restarts where they change fast from ~0)
        no_ic = tuple((k, False if k == "calc_ic" else v) for k, v in self.opts_key)
        self.opts_fallbacks = (no_ic, self.opts_key + (("suppress_algebraic", True),),
                               no_ic + (("suppress_algebraic", True),))
        self._opts_order = [self.opts_key, *self.opts_fallbacks]
        self.cur_chunk = min(16, self.chunk)
        self.input_tol = max(1e-3 * self.rtol, 1e-13)
        # outputs
        self.rows_t, self.rows_w, self.rows_d, self.rows_u = [], [], [], []
        self.events = []
        self._solver_messages = []
        self.stats = {"steps": 0, "residual_evaluations": 0, "jacobian_evaluations": 0, "integrator_calls": 0,
                      "events": 0, "state_events": 0, "time_events": 0, "event_iterations": 0,
                      "state_reselections": 0, "robust_calls": 0,
                      "silent_relation_updates": 0}
        L = model.layout
        self.nv, self.nr, self.nc = len(L.dv), len(L.r), len(L.c)
        self.strict = model.relation_strict

    # ------------------------------------------------------------------ helpers
    def _grid(self):
        n = int(np.floor((self.t1 - self.t0) / self.dt_out + 1e-9))
        g = self.t0 + self.dt_out * np.arange(n + 1)
        if self.t1 - g[-1] > 1e-9 * self.dt_out:
            g = np.append(g, self.t1)
        else:
            g[-1] = self.t1
        return g

    def _rel_from_g(self, g, r_old, crossed=None):
        """Relation values from indicators, with hysteresis around zero."""
        eps = 1e-12
        r = np.where(self.strict, g > 0, g >= 0).astype(float)
        if r_old is not None:
            near = np.abs(g) <= eps
            r[near] = r_old[near]
        if crossed is not None:
            for i, val in crossed.items():
                r[i] = val
        return r

    def _d(self, dv, r, c):
        return np.concatenate([dv, r, c])

    def _record(self, t, w, d, u):
        self.rows_t.append(t)
        self.rows_w.append(w.copy())
        self.rows_d.append(d.copy())
        self.rows_u.append(u.copy())

    def _component_of_failure(self, w, d, u, t):
        """Name the component whose equations are not finite or most violated."""
        try:
            F = np.asarray(self.m.f_res(w, self.p, d, u, t)).ravel()
        except Exception:  # noqa: BLE001
            return None
        eqs = self.m.reduced.equations
        bad = np.flatnonzero(~np.isfinite(F))
        if bad.size:
            return eqs[bad[0]].component or "(root)"
        if F.size:
            return eqs[int(np.argmax(np.abs(F)))].component or "(root)"
        return None

    def _fail(self, msg, t, w=None, d=None, u=None, exc=None):
        comp = self._component_of_failure(w, d, u, t) if w is not None else None
        res = self._result(partial=True)
        text = f"simulation of {self.m.name} failed at t = {t:.9g} s"
        if comp:
            text += f" (component {comp})"
        text += f": {msg}"
        self.progress.close()
        err = SimulationError(text, time=t, component=comp, result=res)
        raise err from exc

    # ------------------------------------------------------------------ init
    def initialize(self):
        m = self.m
        L = m.layout
        grid = self._grid()
        self.inputs.prepare(np.union1d(grid, np.linspace(self.t0, self.t1, 2001)))
        u0 = self.inputs.vector(self.t0, min(self.t0 + self.detect_dt, self.t1))
        w_start, fixed = start_vector(m, self.start)
        dv = L.dv_start.copy()
        c = np.ones(self.nc)          # when conditions true at start do not fire (Modelica)
        r = np.zeros(self.nr)
        g = np.asarray(m.f_ind(w_start, self.p, self._d(dv, r, c), u0, self.t0)).ravel()
        r = self._rel_from_g(g, None)
        w = w_start
        for it in range(30):
            d = self._d(dv, r, c)
            try:
                w = solve_initial(m, self.p, d, u0, self.t0, w, fixed)
            except InitializationError as exc:
                # Newton may stall at a mode boundary: switch the relations to the side the full step
                # points to and try again
                trial = getattr(exc, "trial", None)
                if trial is None or self.nr == 0 or it == 29:
                    raise
                g = np.asarray(m.f_ind(trial, self.p, d, u0, self.t0)).ravel()
                r_new = self._rel_from_g(g, r)
                if np.array_equal(r_new, r):
                    raise
                r = r_new
                w = np.where(np.isfinite(trial), trial, w)
                continue
            # relations at the solved point first: the discrete equations must see them
            r_new = self._rel_from_g(np.asarray(m.f_ind(w, self.p, d, u0, self.t0)).ravel(), r)
            if not np.array_equal(r_new, r):
                r = r_new
                continue
            dv_new, cond, _, _ = [np.asarray(x).ravel() for x in m.f_event(w, self.p, d, u0, self.t0)]
            if np.array_equal(dv_new, dv) and np.array_equal(cond, c):
                break
            dv, c = dv_new, cond
        else:
            raise InitializationError("initialization: relations and discrete variables do not settle")
        d = self._d(dv, r, c)
        dummies = self._select(w, d, u0, self.t0)
        return w, d, u0, dummies

    def _jac_fn(self, w, d, u, t):
        from .initialization import _sparse
        J = _sparse(self.m.f_jac(w, self.p, d, u, t)).tocsr()

        def at(rows, cols):
            return J[rows][:, cols].toarray()
        return at

    def _select(self, w, d, u, t):
        red = self.m.reduced
        if not red.index_reduced:
            return frozenset()
        return select_dummies(red, self._jac_fn(w, d, u, t))

    # ------------------------------------------------------------------ run
    def run(self) -> Result:
        wall0 = _time.perf_counter()
        m = self.m
        w, d, u, dummies = self.initialize()
        self.dummies = dummies
        self.u_chunk = u
        self._record(self.t0, w, d, u)
        t = self.t0
        grid = self._grid()
        # detection points subdivide every output interval uniformly: equal intervals do not restart IDAS
        n_sub = max(1, int(np.ceil(self.dt_out / self.detect_dt - 1e-9)))
        if n_sub > 1:
            frac = np.arange(n_sub) / n_sub
            dgrid = np.concatenate([(grid[:-1, None] + np.diff(grid)[:, None] * frac[None, :]).ravel(), grid[-1:]])
        else:
            dgrid = grid
        tevents = self.inputs.breakpoints(self.t0, self.t1)
        out_set = set(np.round(grid, 12).tolist())
        self._event_history = {}
        self._choice_cache = {}
        try:
            while t < self.t1 - 1e-14 * max(1.0, abs(self.t1)):
                nxt_te = next((te for te in tevents if te > t + 1e-14 * max(1.0, abs(t))), self.t1)
                rem = dgrid[(dgrid > t + 1e-13 * max(1.0, abs(t))) & (dgrid < nxt_te - 1e-13 * max(1.0, abs(nxt_te)))]
                pts = np.append(rem, nxt_te) if len(rem) < self.cur_chunk else rem[:self.cur_chunk]
                n = max(k for k in _LEVELS if k <= len(pts))
                pts = pts[:n]
                while True:   # inputs are polynomials on the chunk: shorten it until they fit
                    u, err = self.inputs.vector(t, float(pts[-1]), with_error=True)
                    if err <= self.input_tol or len(pts) == 1:
                        break
                    pts = pts[:max(k for k in _LEVELS if k < len(pts))]
                self.u_chunk = u
                pending = None
                tr = self._next_time_relation(t, float(pts[-1]), w, d)
                if tr is not None:      # a relation on time alone: an exact time event
                    t_ev, crossed_t = tr
                    pts = np.append(pts[pts < t_ev - 1e-13 * max(1.0, abs(t_ev))], t_ev)
                    n = max(k for k in _LEVELS if k <= len(pts))
                    if n == len(pts):
                        pending = crossed_t
                    pts = pts[:n]
                n_try = len(pts)
                W, ok_upto = self._integrate(t, w, d, pts)
                pts = pts[:ok_upto]
                if ok_upto < n_try:
                    pending = None
                k_bad = self._first_bad_selection(pts, W, d)
                if k_bad is not None:
                    pts, W = pts[:k_bad + 1], W[:, :k_bad + 1]
                # event detection on the chunk
                hit, d = self._detect(t, w, d, pts, W)
                if hit is None:
                    for k, tk in enumerate(pts):
                        if self._is_output(tk, out_set):
                            self._record(tk, W[:, k], d, u)
                    t, w = float(pts[-1]), W[:, -1].copy()
                    if pending is not None:
                        desc = "; ".join(f"{m.relation_info[i][0] or '(root)'}: {m.relation_info[i][1]}"
                                         f" becomes {'true' if v else 'false'}" for i, v in pending.items())
                        w, d = self._event(t, w, d, u, pending, desc)
                        self.stats["time_events"] += 1
                        hit = True   # restart short, like after any event
                    elif abs(t - nxt_te) <= 1e-13 * max(1.0, abs(t)) and t < self.t1:
                        u = self.inputs.vector(t, min(t + self.detect_dt, self.t1))
                        w, d = self._event(t, w, d, u, {}, "time event (input)")
                        self.stats["time_events"] += 1
                else:
                    k, te, we, crossed = hit
                    for j in range(k):
                        if self._is_output(pts[j], out_set):
                            self._record(pts[j], W[:, j], d, u)
                    desc = "; ".join(f"{m.relation_info[i][0] or '(root)'}: {m.relation_info[i][1]}"
                                     f" becomes {'true' if v else 'false'}" for i, v in crossed.items())
                    w, d = self._event(te, we, d, u, crossed, desc)
                    self.stats["state_events"] += 1
                    t = te
                    self._check_zeno(te, tuple(sorted(crossed.items())), w, d, u)
                if k_bad is not None or hit is not None:
                    self._maybe_reselect(t, w, d)
                # chunk length adapts: short after events or trouble, doubling while all is quiet
                if hit is None and k_bad is None and ok_upto == n_try:
                    self.cur_chunk = min(2 * self.cur_chunk, self.chunk)
                else:
                    self.cur_chunk = min(16, self.chunk)
                self.progress.update(t)
        except SimulationError:
            raise
        except VlvlError as exc:
            self._fail(str(exc), t, w, d, u, exc)
        self.progress.close()
        self.stats["wall_time"] = _time.perf_counter() - wall0
        self.stats["real_time_factor"] = (self.t1 - self.t0) / self.stats["wall_time"] \
            if self.stats["wall_time"] > 0 else float("inf")
        return self._result()

    def _is_output(self, tk, out_set):
        return round(float(tk), 12) in out_set

    def _check_zeno(self, te, source, w, d, u):
        """Raise ZenoError when events of one source accumulate geometrically (chattering)."""
        hist = self._event_history.setdefault(source, [])
        hist.append(te)
        if len(hist) > 14:
            hist.pop(0)
        if len(hist) < 14:
            return
        dts = np.diff(hist)
        if np.any(dts <= 0):
            ratios = np.ones(1)
        else:
            ratios = dts[1:] / dts[:-1]
        small = dts[-1] < 1e-4 * (self.t1 - self.t0)
        if np.all(dts < 1e-7 * (self.t1 - self.t0)) and not (np.all(ratios < 0.98) and small):
            # chattering: a relation switching back and forth at a resolution-limited pace
            res = self._result(partial=True)
            self.progress.close()
            what = self.events[-1][1] if self.events else "events"
            raise ZenoError(
                f"simulation of {self.m.name} stopped at t = {te:.9g} s: chattering, {len(hist)} events of one "
                f"source within {hist[-1] - hist[0]:.3g} s (the model switches back and forth, e.g. a stick/slip "
                f"or contact decision without hysteresis); last event: {what}",
                time=te, component=what.split(":")[0], result=res)
        if (np.all(ratios < 0.98) and small) or np.all(dts < 1e-12 * max(1.0, abs(te))):
            r = float(np.exp(np.mean(np.log(np.maximum(ratios, 1e-300)))))
            t_acc = te + dts[-1] * r / (1 - r) if r < 1 else te
            res = self._result(partial=True)
            self.progress.close()
            what = self.events[-1][1] if self.events else "events"
            raise ZenoError(
                f"simulation of {self.m.name} stopped at t = {te:.9g} s: chattering (Zeno) behaviour, events "
                f"accumulate towards t = {t_acc:.6g} s (interval ratio {r:.3f}); last event: {what}",
                time=te, component=what.split(":")[0], result=res)

    # ------------------------------------------------------------------ integration
    def _call(self, t, w, d, pts, opts=None):
        m = self.m
        n = len(pts)
        info = m.partition_info(self.dummies)
        states, zrem, elim = info["states"], info["zrem"], info["elim"]
        integ = m.integrator(self.dummies, n, self.opts_key if opts is None else opts)
        tk = np.concatenate([[t], pts])
        dt = np.diff(tk)
        c = tk[:-1] - dt * np.arange(n)
        U = np.vstack([dt, c])
        pd = np.concatenate([self.p, d, self.u_chunk])
        with _captured_stderr(self._solver_messages):
            out = integ(x0=w[states] if states else np.zeros(1), z0=w[zrem], p=pd, u=U)
        st = integ.stats()
        self.stats["steps"] += int(st.get("nsteps", 0))
        self.stats["residual_evaluations"] += int(st.get("nfevals", 0))
        self.stats["jacobian_evaluations"] += int(st.get("nlinsetups", 0))
        self.stats["integrator_calls"] += 1
        W = np.zeros((len(w), n))
        X = np.asarray(out["xf"]).reshape(-1, n)
        Z = np.asarray(out["zf"]).reshape(len(zrem), n)
        if states:
            W[states, :] = X
        W[zrem, :] = Z
        if elim:
            W[elim, :] = m.eval_columns(info["reconstruct"], n, X if states else np.zeros((0, n)), Z, self.p, d,
                                        self.u_chunk, np.asarray(pts, dtype=float)).reshape(len(elim), n)
        return W

    def _call_robust(self, t, w, d, pts):
        """``_call`` trying the IDAS option sets in order, the last successful one first (sticky).

        A failed attempt can cost up to ``max_num_steps`` steps, so a model that needs a fallback
        (stiff switching with algebraic unknowns) should not pay for the failing default every call.
        """
        err = None
        for k, opts in enumerate(self._opts_order):
            try:
                W = self._call(t, w, d, pts, opts)
            except RuntimeError as exc:
                err = err or exc
                continue
            if k:
                self._opts_order.insert(0, self._opts_order.pop(k))
            if opts is not self.opts_key:
                self.stats["robust_calls"] += 1
            return W
        raise err

    def _integrate(self, t, w, d, pts):
        """Integrate over ``pts``; on failure retry on shorter stretches. Returns (W, n_done)."""
        n = len(pts)
        while True:
            try:
                return self._call_robust(t, w, d, pts[:n]), n
            except RuntimeError as exc:
                if n > 1:
                    # an event or a degenerate state selection inside may have broken the stretch
                    n = max(k for k in _LEVELS if k < n)
                    continue
                msg = str(exc)
                detail = re.findall(r'(IDA_\w+|"[A-Z_]+")', msg)
                said = self._solver_messages[-1].splitlines()[-1] if self._solver_messages else ""
                self._fail(f"IDAS could not integrate beyond this point "
                           f"({', '.join(detail[:2]) or msg.strip().splitlines()[-1]})"
                           + (f"; IDAS says: {said}" if said else ""),
                           t, w, d, self.u_chunk, exc)

    def _first_bad_selection(self, pts, W, d, threshold=0.2):
        """First grid index where the dummy-derivative choice has become ill-conditioned."""
        red = self.m.reduced
        if not red.index_reduced:
            return None
        key = self.dummies
        if key not in self._choice_cache:
            self._choice_cache[key] = selection_has_choice(red, key)
        if not self._choice_cache[key]:
            return None          # every stage is square: nothing to re-select
        for k in range(len(pts)):
            u = self.u_chunk
            q = selection_quality(red, self.dummies, self._jac_fn(W[:, k], d, u, pts[k]))
            if q < threshold:
                return k
        return None

    # ------------------------------------------------------------------ events
    def _signs(self, g):
        return np.where(self.strict if np.ndim(g) == 1 else self.strict[:, None], g > 0, g >= 0)

    def _next_time_relation(self, t, t_end, w, d):
        """First switching instant in (t, t_end] of a relation that depends on time only (bisection)."""
        tmask = self.m.relation_time_only
        if not tmask.any() or t_end <= t:
            return None
        m = self.m
        r = d[self.nv:self.nv + self.nr]
        ts = np.linspace(t, t_end, 65)
        G = m.eval_columns(m.f_ind, 65, w, self.p, d, self.u_chunk, ts).reshape(self.nr, 65)
        best = None
        for i in np.flatnonzero(tmask):
            s = (G[i] > 0 if self.strict[i] else G[i] >= 0).astype(float)
            k = np.flatnonzero((s[1:] != r[i]) & (np.abs(G[i, 1:]) > 1e-12))
            if not k.size:
                continue
            a, b = ts[k[0]], ts[k[0] + 1]
            if best is not None and a >= best[0]:
                continue
            for _ in range(80):
                mid = 0.5 * (a + b)
                gm = float(np.asarray(m.f_ind(w, self.p, d, self.u_chunk, mid)).ravel()[i])
                if (gm > 0 if self.strict[i] else gm >= 0) != bool(r[i]) and abs(gm) > 1e-12:
                    b = mid
                else:
                    a = mid
                if b - a <= 1e-14 * max(1.0, abs(b)):
                    break
            if best is None or b < best[0]:
                best = (b, {int(i): 1.0 - r[i]})
            elif b == best[0]:
                best[1][int(i)] = 1.0 - r[i]
        return best

    def _flags(self, G, GD, tk, r):
        """Per relation and interval: a sure crossing (sign at the end differs from the relation value)
        or a suspected pair of crossings (cubic Hermite on values and rates dips across zero).

        Relations on time alone are handled as time events and skipped here.
        """
        eps = 1e-12
        act = ~self.m.relation_time_only[:, None]
        S = self._signs(G).astype(float)
        sure = (S[:, 1:] != r[:, None]) & (np.abs(G[:, 1:]) > eps) & act
        h = np.diff(tk)[None, :]
        p0, p1 = G[:, :-1], G[:, 1:]
        m0, m1 = GD[:, :-1] * h, GD[:, 1:] * h
        same = (np.sign(p0) == np.sign(p1)) & (p0 != 0) & act & ~sure
        suspect = np.zeros_like(same)
        if same.any():
            a = 6 * p0 + 3 * m0 - 6 * p1 + 3 * m1       # derivative of the Hermite cubic: a s^2 + b s + c
            b = -6 * p0 - 4 * m0 + 6 * p1 - 2 * m1
            c = m0
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                disc = np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))
                q = -0.5 * (b + np.where(b >= 0, 1.0, -1.0) * disc)      # stable quadratic formula
                roots = [q / a, c / q]
            for sr in roots:
                ok = same & np.isfinite(sr) & (sr > 0) & (sr < 1)
                sr = np.where(ok, sr, 0.5)
                val = (2 * sr**3 - 3 * sr**2 + 1) * p0 + (sr**3 - 2 * sr**2 + sr) * m0 + \
                      (-2 * sr**3 + 3 * sr**2) * p1 + (sr**3 - sr**2) * m1
                suspect |= ok & (np.sign(val) != np.sign(p0)) & (np.abs(val) > eps)
        return sure, suspect, S

    def _indicators(self, Wk, d, tk):
        m = self.m
        n = len(tk)
        G = m.eval_columns(m.f_ind, n, Wk, self.p, d, self.u_chunk, tk).reshape(self.nr, n)
        GD = m.eval_columns(m.f_ind_dot, n, Wk, self.p, d, self.u_chunk, tk).reshape(self.nr, n)
        return G, GD

    def _detect(self, t, w, d, pts, W):
        """First event in the chunk: (interval, t_e, w_e, crossed) or None; also the updated d.

        A change of a relation that no equation uses and that fires nothing (for instance ``h < 0``
        becoming false again after an impact) is applied at the detection point without localization
        or restart.
        """
        m = self.m
        if self.nr == 0:
            return None, d
        tk = np.concatenate([[t], pts])
        Wk = np.concatenate([w[:, None], W], axis=1)
        G, GD = self._indicators(Wk, d, tk)
        k0 = 0
        while True:
            r = d[self.nv:self.nv + self.nr]
            sure, suspect, S = self._flags(G[:, k0:], GD[:, k0:], tk[k0:], r)
            any_k = np.flatnonzero((sure | suspect).any(axis=0))
            if not any_k.size:
                return None, d
            k = k0 + int(any_k[0])
            idx = np.flatnonzero(sure[:, k - k0])
            if idx.size and not suspect[:, k - k0].any() and not m.relation_in_equations[idx].any():
                dd = d.copy()
                dd[self.nv + idx] = S[idx, k - k0 + 1]
                dv_new, cond, fire, _ = [np.asarray(x).ravel() for x in
                                         m.f_event(Wk[:, k + 1], self.p, dd, self.u_chunk, tk[k + 1])]
                if not fire.any() and np.array_equal(dv_new, d[:self.nv]):
                    dd[self.nv + self.nr:] = cond
                    d = dd
                    self.stats["silent_relation_updates"] += 1
                    k0 = k + 1
                    if k0 >= len(tk) - 1:
                        return None, d
                    continue
            loc = self._localize(tk[k], Wk[:, k], tk[k + 1], d, r)
            if loc is not None:
                te, we, crossed = loc
                return (k, te, we, crossed), d
            k0 = k + 1        # a suspected dip that is not there: keep scanning
            if k0 >= len(tk) - 1:
                return None, d

    def _localize(self, a, wa, b, d, r):
        """Shrink [a, b] around the first crossing; return (t_e, w_e, {relation: new value}).

        A 16-point sub-grid brackets the crossing; then a secant estimate from the indicator values
        places two points around the root, so the bracket shrinks superlinearly.
        """
        found = None
        pts = np.linspace(a, b, 17)[1:]
        for level in range(40):
            try:
                W = self._call_robust(a, wa, d, pts)
            except RuntimeError:
                if len(pts) > 1:          # the sub-grid reaches into a region the frozen mode cannot
                    pts = pts[:1]         # integrate: bracket with the first point only
                    continue
                raise
            tk = np.concatenate([[a], pts])
            Wk = np.concatenate([wa[:, None], W], axis=1)
            G, GD = self._indicators(Wk, d, tk)
            sure, suspect, S = self._flags(G, GD, tk, r)
            any_k = np.flatnonzero((sure | suspect).any(axis=0))
            if not any_k.size:
                return found
            k = int(any_k[0])
            a, b, wa = tk[k], tk[k + 1], Wk[:, k]
            est = None
            ch = np.flatnonzero(sure[:, k])
            if ch.size:
                found = (b, Wk[:, k + 1].copy(), {int(i): float(S[i, k + 1]) for i in ch})
                g0, g1 = G[ch[0], k], G[ch[0], k + 1]
                if g0 != g1:
                    est = a + (b - a) * g0 / (g0 - g1)
            tol = self.event_tol * max(1.0, abs(b))
            if b - a <= 2 * tol:
                break
            if est is not None:
                delta = max(0.5 * tol, (0.01 if level == 0 else 1e-3) * (b - a))
                inner = [x for x in (est - delta, est + delta) if a + 0.25 * tol < x < b - 0.25 * tol]
                if not inner:
                    break
                pts = np.array(sorted(inner) + [b])
            else:
                pts = np.linspace(a, b, 17)[1:]
        return found

    def _event(self, t, w, d, u, crossed, desc):
        """Event iteration at time t; returns the right-limit (w, d)."""
        m = self.m
        self.stats["events"] += 1
        d_in = d.copy()
        if self.stats["events"] > self.max_events:
            self._fail(f"more than max_events={self.max_events} events", t, w, d, u)
        dv = d[:self.nv].copy()
        r = d[self.nv:self.nv + self.nr].copy()
        c = d[self.nv + self.nr:].copy()
        if self.event_rows:
            self._record(t, w, d, u)
        r = self._rel_from_g(np.asarray(m.f_ind(w, self.p, d, u, t)).ravel(), r, crossed)
        fired_any = []
        frozen = set(crossed)        # the crossing relations keep the side they crossed to
        for it in range(100):
            self.stats["event_iterations"] += 1
            dd = self._d(dv, r, c)
            w = self._consistent(t, w, dd, u)
            # relations at the new continuous solution, before the discrete equations use them
            r_now = self._rel_from_g(np.asarray(m.f_ind(w, self.p, dd, u, t)).ravel(), r,
                                     {i: r[i] for i in frozen})
            if not np.array_equal(r_now, r):
                r = r_now
                continue
            dv_new, cond, fire, w_new = [np.asarray(x).ravel() for x in m.f_event(w, self.p, dd, u, t)]
            if np.any(fire):
                fired_any += [(m.flat.whens[j].component or "(root)") +
                              (f" ({m.flat.whens[j].description})" if m.flat.whens[j].description else "")
                              for j in np.flatnonzero(fire)]
            reinit = not np.array_equal(w_new, w)
            g = np.asarray(m.f_ind(w_new, self.p, self._d(dv_new, r, cond), u, t)).ravel()
            r_new = self._rel_from_g(g, r)
            if not reinit and not np.any(fire) and np.array_equal(dv_new, dv) and np.array_equal(r_new, r) \
                    and np.array_equal(cond, c):
                break
            dv, c, r = dv_new, cond, r_new
            if reinit:
                w = w_new
        else:
            self._fail("event iteration does not converge (discrete variables keep changing)", t, w, d, u)
        d = self._d(dv, r, c)
        w = self._consistent(t, w, d, u)
        text = desc + (f"; when fired in {', '.join(sorted(set(fired_any)))}" if fired_any else "")
        meaningful = bool(fired_any) or not np.array_equal(dv, d_in[:self.nv]) or \
            any(m.relation_in_equations[i] for i in crossed) or not crossed
        if meaningful:
            self.events.append((float(t), text))
        self._record(t, w, d, u)
        return w, d

    def _consistent(self, t, w, d, u):
        """Re-solve the algebraic unknowns for the given states (after reinit or mode change).

        Damped Newton on the full residual with the states held, rows and columns equilibrated (a
        diode bridge mixes 1e-6 ohm and 1e5 siemens). Falls back to CasADi's rootfinder.
        """
        import scipy.sparse.linalg as spla
        from .initialization import _sparse
        m = self.m
        states, algs = m._partition(self.dummies)
        if not algs:
            return w
        w = w.copy()
        scale_z = np.array([abs(m.reduced.unknowns[j].nominal or 1.0) for j in algs])
        F = np.asarray(m.f_res(w, self.p, d, u, t)).ravel()
        for it in range(50):
            if not np.all(np.isfinite(F)):
                break
            J = _sparse(m.f_jac(w, self.p, d, u, t)).tocsc()[:, algs]
            cs = np.maximum(scale_z, np.abs(w[algs]))
            Jc = J @ _diag(cs)
            rs = np.asarray(abs(Jc).max(axis=1).todense()).ravel()
            rs = np.where(rs > 0, rs, 1.0)
            if np.max(np.abs(F) / rs) < 1e-14:
                return w
            try:
                step = spla.splu((_diag(1.0 / rs) @ Jc).tocsc()).solve(-F / rs) * cs
            except RuntimeError:
                break
            base = np.linalg.norm(F / rs)
            lam = 1.0
            for _ in range(20):
                wt = w.copy()
                wt[algs] += lam * step
                Ft = np.asarray(m.f_res(wt, self.p, d, u, t)).ravel()
                if np.all(np.isfinite(Ft)) and np.linalg.norm(Ft / rs) < (1 - 1e-4 * lam) * base + 1e-300:
                    break
                lam *= 0.5
            else:
                break
            w, F = wt, Ft
            if np.max(np.abs(lam * step) / cs) < 1e-13:
                return w
        solver = m.zsolver(self.dummies)
        prm = np.concatenate([w[states], self.p, d, u, [t]])
        try:
            z = np.asarray(solver(w[algs], prm)).ravel()
        except RuntimeError as exc:
            self._fail("no consistent algebraic solution after the event (the new mode is singular)",
                       t, w, d, u, exc)
        w[algs] = z
        return w

    def _maybe_reselect(self, t, w, d):
        red = self.m.reduced
        if not red.index_reduced:
            return
        jac = self._jac_fn(w, d, self.u_chunk, t)
        q = selection_quality(red, self.dummies, jac)
        if q < 0.5:
            new = select_dummies(red, jac)
            if new != self.dummies:
                self.dummies = new
                self.stats["state_reselections"] += 1

    # ------------------------------------------------------------------ result
    def _result(self, partial=False):
        m = self.m
        n = len(self.rows_t)
        if n == 0:
            Y = np.zeros((0, len(m.output_names)))
        else:
            Wm = np.stack(self.rows_w, axis=1)
            Dm = np.stack(self.rows_d, axis=1) if m.layout.nd else np.zeros((0, n))
            Um = np.stack(self.rows_u, axis=1) if m.layout.uin else np.zeros((0, n))
            Y = m.eval_columns(m.f_out, n, Wm, self.p, Dm, Um, np.array(self.rows_t)).reshape(-1, n).T
        stats = dict(self.stats)
        stats["partial"] = partial
        units = {n_: (m._var_info[n_].unit if n_ in m._var_info else "") for n_ in m.output_names}
        return Result(m.name, np.array(self.rows_t), m.output_names, Y, self.events, stats,
                      params=dict(zip(m.layout.p_names, self.p)), units=units)
