"""The compiled, immutable :class:`Model` and its CasADi functions.

A Model holds symbolic artifacts (``flat``, ``reduced``) and numeric CasADi
functions built once at compile time. Every numeric quantity of a run lives in
the simulation (:mod:`vlvl.core.simulator`), never in the model, so many runs
with different parameters, starts and inputs share one model. Integrators are
built on first use for a given state selection and cached.
"""
from __future__ import annotations

from collections import namedtuple
from dataclasses import dataclass, field

import numbers
from collections.abc import Mapping

import casadi as ca
import numpy as np

from . import serialization
from .declarations import check_bounds, numeric_array
from .errors import ArgumentError, ModelDefinitionError, ParameterError, check_writable
from .loops import summary_lines as loop_summary_lines

VariableInfo = namedtuple("VariableInfo", "name kind unit description")


#: IDACalcIC horizons (``simulate(ic_horizon=...)``, option ``ic_horizon`` of an option set: the first
#: requested time handed to IDACalcIC, in output intervals; see Model.integrator), tried in this order
#: by the simulator's fallbacks after the run's own choice. None is IDAS's default (the end of the
#: call): it gives the most accurate consistent derivatives (IDACalcIC's convergence test on the
#: derivatives scales with the horizon; with 1e-3 a rod-legged TVC rig took 31,659 steps instead of
#: 1,161 and drifted 3e-6 from its twin), so it is the default. On callisto-touchdown it failed its line
#: search on consistent points after contact events, one interval failed after some more, 1e-3 passed:
#: the touchdown scenarios set ``ic_horizon=1e-3`` (with the end of the call first, the deployment phase
#: alone took longer than 10 minutes of fallbacks).
IC_HORIZONS = (None, 1.0, 1e-3)


@dataclass
class SymbolLayout:
    """Symbol vectors of a compiled model (all SX column vectors)."""

    t: ca.SX
    w: list
    w_names: list
    p: list
    p_names: list
    p_values: np.ndarray
    dv: list
    dv_names: list
    dv_start: np.ndarray
    pre: list
    r: list
    c: list
    uin: list
    inputs: list = field(default_factory=list)   # (name, vtype, index of a or v, index of b or None)

    @classmethod
    def build(cls, flat, red, real_inputs, disc_inputs, input_window=None):
        w = [u.sym for u in red.unknowns]
        p = [fp.sym for fp in flat.parameters]
        dvars = [v for v in flat.variables if v.kind == "discrete"]
        dv = [v.sym for v in dvars]
        pre = [flat.pre[v.name] for v in dvars]
        r = [rel.sym for rel in flat.relations]
        c = [ca.SX.sym(f"when[{k + 1}].pre") for k in range(len(flat.whens))]
        uin, inputs = [], []
        if real_inputs or disc_inputs:
            if input_window is None:
                input_window = (ca.SX.sym("inputs#ta"), ca.SX.sym("inputs#tb"))
            uin += list(input_window)
        for v, coeffs in real_inputs:
            inputs.append((v.name, "real", len(uin), None))
            uin += list(coeffs)
        for v, s in disc_inputs:
            inputs.append((v.name, v.vtype, len(uin), None))
            uin.append(s)
        return cls(flat.t, w, [u.name for u in red.unknowns], p, [fp.name for fp in flat.parameters],
                   np.array([fp.value for fp in flat.parameters], dtype=float), dv, [v.name for v in dvars],
                   np.array([0.0 if v.start is None else float(v.start) for v in dvars], dtype=float),
                   pre, r, c, uin, inputs)

    @property
    def W(self):
        return ca.vertcat(*self.w) if self.w else ca.SX(0, 1)

    @property
    def P(self):
        return ca.vertcat(*self.p) if self.p else ca.SX(0, 1)

    @property
    def D(self):
        syms = self.dv + self.r + self.c
        return ca.vertcat(*syms) if syms else ca.SX(0, 1)

    @property
    def U(self):
        return ca.vertcat(*self.uin) if self.uin else ca.SX(0, 1)

    @property
    def nd(self):
        return len(self.dv) + len(self.r) + len(self.c)


def _model_infos(model) -> dict:
    out = {v.name: v for v in model.variables()}
    for fp in model.flat.parameters:
        out.setdefault(fp.name, VariableInfo(fp.name, "parameter", fp.unit or "", fp.description or ""))
    return out


def model_lookup(model, name: str) -> VariableInfo:
    """``model[name]`` (see :meth:`Model.__getitem__`)."""
    infos = _model_infos(model)
    if name in infos:
        return infos[name]
    import difflib
    under = [n for n in infos if n.startswith(name + ".") or n.startswith(name + "[")]
    if under:
        raise ModelDefinitionError(f"{model.name}: '{name}' is not a variable but contains {len(under)} "
                                   f"(e.g. {', '.join(under[:4])}); use model.find('{name}')")
    close = difflib.get_close_matches(name, list(infos), n=4, cutoff=0.6)
    raise ModelDefinitionError(f"{model.name}: no variable or parameter '{name}'" +
                               (f"; did you mean {', '.join(close)}?" if close else "") +
                               " (names are dotted, with 1-based indices as recorded)")


def model_find(model, pattern: str) -> list:
    """``model.find(pattern)`` (see :meth:`Model.find`)."""
    import re
    infos = _model_infos(model)
    pattern = str(pattern)
    if "*" in pattern or "?" in pattern:
        rx = re.compile("^" + "".join(".*" if c == "*" else "." if c == "?" else re.escape(c)
                                      for c in pattern) + "$")
        return [v for n, v in infos.items() if rx.match(n)]
    return [v for n, v in infos.items() if n == pattern or n.startswith(pattern + ".") or n.startswith(pattern + "[")]

def _unpickle_model(payload: bytes):
    return Model._from_state(serialization.loads(payload))


def dm_to_numpy(dm) -> np.ndarray:
    """Dense numpy copy of a CasADi DM, without the slow Python-list path for dense matrices."""
    if dm.is_dense():
        return np.array(dm.nonzeros()).reshape(dm.shape[1], dm.shape[0]).T
    return np.asarray(dm.full())


