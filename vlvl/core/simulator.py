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
from functools import partial
import re
import sys
import tempfile
import time as _time

import casadi as ca
import numpy as np
import scipy.linalg

from .errors import InitializationError, SimulationError, ValidityWarning, VlvlError, ZenoError
from .index_reduction import select_dummies, selection_has_choice, selection_quality, selection_stages
from .initialization import solve_initial, start_vector
from .evaluation import EvaluatorCache
from .projection import project
from .inputs import InputSet
from .recording import OutputPlan, RecordedTable
from .result import Result
from .time_events import TimeRelations

_LEVELS = (1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024)
#: Points of the first chunk of a run and of the first chunk after an event (the chunk doubles
#: while all is quiet), for a fixed state selection. Every IDAS call restarts at order 1 with a
#: small step (about 40 steps at rtol 1e-8), so short chunks cost restarts; a long chunk after an
#: event wastes the stretch beyond a state event found in it (localization integrates it again).
_FIRST_CHUNK, _CHUNK_AFTER_EVENT = 64, 32
#: The same while the state selection may change (index-reduced, with a choice): the selection
#: is checked at the end of each chunk, and a long chunk integrates far into a degrading one
#: (1,700 steps instead of 300 on the first 0.6 s of a Cartesian pendulum with 64 points).
_FIRST_CHUNK_DYNAMIC, _CHUNK_AFTER_EVENT_DYNAMIC = 16, 16



#: Algebraic systems up to this size are re-solved after events with a dense LU.
_DENSE_NEWTON = 120
#: Wall time (s) after which a run on the CasADi virtual machine starts the model's deferred C
#: builds (background code generation, ``codegen=True``) beside it and switches to the compiled
#: functions as each is built. A shorter run leaves the compiler for after it (beside a run it
#: slowed it 1.6-5x on a small machine); a long one gains: the first run of the touchdown
#: scenario takes about 13 minutes on the VM against about 4 compiled.
BUILD_DURING_RUN_AFTER = 30.0
#: Wall time (s) between two polls of those builds.
BUILD_POLL_INTERVAL = 0.5


_getrf, _getrs = scipy.linalg.lapack.get_lapack_funcs(("getrf", "getrs"), dtype=np.float64)


def _lu_solve(lu, piv, b):
    """Solve with a ``getrf`` factorization (``b`` a vector)."""
    return _getrs(lu, piv, b)[0]


def _norm(x) -> float:
    """Euclidean norm that returns inf (no overflow warning) for a residual too large to square."""
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.linalg.norm(x))

def _time_map(tk, stop_at_points=False):
    """Columns ``(dt_k, c_k)`` of the scaled-time map ``t = c_k + dt_k * tau`` on the unit intervals
    ``tau in [k, k + 1]`` between the call's times ``tk`` (start and points).

    CasADi stops IDAS exactly at every output time where the control column changes (the step
    is cut there; about twice the steps on a pendulum chain at rtol 1e-8) and otherwise
    interpolates IDAS's polynomial. By default a run of equally spaced points gets bit-identical
    columns (the run's mean spacing; the map meets each point to rounding and the run's ends
    exactly), so IDAS steps freely across it. ``stop_at_points``: the map of each interval from
    its own spacing (columns equal only where rounding makes them so), as before the uniform map
    existed; kept while the state selection may change (index-reduced models with a choice),
    whose runs were tuned with it: on a pendulum in Cartesian coordinates the uniform map with
    long chunks interpolates through the degrading selection at the bottom of the swing
    (1,700 steps for the first 0.6 s) and leaves a position-constraint residual of 7e-7 at the
    output points (1e-8 with stops).
    """
    n = len(tk) - 1
    dt = np.diff(tk)
    if stop_at_points:
        return np.vstack([dt, tk[:-1] - dt * np.arange(n)])
    U = np.empty((2, n))
    tol = 1e-13 * max(1.0, float(np.max(np.abs(tk))))
    k0 = 0
    while k0 < n:
        off = np.flatnonzero(np.abs(dt[k0 + 1:] - dt[k0]) > tol)     # the run's end
        k1 = k0 + 1 + int(off[0]) if off.size else n
        h = (tk[k1] - tk[k0]) / (k1 - k0)
        U[0, k0:k1] = h
        U[1, k0:k1] = tk[k0] - h * k0
        k0 = k1
    return U


def _level_floor(n):
    """Largest chunk length in _LEVELS not above n."""
    return max(k for k in _LEVELS if k <= n)


def _level_ceil(n):
    """Smallest chunk length in _LEVELS not below n."""
    return min(k for k in _LEVELS if k >= n)


def _level_below(n):
    return max(k for k in _LEVELS if k < n)


class _Plan:
    """Points of one chunk and what happens at its end."""

    __slots__ = ("pts", "time_event", "input_break", "input_time", "selection_ok")

    def __init__(self, pts):
        self.pts = pts
        self.time_event = None
        self.input_break = False
        self.input_time = None
        self.selection_ok = True


def model_time_text(text, grid):
    """Rewrite IDAS's scaled time in a solver message as model time.

    IDAS runs in scaled time, one unit per interval of the call's grid ``grid`` (model times of
    the call's start and its points): ``At t = 0.803428 and h = 4.9e-11`` becomes
    ``At t = <model time> s and h = <step in s> s``.
    """
    if grid is None or not text or len(grid) < 2:
        return text
    tk = np.asarray(grid, dtype=float)
    dt = np.diff(tk)

    def seg(tau):
        return int(min(max(np.floor(tau), 0), len(dt) - 1))

    state = {"k": 0}

    def sub_t(mo):
        try:
            tau = float(mo.group(1))
        except ValueError:
            return mo.group(0)
        k = seg(tau)
        state["k"] = k
        return f"t = {tk[k] + dt[k] * (tau - k):.9g} s"

    def sub_h(mo):
        try:
            return f"h = {float(mo.group(1)) * dt[state['k']]:.3g} s"
        except ValueError:
            return mo.group(0)
    num = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)"
    text = re.sub(r"\bt = " + num + r"(?! s)", sub_t, text)
    return re.sub(r"\bh = " + num + r"(?! s)", sub_h, text)


def _residual_d_mask(model) -> np.ndarray:
    """Discrete-vector entries (discrete variables, relations, when memories) the residual reads."""
    mask = model._integrators.get(("residual_d_mask",))
    if mask is None:
        L = model.layout
        mask = np.zeros(L.nd, dtype=bool)
        if L.nd:
            sp_ = ca.jacobian(model._res_expr, L.D).sparsity()
            mask[np.unique(np.asarray(sp_.get_col(), dtype=np.int64))] = True
        model._integrators[("residual_d_mask",)] = mask
    return mask


