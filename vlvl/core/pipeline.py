"""``vlvl.compile``: flatten -> inputs -> relations -> aliases -> structure -> index reduction -> functions.

Every stage's product is kept on the returned :class:`~vlvl.core.model.Model`
(``model.flat``, ``model.reduced``) so it can be printed and tested on its own.
All CasADi functions are built here, once; simulations only evaluate them.
"""
from __future__ import annotations

import time as _time

import casadi as ca
import numpy as np

from .alias import (AliasResult, apply_substitution, eliminate_aliases, eliminate_derivative_aliases,
                    expose_linear_constraints)
from .codegen import default_mode
from .errors import ArgumentError, ModelDefinitionError, StructuralError
from . import model_cache
from .flatten import flatten
from .index_reduction import reduce_index
from .relations import RelationExtractor
from .singular import guard_singular
from .structure import check_balance, incidence
from .model import Model, SymbolLayout


def _topo_discrete(deqs):
    """Order discrete equations so that each uses values computed before it (cycles keep order)."""
    names = {d.target: k for k, d in enumerate(deqs)}
    deps = [{names[s.name()] for s in ca.symvar(d.expr) if s.name() in names and names[s.name()] != k}
             for k, d in enumerate(deqs)]
    order, state = [], [0] * len(deqs)
    for k0 in range(len(deqs)):
        stack = [(k0, iter(sorted(deps[k0])))]
        if state[k0]:
            continue
        state[k0] = 1
        while stack:
            k, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                state[k] = 2
                order.append(k)
            elif state[nxt] == 0:
                state[nxt] = 1
                stack.append((nxt, iter(sorted(deps[nxt]))))
    return [deqs[k] for k in order]


def _check_flat_balance(flat):
    """Balance check on the user's equations, before any elimination (clearest messages)."""
    cont = [v for v in flat.variables if v.kind == "continuous"]
    index = {v.name: k for k, v in enumerate(cont)}
    for name, d in flat.der.items():
        if name in index:
            index[d.name()] = index[name]
    inc = incidence([e.res for e in flat.equations], index)
    check_balance([e.label() for e in flat.equations], [f"{v.name} ({v.component or 'root'})" for v in cont], inc)