def _zero_inputs(model):
    return {n: 0.0 for n, *_ in model.layout.inputs}


def _vcat(xs):
    return ca.vertcat(*xs) if len(xs) else ca.SX(0, 1)


class Model:
    """A compiled model: immutable, reusable for any number of simulations.

    Create with :func:`vlvl.compile`. Use :meth:`simulate` to run it,
    :meth:`summary` / :meth:`variables` / :meth:`parameters` to inspect it.
    ``model.flat`` is the flattened DAE (printable) and ``model.reduced`` the
    index-reduced system.
    """

    def __init__(self):
        raise TypeError("create a Model with vlvl.compile(component)")

    @classmethod
    def _create(cls, *, name, component, flat, reduced, layout, aliases, input_expr, all_names,
                var_info, discrete_order, stats, codegen, tearing=False):
        self = object.__new__(cls)
        self.name = name
        self.flat = flat
        self.reduced = reduced
        self.layout = layout
        self._aliases = aliases
        self._var_info = var_info
        self._stats = stats
        self._timings = {}
        self._warnings = list(getattr(flat, "warnings", []))
        self._integrators = {}
        self._zsolvers = {}
        self.build_counts = {"integrators": 0, "dae_functions": 0, "zsolvers": 0}
        self._codegen = codegen
        self._tearing = bool(tearing)
        self._component_classes = dict(flat.components)
        presets = getattr(component, "trim_presets", None)
        self._trim_presets = dict(presets()) if callable(presets) else {}
        self._build_functions(input_expr, all_names, discrete_order)
        self.default_dummies = self._default_selection()
        return self

    @classmethod
    def _from_state(cls, state: dict, *, component=None, name=None, codegen=None):
        """A model from a pickled state (:meth:`_state`): caches empty. From the model cache
        (``component`` given): the options that do not change the compiled content (``name``,
        ``codegen``) and the root component's trim presets are this compile's."""
        self = object.__new__(cls)
        self.__dict__.update(state)
        self._integrators = {}
        self._zsolvers = {}
        self._pending_builds = {}
        self._deferred_builds = {}
        if component is None:
            # unpickled in another process (a Dask worker, multiprocessing): use the compiled
            # libraries already in the cache, never start compilers there
            if self._codegen:
                self._codegen = "cached"
        else:
            self.name = name
            self._codegen = codegen
            presets = getattr(component, "trim_presets", None)
            self._trim_presets = dict(presets()) if callable(presets) else {}
            self.build_counts = {k: 0 for k in self.build_counts}
        return self

    def _default_selection(self):
        """State selection at the default start point (informational; runs re-select as needed)."""
        if not self.reduced.index_reduced:
            return frozenset()
        try:
            from .simulator import Simulation
            sim = Simulation(self, t_start=0.0, t_end=1.0, dt_out=None, inputs=_zero_inputs(self), params=None,
                             start=None, rtol=1e-8, atol=1e-10, progress=False, max_events=1, event_rows=False,
                             detect_dt=None, chunk=16)
            return sim.initialize()[3]
        except Exception:  # noqa: BLE001 - an inconsistent default start is reported at simulate time
            return frozenset()

    # ------------------------------------------------------------------ build
    def _build_functions(self, input_expr, all_names, discrete_order):
        L, flat, red = self.layout, self.flat, self.reduced
        W, P, D, U, t = L.W, L.P, L.D, L.U, L.t
        pre_to_cur = (ca.vertcat(*L.pre), ca.vertcat(*L.dv)) if L.pre else None

        def cont(expr_list):
            if not expr_list:
                return ca.SX(0, 1)
            e = ca.vertcat(*expr_list)
            if pre_to_cur is not None:
                e = ca.substitute(e, pre_to_cur[0], pre_to_cur[1])
            return e

        args = [W, P, D, U, t]
        names = ["w", "p", "d", "u", "t"]
        res = cont([e.res for e in red.equations])
        self.f_res = ca.Function("residual", args, [res], names, ["res"])
        self.f_jac = ca.Function("jacobian", args, [ca.jacobian(res, W)], names, ["jac"])
        self._res_expr = res
        ie = cont([e.res for e in flat.initial_equations])
        self.f_init_eq = ca.Function("initial_equations", args, [ie], names, ["res"])
        self.f_init_jac = ca.Function("initial_jacobian", args, [ca.jacobian(ie, W)], names, ["jac"])
        g = cont([rel.indicator for rel in flat.relations])
        self.f_ind = ca.Function("indicators", args, [g], names, ["g"])
        # approximate indicator rates: known derivative levels, highest derivatives frozen
        wdot = _vcat([red.unknowns[k].sym if k >= 0 else ca.SX(0.0) for k in red.var_deriv])
        gdot = ca.jtimes(g, W, wdot) + ca.jacobian(g, t) if g.numel() else ca.SX(0, 1)
        self.f_ind_dot = ca.Function("indicator_rates", args, [gdot], names, ["gdot"])
        used = ca.vertcat(res, cont([d.expr for d in flat.discrete_equations]))
        self.relation_in_equations = np.array([bool(ca.depends_on(used, rel.sym)) for rel in flat.relations],
                                              dtype=bool)
        self.relation_strict = np.array([rel.strict for rel in flat.relations], dtype=bool)
        self.relation_info = [(rel.component, rel.description) for rel in flat.relations]
        self.relation_time_only = np.array([
            not ca.depends_on(g[k], W) for k in range(g.numel())], dtype=bool) if g.numel() else np.zeros(0, bool)
        self._build_event_function(discrete_order)
        self._build_outputs(input_expr, all_names)
        asserts = list(getattr(flat, "assertions", []))
        self._assertions = asserts
        self.f_assert = ca.Function("assertions", [P], [_vcat([a.condition for a in asserts])], ["p"], ["ok"])
        self.check_parameters(L.p_values)

    def _build_event_function(self, discrete_order):
        L, flat, red = self.layout, self.flat, self.reduced
        W, P, D, U, t = L.W, L.P, L.D, L.U, L.t
        nd = len(L.dv)
        dv_cur = list(L.dv)
        pre_map = (ca.vertcat(*L.pre), ca.vertcat(*L.dv)) if L.pre else None

        def at_cur(e):
            return ca.substitute(e, pre_map[0], pre_map[1]) if pre_map is not None else e

        conds = [at_cur(w.condition) for w in flat.whens]
        fires = [ca.logic_and(c, ca.logic_not(cp)) for c, cp in zip(conds, L.c)]
        dv_new = list(dv_cur)
        w_new = list(L.w)
        idx_dv = {n: k for k, n in enumerate(L.dv_names)}
        idx_w = {u.sym.name(): k for k, u in enumerate(red.unknowns)}
        self.reinit_targets = []
        for j, (w, fire) in enumerate(zip(flat.whens, fires)):
            for kind, target, expr in w.actions:
                expr = at_cur(expr)
                if kind == "assign":
                    k = idx_dv[target]
                    dv_new[k] = ca.if_else(fire, expr, dv_new[k])
                else:
                    k, scale = self._reinit_index(target, idx_w, w.component)
                    w_new[k] = ca.if_else(fire, expr / scale, w_new[k])
                    self.reinit_targets.append((k, target, w.component))
        # discrete equations in dependency order, each seeing the values computed before it
        cur_syms = ca.vertcat(*L.dv) if nd else None
        for deq in discrete_order:
            k = idx_dv[deq.target]
            e = deq.expr
            # current values first (those computed before this equation), then pre(): pre(x) stays
            # the value before this event iteration even where x was just assigned
            if cur_syms is not None:
                e = ca.substitute(e, cur_syms, ca.vertcat(*dv_new))
            if pre_map is not None:
                e = ca.substitute(e, pre_map[0], ca.vertcat(*dv_cur))
            dv_new[k] = e
        self.discrete_defined = {d.target for d in discrete_order}
        args = [W, L.P, L.D, L.U, L.t]
        self.f_event = ca.Function("event_update", args,
                                   [_vcat(dv_new), _vcat(conds), _vcat(fires), _vcat(w_new)],
                                   ["w", "p", "d", "u", "t"], ["dv", "cond", "fire", "w_new"])

    def _reinit_index(self, target, idx_w, component):
        sym_name = target
        if target in self._aliases.substitutions:
            expr = self._aliases.substitutions[target]
            syms = ca.symvar(expr)
            if len(syms) != 1 or syms[0].name() not in idx_w:
                raise ModelDefinitionError(f"{component}: reinit({target}) is not possible: the variable "
                                           f"is fixed by {expr}")
            scale = float(ca.DM(ca.jacobian(expr, syms[0])))
            return self._reinit_checked(idx_w[syms[0].name()], target, component), scale
        if sym_name not in idx_w:
            raise ModelDefinitionError(f"{component}: reinit({target}): not a continuous unknown")
        return self._reinit_checked(idx_w[sym_name], target, component), 1.0

    def _reinit_checked(self, k, target, component):
        """A reinit target must be a state candidate (appear differentiated), never an algebraic unknown."""
        if self.reduced.var_deriv[k] < 0:
            raise ModelDefinitionError(
                f"{component or '(root)'}: reinit({target}) targets an algebraic variable (it never appears "
                f"under der()); only states can be reinitialized, its value would be recomputed from the "
                f"equations right after the event")
        return k

    def _build_outputs(self, input_expr, all_names):
        L, red = self.layout, self.reduced
        idx_w = {u.sym.name(): k for k, u in enumerate(red.unknowns)}
        exprs, names = [], []
        seen = set()

        def add(n, e):
            if n not in seen:
                seen.add(n)
                names.append(n)
                exprs.append(e)

        idx_w.update({u.name: k for k, u in enumerate(red.unknowns)})
        for n in all_names:
            if n in input_expr:
                add(n, input_expr[n])
            elif n in idx_w:
                add(n, L.w[idx_w[n]])
            elif n in self._aliases.substitutions:
                add(n, self._aliases.substitutions[n])
            elif n in L.dv_names:
                add(n, L.dv[L.dv_names.index(n)])
        for alias, target in getattr(self.flat, "extra_names", {}).items():
            if target in idx_w:
                add(alias, L.w[idx_w[target]])
            elif target in self._aliases.substitutions:
                add(alias, self._aliases.substitutions[target])
        for k, u in enumerate(red.unknowns):
            add(u.name, u.sym)
            add(u.sym.name(), u.sym)
        for n, e in self._aliases.substitutions.items():
            add(n, e)
        out = _vcat(exprs)
        if L.pre:
            out = ca.substitute(out, ca.vertcat(*L.pre), ca.vertcat(*L.dv))
        # anything left symbolic that is not an argument is an internal error
        self.output_names = names
        self._output_index = {n: k for k, n in enumerate(names)}
        self._out_expr = out      # per-name expressions: vlvl.core.recording plans cheap copies from them
        self.f_out = ca.Function("outputs", [L.W, L.P, L.D, L.U, L.t], [out], ["w", "p", "d", "u", "t"], ["y"])

    # ------------------------------------------------------------ evaluation helpers
    def mapped(self, fn: ca.Function, n: int) -> ca.Function:
        """``fn.map(n)``, cached: building a map is far costlier than evaluating it."""
        key = ("map", fn.name(), id(fn), n)
        out = self._integrators.get(key)
        if out is None:
            out = fn.map(n)
            self._integrators[key] = out
        return out

    def eval_columns(self, fn: ca.Function, n: int, *args) -> np.ndarray:
        """Evaluate ``fn`` on ``n`` columns at once; returns a dense (n_out, n) array (first output)."""
        res = self.mapped(fn, n)(*args)
        res = res[0] if isinstance(res, (list, tuple)) else res
        return dm_to_numpy(res)

    # ------------------------------------------------------------ integrators
    def _partition(self, dummies):
        red = self.reduced
        states = red.states(dummies)
        algs = red.algebraics(dummies)
        return states, algs

    def integrator(self, dummies, n_out: int, opts_key: tuple, tables: tuple = ()):
        """IDAS integrator over ``n_out`` unit intervals of scaled time (cached).

        ``tables`` (``((ia, n_rows), ...)``, see :meth:`InputSet.use_dae_tables`): Real inputs
        given by dense tables, evaluated inside the DAE; their times and values follow the
        parameter vector of the call."""
        key = (dummies, n_out, opts_key) + ((tables,) if tables else ())
        if key in self._integrators:
            return self._integrators[key]
        dae = self._dae_tables(dummies, tables) if tables else self._dae_function(dummies)
        opts = dict(opts_key)
        horizon = opts.pop("ic_horizon", None)
        if horizon is not None and opts.get("calc_ic", True) and "first_time" not in opts:
            # IDACalcIC takes its trial step from the first requested time; by default that is the
            # end of the whole call, so its line search can fail on long calls over stiff models
            # (a consistent point, IDA_LINESEARCH_FAIL). A horizon in output intervals makes it
            # independent of the call's length (fallbacks of the simulator: IC_HORIZONS).
            opts["first_time"] = horizon / n_out
        integ = ca.integrator(f"idas_{n_out}", "idas", dae, 0.0, [float(k + 1) for k in range(n_out)], opts)
        self.build_counts["integrators"] += 1
        self._integrators[key] = integ
        return integ

    def partition_info(self, dummies) -> dict:
        """States, implicit and explicitly solved algebraic unknowns for one state selection (cached).

        Keys: ``states``, ``algs`` (all algebraic), ``zrem`` (left to IDAS), ``elim`` (solved
        explicitly), ``res`` and ``xdot`` (expressions of x, zrem, p, d, u, t), ``reconstruct``
        (symbolic Function giving the eliminated unknowns) and ``reconstruct_eval`` (the same for
        numeric evaluation; compiled with codegen).
        """
        key = ("partition", dummies)
        if key in self._integrators:
            return self._integrators[key]
        from .causalize import causalize
        L, red = self.layout, self.reduced
        states, algs = self._partition(dummies)
        z = [L.w[j] for j in algs]
        res = [self._res_expr[i] for i in range(self._res_expr.numel())]
        tearing = getattr(self, "_tearing", False)
        cz = causalize(res, z, set(L.p_names), tearing=tearing,
                       values=dict(zip(L.p_names, map(float, L.p_values))) if tearing else None)
        src = _vcat([z[k] for k, _ in cz.explicit])
        dst = _vcat([e for _, e in cz.explicit])
        rem_res = _vcat([res[i] for i in cz.remaining_eq])
        xdot = _vcat([L.w[red.var_deriv[j]] for j in states])
        if src.numel():
            rem_res = ca.substitute(rem_res, src, dst)
            xdot = ca.substitute(xdot, src, dst)
        x = _vcat([L.w[j] for j in states])
        zrem = [algs[k] for k in cz.remaining_z]
        elim = [algs[k] for k, _ in cz.explicit]
        zr = _vcat([L.w[j] for j in zrem])
        reconstruct = ca.Function("reconstruct", [x, zr, L.P, L.D, L.U, L.t], [dst],
                                  ["x", "z", "p", "d", "u", "t"], ["w_elim"])
        # "reconstruct" stays symbolic (the FMU export calls it on SX); "reconstruct_eval" is what
        # numeric evaluation uses: the compiled library once codegen has built it
        info = {"states": states, "algs": algs, "zrem": zrem, "elim": elim, "res": rem_res,
                "xdot": xdot, "reconstruct": reconstruct, "reconstruct_eval": reconstruct}
        self._integrators[key] = info
        if self._codegen and elim:
            # evaluated on every output point of every chunk: on the CasADi VM it costs about ten
            # times the compiled code (46 us against 4 us per point on callisto-slosh). "wait":
            # built in the background while the DAE library is compiled; background codegen: a
            # cached library is loaded at once, else the build starts once the DAE's has finished
            # (refresh_codegen), so the first runs on the VM compete with one compiler only.
            from .codegen import DeferredBuild, compile_in_background
            built = compile_in_background(reconstruct, evaluation_only=True, start=self._codegen == "wait")
            if isinstance(built, ca.Function):
                info["reconstruct_eval"] = built
            elif isinstance(built, DeferredBuild):
                if self._codegen != "cached":      # unpickled elsewhere: cached libraries only
                    self._deferred_builds = {**getattr(self, "_deferred_builds", {}), key: built}
            else:
                self._pending_builds = {**getattr(self, "_pending_builds", {}), key: built}
        return info

    def _dae_function(self, dummies):
        key = ("dae", dummies)
        if key in self._integrators:
            return self._integrators[key]
        dae = self._dae_plain(dummies)
        if self._codegen:
            from .codegen import DeferredBuild, compile_in_background, compiled
            if self._codegen == "wait":
                dae = compiled(dae, derivatives=False)
                self.refresh_codegen(wait=True)      # the reconstruction, built meanwhile
            else:        # a cached library at once; otherwise built after this run (simulate)
                built = compile_in_background(dae, start=False)
                if isinstance(built, ca.Function):
                    dae = built
                elif isinstance(built, DeferredBuild) and self._codegen is True:
                    self._deferred_builds = {**getattr(self, "_deferred_builds", {}), key: built}
        self._integrators[key] = dae
        return dae

    def _dae_tables(self, dummies, tables):
        """The DAE with the Real inputs of ``tables`` read from linear interpolants of model time.

        The DAE function's parameter vector is ``[p, d, u]`` with each Real input a polynomial in
        the chunk coordinate ``s``; here the coefficients of a table input are replaced, at every
        evaluation, by the tangent line of the table at the current time (value and slope exact,
        so a model that differentiates the input sees the table's slope). Outside the table the
        end values are held. The tables' times and values follow ``[p, d, u]`` in the parameter
        vector. Wraps the plain (CasADi VM) DAE function.
        """
        key = ("dae_tables", dummies, tables)
        if key in self._integrators:
            return self._integrators[key]
        from .inputs import DEGREE
        L = self.layout
        base = self._dae_plain(dummies)
        n_pd = base.size1_in(3)
        n_data = sum(2 * n for _, n in tables)
        tau = ca.MX.sym("t")
        x = ca.MX.sym("x", base.size1_in(1))
        z = ca.MX.sym("z", base.size1_in(2))
        pd = ca.MX.sym("p", n_pd + n_data)
        uu = ca.MX.sym("u", base.size1_in(4))
        t = uu[1] + uu[0] * tau
        off_u = len(L.p_names) + L.nd
        ta, tb = pd[off_u], pd[off_u + 1]
        s = (2 * t - ta - tb) / (tb - ta)
        pieces, pos, off = [], 0, n_pd
        for ia, n in sorted(tables):
            g, v = pd[off:off + n], pd[off + n:off + 2 * n]
            off += 2 * n
            interp = ca.interpolant(f"input_table_{n}", "linear", [n], 1)
            # value and slope in model time (d/dt, not d/dtau: a padding interval of the call
            # has dt/dtau = 0)
            ts, gs, vs = ca.MX.sym("t"), ca.MX.sym("g", n), ca.MX.sym("v", n)
            vts = interp(ca.fmin(ca.fmax(ts, gs[0]), gs[n - 1]), gs, vs)
            table = ca.Function(f"input_table_{n}_slope", [ts, gs, vs], [vts, ca.jacobian(vts, ts)])
            val, slope = table(t, g, v)
            c1 = slope * 0.5 * (tb - ta)
            pieces += [pd[pos:off_u + ia], val - c1 * s, c1, ca.MX.zeros(DEGREE - 1)]
            pos = off_u + ia + DEGREE + 1
        pieces.append(pd[pos:n_pd])
        out = base(tau, x, z, ca.vertcat(*pieces), uu)
        dae = ca.Function("dae_tables", [tau, x, z, pd, uu], out, ["t", "x", "z", "p", "u"],
                          ["ode", "alg", "quad", "zero"])
        self._integrators[key] = dae
        return dae

    def _dae_plain(self, dummies):
        key = ("dae_plain", dummies)
        if key in self._integrators:
            return self._integrators[key]
        L = self.layout
        info = self.partition_info(dummies)
        states = info["states"]
        x = _vcat([L.w[j] for j in states])
        z = _vcat([L.w[j] for j in info["zrem"]])
        if not states:
            x = ca.SX.sym("no_state")   # IDAS needs one differential state; this one stays 0
        tau, dt, c = ca.SX.sym("tau"), ca.SX.sym("dt"), ca.SX.sym("c")
        pd = ca.vertcat(L.P, L.D, L.U)
        uu = ca.vertcat(dt, c)
        tt = c + dt * tau
        xdot = info["xdot"] if states else ca.SX(0.0)
        res = ca.substitute(info["res"], L.t, tt)
        xdot = ca.substitute(xdot, L.t, tt)
        dae = ca.Function("dae", [tau, x, z, pd, uu], [dt * xdot, res, ca.SX(0, 1), ca.SX(0, 1)],
                          ["t", "x", "z", "p", "u"], ["ode", "alg", "quad", "zero"])
        self.build_counts["dae_functions"] += 1
        self._integrators[key] = dae
        return dae

    def refresh_codegen(self, wait: bool = False) -> int:
        """Swap in the compiled DAE functions and reconstructions whose background build has
        finished (or wait for them); integrators of the plain function are dropped. A deferred
        reconstruction build starts once no DAE build is pending. Returns the number of builds
        still pending or not started."""
        if not hasattr(self, "_pending_builds"):
            self._pending_builds = {}
        pending = self._pending_builds
        while True:
            for key, build in list(pending.items()):
                fn = build.wait() if wait else build.poll()
                if fn is None:
                    continue
                del pending[key]
                self._swap_in(key, fn)
            deferred = getattr(self, "_deferred_builds", {})
            if not deferred or any(k[0] == "dae" for k in pending):
                break
            # one compiler at a time: a DAE library first, the reconstructions once those are done
            dae_keys = [k for k in deferred if k[0] == "dae"]
            for key in (dae_keys[:1] or list(deferred)):
                built = deferred.pop(key).start()     # the source generated at the lookup
                if isinstance(built, ca.Function):
                    self._swap_in(key, built)
                else:
                    pending[key] = built
            if not wait and not any(k[0] == "dae" for k in deferred):
                break
        return len(pending) + len(getattr(self, "_deferred_builds", {}))

    def _swap_in(self, key, fn):
        """Use a compiled library: a reconstruction, or a DAE (its integrators on the VM dropped)."""
        if key[0] == "partition":           # the reconstruction of the explicitly solved unknowns
            self._integrators[key]["reconstruct_eval"] = fn
            return
        self._integrators[key] = fn
        dummies = key[1]
        for k in [k for k in self._integrators if isinstance(k, tuple) and len(k) == 3
                  and k[0] == dummies and isinstance(k[1], int)]:
            del self._integrators[k]

    def zsolver(self, dummies):
        """Newton solver for the algebraic unknowns given states (consistent re-initialization)."""
        if dummies in self._zsolvers:
            return self._zsolvers[dummies]
        L = self.layout
        states, algs = self._partition(dummies)
        x = _vcat([L.w[j] for j in states])
        z = _vcat([L.w[j] for j in algs])
        prm = ca.vertcat(x, L.P, L.D, L.U, L.t)
        if z.numel() == 0:
            fn = None
        else:
            fn = ca.rootfinder("zsolve", "newton", {"x": z, "p": prm, "g": self._res_expr},
                               {"abstol": 1e-12, "max_iter": 50, "error_on_fail": True})
        self.build_counts["zsolvers"] += 1
        self._zsolvers[dummies] = fn
        return fn

    # ---------------------------------------------------------------- public
    def parameters(self) -> dict:
        """Tunable parameters: dotted path -> default value (changeable without recompiling)."""
        return {n: float(v) for n, v in zip(self.layout.p_names, self.layout.p_values)}

    def parameter_info(self) -> list:
        return list(self.flat.parameters)

    def inputs(self) -> list[str]:
        return [n for n, *_ in self.layout.inputs]

    def outputs(self) -> list[str]:
        return list(self.flat.outputs)

    def variables(self) -> list:
        """Every recorded quantity as ``VariableInfo(name, kind, unit, description)``.

        ``kind`` is one of state, algebraic, discrete, input, output, alias.
        """
        red = self.reduced
        states = set(red.states(self.default_dummies))
        out = []
        outputs = set(self.flat.outputs)
        wkind = {}
        for k, u in enumerate(red.unknowns):
            wkind[u.name] = "state" if k in states else "algebraic"
        for n in self.output_names:
            info = self._var_info.get(n)
            unit = info.unit if info else ""
            desc = info.description if info else ""
            if n in outputs:
                kind = "output"
            elif info is not None and info.kind == "input":
                kind = "input"
            elif n in self.layout.dv_names:
                kind = "discrete"
            elif n in wkind:
                kind = wkind[n]
            else:
                kind = "alias"
            out.append(VariableInfo(n, kind, unit, desc))
        return out

    def states(self) -> list[str]:
        """Differential states (for index-reduced models: with the state selection at the default start)."""
        return [self.reduced.unknowns[j].name for j in self.reduced.states(self.default_dummies)]

    def events(self) -> list[str]:
        """Event sources: relations (zero crossings) and when clauses."""
        out = [f"{c or '(root)'}: {d}" for c, d in self.relation_info]
        out += [f"{w.component or '(root)'}: when {w.description or w.condition}" for w in self.flat.whens]
        return out

    def summary(self) -> str:
        """Human-readable summary: components, equation counts, states, events, inputs, outputs."""
        red = self.reduced
        comp_counts = {}
        for path, cls in self._component_classes.items():
            comp_counts[cls] = comp_counts.get(cls, 0) + 1
        states = self.states()
        lines = [f"Model {self.name}",
                 f"  components: {len(self._component_classes)} ("
                 + ", ".join(f"{n} {c}" for c, n in sorted(comp_counts.items())) + ")",
                 f"  flat system: {self._stats['flat_equations']} equations, "
                 f"{self._stats['flat_unknowns']} unknowns; {self._stats['alias_removed']} removed as aliases",
                 f"  reduced system: {len(red.equations)} equations "
                 f"({red.n_differentiated} differentiated for index reduction), {len(red.unknowns)} unknowns",
                 f"  states ({len(states)}): " + ", ".join(states[:30]) + (" ..." if len(states) > 30 else ""),
                 f"  algebraic unknowns: {len(red.unknowns) - len(states)}",
                 f"  discrete variables ({len(self.layout.dv_names)}): " + ", ".join(self.layout.dv_names[:20]),
                 f"  events: {len(self.relation_info)} zero-crossing relations, {len(self.flat.whens)} when clauses",
                 f"  parameters: {len(self.layout.p_names)} tunable",
                 f"  inputs ({len(self.layout.inputs)}): " + ", ".join(self.inputs()),
                 f"  outputs ({len(self.flat.outputs)}): " + ", ".join(self.flat.outputs[:30])]
        lines += loop_summary_lines(getattr(self.flat, "loops", []))
        if self._timings:
            lines.append(f"  compile time: {self._timings.get('total', 0.0):.3f} s" +
                         (" (loaded from the model cache)" if self._timings.get("cache_hit") else ""))
        if self._warnings:
            lines.append(f"  warnings: {len(self._warnings)} (model.warnings())")
        return "\n".join(lines)

    def warnings(self) -> list[str]:
        return list(self._warnings)

    def compile_timings(self) -> dict:
        """Wall seconds of the compile stages (``flatten``, ``relations``, ``alias``,
        ``index_reduction``, ``functions``, ``cache``: key, load or store, ``total``) and
        ``cache_hit`` (True: loaded from the model cache, :mod:`vlvl.core.model_cache`; the stages
        after ``flatten`` did not run)."""
        return dict(self._timings)

    # ------------------------------------------------------------- dotted access
    def __getitem__(self, name: str) -> VariableInfo:
        """``model["tanksAssembly.tank[2].m_liq"]``: the :class:`VariableInfo` of a recorded variable
        or of a tunable parameter (kind ``"parameter"``), by its dotted, 1-based name; unknown names
        raise :class:`~vlvl.core.errors.ModelDefinitionError` with close names."""
        return model_lookup(self, name)

    def find(self, pattern: str) -> list:
        """Every :class:`VariableInfo` (variables and tunable parameters) whose name is ``pattern``,
        starts with ``pattern`` at a name boundary (``"tanksAssembly.tank[2]"``, ``"body.r_0"``) or
        matches it as a glob (``*``, ``?``; brackets are literal); ``[]`` if none."""
        return model_find(self, pattern)

    # ------------------------------------------------------------ pickling
    def __reduce__(self):
        """Pickle support (multiprocessing, Dask workers, the model cache): the SX expressions are
        serialized in one batch (:mod:`vlvl.core.serialization`), the CasADi functions with CasADi's
        pickle context; built integrators and solvers are caches and are rebuilt on first use where
        the model is unpickled."""
        return _unpickle_model, (serialization.dumps(self._state()),)

    def _state(self) -> dict:
        """What a pickle of the model holds: everything but the caches and the compiler processes."""
        return {k: v for k, v in self.__dict__.items()
                if k not in ("_integrators", "_zsolvers", "_pending_builds", "_deferred_builds")}

    def __repr__(self):
        return f"<vlvl.Model {self.name}: {len(self.states())} states, {len(self.reduced.equations)} equations>"

    def parameter_vector(self, params: dict | None) -> np.ndarray:
        """Default parameter values with overrides by dotted path; bounds and assertions are checked."""
        p = self.layout.p_values.copy()
        if params is None:
            return p
        if not isinstance(params, Mapping):
            raise ParameterError(f"params must be a dict of dotted parameter paths to values, got "
                                 f"{type(params).__name__} {params!r:.60}")
        if not params:
            return p
        index = {n: k for k, n in enumerate(self.layout.p_names)}
        info = {fp.name: fp for fp in self.flat.parameters}
        for key, val in params.items():
            if not isinstance(key, str):
                raise ParameterError(f"params: keys are dotted parameter paths (str), got {key!r}")
            keys = [key] if key in index else [n for n in index if n.startswith(key + "[")]
            if not keys:
                if key in self.flat.bound_parameters:
                    raise ParameterError(f"parameter '{key}' is bound to another parameter and not tunable")
                close = [n for n in index if n.rsplit(".", 1)[-1] == key.rsplit(".", 1)[-1]][:5]
                raise ParameterError(f"unknown parameter '{key}'" +
                                     (f"; did you mean {', '.join(close)}?" if close else "") +
                                     " (structural parameters need a new compile)")
            arr = numeric_array(val, f"parameter '{key}'", ParameterError).ravel(order="F")
            if arr.size != len(keys) and not (arr.size == 1 and len(keys) > 1):
                raise ParameterError(f"parameter '{key}': expected {len(keys)} value(s), got {arr.size}")
            vals = np.broadcast_to(arr, (len(keys),))
            for n, v in zip(keys, vals):
                fp = info[n]
                check_bounds(v, f"parameter '{n}'", fp.min, fp.max, fp.unit,
                             getattr(fp, "min_exclusive", False), getattr(fp, "max_exclusive", False))
                p[index[n]] = v
        self.check_parameters(p)
        return p

    def check_parameters(self, p) -> None:
        """Evaluate the components' parameter assertions (``Component.assert_``) on ``p``."""
        if not self._assertions:
            return
        ok = np.asarray(self.f_assert(p)).ravel()
        values = dict(zip(self.layout.p_names, np.asarray(p, dtype=float)))
        for a, v in zip(self._assertions, ok):
            if not (np.isfinite(v) and v != 0):
                used = [s.name() for s in ca.symvar(a.condition)][:8]
                shown = ", ".join(f"{n} = {values[n]:.6g}" for n in used if n in values)
                raise ParameterError(f"{a.component or '(root)'}: {a.message}" + (f" ({shown})" if shown else ""))

    # ------------------------------------------------------------ run arguments
    MAX_OUTPUT_ROWS = 50_000_000
    MAX_OUTPUT_BYTES = 8 * 2 ** 30

    def check_run_arguments(self, *, t_start, t_end, dt_out, rtol, atol, detect_dt=None, max_events=100000,
                            chunk=256, params=None, start=None, inputs=None):
        """Validate the arguments of a run before anything is allocated or integrated.

        Raises :class:`~vlvl.core.errors.ArgumentError` (times, grid, tolerances),
        :class:`~vlvl.core.errors.ParameterError` (``params``), an ``InitializationError`` (``start``)
        or an ``InputError`` (``inputs``), each naming the argument and what is wrong.
        """
        t0 = _real("t_start", t_start)
        t1 = _real("t_end", t_end)
        if not t1 > t0:
            raise ArgumentError(f"simulate(): t_end ({t1:g} s) must be greater than t_start ({t0:g} s)")
        span = t1 - t0
        if dt_out is not None:
            dt = _real("dt_out", dt_out, positive=True)
            rows = span / dt + 1
            width = len(getattr(self, "output_names", ())) + 1
            if rows > self.MAX_OUTPUT_ROWS or rows * width * 8 > self.MAX_OUTPUT_BYTES:
                raise ArgumentError(
                    f"simulate(): dt_out = {dt:g} s over {span:g} s asks for {rows:.3g} output rows of "
                    f"{width} values ({rows * width * 8 / 2 ** 30:.3g} GiB); the limit is "
                    f"{self.MAX_OUTPUT_ROWS:.3g} rows and {self.MAX_OUTPUT_BYTES / 2 ** 30:g} GiB: use a larger dt_out")
        if detect_dt is not None:
            dd = _real("detect_dt", detect_dt, positive=True)
            if span / dd > 1e9:
                raise ArgumentError(f"simulate(): detect_dt = {dd:g} s gives {span / dd:.3g} detection points "
                                    f"over {span:g} s; use a larger detect_dt")
        r = _real("rtol", rtol, positive=True)
        if r >= 1.0:
            raise ArgumentError(f"simulate(): rtol = {r:g} must be below 1 (a relative tolerance, e.g. 1e-6)")
        _real("atol", atol, positive=True)
        _integer("max_events", max_events, minimum=0)
        _integer("chunk", chunk, minimum=1)
        p = self.parameter_vector(params)
        if start is not None:
            if not isinstance(start, Mapping):
                raise ArgumentError(f"start must be a dict of dotted variable paths to values, got "
                                    f"{type(start).__name__}")
            from .initialization import start_vector
            start_vector(self, start)
        self._check_inputs(inputs)
        return p

    def _check_inputs(self, inputs):
        from .inputs import InputError
        if inputs is None:
            return
        if not isinstance(inputs, Mapping):
            raise InputError(f"inputs must be a dict of input names to values, got {type(inputs).__name__}")
        exact = {name for name, *_ in self.layout.inputs}
        dims = {}
        for name in exact:
            if "[" in name:
                base = name.split("[", 1)[0]
                dims[base] = dims.get(base, 0) + 1
        for key, spec in inputs.items():
            if not isinstance(key, str):
                raise InputError(f"inputs: keys are input names (str), got {key!r}")
            if key in exact:
                n = 1
            elif key in dims:
                n = dims[key]
            else:
                continue    # unknown names are reported with the model's inputs by the run itself
            where = f"input '{key}'"
            if callable(spec):
                continue
            if isinstance(spec, tuple):
                if len(spec) != 2:
                    raise InputError(f"{where}: a table is a (times, values) pair, got a tuple of {len(spec)}")
                tt = numeric_array(spec[0], f"{where} (table times)", InputError)
                vv = numeric_array(spec[1], f"{where} (table values)", InputError)
                if tt.ndim != 1 or tt.size == 0:
                    raise InputError(f"{where}: table times must be a non-empty 1-D array, got shape {tt.shape}")
                want = (tt.size,) if n == 1 else (tt.size, n)
                if vv.shape != want and not (n == 1 and vv.shape == (tt.size, 1)):
                    raise InputError(f"{where}: table values of shape {vv.shape} for {tt.size} times; "
                                     f"expected {want}")
                if np.any(np.diff(tt) < 0):
                    raise InputError(f"{where}: table times must be non-decreasing")
                continue
            arr = numeric_array(spec, where, InputError)
            if arr.size != n:
                raise InputError(f"{where}: expected {'a number' if n == 1 else f'{n} values'}, a callable "
                                 f"of t or a (times, values) tuple; got {arr.size} value(s)")

    def simulate(self, t_end: float = 1.0, dt_out: float | None = None, *, inputs=None, params=None,
                 start=None, t_start: float = 0.0, rtol: float = 1e-8, atol: float = 1e-10,
                 progress: bool = False, max_events: int = 100000, event_rows: bool = True,
                 detect_dt: float | None = None, chunk: int = 256, strict_inputs: bool = False,
                 ic_horizon: float | None = None):
        """Simulate from ``t_start`` to ``t_end``; returns a :class:`~vlvl.core.result.Result`.

        Parameters
        ----------
        t_end, dt_out : float
            End time and output grid step (s). Events are located exactly in
            between and recorded as extra rows (left and right limits).
        inputs : dict
            Top-level input name -> constant, callable of t, or ``(t, values)`` table. Inputs not
            given take their declared default (0, false); ``res.metadata["defaulted_inputs"]``
            lists them. Breakpoints of a Real table are linear kinks: they end an integration
            chunk but are not events (steps, i.e. repeated times, and Boolean switches are).
        strict_inputs : bool
            Require every top-level input to be given (an :class:`~vlvl.core.inputs.InputError`
            names the missing one).
        params, start : dict
            Overrides by dotted path of parameter defaults and start values.
        rtol, atol : float
            IDAS relative and absolute tolerances.
        detect_dt : float, optional
            Spacing of zero-crossing checks (default ``dt_out``, at most 1/100 of the span).
        ic_horizon : float, optional
            First requested time of IDACalcIC at every (re)start, in output intervals (default: IDAS's
            own, the end of each integration call). Stiff contact models whose restarts fail CalcIC's
            line search run better with a short one (the touchdown scenarios use 1e-3); the other
            horizons of :data:`IC_HORIZONS` are tried as fallbacks either way.
        """
        from .simulator import Simulation
        if ic_horizon is not None:
            h = _real("ic_horizon", ic_horizon, positive=True)
            if h > 1.0:
                raise ArgumentError(f"simulate(): ic_horizon = {ic_horizon!r} must be in (0, 1] output intervals")
            ic_horizon = h
        self.check_run_arguments(t_start=t_start, t_end=t_end, dt_out=dt_out, rtol=rtol, atol=atol,
                                 detect_dt=detect_dt, max_events=max_events, chunk=chunk, params=params,
                                 start=start, inputs=inputs)
        sim = Simulation(self, t_start=t_start, t_end=t_end, dt_out=dt_out, inputs=inputs, params=params,
                         start=start, rtol=rtol, atol=atol, progress=progress, max_events=max_events,
                         event_rows=event_rows, detect_dt=detect_dt, chunk=chunk, strict_inputs=strict_inputs,
                         ic_horizon=ic_horizon)
        try:
            return sim.run()
        finally:
            if self._codegen is True and getattr(self, "_deferred_builds", None):
                # background C builds start after the run, not during it: on a small machine a
                # compiler beside the run slowed it 1.6-5x (the CPU, and BLAS threads waiting
                # for a busy core); the next run uses the library once it is built
                self.refresh_codegen()

    # ------------------------------------------------------------ trim and linearization
    def operating_point(self, at=None, **kw):
        """A consistent operating point (initial point, or ``res.at(t)`` of a result); see
        :func:`vlvl.core.linearize.operating_point`."""
        from .linearize import operating_point
        return operating_point(self, at, **kw)

    def trim(self, free, targets=None, **kw):
        """Equilibrium or steady operating point by Newton on the reduced DAE; see
        :func:`vlvl.core.linearize.trim`. ``free`` may name a preset (:meth:`trim_presets`)."""
        from .linearize import trim
        return trim(self, free, targets, **kw)

    def trim_presets(self) -> dict:
        """Named trim problems of the root component (name -> dict of free, targets, description)."""
        return {k: dict(v) for k, v in self._trim_presets.items()}

    def linearize(self, at=None, *, inputs=None, outputs=None, **kw):
        """Exact (A, B, C, D) at an operating point by automatic differentiation; see
        :func:`vlvl.core.linearize.linearize`."""
        from .linearize import linearize
        return linearize(self, at, inputs=inputs, outputs=outputs, **kw)

    def export_fmu(self, path, fmi_version: str = "2.0", kind: str = "cs", **options):
        """Export a self-contained FMI 2.0 FMU (``kind`` "cs", "me" or "both"); see docs/simulink.md.

        Implemented in :mod:`vlvl.apps.fmu` (imported lazily: the apps layer sits above core).
        """
        from ..apps.fmu import export_fmu
        check_writable(path, what="FMU")
        return export_fmu(self, path, fmi_version=fmi_version, kind=kind, **options)


def _real(name, value, positive=False) -> float:
    """A finite real argument (not a bool or a string); ``positive``: strictly greater than 0."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ArgumentError(f"simulate(): {name} must be a number, got {type(value).__name__} {value!r:.40}")
    v = float(value)
    if not np.isfinite(v):
        raise ArgumentError(f"simulate(): {name} = {v} is not finite")
    if positive and v <= 0:
        raise ArgumentError(f"simulate(): {name} = {v:g} must be positive")
    return v


def _integer(name, value, minimum=0) -> int:
    if isinstance(value, bool) or not isinstance(value, (numbers.Integral, np.integer)):
        if isinstance(value, (float, np.floating)) and np.isfinite(value) and float(value).is_integer():
            value = int(value)
        else:
            raise ArgumentError(f"simulate(): {name} must be an integer, got {value!r:.40}")
    if value < minimum:
        raise ArgumentError(f"simulate(): {name} = {value} must be at least {minimum}")
    return int(value)