def _alg_jacobian(model, dummies, alg_idx) -> ca.Function:
    """Residual Jacobian with respect to the algebraic unknowns of one state selection (cached)."""
    key = ("alg_jacobian", dummies)
    fn = model._integrators.get(key)
    if fn is None:
        L = model.layout
        z = ca.vertcat(*[L.w[int(j)] for j in alg_idx])
        fn = ca.Function("jacobian_z", [L.W, L.P, L.D, L.U, L.t], [ca.jacobian(model._res_expr, z)],
                         ["w", "p", "d", "u", "t"], ["jac"])
        model._integrators[key] = fn
    return fn


def _stage_jacobian(model, dummies):
    """Jacobian of the constraint rows with respect to the candidate columns that the
    state-selection check of ``dummies`` reads (:func:`selection_stages`), as one dense function
    of ``(w, p, d, u, t)``, with those rows and columns (cached)."""
    key = ("stage_jacobian", dummies)
    hit = model._integrators.get(key)
    if hit is None:
        L = model.layout
        stages = selection_stages(model.reduced, dummies)
        rows = sorted({i for H, _ in stages for i in H})
        cols = sorted({j for _, z in stages for j in z})
        res = ca.vertcat(*[model._res_expr[i] for i in rows])
        jac = ca.densify(ca.jacobian(res, ca.vertcat(*[L.W[j] for j in cols])))
        fn = ca.Function("selection_blocks", [L.W, L.P, L.D, L.U, L.t], [jac], ["w", "p", "d", "u", "t"], ["jac"])
        hit = (fn, rows, cols, stages)
        model._integrators[key] = hit
    return hit


def _evaluators(model) -> EvaluatorCache:
    """Buffered evaluators of the model's functions (cached on the model, shared by its runs)."""
    ev = model._integrators.get(("evaluators",))
    if ev is None:
        ev = EvaluatorCache()
        L = model.layout
        args = [L.W, L.P, L.D, L.U, L.t]
        ev.f_ind_both = ca.Function("indicators_and_rates", args,
                                    [model.f_ind(*args), model.f_ind_dot(*args)],
                                    ["w", "p", "d", "u", "t"], ["g", "gdot"])
        model._integrators[("evaluators",)] = ev
    return ev


class _StderrCapture:
    """What SUNDIALS prints on file descriptor 2 during integrator calls, kept for error messages.

    One temporary file per run; each call only redirects the descriptor (two ``dup2``) and the
    text is read back only when a call fails.
    """

    def __init__(self):
        self.tmp = None
        self.saved = None
        self.mark = 0

    def __enter__(self):
        try:
            if self.tmp is None:
                self.tmp = tempfile.TemporaryFile(mode="w+b")
            sys.stderr.flush()
            self.saved = os.dup(2)
            self.mark = self.tmp.seek(0, 2)
            os.dup2(self.tmp.fileno(), 2)
        except (OSError, ValueError):
            self.saved = None
        return self

    def __exit__(self, *exc):
        if self.saved is not None:
            os.dup2(self.saved, 2)
            os.close(self.saved)
            self.saved = None
        return False

    def last_text(self) -> str:
        """Text written during the last call (empty if none)."""
        if self.tmp is None:
            return ""
        try:
            self.tmp.seek(self.mark)
            return self.tmp.read().decode(errors="replace").strip()
        except (OSError, ValueError):
            return ""

    def close(self):
        if self.tmp is not None:
            self.tmp.close()
            self.tmp = None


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


def validity_summary(found) -> list:
    """One line per (component, message) of ``res.metadata["validity"]`` entries: the first time out of
    range and the worst value (used by the ValidityWarning and by ``vlvl run``)."""
    groups = {}
    for f in found:
        groups.setdefault((f["component"], f["message"]), []).append(f)
    out = []
    for (comp, msg), fs in groups.items():
        w = max(fs, key=lambda f: abs(f["worst"]))
        out.append(f"{comp} outside its validity from t = {min(f['t_first'] for f in fs):.6g} s "
                   f"({msg or 'declared range'}; {w['name']} reaches {w['worst']:.4g} at t = {w['t_worst']:.6g} s, "
                   f"range [{w['lo']}, {w['hi']}])")
    return out


class OptionSets:
    """The IDAS option sets of one model and tolerance, in the order they are tried, and how many
    calls each has failed (kept on the model across runs; see ``Simulation._call_robust``)."""

    def __init__(self, order):
        self.order = list(order)
        self.failures = {}

    def trial(self) -> list:
        """The first set, then the others by fewest failures (their order among equals)."""
        return self.order[:1] + sorted(self.order[1:], key=lambda o: self.failures.get(o, 0))

    def failed(self, opts):
        self.failures[opts] = self.failures.get(opts, 0) + 1

    def worked(self, opts):
        """A fallback succeeded: it is tried first from now on."""
        self.order.insert(0, self.order.pop(self.order.index(opts)))