def compile(component, *, name: str | None = None, codegen: bool | str | None = None,  # noqa: A001
            tearing: bool = False, cache: bool | None = None) -> Model:
    """Compile a component tree into an immutable, reusable :class:`Model`.

    Parameters
    ----------
    component : Component
        The root of the model (an assembly or a vehicle).
    name : str, optional
        Model name (default: the root's class name).
    codegen : bool, "wait" or None
        Compile the DAE functions to C with the system compiler (cached on
        disk by content hash) for faster simulation. ``True``: a cached library is
        loaded at once; otherwise the first run uses the CasADi virtual machine and the
        compiler starts when it ends (a detached process: the interpreter's exit does not
        wait for it), so a later run uses the library (``model.refresh_codegen(wait=True)``
        waits for it).
        ``"wait"``: compile before the first run. ``False``: the CasADi virtual machine.
        Default (None): ``True`` where a C compiler is found, else ``False`` without a
        warning; the environment variable ``VLVL_CODEGEN`` (0 / 1 / wait) overrides the
        default (:func:`vlvl.core.codegen.default_mode`).
    tearing : bool
        Tear the algebraic loops (see :mod:`vlvl.core.causalize`): their explicitly solvable
        unknowns leave the implicit system, which keeps only the tear variables and the loops'
        residual equations (Callisto: 143 implicit algebraic unknowns without, see
        docs/performance.md for the figures with).
    cache : bool, optional
        Keep the compiled model in the on-disk model cache and load it from there when the same
        content is compiled again (:mod:`vlvl.core.model_cache`: keyed by the SHA-256 of the flat
        model, the options and vlvl's code; callisto-slosh: 0.7 s instead of 4-5 s). Default:
        on, unless the environment variable ``VLVL_MODEL_CACHE`` is 0.
        ``model.compile_timings()["cache_hit"]`` tells whether a model came from the cache.
    """
    codegen = default_mode() if codegen is None else codegen
    if not (isinstance(codegen, bool) or codegen == "wait"):
        raise ArgumentError(f"compile(): codegen must be True, False, 'wait' or None, got {codegen!r:.40}")
    for opt, value in (("tearing", tearing), ("cache", cache)):
        if not (isinstance(value, bool) or (value is None and opt == "cache")):
            raise ArgumentError(f"compile(): {opt} must be True or False, got {value!r:.40}")
    timings = {}
    t_start = _time.perf_counter()
    flat = flatten(component)
    timings["flatten"] = _time.perf_counter() - t_start
    digest = None
    if model_cache.enabled(cache):
        tstage = _time.perf_counter()
        digest = model_cache.key(flat, tearing=bool(tearing))
        state = model_cache.load(digest) if digest is not None else None
        timings["cache"] = _time.perf_counter() - tstage
        if state is not None:
            model = Model._from_state(state, component=component, name=name or flat.name, codegen=codegen)
            timings["total"] = _time.perf_counter() - t_start
            model._timings = {**timings, "cache_hit": True}
            return model
    t = flat.t
    n_flat_eqs = len(flat.equations)
    n_flat_vars = sum(1 for v in flat.variables if v.kind == "continuous")
    all_names = [v.name for v in flat.variables]
    var_info = {v.name: v for v in flat.variables}

    _check_flat_balance(flat)

    # ---- inputs become polynomials on each chunk (real) or discrete values
    tstage = _time.perf_counter()
    from .inputs import DEGREE
    real_inputs, disc_inputs = [], []
    src, dst = [], []
    input_expr = {}
    ta, tb = ca.SX.sym("inputs#ta"), ca.SX.sym("inputs#tb")
    s_norm = (2 * t - ta - tb) / (tb - ta)
    for v in flat.inputs:
        if v.vtype == "real":
            coeffs = [ca.SX.sym(f"{v.name}#c{j}") for j in range(DEGREE + 1)]
            expr = coeffs[-1]
            for cj in reversed(coeffs[:-1]):
                expr = cj + s_norm * expr
            real_inputs.append((v, coeffs))
            input_expr[v.name] = expr
            src.append(v.sym)
            dst.append(expr)
            if v.name in flat.der:
                src.append(flat.der.pop(v.name))
                dst.append(ca.jacobian(expr, t))
        else:
            sym = ca.SX.sym(f"{v.name}#v")
            disc_inputs.append((v, sym))
            input_expr[v.name] = sym
            src.append(v.sym)
            dst.append(sym)
    input_window = (ta, tb) if real_inputs else None
    flat.relations = []
    apply_substitution(flat, ca.vertcat(*src), ca.vertcat(*dst)) if src else None
    flat.variables = [v for v in flat.variables if v.kind != "input"]

    # ---- relations -> events
    continuous = {v.name for v in flat.variables if v.kind == "continuous"}
    continuous |= {s.name() for s in flat.der.values()} | {"time"}
    rx = RelationExtractor(continuous)
    res = rx.rewrite_attributed([e.res for e in flat.equations], [e.component for e in flat.equations])
    for e, r in zip(flat.equations, res):
        e.res = r if r is not None else ca.SX(0.0)
    dres = rx.rewrite_attributed([d.expr for d in flat.discrete_equations],
                                 [d.component for d in flat.discrete_equations])
    for d, r in zip(flat.discrete_equations, dres):
        d.expr = r if r is not None else ca.SX(0.0)
    conds = rx.rewrite_attributed([w.condition for w in flat.whens], [w.component for w in flat.whens])
    for w, c in zip(flat.whens, conds):
        w.condition = c if c is not None else ca.SX(0.0)
    flat.relations = rx.relations
    # finite derivatives of sqrt/atan2 at their singular points (a magnitude that starts at zero)
    guarded = guard_singular([e.res for e in flat.equations] + [e.res for e in flat.initial_equations])
    for e, g in zip(flat.equations + flat.initial_equations, guarded):
        e.res = g
    timings["relations"] = _time.perf_counter() - tstage

    # ---- alias elimination
    tstage = _time.perf_counter()
    known = {"time"} | {s_.name() for _, cs in real_inputs for s_ in cs} | \
        {s_.name() for _, s_ in disc_inputs} | ({ta.name(), tb.name()} if real_inputs else set())
    aliases = eliminate_aliases(flat, keep_names=set(), known=known)
    eliminate_derivative_aliases(flat, aliases, keep_names=set())
    expose_linear_constraints(flat, known=known)
    timings["alias"] = _time.perf_counter() - tstage

    # ---- structure + index reduction
    tstage = _time.perf_counter()
    input_slopes = {}
    red = reduce_index(flat, t, input_slopes)
    timings["index_reduction"] = _time.perf_counter() - tstage

    # ---- symbol layout and functions
    tstage = _time.perf_counter()
    layout = SymbolLayout.build(flat, red, real_inputs, disc_inputs, input_window)
    model = Model._create(
        name=name or flat.name, component=component, flat=flat, reduced=red, layout=layout,
        aliases=aliases, input_expr=input_expr, all_names=all_names, var_info=var_info,
        discrete_order=_topo_discrete(flat.discrete_equations),
        stats={"flat_equations": n_flat_eqs, "flat_unknowns": n_flat_vars,
               "alias_removed": aliases.removed_equations,
               "relations": len(flat.relations), "whens": len(flat.whens),
               "differentiated_equations": red.n_differentiated},
        codegen=codegen, tearing=tearing)
    timings["functions"] = _time.perf_counter() - tstage
    timings["total"] = _time.perf_counter() - t_start
    model._timings.update(timings)
    for w in rx.warnings:
        model._warnings.append(w)
    if digest is not None:
        tstage = _time.perf_counter()
        model._timings["cache_stored"] = model_cache.store(digest, model._state())
        model._timings["cache"] += _time.perf_counter() - tstage
        model._timings["total"] = _time.perf_counter() - t_start
    model._timings["cache_hit"] = False
    return model
