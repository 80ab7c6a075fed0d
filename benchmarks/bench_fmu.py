"""FMU benchmark: wall time of the exported Co-Simulation FMU under fmpy vs. ``model.simulate``.

For each model the same run (same parameters, end time and output grid) is done three ways:

* ``simulate``: ``model.simulate(t_end, dt_out)`` (IDAS, vlvl's event loop; rtol 1e-8 default) of the
  model compiled as ``vl.compile`` does by default (CasADi VM); with ``--codegen`` also of the model
  compiled to C (``codegen="wait"``), column ``sim cg``,
* ``fmu cs``:   ``fmpy.simulate_fmu`` of the CS FMU (embedded Radau IIA, one ``fmi2DoStep`` per output
  interval, tolerance ``--tol``),
* ``fmu me``:   ``fmpy.simulate_fmu`` of the ME FMU with fmpy's CVODE (tolerance ``--tol``).

The FMUs are extracted once and simulated without validation, so the timings contain the FMU
and fmpy's stepping loop, not unzipping or XML parsing. Export times (code generation and gcc)
are printed separately. The reported wall times are the minimum over ``--repeat`` runs; the
error is the largest deviation from ``simulate`` on the output grid, relative to the signal's
maximum magnitude.

Usage::

    python benchmarks/bench_fmu.py                      # bouncing-mass, oscillator, chain of 20, callisto
    python benchmarks/bench_fmu.py --n 50 --repeat 5 --tol 1e-7
    python benchmarks/bench_fmu.py --models oscillator,callisto

``callisto``: the CALLISTO vehicle (free 6-DOF body, LOX and LH2 tanks with one slosh pendulum each,
drained by the thrust; 23 states, 143 implicit algebraic unknowns in the FMU) for 5 s under constant
inputs (thrust 40 kN with a small lateral component), the case whose CS FMU was 34-72x slower than
simulate before the sparse factorization of the algebraic Newton (goal: ratio <= 1).

The last line of the output, ``FIGURES {json}``, carries the same numbers for
``scripts/performance_report.py``.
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
for p in (ROOT, os.path.join(ROOT, "examples")):
    if p not in sys.path:
        sys.path.insert(0, p)

import numpy as np  # noqa: E402


CALLISTO_INPUTS = {"Thrust": [300.0, -200.0, 40000.0], "beta1": 0.0, "beta2": 0.0, "deployCmd": 0.0,
                   "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]}


def _models(n):
    from vlvl.apps.scenarios import build_model
    from vlvl.vehicles import Callisto
    out = {
        "bouncing-mass": (lambda: build_model("bouncing-mass"), 3.0, 0.01, ["h", "v"], None),
        "oscillator": (lambda: build_model("oscillator"), 5.0, 0.01, ["mass.s", "mass.v"], None),
        "callisto": (Callisto, 5.0, 0.01, ["body.r_0[1]", "body.r_0[3]", "body.v_0[3]",
                                           "tanksAssembly.tank[2].pendulum1.theta[1]"], CALLISTO_INPUTS),
    }
    try:
        import chain
        out["chain"] = (lambda: chain.build(n), 1.0, 0.001, [f"mass[{n}].s", "mass[1].s"], None)
    except ImportError:
        pass
    return out


def _fmu_input(path, inputs, t_end):
    """fmpy input signal (constant over the run) for the FMU's input variables, and simulate()'s dict."""
    if not inputs:
        return None, None
    from fmpy import read_model_description
    md = read_model_description(path)
    names = [v.name for v in md.modelVariables if v.causality == "input"]
    sig = np.zeros(2, dtype=[("time", float)] + [(n, float) for n in names])
    sig["time"] = [0.0, t_end]
    for n in names:
        v = inputs[n.split("[")[0]]
        sig[n] = v[int(n.split("[")[1][:-1]) - 1] if isinstance(v, list) else v
    return sig, {k: v for k, v in inputs.items() if any(n.split("[")[0] == k for n in names)}


def _best(fn, repeat):
    best, out = np.inf, None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def _err(r, res, names):
    t = r["time"]
    keep = np.r_[np.diff(t) > 0, True] & np.r_[True, np.diff(t) > 0]
    e = 0.0
    for n in names:
        ref = np.interp(t[keep], res.t, res[n])
        e = max(e, float(np.max(np.abs(r[n][keep] - ref)) / np.max(np.abs(ref))))
    return e


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=20, help="chain length (default 20)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--tol", type=float, default=1e-8, help="FMU integrator relative tolerance")
    ap.add_argument("--models", default="bouncing-mass,oscillator,chain,callisto")
    ap.add_argument("--kinds", default="cs,me", help="FMU interfaces to measure (default cs,me)")
    ap.add_argument("--codegen", action="store_true", help="also time simulate() of the model compiled to C")
    ap.add_argument("--tearing", action="store_true", help="compile (and export) with tearing=True")
    args = ap.parse_args(argv)
    kinds = [k for k in args.kinds.split(",") if k in ("cs", "me")]
    warnings.simplefilter("ignore")
    import vlvl as vl
    from fmpy import extract, simulate_fmu
    from vlvl.apps.fmu import export_fmu

    models = _models(args.n)
    tmp = tempfile.mkdtemp(prefix="bench_fmu_")
    rows = []
    for name in args.models.split(","):
        if name not in models:
            print(f"skipping unknown model {name}")
            continue
        build, t_end, dt, names, inputs = models[name]
        t0 = time.perf_counter()
        m = vl.compile(build(), tearing=args.tearing, codegen=False)
        t_compile = time.perf_counter() - t0
        line = {"model": name, "states": len(m.states()), "compile": t_compile}
        for kind in kinds:
            t0 = time.perf_counter()
            path = export_fmu(m, os.path.join(tmp, f"{name}_{kind}.fmu"), kind=kind, stop_time=t_end)
            line[f"export {kind}"] = time.perf_counter() - t0
            sig, sim_inputs = _fmu_input(path, inputs, t_end)
            if "simulate" not in line:
                m.simulate(t_end, dt, inputs=sim_inputs)       # warm-up (integrator construction)
                line["simulate"], res = _best(lambda: m.simulate(t_end, dt, event_rows=False, inputs=sim_inputs),
                                              args.repeat)
            d = extract(path, unzipdir=os.path.join(tmp, f"{name}_{kind}"))
            run = (lambda d=d, sig=sig: simulate_fmu(d, validate=False, stop_time=t_end, output_interval=dt,
                                                     output=names, input=sig, relative_tolerance=args.tol))
            t_fmu, r = _best(run, args.repeat)
            line[f"fmu {kind}"] = t_fmu
            line[f"err {kind}"] = _err(r, res, names)
        if args.codegen:
            mc = vl.compile(build(), codegen="wait", tearing=args.tearing)
            mc.simulate(t_end, dt, inputs=sim_inputs)
            line["sim cg"], _ = _best(lambda: mc.simulate(t_end, dt, event_rows=False, inputs=sim_inputs),
                                      args.repeat)
        rows.append(line)
    print(f"\nFMU benchmark (fmpy, FMU tolerance {args.tol:g}; wall times are the best of {args.repeat})\n")

    def cell(ln, key, fmt):
        return fmt(ln[key]) if key in ln else "-"

    cols = [("model", 15, lambda ln: f"{ln['model']:<15}"), ("states", 7, lambda ln: f"{ln['states']:>7}"),
            ("simulate", 10, lambda ln: f"{ln['simulate']:>9.3f}s")]
    if args.codegen:
        cols.append(("sim cg", 10, lambda ln: f"{ln['sim cg']:>9.3f}s"))
    for kind in kinds:
        cols += [(f"fmu {kind}", 10, lambda ln, k=kind: cell(ln, f"fmu {k}", lambda v: f"{v:>9.3f}s")),
                 (f"{kind}/sim", 8, lambda ln, k=kind: f"{ln[f'fmu {k}'] / ln['simulate']:>8.2f}")]
        if args.codegen:
            cols.append((f"{kind}/cg", 8, lambda ln, k=kind: f"{ln[f'fmu {k}'] / ln['sim cg']:>8.2f}"))
        cols += [(f"err {kind}", 10, lambda ln, k=kind: f"{ln[f'err {k}']:>10.1e}"),
                 (f"export {kind}", 11, lambda ln, k=kind: f"{ln[f'export {k}']:>10.2f}s")]
    hdr = "".join(f"{c[0]:<{c[1]}}" if i == 0 else f"{c[0]:>{c[1]}}" for i, c in enumerate(cols))
    print(hdr)
    print("-" * len(hdr))
    for ln in rows:
        print("".join(f(ln) for _n, _w, f in cols))
    print("FIGURES " + json.dumps({"tol": args.tol, "repeat": args.repeat, "rows": rows}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
