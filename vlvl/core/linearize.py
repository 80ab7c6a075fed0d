"""Operating points, trim and exact linearization of a compiled model.

The compiled model is the index-reduced DAE ``F(w, p, d, u, t) = 0`` in the unknowns ``w`` (every
variable at every derivative level). For one state selection (the dummy derivatives at the point)
``w`` splits into the states ``x`` and the other unknowns ``z`` (algebraic unknowns and the
derivatives of the states). Linearization uses the implicit-function theorem on the exact
Jacobians that CasADi's automatic differentiation gives::

    F_z dz = -(F_x dx + F_u du)      =>   dz/dx = -F_z^-1 F_x,   dz/du = -F_z^-1 F_u
    dx/dt = S z (+ the states that are derivatives of states)       A = dxdot/dx,  B = dxdot/du
    y = h(w, u)                      =>   C = h_x + h_z dz/dx,   D = h_u + h_z dz/du

No finite differences are involved. Real inputs enter the DAE as polynomial coefficients on a
window (:mod:`vlvl.core.inputs`); an input perturbation is a perturbation of its constant
coefficient, i.e. the input is held constant over the window, as a linearization assumes.

Discrete variables, relation values and when-clause memories are those of the point: a
mode-dependent system (a friction element that sticks, a latched leg) is linearized in its current
mode.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .errors import InitializationError, VlvlError


class LinearizationError(VlvlError):
    """A linearization or trim problem is ill-posed (unknown names, singular algebraic part, ...)."""


@dataclass
class OperatingPoint:
    """A consistent point of a compiled model: every unknown, the discrete state and the inputs.

    Create with :meth:`vlvl.Model.operating_point`, :meth:`vlvl.Model.trim`, or from a result with
    ``model.operating_point(res.at(t))``; pass it to :meth:`vlvl.Model.linearize`.

    Attributes
    ----------
    t : float
        Model time (s).
    w : ndarray
        Every unknown of the reduced DAE (the model's ``reduced.unknowns`` order).
    p, d, u : ndarray
        Parameter vector, discrete vector (discrete variables, relations, when memories) and input
        vector (window + polynomial coefficients) of the point.
    dummies : frozenset
        The state selection (dummy derivatives) at the point.
    inputs : dict
        Input name -> value at the point.
    residual : float
        Largest residual of the DAE at the point (scaled by nothing: physical units).
    """

    model_name: str
    t: float
    w: np.ndarray
    p: np.ndarray
    d: np.ndarray
    u: np.ndarray
    dummies: frozenset
    inputs: dict
    residual: float = 0.0
    _values: dict = field(default_factory=dict, repr=False)

    def __getitem__(self, name):
        if name in self._values:
            return self._values[name]
        raise LinearizationError(f"'{name}' is not a variable of model {self.model_name} "
                                 f"at this operating point")

    def names(self):
        return list(self._values)


@dataclass
class Snapshot:
    """Every recorded value of a result at one time (right limit at an event): ``res.at(t)``."""

    t: float
    values: dict
    params: dict = field(default_factory=dict)
    model_name: str = ""


# --------------------------------------------------------------------------- helpers
def _dense(dm) -> np.ndarray:
    return np.asarray(ca.DM(dm).full(), dtype=float)


def _functions(model, rows=()):
    """CasADi functions of the Jacobians of the residual w.r.t. w and u, and of the output rows
    ``rows`` w.r.t. w and u (cached on the model per row set)."""
    L = model.layout
    args = [L.W, L.P, L.D, L.U, L.t]
    names = ["w", "p", "d", "u", "t"]
    key = ("linearize", "residual")
    fns = model._integrators.get(key)
    if fns is None:
        res = model._res_expr
        fns = {"Fw": ca.Function("lin_Fw", args, [ca.jacobian(res, L.W)], names, ["J"]),
               "Fu": ca.Function("lin_Fu", args, [ca.jacobian(res, L.U)], names, ["J"])}
        model._integrators[key] = fns
    rows = tuple(int(r) for r in rows)
    hkey = ("linearize", "outputs", rows)
    hf = model._integrators.get(hkey)
    if hf is None:
        out = model.f_out(L.W, L.P, L.D, L.U, L.t)
        sel = out[list(rows)] if rows else ca.SX(0, 1)
        hf = {"y": ca.Function("lin_y", args, [sel], names, ["y"]),
              "Hw": ca.Function("lin_Hw", args, [ca.jacobian(sel, L.W)], names, ["J"]),
              "Hu": ca.Function("lin_Hu", args, [ca.jacobian(sel, L.U)], names, ["J"])}
        model._integrators[hkey] = hf
    return {**fns, **hf}


def _input_columns(model, names):
    """Indices into the input vector U of the constant coefficient of each named real input."""
    real = {n: ia for n, vtype, ia, _ in model.layout.inputs if vtype == "real"}
    disc = {n for n, vtype, *_ in model.layout.inputs if vtype != "real"}
    cols = []
    out_names = []
    for name in names:
        if name in real:
            cols.append(real[name])
            out_names.append(name)
            continue
        elems = sorted((n for n in real if n.startswith(name + "[")),
                       key=lambda s: int(s[len(name) + 1:-1]))
        if elems:
            cols += [real[n] for n in elems]
            out_names += elems
            continue
        if name in disc or any(n.startswith(name + "[") for n in disc):
            raise LinearizationError(f"input '{name}' is Boolean/Integer: only Real inputs can be "
                                     f"linearization inputs")
        raise LinearizationError(f"'{name}' is not an input of model {model.name}; inputs are "
                                 f"{', '.join(model.inputs()) or '(none)'}")
    return cols, out_names


def _output_rows(model, names):
    rows, out_names = [], []
    index = model._output_index
    for name in names:
        if name in index:
            rows.append(index[name])
            out_names.append(name)
            continue
        elems = [n for n in model.output_names if n.startswith(name + "[")]
        if elems:
            def key(s):
                return [int(x) for x in s[len(name) + 1:-1].split(",")]
            try:
                elems.sort(key=key)
            except ValueError:
                elems = []
        if elems:
            rows += [index[n] for n in elems]
            out_names += elems
            continue
        close = [n for n in model.output_names if name.rsplit(".", 1)[-1] in n][:6]
        raise LinearizationError(f"'{name}' is not a variable of model {model.name}" +
                                 (f"; similar names: {', '.join(close)}" if close else ""))
    return rows, out_names


def _values_at(model, w, p, d, u, t):
    y = np.asarray(model.f_out(w, p, d, u, t)).ravel()
    return dict(zip(model.output_names, y))


def _input_vector(model, values: dict, t: float):
    from .inputs import InputSet
    given = {}
    for name, vtype, *_ in model.layout.inputs:
        given[name] = float(values.get(name, 0.0))
    iset = InputSet(model.layout, given, t, t + 1.0)
    return iset.vector(t - 0.5, t + 0.5)


def _make_point(model, sim, w, d, u, t, dummies, inputs):
    F = np.asarray(model.f_res(w, sim.p, d, u, t)).ravel()
    resid = float(np.max(np.abs(F))) if F.size else 0.0
    values = _values_at(model, w, sim.p, d, u, t)
    return OperatingPoint(model.name, float(t), w.copy(), sim.p.copy(), d.copy(), u.copy(), dummies,
                          dict(inputs), resid, values)


def _simulation(model, t, inputs, params, start):
    from .simulator import Simulation
    full = {n: 0.0 for n, *_ in model.layout.inputs}
    full.update(_expand_inputs(model, inputs))
    return Simulation(model, t_start=t, t_end=t + 1.0, dt_out=None, inputs=full, params=params, start=start,
                      rtol=1e-8, atol=1e-10, progress=False, max_events=1, event_rows=False, detect_dt=None,
                      chunk=16), full


def _expand_inputs(model, inputs):
    """Input dict with vector inputs split into elements and values checked to be constants."""
    out = {}
    names = [n for n, *_ in model.layout.inputs]
    for key, val in (inputs or {}).items():
        if callable(val) or isinstance(val, tuple):
            raise LinearizationError(f"input '{key}': an operating point needs a constant value")
        elems = [n for n in names if n.startswith(key + "[")]
        if key in names:
            out[key] = _finite(val, f"input '{key}'")
        elif elems:
            arr = np.ravel(np.asarray(val, dtype=float))
            if arr.size not in (1, len(elems)):
                raise LinearizationError(f"input '{key}': expected {len(elems)} values, got {arr.size}")
            for n, v in zip(elems, np.broadcast_to(arr, (len(elems),))):
                out[n] = _finite(v, f"input '{n}'")
        else:
            raise LinearizationError(f"'{key}' is not an input of model {model.name}; inputs are "
                                     f"{', '.join(names) or '(none)'}")
    return out


def _finite(v, what):
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise LinearizationError(f"{what}: {v!r} is not a number") from None
    if not np.isfinite(f):
        raise LinearizationError(f"{what}: {f} is not finite")
    return f


# --------------------------------------------------------------------------- operating points
def operating_point(model, at=None, *, t: float = 0.0, inputs=None, params=None, start=None) -> OperatingPoint:
    """A consistent operating point: the initial point of a run, or a point of a result.

    Parameters
    ----------
    at : Snapshot or OperatingPoint, optional
        ``res.at(t)`` of a result of this model (its states are held, the algebraic unknowns are
        re-solved so that the point is consistent), or an existing point (returned as is).
    t : float
        Time of the point when ``at`` is not given (s).
    inputs, params, start : dict
        As in :meth:`vlvl.Model.simulate`; inputs must be constants. Inputs not given are 0.
    """
    if isinstance(at, OperatingPoint):
        return at
    if at is not None and not isinstance(at, Snapshot):
        raise LinearizationError(f"at= must be res.at(t) (a Snapshot) or an OperatingPoint, got "
                                 f"{type(at).__name__}")
    if at is None:
        sim, full = _simulation(model, float(t), inputs, params, start)
        try:
            w, d, u, dummies = sim.initialize()
        except InitializationError as exc:
            raise LinearizationError(f"{model.name}: no consistent operating point at t = {t} s: {exc}") from exc
        return _make_point(model, sim, w, d, u, float(t), dummies, full)
    return _point_from_snapshot(model, at, params)


def _point_from_snapshot(model, snap: Snapshot, params):
    red, L = model.reduced, model.layout
    params = dict(snap.params if params is None else params)
    params = {k: v for k, v in params.items() if k in set(L.p_names) or any(
        n.startswith(k + "[") for n in L.p_names)}
    inputs = {n: snap.values[n] for n, *_ in L.inputs if n in snap.values}
    sim, full = _simulation(model, snap.t, inputs, params, None)
    t = snap.t
    u = sim.inputs.vector(t - 0.5, t + 0.5)
    w = np.zeros(len(red.unknowns))
    missing = []
    for k, unk in enumerate(red.unknowns):
        for n in (unk.name, unk.sym.name(), *getattr(unk, "aliases", [])):
            if n in snap.values:
                w[k] = snap.values[n]
                break
        else:
            missing.append(unk.name)
    dv = np.array([snap.values.get(n, s) for n, s in zip(L.dv_names, L.dv_start)], dtype=float)
    # relations from the indicators at the point, when memories from the conditions
    r = np.zeros(len(L.r))
    c = np.ones(len(L.c))
    d = np.concatenate([dv, r, c])
    g = np.asarray(model.f_ind(w, sim.p, d, u, t)).ravel()
    r = sim._rel_from_g(g, None)
    d = np.concatenate([dv, r, c])
    _, cond, _, _ = [np.asarray(x).ravel() for x in model.f_event(w, sim.p, d, u, t)]
    d = np.concatenate([dv, r, cond])
    dummies = sim._select(w, d, u, t)
    sim.dummies = dummies
    w = _solve_algebraic(model, sim, w, d, u, t, dummies)
    return _make_point(model, sim, w, d, u, t, dummies, full)


def _solve_algebraic(model, sim, w, d, u, t, dummies, tol=1e-12):
    """Newton on the non-state unknowns with the states held (dense; models here are small)."""
    states, algs = model._partition(dummies)
    if not algs:
        return w
    w = w.copy()
    scale = np.array([abs(model.reduced.unknowns[j].nominal or 1.0) for j in algs])
    for _ in range(60):
        F = np.asarray(model.f_res(w, sim.p, d, u, t)).ravel()
        if not np.all(np.isfinite(F)):
            raise LinearizationError(f"{model.name}: the equations are not finite at t = {t} s")
        J = _dense(model.f_jac(w, sim.p, d, u, t))[:, algs]
        cs = np.maximum(scale, np.abs(w[algs]))
        rs = np.max(np.abs(J * cs), axis=1)
        rs = np.where(rs > 0, rs, 1.0)
        if np.max(np.abs(F) / rs) < tol:
            return w
        step = np.linalg.lstsq((J * cs) / rs[:, None], -F / rs, rcond=None)[0] * cs
        w[algs] += step
        if np.max(np.abs(step) / cs) < 1e-14:
            return w
    raise LinearizationError(f"{model.name}: the algebraic unknowns do not converge at t = {t} s "
                             f"(largest residual {np.max(np.abs(F)):.3g})")


# --------------------------------------------------------------------------- linearization
def _state_maps(model, point):
    red = model.reduced
    states, algs = model._partition(point.dummies)
    return states, algs, [red.var_deriv[j] for j in states]


def linearize(model, at=None, *, inputs=None, outputs=None, **point_kw):
    """Exact state-space model ``dx = A x + B u``, ``y = C x + D u`` at an operating point.

    Parameters
    ----------
    at : OperatingPoint or Snapshot, optional
        The point (``model.trim(...)``, ``model.operating_point(...)`` or ``res.at(t)``); default: the
        initial point of the model with ``point_kw`` (``t``, ``inputs``, ``params``, ``start``).
    inputs : list of str, optional
        Real top-level inputs (a vector name expands to its elements); default: every Real input.
    outputs : list of str, optional
        Any recorded variable (a vector name expands to its elements); default: the model's
        top-level outputs, or the states when it has none.

    Returns
    -------
    vlvl.core.linear_system.LinearSystem
    """
    from .linear_system import LinearSystem
    point = operating_point(model, at, **point_kw) if not isinstance(at, OperatingPoint) else at
    if inputs is None:
        inputs = [n for n, vtype, *_ in model.layout.inputs if vtype == "real"]
    ucols, unames = _input_columns(model, list(inputs))
    states, algs, xdot_idx = _state_maps(model, point)
    if outputs is None:
        outputs = model.outputs() or [model.reduced.unknowns[j].name for j in states]
    yrows, ynames = _output_rows(model, list(outputs))
    fns = _functions(model, yrows)
    args = (point.w, point.p, point.d, point.u, point.t)
    Fw = _dense(fns["Fw"](*args))
    Fu = _dense(fns["Fu"](*args))[:, ucols] if ucols else np.zeros((Fw.shape[0], 0))
    Fx, Fz = Fw[:, states], Fw[:, algs]
    if Fz.shape[0] != Fz.shape[1]:
        raise LinearizationError(f"{model.name}: the reduced DAE has {Fz.shape[0]} equations for "
                                 f"{Fz.shape[1]} non-state unknowns")
    try:
        lu = _lu(Fz)
    except np.linalg.LinAlgError:
        raise LinearizationError(f"{model.name}: the algebraic part is singular at t = {point.t} s; "
                                 f"{_singular_hint(model, Fz, algs)}") from None
    dzdx = -lu(Fx)
    dzdu = -lu(Fu)
    nx = len(states)
    pos_state = {j: k for k, j in enumerate(states)}
    pos_alg = {j: k for k, j in enumerate(algs)}

    def rows_of(idx_list, dx, du):
        A_ = np.zeros((len(idx_list), nx))
        B_ = np.zeros((len(idx_list), len(ucols)))
        for r, j in enumerate(idx_list):
            if j in pos_state:
                A_[r, pos_state[j]] = 1.0
            else:
                A_[r] = dx[pos_alg[j]]
                B_[r] = du[pos_alg[j]]
        return A_, B_

    A, B = rows_of(xdot_idx, dzdx, dzdu)
    Hw = _dense(fns["Hw"](*args))
    Hu = _dense(fns["Hu"](*args))[:, ucols] if ucols else np.zeros((len(yrows), 0))
    C = Hw[:, states] + Hw[:, algs] @ dzdx
    D = Hu + Hw[:, algs] @ dzdu
    snames = [model.reduced.unknowns[j].name for j in states]
    x0 = point.w[states]
    u0 = np.array([point.u[c] for c in ucols])
    y0 = np.array([point[n] for n in ynames])
    return LinearSystem(A, B, C, D, state_names=snames, input_names=unames, output_names=ynames,
                        x0=x0, u0=u0, y0=y0, t=point.t, model_name=model.name)


def _lu(M):
    import scipy.linalg as sla
    if M.size == 0:
        return lambda R: np.zeros((0, R.shape[1]))
    cond = np.linalg.cond(M)
    if not np.isfinite(cond) or cond > 1e15:
        raise np.linalg.LinAlgError("singular")
    fac = sla.lu_factor(M)
    return lambda R: sla.lu_solve(fac, R) if R.shape[1] else np.zeros((M.shape[0], 0))


def _singular_hint(model, Fz, algs):
    _, s, vt = np.linalg.svd(Fz)
    v = np.abs(vt[-1])
    top = np.argsort(v)[::-1][:4]
    return "unknowns in the singular direction: " + ", ".join(model.reduced.unknowns[algs[k]].name for k in top)


# --------------------------------------------------------------------------- trim
def trim(model, free, targets=None, *, inputs=None, params=None, start=None, at=None, t: float = 0.0,
         tol: float = 1e-10, max_iter: int = 50) -> OperatingPoint:
    """Find an operating point (equilibrium or steady motion) by Newton on the reduced DAE.

    Every unknown of the reduced DAE is solved together with the ``free`` variables, subject to:
    the equations of the model; each state that is not free keeps its value of the initial point
    (start values, ``start`` overrides) or of ``at``; every ``targets`` entry; and, for each free
    state, the *steady* condition (unless a target names that derivative): the first derivative in its
    chain that is not itself a state is zero (a free angle ``phi`` with rate ``w`` held: ``der(w) = 0``).

    Parameters
    ----------
    free : list of str, or str
        State names and/or Real input names to be solved (vector names expand to elements; ``*``
        matches any characters, brackets are literal). A string names a trim preset of the model's
        root component (``trim_presets()``, e.g. ``"hover"`` on every
        :class:`~vlvl.vehicles.GenericVehicle`); ``targets``, ``inputs``, ``start`` given here add to it.
    targets : dict, optional
        Name -> value for any recorded variable, e.g. ``{"der(body.v_0[3])": 0.0}`` (hover: no vertical
        acceleration) or ``{"bus.kinematics.euler[2]": 0.1}``.
    inputs, params, start : dict
        Fixed input values (constants; inputs not given are 0 unless free), parameters and starts.
    at : OperatingPoint or Snapshot, optional
        The point whose held states and inputs are used as the starting guess.

    Returns
    -------
    OperatingPoint
        The trimmed point; ``point.inputs`` holds the solved free inputs.

    Raises
    ------
    LinearizationError
        Unknown names, more or fewer conditions than free variables (naming them), or a singular
        problem (naming the targets and free variables in the singular direction).
    """
    if isinstance(free, str):
        presets = getattr(model, "_trim_presets", {}) or {}
        if free not in presets:
            raise LinearizationError(f"trim: '{free}' is not a trim preset of {model.name}; presets: "
                                     f"{', '.join(presets) or '(none)'} (or pass free=[names])")
        spec = dict(presets[free])
        spec.pop("description", None)
        free = list(spec.pop("free"))
        targets = {**spec.pop("targets", {}), **dict(targets or {})}
        inputs = {**spec.pop("inputs", {}), **dict(inputs or {})}
        start = {**spec.pop("start", {}), **dict(start or {})}
    targets = dict(targets or {})
    base = operating_point(model, at, t=t, inputs=inputs, params=params, start=start) if at is None or \
        not isinstance(at, OperatingPoint) else at
    red, L = model.reduced, model.layout
    states, algs = model._partition(base.dummies)
    state_set = set(states)
    name_index = {u.name: k for k, u in enumerate(red.unknowns)}
    real_inputs = {n: ia for n, vtype, ia, _ in L.inputs if vtype == "real"}

    free_states, free_inputs = [], []
    for name in free:
        hits = _expand_name(name, [red.unknowns[j].name for j in states] + list(real_inputs)) if "*" in name \
            else _expand_name(name, list(name_index) + list(real_inputs))
        if not hits and "*" in name:
            continue
        if not hits:
            raise LinearizationError(f"trim: free variable '{name}' is neither a state nor a Real input of "
                                     f"{model.name}; states: {', '.join(red.unknowns[j].name for j in states)}; "
                                     f"inputs: {', '.join(real_inputs) or '(none)'}")
        for h in hits:
            if h in real_inputs:
                free_inputs.append(h)
            elif name_index[h] in state_set:
                free_states.append(name_index[h])
            else:
                raise LinearizationError(f"trim: '{h}' is not a state at this point (states: "
                                         f"{', '.join(red.unknowns[j].name for j in states)}); algebraic "
                                         f"unknowns are always free")
    ucols = [real_inputs[n] for n in free_inputs]
    # target rows of the outputs function
    trows, tnames, tvals = [], [], []
    for name, val in targets.items():
        rows, names = _output_rows(model, [name])
        vals = np.broadcast_to(np.ravel(np.asarray(val, dtype=float)), (len(rows),))
        trows += rows
        tnames += names
        tvals += [_finite(v, f"trim target '{n}'") for n, v in zip(names, vals)]
    # steady conditions for free states without a target on their chain
    targeted = set(tnames)
    steady = []
    for j in free_states:
        k = red.var_deriv[j]
        while k >= 0 and k in state_set:
            k = red.var_deriv[k]
        if k < 0:
            continue
        if red.unknowns[k].name in targeted:
            continue
        steady.append(k)
    held = [j for j in states if j not in set(free_states)]
    n_unknowns = len(red.unknowns) + len(ucols)
    n_eqs = (len(red.equations)) + len(held) + len(trows) + len(steady)
    if n_eqs != n_unknowns:
        extra = n_eqs - n_unknowns
        raise LinearizationError(
            f"trim: {len(free_states) + len(free_inputs)} free variables ({', '.join(_names(red, free_states) + free_inputs)}) "
            f"but {len(trows) + len(steady)} conditions (targets: {', '.join(tnames) or 'none'}; steady: "
            f"{', '.join(red.unknowns[k].name + ' = 0' for k in steady) or 'none'}): "
            + (f"{extra} more condition(s) than free variables; free more variables or drop targets"
               if extra > 0 else f"{-extra} free variable(s) without a condition; add targets"))
    fns = _functions(model, trows)
    w = base.w.copy()
    u = base.u.copy()
    p, d, tt = base.p, base.d, base.t
    x_held = base.w[held]
    tvals = np.array(tvals)

    def system(w, u):
        F = np.asarray(model.f_res(w, p, d, u, tt)).ravel()
        y = np.asarray(fns["y"](w, p, d, u, tt)).ravel()
        G = np.concatenate([F, w[held] - x_held, y - tvals, w[steady]])
        Fw = _dense(fns["Fw"](w, p, d, u, tt))
        Fu = _dense(fns["Fu"](w, p, d, u, tt))[:, ucols]
        Hw = _dense(fns["Hw"](w, p, d, u, tt)).reshape(len(trows), len(w))
        Hu = _dense(fns["Hu"](w, p, d, u, tt)).reshape(len(trows), len(u))[:, ucols]
        Iw = np.eye(len(w))
        Jw = np.vstack([Fw, Iw[held], Hw, Iw[steady]])
        Ju = np.vstack([Fu, np.zeros((len(held), len(ucols))), Hu, np.zeros((len(steady), len(ucols)))])
        return G, np.hstack([Jw, Ju])

    nominal = np.array([abs(un.nominal or 1.0) for un in red.unknowns] + [1.0] * len(ucols))
    labels = [f"equation of {e.component or '(root)'}" for e in red.equations] + \
        [f"held state {red.unknowns[j].name}" for j in held] + [f"target {n}" for n in tnames] + \
        [f"steady {red.unknowns[k].name} = 0" for k in steady]
    unk_labels = [un.name for un in red.unknowns] + free_inputs
    for it in range(max_iter):
        G, J = system(w, u)
        if not np.all(np.isfinite(G)):
            raise LinearizationError(f"trim: the equations are not finite (iteration {it})")
        cs = np.maximum(nominal, np.abs(np.concatenate([w, u[ucols]])))
        Js = J * cs
        rs = np.max(np.abs(Js), axis=1)
        rs = np.where(rs > 0, rs, 1.0)
        M = Js / rs[:, None]
        if np.max(np.abs(G) / rs) < tol:
            break
        # minimum-norm step: a direction that is singular at the guess only (a pendulum angle before the
        # thrust is known) is left alone until the other unknowns make it regular
        step = np.linalg.lstsq(M, -G / rs, rcond=1e-13)[0] * cs
        lam = 1.0
        base_norm = np.linalg.norm(G / rs)
        for _ in range(30):
            w_t = w + lam * step[:len(w)]
            u_t = u.copy()
            u_t[ucols] += lam * step[len(w):]
            G_t = np.concatenate([np.asarray(model.f_res(w_t, p, d, u_t, tt)).ravel(), w_t[held] - x_held,
                                  np.asarray(fns["y"](w_t, p, d, u_t, tt)).ravel() - tvals,
                                  w_t[steady]])
            if np.all(np.isfinite(G_t)) and np.linalg.norm(G_t / rs) <= (1 - 1e-4 * lam) * base_norm:
                break
            lam *= 0.5
        w, u = w_t, u_t
    else:
        raise LinearizationError(f"trim: Newton did not converge in {max_iter} iterations (largest scaled "
                                 f"residual {np.max(np.abs(G) / rs):.3g} in {labels[int(np.argmax(np.abs(G) / rs))]})")
    if np.linalg.cond(M) > 1e13:
        raise LinearizationError("trim: the problem is singular at the solution: " +
                                 _trim_singular(M, labels, unk_labels))
    inputs_out = dict(base.inputs)
    for n, c in zip(free_inputs, ucols):
        inputs_out[n] = float(u[c])
    from types import SimpleNamespace
    sim = SimpleNamespace(p=p)
    return _make_point(model, sim, w, d, u, tt, base.dummies, inputs_out)


def _names(red, idx):
    return [red.unknowns[j].name for j in idx]


def _expand_name(name, names):
    """Exact name, a vector name (its elements), or a pattern where ``*`` matches anything
    (brackets are literal: ``tanksAssembly.tank[*].pendulum1.*.phi_*``)."""
    if name in names:
        return [name]
    if "*" in name:
        rx = re.compile("^" + ".*".join(re.escape(part) for part in name.split("*")) + "$")
        return [n for n in names if rx.match(n)]
    return [n for n in names if n.startswith(name + "[")]


def _trim_singular(M, labels, unk_labels):
    U, s, Vt = np.linalg.svd(M)
    v = np.abs(Vt[-1])
    uu = np.abs(U[:, -1])
    unk = [unk_labels[k] for k in np.argsort(v)[::-1][:4] if v[k] > 1e-3]
    eqs = [labels[k] for k in np.argsort(uu)[::-1][:4] if uu[k] > 1e-3]
    return (f"conditions in the singular direction: {', '.join(eqs)}; unknowns: {', '.join(unk)} "
            f"(a target may be implied by the held states, or a free variable may not influence any condition)")
