"""Callisto benchmark: compile time by stage and real-time factor of the ``callisto-slosh`` scenario.

The scenario (closed loop of Callisto and its attitude controller, paper Fig. 27; see
docs/callisto.md) is built through the scenario registry (``vlvl.apps.scenarios.get_scenario``)
and run twice in the same process: plain CasADi functions (``codegen=False``) and generated C
(``codegen=True``; skipped when ``vlvl.core.codegen.compiler_available()`` is false). For each:

* compile time by stage (``model._timings``: flatten, alias elimination, index reduction, ...),
* first simulate (builds the DAE function and the integrator; with codegen: generates the C
  and compiles or loads it from the cache) and steady simulates (minimum over ``--repeat``),
* real-time factor = simulated time / steady wall time,
* solver statistics of the last run (steps, residual and Jacobian evaluations, events, ...),
* optionally (``--mcap``) the time to write the MCAP log (bus channels + Foxglove /tf, /scene).

The two results are compared on the output grid (largest difference over every recorded variable,
scaled by max(1, |value|)).

Usage::

    python benchmarks/bench_callisto.py                     # full scenario (50 s), 1 steady repeat
    python benchmarks/bench_callisto.py --t-end 10 --repeat 3
    python benchmarks/bench_callisto.py --no-codegen --mcap --json callisto.json
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
import warnings

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import numpy as np  # noqa: E402

import vlvl as vl  # noqa: E402
from _format import fmt_time  # noqa: E402
from vlvl.apps.scenarios import get_scenario  # noqa: E402
from vlvl.core import codegen as cg  # noqa: E402

SCENARIO = "callisto-slosh"
SOLVER_KEYS = ("steps", "residual_evaluations", "jacobian_evaluations", "integrator_calls", "events",
               "state_events", "time_events", "event_iterations", "state_reselections", "robust_calls",
               "option_fallbacks", "time_in_idas", "wall_time")


def run_one(codegen, t_end, dt_out, repeat, write_mcap):
    sc = get_scenario(SCENARIO)
    t_end = sc.t_end if t_end is None else t_end
    dt_out = sc.dt_out if dt_out is None else dt_out
    out = {"codegen": codegen, "t_end": t_end, "dt_out": dt_out}
    t0 = time.perf_counter()
    comp = sc.build()
    out["build"] = time.perf_counter() - t0
    cg0 = cg.stats()
    with warnings.catch_warnings(record=True) as wlist:
        warnings.simplefilter("always", cg.CodegenWarning)
        t0 = time.perf_counter()
        model = vl.compile(comp, codegen="wait" if codegen else False)   # steady runs: the compiled library
        out["compile_wall"] = time.perf_counter() - t0
        out["timings"] = dict(model._timings)
        out["states"] = len(model.states())
        out["eq_flat"] = model._stats["flat_equations"]
        out["eq_reduced"] = len(model.reduced.equations)
        kw = dict(t_end=t_end, dt_out=dt_out, inputs=sc.inputs, params=dict(sc.params) or None)
        t0 = time.perf_counter()
        res = model.simulate(**kw)
        out["first_sim"] = time.perf_counter() - t0
    cg1 = cg.stats()
    out["cc_seconds"] = cg1["compile_seconds"] - cg0["compile_seconds"]
    out["cc_compiles"] = cg1["compiles"] - cg0["compiles"]
    out["cc_cache_hits"] = cg1["cache_hits"] - cg0["cache_hits"]
    out["codegen_warnings"] = [str(w.message) for w in wlist if issubclass(w.category, cg.CodegenWarning)]
    walls = []
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        res = model.simulate(**kw)
        walls.append(time.perf_counter() - t0)
    out["steady_all"] = walls
    out["steady_sim"] = min(walls)
    out["rtf"] = t_end / out["steady_sim"]
    out["wall_over_idas"] = walls[-1] / res.stats["time_in_idas"] if res.stats.get("time_in_idas") else None
    out["rows"] = len(res.t)
    out["solver"] = {k: res.stats.get(k) for k in SOLVER_KEYS}
    if write_mcap:
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "callisto.mcap")
            t0 = time.perf_counter()
            res.to_mcap(path, model=model)
            out["mcap_write"] = time.perf_counter() - t0
            out["mcap_bytes"] = os.path.getsize(path)
    return out, res


def compare(a, b):
    names = [n for n in a.names() if n in set(b.names())]
    if len(a.t) != len(b.t) or not np.allclose(a.t, b.t, rtol=0, atol=1e-12):
        return {"comparable": False, "rows": (len(a.t), len(b.t))}
    worst, worst_name = 0.0, ""
    for n in names:
        x, y = np.asarray(a[n]), np.asarray(b[n])
        d = float(np.max(np.abs(x - y) / np.maximum(1.0, np.maximum(np.abs(x), np.abs(y))))) if x.size else 0.0
        if d > worst:
            worst, worst_name = d, n
    return {"comparable": True, "max_rel": worst, "worst": worst_name, "variables": len(names)}


def report(runs, cmp):
    cols = list(runs)
    lines = [f"vlvl {vl.__version__} - scenario {SCENARIO}: t_end {runs[cols[0]]['t_end']} s, "
             f"dt_out {runs[cols[0]]['dt_out']} s, {runs[cols[0]]['states']} states, "
             f"{runs[cols[0]]['eq_flat']} flat equations, {runs[cols[0]]['eq_reduced']} after reduction"]
    w = 16
    lines.append(f"{'':28s}" + "".join(f"{c:>{w}s}" for c in cols))

    def row(label, f):
        lines.append(f"{label:28s}" + "".join(f"{f(runs[c]):>{w}s}" for c in cols))

    row("build component", lambda o: fmt_time(o["build"]))
    stages = [k for k in runs[cols[0]]["timings"] if k != "total"]
    for k in stages:
        row(f"  compile: {k}", lambda o, k=k: fmt_time(o["timings"].get(k)))
    row("compile total (_timings)", lambda o: fmt_time(o["timings"].get("total")))
    row("compile wall", lambda o: fmt_time(o["compile_wall"]))
    row("first simulate", lambda o: fmt_time(o["first_sim"]))
    row("  C compile (cc)", lambda o: fmt_time(o["cc_seconds"]) if o["codegen"] else "-")
    row("  cc compiles / cache hits", lambda o: f"{o['cc_compiles']}/{o['cc_cache_hits']}" if o["codegen"] else "-")
    row("steady simulate (min)", lambda o: fmt_time(o["steady_sim"]))
    row("real-time factor", lambda o: f"{o['rtf']:.2f}")
    row("wall / inside IDAS", lambda o: f"{o['wall_over_idas']:.2f}" if o.get("wall_over_idas") else "-")
    for k in SOLVER_KEYS:
        row(f"  {k}", lambda o, k=k: (fmt_time(o["solver"][k]) if k in ("wall_time", "time_in_idas")
                                      else str(o["solver"][k])))
    row("rows", lambda o: str(o["rows"]))
    if "mcap_write" in runs[cols[0]]:
        row("MCAP write", lambda o: fmt_time(o.get("mcap_write")))
        row("MCAP size", lambda o: f"{o.get('mcap_bytes', 0) / 1e6:.2f} MB")
    for c in cols:
        for msg in runs[c]["codegen_warnings"]:
            lines.append(f"  [{c}] CodegenWarning: {msg}")
    if cmp is not None:
        if cmp["comparable"]:
            lines.append(f"plain vs codegen: max scaled difference {cmp['max_rel']:.2e} ({cmp['worst']}) over "
                         f"{cmp['variables']} variables")
        else:
            lines.append(f"plain vs codegen: different output rows {cmp['rows']}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--t-end", type=float, default=None, help="simulated time (default: the scenario's, 50 s)")
    ap.add_argument("--dt-out", type=float, default=None, help="output step (default: the scenario's)")
    ap.add_argument("--repeat", type=int, default=1, help="steady simulates per column (minimum reported)")
    ap.add_argument("--no-codegen", action="store_true", help="plain CasADi only")
    ap.add_argument("--mcap", action="store_true", help="also time writing the MCAP log")
    ap.add_argument("--json", default=None, help="write all numbers to this JSON file")
    args = ap.parse_args(argv)
    flags = [False]
    if not args.no_codegen:
        if cg.compiler_available():
            flags.append(True)
        else:
            print("no C compiler found (vlvl.core.codegen.compiler_available() is false): plain column only")
    runs, results = {}, {}
    for f in flags:
        label = "codegen" if f else "plain"
        runs[label], results[label] = run_one(f, args.t_end, args.dt_out, args.repeat, args.mcap)
    cmp = compare(results["plain"], results["codegen"]) if "codegen" in results else None
    print(report(runs, cmp))
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"scenario": SCENARIO, "runs": runs, "compare": cmp}, fh, indent=2, default=str)
    return 0


if __name__ == "__main__":
    sys.exit(main())