class Simulation:
    """One run of a compiled model. Holds all numeric state; the model stays immutable."""

    def __init__(self, model, *, t_start, t_end, dt_out, inputs, params, start, rtol, atol, progress,
                 max_events, event_rows, detect_dt, chunk, strict_inputs=False, ic_horizon=None):
        if not (np.isfinite(t_start) and np.isfinite(t_end)) or t_end <= t_start:
            raise VlvlError(f"simulate(): t_end ({t_end}) must be finite and greater than t_start ({t_start})")
        self.m = model
        if getattr(model, "_pending_builds", None) or getattr(model, "_deferred_builds", None):
            model.refresh_codegen()          # a background C build finished: use it from this run on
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
        self.inputs = InputSet(model.layout, inputs, self.t0, self.t1, strict=strict_inputs)
        self.progress = _Progress(progress, self.t0, self.t1)
        self.max_events = max_events
        self.event_rows = event_rows
        self.chunk = max(1, min(int(chunk), _LEVELS[-1]))
        self.event_tol = 1e-10
        from .model import IC_HORIZONS
        self.opts_key = (("abstol", self.atol), ("reltol", self.rtol), ("max_num_steps", 20000),
                         ("calc_ic", True), ("disable_internal_warnings", True),
                         ("show_eval_warnings", False)) + ((("ic_horizon", float(ic_horizon)),) if ic_horizon else ())
        # fallbacks, tried in order when a call fails: (1) skip IDACalcIC (every restart is already
        # consistent; CalcIC's line search can fail spuriously on states near zero), (2) keep algebraic
        # unknowns out of the error test. (2) is what restarts of models with algebraic forces and
        # accelerations need: IDACalcIC (IDA_YA_YDP_INIT) makes the algebraic unknowns and the state
        # derivatives consistent but CasADi starts the algebraic derivatives at zero, so after a
        # restart where an algebraic unknown moves (a ramp kink in a reference, a mode change) the
        # first local error estimate of that unknown is ~h*dz/dt instead of O(h^2); for unknowns
        # near zero (weight 1/atol) it fails for every h down to hmin (IDA_ERR_FAIL at t = 0).
        # (2) is tried without IDACalcIC first: a restart is consistent (the run's initialization, the
        # event iteration's re-solve or an IDAS output point), and CalcIC's Newton costs Jacobian
        # evaluations on every call (the penalty-contact touchdown: about 18 ms a call, 15 % of its
        # time inside IDAS, same steps and events); the set with CalcIC is the last resort.
        # The order that worked is kept on the model, so later runs start with it.
        no_ic = tuple((k, False if k == "calc_ic" else v) for k, v in self.opts_key if k != "ic_horizon")
        # (0) IDACalcIC with the other horizons (IC_HORIZONS, in order, without the run's own): some
        # restarts of stiff contact models fail CalcIC's line search with a long one.
        self._ic_short = min(h for h in IC_HORIZONS if h is not None)
        base = tuple(kv for kv in self.opts_key if kv[0] != "ic_horizon")
        self.opts_fallbacks = (*(base + ((("ic_horizon", h),) if h is not None else ())
                                 for h in IC_HORIZONS if h != (ic_horizon or None)),
                               no_ic, no_ic + (("suppress_algebraic", True),),
                               self.opts_key + (("suppress_algebraic", True),))
        sets_key = ("option_sets", self.opts_key)
        if sets_key not in model._integrators:
            order = [self.opts_key, *self.opts_fallbacks]
            if getattr(model, "_tearing", False):
                # a torn model's algebraic unknowns are its tear variables (accelerations, cut forces
                # of the loops): functions of the states on the solution, kept out of the error test
                # from the start, as for an index-1 mechanism written by hand
                order.sort(key=lambda o: not dict(o).get("suppress_algebraic", False))
            model._integrators[sets_key] = OptionSets(order)
        self._option_sets = model._integrators[sets_key]
        self.cur_chunk = min(_FIRST_CHUNK, self.chunk)   # run() sets it once the selection is known
        self._choice_cache = {}
        self._newton_cache = {}
        self.input_tol = max(1e-3 * self.rtol, 1e-13)
        # outputs
        self.rows_t, self.rows_w, self.rows_d, self.rows_u = [], [], [], []
        self.events = []
        self._stderr = _StderrCapture()
        self.stats = {"steps": 0, "residual_evaluations": 0, "jacobian_evaluations": 0, "integrator_calls": 0,
                      "events": 0, "state_events": 0, "time_events": 0, "event_iterations": 0,
                      "state_reselections": 0, "robust_calls": 0, "option_fallbacks": 0, "calc_ic_shortenings": 0,
                      "silent_relation_updates": 0, "input_breakpoints": 0, "short_restarts": 0, "time_in_idas": 0.0,
                      "codegen_started_at": None, "codegen_in_use_from": None}
        L = model.layout
        self.nv, self.nr, self.nc = len(L.dv), len(L.r), len(L.c)
        self.strict = model.relation_strict
        self.ev = _evaluators(model)
        self.time_rel = TimeRelations.of(model)
        self.defaulted_inputs = list(self.inputs.defaulted)
        # dense Real tables are evaluated inside the DAE (no chunk boundary per breakpoint)
        self.tables_key = self.inputs.use_dae_tables(self.time_rel.input_columns)
        self.table_data = self.inputs.table_data()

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

    # single-point evaluations through CasADi function buffers (no DM conversion)
    def _ind(self, w, p, d, u, t):
        return self.ev.get(self.m.f_ind).first(w, p, d, u, np.array([t], dtype=float))

    def _evt(self, w, p, d, u, t):
        return self.ev.get(self.m.f_event)(w, p, d, u, np.array([t], dtype=float))

    def _res(self, w, p, d, u, t):
        return self.ev.get(self.m.f_res).first(w, p, d, u, np.array([t], dtype=float))

    def _jac(self, w, d, u, t):
        """Residual Jacobian with respect to every unknown (SciPy CSC)."""
        return self.ev.get(self.m.f_jac).sparse_first(w, self.p, d, u, np.array([t], dtype=float))

    def _d(self, dv, r, c):
        return np.concatenate([dv, r, c])

    def _u_at(self, t):
        """The chunk's input vector as the DAE sees it at time t (tables inside the DAE exact)."""
        return self.inputs.patch(self.u_chunk, t) if self.tables_key else self.u_chunk

    def _u_cols(self, ts):
        """``(u, mapped)``: the input argument for a column evaluation at the times ``ts``."""
        if self.tables_key:
            return self.inputs.patch(self.u_chunk, np.asarray(ts, dtype=float)), True
        return self.u_chunk, False

    def _record(self, t, w, d, u):
        self.rows_t.append(t)
        self.rows_w.append(w.copy())
        self.rows_d.append(d.copy())
        self.rows_u.append(u.copy())

    def _component_of_failure(self, w, d, u, t):
        """Name the component whose equations are not finite or most violated."""
        try:
            F = self._res(w, self.p, d, u, t)
        except Exception:  # noqa: BLE001
            return None
        eqs = self.m.reduced.equations
        bad = np.flatnonzero(~np.isfinite(F))
        if bad.size:
            return eqs[bad[0]].component or "(root)"
        if F.size:
            return eqs[int(np.argmax(np.abs(F)))].component or "(root)"
        return None

    def _close_stderr(self):
        self._stderr.close()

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
        u0 = self.inputs.patch(self.inputs.vector(self.t0, min(self.t0 + self.detect_dt, self.t1)), self.t0)
        w_start, fixed = start_vector(m, self.start)
        dv = L.dv_start.copy()
        c = np.ones(self.nc)          # when conditions true at start do not fire (Modelica)
        r = np.zeros(self.nr)
        g = self._ind(w_start, self.p, self._d(dv, r, c), u0, self.t0)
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
                g = self._ind(trial, self.p, d, u0, self.t0)
                r_new = self._rel_from_g(g, r)
                if np.array_equal(r_new, r):
                    raise
                r = r_new
                w = np.where(np.isfinite(trial), trial, w)
                continue
            # relations at the solved point first: the discrete equations must see them
            r_new = self._rel_from_g(self._ind(w, self.p, d, u0, self.t0), r)
            if not np.array_equal(r_new, r):
                r = r_new
                continue
            dv_new, cond, _, _ = self._evt(w, self.p, d, u0, self.t0)
            if np.array_equal(dv_new, dv) and np.array_equal(cond, c):
                break
            dv, c = dv_new, cond
        else:
            raise InitializationError("initialization: relations and discrete variables do not settle")
        d = self._d(dv, r, c)
        dummies = self._select(w, d, u0, self.t0)
        return w, d, u0, dummies

    def _jac_fn(self, w, d, u, t):
        J = self._jac(w, d, u, t).tocsr()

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
        """Integrate from ``t_start`` to ``t_end``; returns the :class:`Result`.

        Each pass of the loop is one chunk, in named stages a profiler can attribute time to:
        :meth:`_plan` (points of the chunk: output/detection grid, the next time event, the input
        fit), :meth:`_advance` (IDAS over the points), :meth:`_detect` (zero crossings, with
        :meth:`_localize` inside), :meth:`_record_chunk` (output rows), :meth:`_event`
        (event iteration at a state or time event) and :meth:`_adapt` (next chunk length).
        """
        wall0 = _time.perf_counter()
        self._blas_limit = None
        if getattr(self.m, "_pending_builds", None):
            self._limit_blas()             # a compiler of this model runs beside the run
        w, d, u, dummies = self.initialize()
        self.dummies = dummies
        self.u_chunk = u
        self._record(self.t0, w, d, u)
        self._check_finite(self.t0, w[:, None], np.array([self.t0]), d, u)
        t = self.t0
        self._setup_grids()
        self._event_history = {}
        self._choice_cache = {}
        self.cur_chunk = min(_FIRST_CHUNK_DYNAMIC if self._dynamic_selection() else _FIRST_CHUNK, self.chunk)
        try:
            while t < self.t1 - 1e-14 * max(1.0, abs(self.t1)):
                plan = self._plan(t, w, d)
                u = self.u_chunk
                W, pts, complete = self._advance(t, w, d, plan)
                hit, d = self._detect(t, w, d, pts, W)
                # non-finite values stop the run, on the part of the chunk that is kept
                self._check_finite(t, W[:, :len(pts) if hit is None else hit[0]], pts, d, u)
                if hit is not None:
                    self._check_finite(t, hit[2][:, None], np.array([hit[1]]), d, u)
                if hit is None:
                    t, w = float(pts[-1]), W[:, -1].copy()
                    at_event = complete and plan.time_event is not None and t < self.t1    # none at t_end
                    # at a time event the event iteration records the left and right limits
                    self._record_chunk(pts, W, d, u, len(pts) - 1 if at_event else len(pts))
                    if at_event:
                        w, d = self._time_event(t, w, d, self._u_at(t), plan.time_event)
                        hit = True       # restart short, like after any event
                    elif complete and plan.input_break and t < self.t1:
                        w, d = self._input_break(t, w, d, plan)
                else:
                    k, te, we, crossed = hit
                    self._record_chunk(pts, W, d, u, k)
                    w, d = self._state_event(te, we, d, self._u_at(te), crossed)
                    t = te
                self._adapt(t, w, d, hit is not None, complete, plan.selection_ok)
                self._codegen_tick(t, wall0)
                self.progress.update(t)
        except SimulationError:
            raise
        except VlvlError as exc:
            self._fail(str(exc), t, w, d, u, exc)
        finally:
            self._close_stderr()
            if self._blas_limit is not None:
                self._blas_limit.restore_original_limits()
        self.progress.close()
        self.stats["wall_time"] = _time.perf_counter() - wall0
        self.stats["real_time_factor"] = (self.t1 - self.t0) / self.stats["wall_time"] \
            if self.stats["wall_time"] > 0 else float("inf")
        res = self._result()
        self._check_outputs(res)
        self._check_validity(res)
        return res

    def _codegen_tick(self, t, wall0):
        """A long run with background code generation builds the C beside it and uses each library
        from the next chunk on (:data:`BUILD_DURING_RUN_AFTER`, :data:`BUILD_POLL_INTERVAL`)."""
        m = self.m
        if m._codegen is not True:
            return
        now = _time.perf_counter()
        if now - wall0 < BUILD_DURING_RUN_AFTER or now < getattr(self, "_next_codegen_poll", 0.0):
            return
        self._next_codegen_poll = now + BUILD_POLL_INTERVAL
        if not (getattr(m, "_pending_builds", None) or getattr(m, "_deferred_builds", None)):
            return
        if self.stats.get("codegen_started_at") is None:
            self.stats["codegen_started_at"] = t
            self._limit_blas()
        before = m._dae_function(self.dummies)
        m.refresh_codegen()          # starts the deferred builds (one compiler), swaps in the finished
        if m._dae_function(self.dummies) is not before and self.stats.get("codegen_in_use_from") is None:
            self.stats["codegen_in_use_from"] = t

    def _limit_blas(self):
        """One BLAS thread for the rest of the run: beside a compiler on a small machine a
        multithreaded BLAS call (the dense QR of the state selection's quality) waits for the busy
        core; on the touchdown one chunk took 30 s instead of 0.6 s."""
        if self._blas_limit is None:
            from threadpoolctl import threadpool_limits
            self._blas_limit = threadpool_limits(limits=1, user_api="blas")

    def _check_validity(self, res):
        """Declared validity ranges (``Component.valid_range``) on the recorded rows: every excursion in
        ``res.metadata["validity"]``, one :class:`ValidityWarning` per component and message."""
        entries = getattr(self.m.flat, "validity", [])
        found = []
        for v in entries:
            for name in v.names:
                if name not in res:
                    continue
                x = np.asarray(res[name], dtype=float)
                bad = np.zeros(x.shape, dtype=bool)
                if v.lo is not None:
                    bad |= x < v.lo
                if v.hi is not None:
                    bad |= x > v.hi
                if not bad.any():
                    continue
                k = int(np.argmax(np.where(bad, np.abs(x), -np.inf)))
                found.append({"name": name, "component": v.component or "(root)", "message": v.message,
                              "lo": v.lo, "hi": v.hi, "worst": float(x[k]), "t_worst": float(res.t[k]),
                              "t_first": float(res.t[int(np.argmax(bad))])})
        res.metadata["validity"] = found
        if found:
            import warnings
            for text in validity_summary(found):
                warnings.warn(ValidityWarning(f"{self.m.name}: {text}"), stacklevel=4)

    # ------------------------------------------------------------------ stages
    def _setup_grids(self):
        """Output grid, detection grid (uniform subdivision: equal intervals do not restart IDAS),
        input breakpoints and the per-run cache of time-relation instants."""
        grid = self._grid()
        n_sub = max(1, int(np.ceil(self.dt_out / self.detect_dt - 1e-9)))
        if n_sub > 1:
            frac = np.arange(n_sub) / n_sub
            dgrid = np.concatenate([(grid[:-1, None] + np.diff(grid)[:, None] * frac[None, :]).ravel(),
                                    grid[-1:]])
        else:
            dgrid = grid
        self.grid, self.dgrid = grid, dgrid
        self.out_set = set(np.round(grid, 12).tolist())
        self.tevents = np.asarray(self.inputs.breakpoints(self.t0, self.t1), dtype=float)
        self.tevents_event = set(self.inputs.event_breakpoints(self.t0, self.t1))
        self.time_rel.start_run(dgrid)

    def _plan(self, t, w, d):
        """Points of the next chunk: detection points up to the next input breakpoint or time event,
        any count up to the current chunk length (the IDAS call pads it to a power of two; a
        power-of-two count while the state selection may change), inputs polynomial on the chunk."""
        tol_t = 1e-14 * max(1.0, abs(t))
        k_te = int(np.searchsorted(self.tevents, t + tol_t, side="right"))
        nxt_te = float(self.tevents[k_te]) if k_te < len(self.tevents) else self.t1
        lo = np.searchsorted(self.dgrid, t + 1e-13 * max(1.0, abs(t)), side="right")
        hi = np.searchsorted(self.dgrid, nxt_te - 1e-13 * max(1.0, abs(nxt_te)), side="left")
        rem = self.dgrid[lo:max(lo, hi)]
        pts = np.append(rem, nxt_te) if len(rem) < self.cur_chunk else rem[:self.cur_chunk]
        pad = not self._dynamic_selection()      # else: power-of-two chunks, no padding
        if not pad:
            pts = pts[:_level_floor(len(pts))]
        while True:   # inputs are polynomials on the chunk: shorten it until they fit
            u, err = self.inputs.vector(t, float(pts[-1]), with_error=True)
            if err <= self.input_tol or len(pts) == 1:
                break
            pts = pts[:_level_below(len(pts))]
        self.u_chunk = u
        plan = _Plan(pts)
        plan.input_break = abs(float(pts[-1]) - nxt_te) <= 1e-13 * max(1.0, abs(nxt_te))
        plan.input_time = nxt_te
        tr = self.time_rel.next_event(t, float(pts[-1]), self.t1, self.p, d, u, d[self.nv:self.nv + self.nr])
        if tr is not None:      # a relation on time alone: an exact time event ends the chunk
            t_ev, crossed_t = tr
            pts = np.append(pts[pts < t_ev - 1e-13 * max(1.0, abs(t_ev))], t_ev)
            n = len(pts) if pad else _level_floor(len(pts))
            if n == len(pts):
                plan.time_event = (t_ev, crossed_t)
                plan.input_break = plan.input_break and t_ev == float(plan.pts[-1])
            else:
                plan.input_break = False
            plan.pts = pts[:n]
        return plan

    def _advance(self, t, w, d, plan):
        """IDAS over the planned points; stops early where the state selection degrades.

        Returns ``(W, pts, complete)``: solutions at the points reached and whether the whole plan
        was integrated (a pending time event or input break then applies at its end).
        """
        n_try = len(plan.pts)
        W, ok_upto = self._integrate(t, w, d, plan.pts)
        if ok_upto < 0:                 # only a short stretch into the first interval integrated
            plan.selection_ok = True
            return W, np.array([self._short_t]), False
        pts = plan.pts[:ok_upto]
        k_bad = self._first_bad_selection(pts, W, d)
        if k_bad is not None:
            pts, W = pts[:k_bad + 1], W[:, :k_bad + 1]
        plan.selection_ok = k_bad is None
        complete = ok_upto == n_try and k_bad is None
        return W, pts, complete

    def _record_chunk(self, pts, W, d, u, upto):
        """Output rows: the points of the chunk before index ``upto`` that lie on the output grid."""
        out = self.out_set
        for k in range(upto):
            if round(float(pts[k]), 12) in out:
                self._record(float(pts[k]), W[:, k], d, self._u_at(float(pts[k])) if self.tables_key else u)

    def _time_event(self, t, w, d, u, time_event):
        t_ev, crossed = time_event
        desc = self._describe(crossed)
        w, d = self._event(t, w, d, u, crossed, desc)
        self.stats["time_events"] += 1
        return w, d

    def _input_break(self, t, w, d, plan):
        """End of an input piece. Breakpoints of a linear (continuous) table only end the chunk
        (IDAS restarts with the next piece's polynomial, no event iteration, nothing in
        ``res.events``); discrete input switches run the event iteration."""
        u = self.inputs.patch(self.inputs.vector(t, min(t + self.detect_dt, self.t1)), t)
        if t not in self.tevents_event:
            self.u_chunk = u
            self.stats["input_breakpoints"] += 1
            return self._consistent(t, w, d, u), d
        w, d = self._event(t, w, d, u, {}, "time event (input)")
        self.stats["time_events"] += 1
        return w, d

    def _state_event(self, te, we, d, u, crossed):
        w, d = self._event(te, we, d, u, crossed, self._describe(crossed))
        self.stats["state_events"] += 1
        self._check_zeno(te, tuple(sorted(crossed.items())), w, d, u)
        return w, d

    def _adapt(self, t, w, d, had_event, complete, selection_ok):
        """Re-check the state selection after trouble; the chunk doubles while all is quiet and is
        short after events or trouble."""
        if had_event or not selection_ok:
            self._maybe_reselect(t, w, d)
        if not had_event and complete:
            self.cur_chunk = min(2 * self.cur_chunk, self.chunk, getattr(self, "_ic_chunk_cap", self.chunk))
        else:
            self.cur_chunk = min(_CHUNK_AFTER_EVENT_DYNAMIC if self._dynamic_selection() else _CHUNK_AFTER_EVENT,
                                 self.chunk)

    def _describe(self, crossed):
        m = self.m
        return "; ".join(f"{m.relation_info[i][0] or '(root)'}: {m.relation_info[i][1]}"
                         f" becomes {'true' if v else 'false'}" for i, v in crossed.items())

    # ------------------------------------------------------------------ finite values
    def _check_finite(self, t, W, pts, d, u):
        """Stop with a SimulationError naming the variable and its component at the first
        non-finite value of an unknown (the rows before it are kept in the partial result)."""
        if np.isfinite(W).all():
            return
        bad_cols = np.flatnonzero(~np.isfinite(W).all(axis=0))
        k = int(bad_cols[0])
        j = int(np.flatnonzero(~np.isfinite(W[:, k]))[0])
        self._record_chunk(pts, W, d, u, k)
        unk = self.m.reduced.unknowns[j]
        comp = self._component_of_unknown(unk.name)
        val = W[j, k]
        self.progress.close()
        res = self._result(partial=True)
        tk = float(pts[k])
        raise SimulationError(f"simulation of {self.m.name} failed at t = {tk:.9g} s (component {comp}): "
                              f"{unk.name} became {val} (not finite)", time=tk, component=comp, result=res)

    def _check_outputs(self, res):
        """Recorded names that are not finite although every unknown is (a derived quantity such as
        ``sqrt`` of a negative value): the run stops there, naming the variable."""
        table = res._table
        if table is None or table.plan.n_computed == 0 or table.n_rows == 0:
            return
        C = table._comp()
        ok = np.isfinite(C)
        if ok.all():
            return
        k = int(np.flatnonzero(~ok.all(axis=0))[0])
        j = int(np.flatnonzero(~ok[:, k])[0])
        names = np.flatnonzero((table.plan.kinds == 3) & (table.plan.src == j))
        name = self.m.output_names[int(names[0])] if names.size else f"output {j}"
        comp = self._component_of_unknown(name)
        tk = float(table.T[k])
        keep = np.flatnonzero(table.T < tk)
        partial = self._result(partial=True, upto=len(keep))
        raise SimulationError(f"simulation of {self.m.name} failed at t = {tk:.9g} s (component {comp}): "
                              f"{name} became {C[j, k]} (not finite)", time=tk, component=comp, result=partial)

    def _component_of_unknown(self, name):
        info = self.m._var_info.get(name)
        comp = getattr(info, "component", None) if info is not None else None
        if comp is None:
            comp = name.rsplit(".", 1)[0] if "." in name else "(root)"
        return comp or "(root)"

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
        """One IDAS call over ``pts`` (scaled time: unit intervals); returns every unknown there.

        Integrators are cached per power-of-two count of intervals; a call over fewer points pads
        the grid with intervals of zero length at its last point (``dt = 0``: the states stand
        still, IDAS crosses them in a few cheap steps) instead of splitting the stretch into
        several calls, each of which would restart IDAS.
        """
        m = self.m
        n = len(pts)
        n_int = _level_ceil(n)
        info = m.partition_info(self.dummies)
        states, zrem, elim = info["states"], info["zrem"], info["elim"]
        integ = m.integrator(self.dummies, n_int, self.opts_key if opts is None else opts, self.tables_key)
        tk = np.concatenate([[t], pts])
        self._call_grid = tk
        stops = self._dynamic_selection()
        U = _time_map(tk, stop_at_points=stops)
        if n_int > n:
            U = np.hstack([U, np.vstack([np.zeros(n_int - n), np.full(n_int - n, float(pts[-1]))])])
        pd = np.concatenate([self.p, d, self.u_chunk, self.table_data])
        ev = self.ev.get(integ)         # through a function buffer: no DM conversions
        t_in = _time.perf_counter()
        try:
            with self._stderr:
                xf, zf = ev(w[states] if states else np.zeros(1), w[zrem], pd, U)[:2]
        finally:
            self.stats["time_in_idas"] += _time.perf_counter() - t_in
        st = ev.buf.stats()
        self.stats["steps"] += int(st.get("nsteps", 0))
        self.stats["residual_evaluations"] += int(st.get("nfevals", 0))
        self.stats["jacobian_evaluations"] += int(st.get("nlinsetups", 0))
        self.stats["integrator_calls"] += 1
        W = np.empty((len(w), n))
        X = xf.reshape(-1, n_int)[:, :n] if states else np.zeros((0, n))
        Z = zf.reshape(len(zrem), n_int)[:, :n]
        if zrem and not stops:
            Z = self._project(X, Z, d, pts)
        W[states, :] = X
        W[zrem, :] = Z
        if elim:
            uc, um = self._u_cols(pts)
            W[elim, :] = self.ev.get(info["reconstruct_eval"], n, (True, True, False, False, um, True))(
                X, Z, self.p, d, uc, np.asarray(pts, dtype=float))[0].reshape(len(elim), n)
        return W

    def _project(self, X, Z, d, pts):
        """The implicit algebraic unknowns at the points, re-solved for the states there
        (:func:`vlvl.core.projection.project`; the compiled DAE's residual where codegen built it)."""
        m = self.m
        uc, um = self._u_cols(pts)
        dae = None if self.tables_key else m._dae_function(self.dummies)
        if dae is not None and dae.class_name() != "External":
            dae = None
        pd = np.concatenate([self.p, d, self.u_chunk]) if dae is not None else None
        return project(m, self.dummies, self.ev, X, Z, self.p, d, uc, um, np.asarray(pts, dtype=float), dae, pd)

    def _call_robust(self, t, w, d, pts):
        """``_call`` trying the IDAS option sets in order, the last successful one first (sticky,
        kept on the model across runs; see ``opts_fallbacks``).

        After the first, the sets that have failed fewest calls of this model are tried first (in
        their order among equals): a set that failed on an earlier restart is the least likely to
        work on this one, and some do not fail quickly but crawl (one restart of the tipover on the
        set with the algebraic unknowns in the error test ran for more than 10 minutes)."""
        err = None
        sets = self._option_sets
        for k, opts in enumerate(sets.trial()):
            try:
                W = self._call(t, w, d, pts, opts)
            except RuntimeError as exc:
                err = err or exc
                self._last_solver_text = self._stderr.last_text() or getattr(self, "_last_solver_text", "")
                if "IDACalcIC" in str(exc) and len(pts) > 16 and dict(opts).get("ic_horizon", 0) <= self._ic_short:
                    # IDACalcIC failed with the shortest horizon too (the run's own or a fallback
                    # tried before it): over a long stretch its line search can
                    # fail on a point that is consistent (stiff penalty and latch laws); a
                    # shorter stretch (tried by _integrate) succeeds where the fallbacks without
                    # CalcIC would crawl. Later stretches are capped at that length.
                    self._ic_chunk_cap = max(16, len(pts) // 2)
                    self.stats["calc_ic_shortenings"] += 1
                    raise
                sets.failed(opts)
                continue
            if k:
                self.stats["option_fallbacks"] += k
                sets.worked(opts)
            if opts != self.opts_key:
                self.stats["robust_calls"] += 1
            return W
        raise err

    def _integrate(self, t, w, d, pts):
        """Integrate over ``pts``; on failure retry on shorter stretches. Returns (W, n_done)."""
        n = len(pts)
        while True:
            try:
                W = self._call_robust(t, w, d, pts[:n])
                self._short_streak = 0
                return W, n
            except RuntimeError as exc:
                if n > 1:
                    # an event or a degenerate state selection inside may have broken the stretch
                    n = _level_below(n)
                    continue
                # one interval fails: try a short stretch into it (a restart after a switching
                # event whose first steps over the whole interval fail; a short call succeeds and
                # the next one starts from a settled point)
                streak = getattr(self, "_short_streak", 0)
                for frac in ((1e-3, 1e-6) if streak < 20 else ()):      # no crawl: 20 in a row at most
                    ts = t + (float(pts[0]) - t) * frac
                    if not ts > t:
                        break
                    try:
                        W = self._call_robust(t, w, d, np.array([ts]))
                    except RuntimeError:
                        continue
                    self._short_t = ts
                    self._short_streak = streak + 1
                    self.stats["short_restarts"] += 1
                    return W, -1
                msg = self._model_time_text(str(exc))
                detail = re.findall(r'(IDA_\w+|"[A-Z_]+")', msg)
                said = getattr(self, "_last_solver_text", "")
                said = self._model_time_text(said.splitlines()[-1]) if said else ""
                self._fail(f"IDAS could not integrate beyond this point "
                           f"({', '.join(detail[:2]) or msg.strip().splitlines()[-1]})"
                           + (f"; IDAS says: {said}" if said else ""),
                           t, w, d, self.u_chunk, exc)

    def _model_time_text(self, text):
        return model_time_text(text, getattr(self, "_call_grid", None))

    def _dynamic_selection(self):
        """Whether the current state selection can change during the run (index-reduced, with a
        choice of dummy derivatives)."""
        red = self.m.reduced
        if not red.index_reduced:
            return False
        key = self.dummies
        if key not in self._choice_cache:
            self._choice_cache[key] = selection_has_choice(red, key)
        return self._choice_cache[key]

    def _first_bad_selection(self, pts, W, d, threshold=0.2):
        """First grid index where the dummy-derivative choice has become ill-conditioned."""
        red = self.m.reduced
        if not self._dynamic_selection():
            return None          # every stage is square: nothing to re-select
        fn, rows, cols, stages = _stage_jacobian(self.m, self.dummies)
        n = len(pts)
        uc, um = self._u_cols(pts)
        # the blocks of every point in one call (a function of the constraint rows and candidate
        # columns only, not the model's whole Jacobian at each point)
        nc = len(cols)
        B = self.ev.get(fn, n, (True, False, False, um, True))(W, self.p, d, uc, np.asarray(pts, dtype=float))[0]
        B = B.reshape(len(rows), nc * n)                      # point k: columns k*nc .. (k+1)*nc
        ri = {i: k for k, i in enumerate(rows)}
        ci = {j: k for k, j in enumerate(cols)}
        block = {(tuple(H), tuple(z)): np.ix_([ri[i] for i in H], [ci[j] for j in z]) for H, z in stages}
        for k in range(n):
            Bk = B[:, k * nc:(k + 1) * nc]

            def at(H, z, Bk=Bk):
                return Bk[block[tuple(H), tuple(z)]]
            if selection_quality(red, self.dummies, at, stages) < threshold:
                return k
        return None

    # ------------------------------------------------------------------ events
    def _signs(self, g):
        return np.where(self.strict if np.ndim(g) == 1 else self.strict[:, None], g > 0, g >= 0)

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
        # On [0, 1] the Hermite cubic is p0 H00 + p1 H01 + m0 H10 + m1 H11 with H00 + H01 = 1,
        # H00, H01 >= 0 and |H10|, |H11| <= 4/27: with p0, p1 of one sign it cannot reach zero
        # unless min(|p0|, |p1|) <= 4/27 (|m0| + |m1|). Only those intervals get the root test.
        with np.errstate(invalid="ignore", over="ignore"):
            near = same & (np.minimum(np.abs(p0), np.abs(p1)) <= (4.0 / 27.0) * (np.abs(m0) + np.abs(m1)))
        suspect = np.zeros_like(same)
        idx = np.nonzero(near)
        if idx[0].size:
            p0, p1, m0, m1 = p0[idx], p1[idx], m0[idx], m1[idx]
            a = 6 * p0 + 3 * m0 - 6 * p1 + 3 * m1       # derivative of the Hermite cubic: a s^2 + b s + c
            b = -6 * p0 - 4 * m0 + 6 * p1 - 2 * m1
            c = m0
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                disc = np.sqrt(np.maximum(b * b - 4 * a * c, 0.0))
                q = -0.5 * (b + np.where(b >= 0, 1.0, -1.0) * disc)      # stable quadratic formula
                roots = [q / a, c / q]
            dip = np.zeros(p0.shape, dtype=bool)
            for sr in roots:
                ok = np.isfinite(sr) & (sr > 0) & (sr < 1)
                sr = np.where(ok, sr, 0.5)
                val = (2 * sr**3 - 3 * sr**2 + 1) * p0 + (sr**3 - 2 * sr**2 + sr) * m0 + \
                      (-2 * sr**3 + 3 * sr**2) * p1 + (sr**3 - sr**2) * m1
                dip |= ok & (np.sign(val) != np.sign(p0)) & (np.abs(val) > eps)
            suspect[idx] = dip
        return sure, suspect, S

    def _indicators(self, Wk, d, tk):
        n = len(tk)
        uc, um = self._u_cols(tk)
        G, GD = self.ev.get(self.ev.f_ind_both, n, (True, False, False, um, True))(
            Wk, self.p, d, uc, np.asarray(tk, dtype=float))
        return G.reshape(self.nr, n), GD.reshape(self.nr, n)

    def _detect(self, t, w, d, pts, W):
        """First event in the chunk: (interval, t_e, w_e, crossed) or None; also the updated d.

        A change of a relation that no equation uses and that fires nothing (for instance ``h < 0``
        becoming false again after an impact) is applied at the detection point without localization
        or restart.
        """
        m = self.m
        if self.nr == 0 or m.relation_time_only.all():
            return None, d            # no relations, or all on time alone (exact time events)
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
                dv_new, cond, fire, _ = self._evt(Wk[:, k + 1], self.p, dd, self._u_at(tk[k + 1]), tk[k + 1])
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
            except RuntimeError as exc:
                if len(pts) > 1:          # the sub-grid reaches into a region the frozen mode cannot
                    pts = pts[:1]         # integrate: bracket with the first point only
                    continue
                if found is not None:     # the crossing is bracketed already: take the bracket's end
                    return found
                msg = self._model_time_text(str(exc))
                detail = re.findall(r'(IDA_\w+|"[A-Z_]+")', msg)
                self._fail(f"IDAS could not integrate while locating an event in [{a:.9g}, {b:.9g}] s "
                           f"({', '.join(detail[:2]) or msg.strip().splitlines()[-1]})", a, wa, d, self.u_chunk, exc)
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
        r = self._rel_from_g(self._ind(w, self.p, d, u, t), r, crossed)
        fired_any = []
        frozen = set(crossed)        # the crossing relations keep the side they crossed to
        for it in range(100):
            self.stats["event_iterations"] += 1
            dd = self._d(dv, r, c)
            w = self._consistent(t, w, dd, u)
            # relations at the new continuous solution, before the discrete equations use them
            r_now = self._rel_from_g(self._ind(w, self.p, dd, u, t), r,
                                     {i: r[i] for i in frozen})
            if not np.array_equal(r_now, r):
                r = r_now
                continue
            dv_new, cond, fire, w_new = self._evt(w, self.p, dd, u, t)
            if np.any(fire):
                fired_any += [(m.flat.whens[j].component or "(root)") +
                              (f" ({m.flat.whens[j].description})" if m.flat.whens[j].description else "")
                              for j in np.flatnonzero(fire)]
            reinit = not np.array_equal(w_new, w)
            g = self._ind(w_new, self.p, self._d(dv_new, r, cond), u, t)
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
        diode bridge mixes 1e-6 ohm and 1e5 siemens). Falls back to CasADi's rootfinder. A call
        on the point the previous call returned, with only discrete values changed that no
        equation reads (counters, when-condition memories), returns it at once.
        """
        used = _residual_d_mask(self.m)
        key = (t, w.tobytes(), d[used].tobytes(), u.tobytes(), self.dummies)
        last = getattr(self, "_last_consistent", None)
        if last is not None and last[0] == key:
            return last[1].copy()
        w = self._consistent_solve(t, w, d, u)
        self._last_consistent = ((t, w.tobytes(), d[used].tobytes(), u.tobytes(), self.dummies), w.copy())
        return w

    def _newton_setup(self):
        """What the consistent re-solve needs for the current state selection, built once per
        selection: (states, algebraic indices, their nominal scales, Jacobian evaluator, dense)."""
        hit = self._newton_cache.get(self.dummies)
        if hit is None:
            m = self.m
            states, algs = m._partition(self.dummies)
            alg_idx = np.asarray(algs, dtype=np.int64)
            scale_z = np.array([abs(m.reduced.unknowns[j].nominal or 1.0) for j in algs])
            ev_jz = self.ev.get(_alg_jacobian(m, self.dummies, alg_idx)) if algs else None
            hit = (states, algs, alg_idx, scale_z, ev_jz, len(alg_idx) <= _DENSE_NEWTON)
            self._newton_cache[self.dummies] = hit
        return hit

    def _consistent_solve(self, t, w, d, u):
        import scipy.sparse as sp
        import scipy.sparse.linalg as spla
        m = self.m
        states, algs, alg_idx, scale_z, ev_jz, dense = self._newton_setup()
        if not algs:
            return w
        w = w.copy()
        F = self._res(w, self.p, d, u, t)
        if not np.any(F):
            return w          # already consistent to the last bit
        tt = np.array([t], dtype=float)
        for it in range(50):
            if not np.all(np.isfinite(F)):
                break
            cs = np.maximum(scale_z, np.abs(w[alg_idx]))
            if dense:             # small systems: dense LU (no sparse-matrix construction per step)
                A = ev_jz(w, self.p, d, u, tt)[0].reshape(len(F), len(alg_idx)) * cs[None, :]
                rs = np.max(np.abs(A), axis=1) if A.size else np.ones(len(F))
                rs = np.where(rs > 0, rs, 1.0)
                err = np.max(np.abs(F) / rs)
                if err < 1e-14:
                    return w
                # LAPACK getrf/getrs directly: the SciPy wrappers' checks cost more than the
                # factorization of these small systems (one per Newton step of every event)
                lu, piv, info = _getrf(A / rs[:, None], overwrite_a=True)
                if info < 0 or not np.all(np.isfinite(lu)) or np.min(np.abs(np.diag(lu))) == 0.0:
                    break
                solve = partial(_lu_solve, lu, piv)
                step = solve(-F / rs) * cs
            else:
                J = ev_jz.sparse_first(w, self.p, d, u, tt)   # columns: algebraics
                col_of = np.repeat(np.arange(J.shape[1]), np.diff(J.indptr))
                data = J.data * cs[col_of]
                rs = np.zeros(J.shape[0])
                np.maximum.at(rs, J.indices, np.abs(data))
                rs = np.where(rs > 0, rs, 1.0)
                err = np.max(np.abs(F) / rs)
                if err < 1e-14:
                    return w
                A = sp.csc_matrix((data * (1.0 / rs)[J.indices], J.indices, J.indptr), shape=J.shape)
                try:
                    solve = spla.splu(A).solve
                except RuntimeError:
                    break
                step = solve(-F / rs) * cs
            base = _norm(F / rs)
            size = _norm(step / cs)
            lam = 1.0
            for _ in range(20):
                wt = w.copy()
                wt[alg_idx] += lam * step
                Ft = self._res(wt, self.p, d, u, t)
                if np.all(np.isfinite(Ft)) and _norm(Ft / rs) < (1 - 1e-4 * lam) * base + 1e-300:
                    break
                # natural monotonicity (Deuflhard): the next simplified Newton correction, with the
                # same factorization, is smaller than this step. Accepts the full step where a
                # bilinear output equation (a loss power v*i) makes the residual grow while the
                # iterate has jumped to the new mode's solution (a switch's large step).
                if np.all(np.isfinite(Ft)) and _norm(solve(-Ft / rs)) < (1 - 0.25 * lam) * size:
                    break
                lam *= 0.5
                if lam < 1.0 and err < 1e-11:
                    return w      # at the rounding floor: a full step does not reduce the residual
            else:
                break
            w, F = wt, Ft
            if np.max(np.abs(lam * step) / cs) < 1e-13 or (lam == 1.0 and np.max(np.abs(Ft) / rs) < 1e-14):
                return w          # converged (a linear system: after the first full step)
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
        jac = self._jac_fn(w, d, self._u_at(t), t)
        q = selection_quality(red, self.dummies, jac)
        if q < 0.5:
            new = select_dummies(red, jac)
            if new != self.dummies:
                self.dummies = new
                self.stats["state_reselections"] += 1

    # ------------------------------------------------------------------ result
    def _result(self, partial=False, upto=None):
        """The :class:`Result`: raw rows, every recorded name evaluated lazily from them
        (:class:`~vlvl.core.recording.RecordedTable`)."""
        m = self.m
        n = len(self.rows_t) if upto is None else int(upto)
        L = m.layout
        T = np.array(self.rows_t[:n], dtype=float)
        Wm = np.stack(self.rows_w[:n], axis=1) if n else np.zeros((len(L.w), 0))
        Dm = np.stack(self.rows_d[:n], axis=1) if n and L.nd else np.zeros((L.nd, n))
        Um = np.stack(self.rows_u[:n], axis=1) if n and L.uin else np.zeros((len(L.uin), n))
        table = RecordedTable(OutputPlan.of(m), T, Wm, self.p, Dm, Um)
        stats = dict(self.stats)
        stats["partial"] = partial
        units = {n_: (m._var_info[n_].unit if n_ in m._var_info else "") for n_ in m.output_names}
        meta = {"defaulted_inputs": list(self.defaulted_inputs), "rtol": self.rtol, "atol": self.atol,
                "t_start": self.t0, "t_end": self.t1, "dt_out": self.dt_out}
        return Result(m.name, T, m.output_names, table, self.events, stats,
                      params=dict(zip(L.p_names, self.p)), units=units, metadata=meta,
                      bus_names=bus_signal_names(m))


def bus_signal_names(model) -> list:
    """Recorded names of the model's output bus: every ``bus.*`` signal (at the root or one level
    down, e.g. ``vehicle.bus.kinematics.r_0[1]``); empty if the model has no bus."""
    cached = model._integrators.get(("bus_names",))
    if cached is None:
        names = model.output_names
        root = [n for n in names if n.startswith("bus.")]
        if root:
            cached = root
        else:
            prefixes = sorted({n.split(".bus.", 1)[0] for n in names if ".bus." in n}, key=len)
            top = [p for p in prefixes if "." not in p]
            pref = (top or prefixes)[:1]
            cached = [n for n in names if pref and n.startswith(pref[0] + ".bus.")]
        model._integrators[("bus_names",)] = cached
    return list(cached)
