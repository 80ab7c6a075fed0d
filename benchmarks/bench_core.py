"""Core benchmark: compile and simulate two reference models, plain CasADi vs. generated C.

Models
------
* ``chain``  -- ``examples/chain.py``: ``--n`` masses (default 100) coupled by
  nonlinear spring-dampers; index reduction, 2n states, no events.
* ``bounce`` -- ``examples/bouncing_mass.py``: point mass with restitution;
  2 states, one zero-crossing relation, one ``when``/``reinit``.

Each model is compiled and simulated with ``codegen=False`` and
``codegen=True`` in the same process and the two results are compared.

Usage::

    python benchmarks/bench_core.py                   # n = 100, chain 1 s, bounce 3 s, 3 repeats
    python benchmarks/bench_core.py --n 50 --t-end 0.5 --repeat 5
    python benchmarks/bench_core.py --warm-cache      # reuse ~/.cache/vlvl/codegen

By default the generated libraries go to a fresh temporary cache directory, so
the first codegen simulation includes the C compiler run ("cold" cache); a
second compile of the same model then measures the warm-cache path.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import warnings

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

import vlvl as vl  # noqa: E402
from _format import fmt_time  # noqa: E402
from vlvl.core import codegen as cg  # noqa: E402
from examples import bouncing_mass, chain  # noqa: E402

SOLVER_KEYS = ("steps", "residual_evaluations", "jacobian_evaluations", "integrator_calls", "events",
               "state_events", "time_events", "event_iterations", "state_reselections", "robust_calls")


# --------------------------------------------------------------------------- measurement
def _first(label, build, t_end, dt_out, codegen):
    """Build, compile and simulate once; returns (numbers, model, result)."""
    out = {"label": label, "codegen": codegen}
    t0 = time.perf_counter()
    comp = build()
    out["build"] = time.perf_counter() - t0

    cg0 = cg.stats()
    with warnings.catch_warnings(record=True) as wlist:
        warnings.simplefilter("always", cg.CodegenWarning)
        t0 = time.perf_counter()
        model = vl.compile(comp, codegen=codegen)
        out["compile_wall"] = time.perf_counter() - t0
        out["timings"] = dict(model._timings)
        st = model._stats
        red = model.reduced
        out["eq_flat"] = st["flat_equations"]
        out["unknowns_flat"] = st["flat_unknowns"]
        out["eq_after_alias"] = st["flat_equations"] - st["alias_removed"]
        out["eq_reduced"] = len(red.equations)
        out["eq_differentiated"] = red.n_differentiated
        out["unknowns_reduced"] = len(red.unknowns)
        out["states"] = len(model.states())
        # first simulate: builds the DAE function (with codegen: generates and compiles C) and integrators
        t0 = time.perf_counter()
        res = model.simulate(t_end=t_end, dt_out=dt_out)
        out["first_sim"] = time.perf_counter() - t0
    cg1 = cg.stats()
    out["cc_seconds"] = cg1["compile_seconds"] - cg0["compile_seconds"]
    out["cc_compiles"] = cg1["compiles"] - cg0["compiles"]
    out["cc_cache_hits"] = cg1["cache_hits"] - cg0["cache_hits"]
    out["codegen_warnings"] = [str(w.message) for w in wlist if issubclass(w.category, cg.CodegenWarning)]
    out["external"] = any(f.class_name() == "External" for k, f in model._integrators.items()
                          if isinstance(k, tuple) and k and k[0] == "dae")
    return out, model, res


def measure(label, build, t_end, dt_out, flags, repeat):
    """Numbers for each codegen flag in ``flags``; steady-state repeats are interleaved between flags
    so that a change of background load hits both columns alike. Returns {flag: (numbers, result)}."""
    runs = {f: _first(label, build, t_end, dt_out, f) for f in flags}
    walls = {f: [] for f in flags}
    loops = {f: [] for f in flags}
    last = {}
    for _ in range(max(1, repeat)):
        for f in flags:   # the model's integrators are cached: nothing is built any more
            model = runs[f][1]
            t0 = time.perf_counter()
            res = model.simulate(t_end=t_end, dt_out=dt_out)
            walls[f].append(time.perf_counter() - t0)
            loops[f].append(res.stats["wall_time"])
            last[f] = res
    out = {}
    for f in flags:
        o, model, _ = runs[f]
        res = last[f]
        o["steady_sim"] = min(walls[f])
        o["steady_max"] = max(walls[f])
        o["steady_all"] = walls[f]
        o["steady_loop"] = min(loops[f])   # Simulation.run() loop only (stats['wall_time'])
        o["rtf"] = t_end / o["steady_sim"]
        o["solver"] = {k: res.stats.get(k) for k in SOLVER_KEYS}
        o["n_result_events"] = len(res.events)
        o["rows"] = len(res.t)
        o["build_counts"] = dict(model.build_counts)
        out[f] = (o, res)
    for f in flags:
        # a second model of the same component: with codegen the library now comes from the disk cache
        o = out[f][0]
        cg2 = cg.stats()
        t0 = time.perf_counter()
        model2 = vl.compile(build(), codegen=f)
        model2.simulate(t_end=t_end, dt_out=dt_out)
        o["second_model"] = time.perf_counter() - t0
        o["second_cache_hits"] = cg.stats()["cache_hits"] - cg2["cache_hits"]
    return out


def profile_simulate(build, t_end, dt_out, codegen, top=12):
    """cProfile of one steady-state simulate: the vlvl functions with the largest cumulative time."""
    import cProfile
    import pstats
    model = vl.compile(build(), codegen=codegen)
    model.simulate(t_end=t_end, dt_out=dt_out)
    prof = cProfile.Profile()
    prof.enable()
    model.simulate(t_end=t_end, dt_out=dt_out)
    prof.disable()
    st = pstats.Stats(prof)
    total = st.total_tt
    rows = []
    for (path, line, fn), (_, ncalls, _, cum, _) in st.stats.items():
        if os.sep + "vlvl" + os.sep in path and fn not in ("simulate", "run"):
            rows.append((cum, ncalls, f"{os.path.relpath(path, ROOT)}:{line}({fn})"))
    rows.sort(reverse=True)
    lines = [f"  cProfile of one steady simulate ({'codegen' if codegen else 'plain'}), total {fmt_time(total)}:"]
    for cum, ncalls, name in rows[:top]:
        lines.append(f"    {100 * cum / total:5.1f}%  {fmt_time(cum):>9}  {ncalls:6d} calls  {name}")
    return "\n".join(lines)


def compare(res_a, res_b):
    """Max absolute and max scaled difference over every recorded variable (same names)."""
    names = [n for n in res_a.names() if n in set(res_b.names())]
    if len(res_a.t) == len(res_b.t) and np.allclose(res_a.t, res_b.t, rtol=0, atol=1e-12):
        dt = float(np.max(np.abs(res_a.t - res_b.t))) if len(res_a.t) else 0.0
        pairs = [(res_a[n], res_b[n]) for n in names]
    else:  # different event rows: compare on the first result's time grid (right limits)
        dt = float("nan")
        pairs = [(res_a[n], np.array([res_b.at(n, t) for t in res_a.t])) for n in names]
    worst_abs, worst_rel, worst_name = 0.0, 0.0, ""
    for n, (a, b) in zip(names, pairs):
        d = np.abs(a - b)
        if not d.size:
            continue
        da = float(np.max(d))
        dr = float(np.max(d / np.maximum(1.0, np.maximum(np.abs(a), np.abs(b)))))
        if da > worst_abs:
            worst_abs, worst_name = da, n
        worst_rel = max(worst_rel, dr)
    return {"max_abs": worst_abs, "max_rel": worst_rel, "worst": worst_name, "max_dt": dt,
            "variables": len(names), "rows": (len(res_a.t), len(res_b.t))}


# --------------------------------------------------------------------------- printing
def _fmt(x, kind):
    if x is None:
        return "-"
    if kind == "t":
        return fmt_time(x)
    if kind == "x":
        return f"{x:.2f}x" if np.isfinite(x) else "-"
    if kind == "f":
        return f"{x:.3g}"
    return str(x)


def table(title, rows, with_cg):
    """rows: (label, plain value, codegen value, kind, ratio?)"""
    heads = ["", "plain", "codegen", "codegen/plain"] if with_cg else ["", "plain"]
    body = []
    for label, a, b, kind, ratio in rows:
        if label.startswith("--"):
            body.append([label] + [""] * (len(heads) - 1))
            continue
        line = [label, _fmt(a, kind)]
        if with_cg:
            r = (b / a) if (ratio and a not in (None, 0) and b is not None) else None
            line += [_fmt(b, kind), _fmt(r, "x") if r is not None else ""]
        body.append(line)
    widths = [max(len(str(r[k])) for r in [heads] + body) for k in range(len(heads))]
    sep = "+" + "+".join("-" * (w + 2) for w in widths) + "+"
    lines = [title, sep,
             "| " + " | ".join(h.ljust(widths[0]) if k == 0 else h.rjust(widths[k])
                               for k, h in enumerate(heads)) + " |", sep]
    for r in body:
        lines.append("| " + " | ".join(str(c).ljust(widths[0]) if k == 0 else str(c).rjust(widths[k])
                                       for k, c in enumerate(r)) + " |")
    lines.append(sep)
    return "\n".join(lines)


def model_rows(p, c):
    g = (lambda key, sub=None: (c[key] if sub is None else c[key].get(sub)) if c else None)
    stages = list(p["timings"])
    if c:
        stages += [k for k in c["timings"] if k not in stages]
    stages = [s for s in stages if s != "total"]
    rows = [("-- build / compile", None, None, "", False),
            ("build() (Python tree)", p["build"], g("build"), "t", True)]
    for s in stages:
        rows.append((f"compile: {s}", p["timings"].get(s), c["timings"].get(s) if c else None, "t", True))
    rest_p = p["timings"].get("total", 0.0) - sum(p["timings"].get(s, 0.0) for s in stages)
    rest_c = (c["timings"].get("total", 0.0) - sum(c["timings"].get(s, 0.0) for s in stages)) if c else None
    rows += [("compile: untimed rest", rest_p, rest_c, "t", False),
             ("compile: total", p["timings"].get("total"), c["timings"].get("total") if c else None, "t", True),
             ("-- structure", None, None, "", False),
             ("equations (flat)", p["eq_flat"], g("eq_flat"), "i", False),
             ("equations after alias elimination", p["eq_after_alias"], g("eq_after_alias"), "i", False),
             ("equations after index reduction", p["eq_reduced"], g("eq_reduced"), "i", False),
             ("  of which differentiated", p["eq_differentiated"], g("eq_differentiated"), "i", False),
             ("unknowns after index reduction", p["unknowns_reduced"], g("unknowns_reduced"), "i", False),
             ("states", p["states"], g("states"), "i", False),
             ("-- simulate", None, None, "", False),
             ("first simulate (builds integrators)", p["first_sim"], g("first_sim"), "t", True),
             ("  of which C compiler", None, g("cc_seconds"), "t", False),
             ("steady simulate (min of repeats)", p["steady_sim"], g("steady_sim"), "t", True),
             ("  slowest repeat", p["steady_max"], g("steady_max"), "t", True),
             ("  run() loop only (stats wall_time)", p["steady_loop"], g("steady_loop"), "t", True),
             ("real-time factor (t_end / steady)", p["rtf"], g("rtf"), "f", True),
             ("2nd compile + 1st simulate (warm cache)", p["second_model"], g("second_model"), "t", True),
             ("-- solver statistics (steady run)", None, None, "", False)]
    for k in SOLVER_KEYS:
        rows.append((k, p["solver"][k], c["solver"][k] if c else None, "i", False))
    rows.append(("events in result (meaningful)", p["n_result_events"], g("n_result_events"), "i", False))
    rows.append(("output rows", p["rows"], g("rows"), "i", False))
    return rows


def environment():
    cc = cg.find_compiler()
    ccv = ""
    if cc:
        try:
            ccv = subprocess.run([*cc, "--version"], capture_output=True, text=True, timeout=20).stdout.splitlines()[0]
        except Exception:  # noqa: BLE001
            ccv = cc[0]
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"date": _dt.datetime.now().astimezone().isoformat(timespec="seconds"),
            "python": platform.python_version(), "casadi": ca.__version__, "numpy": np.__version__,
            "platform": platform.platform(), "cpu": cpu, "cores": os.cpu_count(), "compiler": ccv or None,
            "cflags": os.environ.get("VLVL_CFLAGS", " ".join(cg.DEFAULT_OPT_FLAGS))}


# --------------------------------------------------------------------------- main
def events_table(repeat):
    """Events per wall second: 1,000 sampling events, and a 10 kHz PWM buck leg (event_models.py)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import event_models as em
    print("\n== events per wall second (steady simulate, plain CasADi)")
    print(f"  {'model':44s} {'events':>7s} {'time ev.':>8s} {'state ev.':>9s} {'wall':>9s} {'events/s':>9s} "
          f"{'IDAS':>9s}")
    out = {}
    for key, label, fac, t_end, dt in (("sampled", "sampled lag, 1 kHz sampling, 1 s", em.SampledLag, 1.0, 0.01),
                                       ("pwm", "PWM buck leg, 10 kHz, 10 ms", em.BuckLeg, 0.01, 1e-4)):
        r = em.events_per_second(fac, t_end, dt, repeat=repeat)
        r.pop("result")
        out[key] = r
        print(f"  {label:44s} {r['events']:>7d} {r['time_events']:>8d} {r['state_events']:>9d} "
              f"{fmt_time(r['wall']):>9s} {r['events_per_s']:>9.0f} {fmt_time(r['time_in_idas']):>9s}")
    print("  goal: >= 5,000 time events per wall second on a small switching circuit")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100, help="number of masses of the chain (default 100)")
    ap.add_argument("--t-end", type=float, default=None,
                    help="simulated time for both models (default: chain 1 s, bouncing mass 3 s)")
    ap.add_argument("--repeat", type=int, default=3, help="steady-state simulate repeats (min is reported)")
    ap.add_argument("--models", default="chain,bounce,events",
                    help="comma list of chain, bounce, events (events per wall second: event_models.py)")
    ap.add_argument("--no-codegen", action="store_true", help="only the plain CasADi path")
    ap.add_argument("--warm-cache", action="store_true",
                    help="use the normal codegen cache ($VLVL_CACHE_DIR or ~/.cache/vlvl/codegen) instead "
                         "of a fresh temporary one")
    ap.add_argument("--profile", action="store_true",
                    help="also print a cProfile summary (vlvl functions) of one steady simulate per model")
    ap.add_argument("--json", metavar="PATH", help="also write all numbers to a JSON file")
    args = ap.parse_args(argv)

    env = environment()
    print(f"vlvl core benchmark  {env['date']}")
    print(f"  {env['cpu']}, {env['cores']} cores; Python {env['python']}, CasADi {env['casadi']}, "
          f"NumPy {env['numpy']}")
    with_cg = not args.no_codegen
    if with_cg and not cg.compiler_available():
        print("  no C compiler found (vlvl.core.codegen.compiler_available() is False): "
              "codegen column skipped")
        with_cg = False
    elif with_cg:
        print(f"  C compiler: {env['compiler']}  flags: {env['cflags']}")
    tmp_cache = None
    if with_cg and not args.warm_cache:
        tmp_cache = tempfile.mkdtemp(prefix="vlvl-bench-cg-")
        os.environ["VLVL_CACHE_DIR"] = tmp_cache
        print(f"  codegen cache: fresh temporary directory {tmp_cache} (first codegen simulate is cold)")
    elif with_cg:
        print(f"  codegen cache: {cg.default_cache_dir()} (may be warm)")

    specs = {
        "chain": (f"chain of {args.n} masses with nonlinear spring-dampers (examples/chain.py)",
                  lambda: chain.build(args.n), args.t_end or 1.0, 1e-3),
        "bounce": ("bouncing mass, e = 0.8 (examples/bouncing_mass.py)",
                   bouncing_mass.build, args.t_end or 3.0, 1e-2),
    }
    report = {"environment": env, "args": vars(args), "models": {}}
    t_all = time.perf_counter()
    # warm-up: imports, LAPACK/SUNDIALS plugin loading and first-call costs are not charged to a model
    vl.compile(bouncing_mass.build(), codegen=False).simulate(t_end=0.1, dt_out=0.01)
    vl.compile(chain.build(3), codegen=False).simulate(t_end=0.01, dt_out=1e-3)
    try:
        for key in [k.strip() for k in args.models.split(",") if k.strip()]:
            if key == "events":
                report["models"]["events"] = events_table(args.repeat)
                continue
            title, build, t_end, dt_out = specs[key]
            print(f"\n== {title}: t_end = {t_end:g} s, dt_out = {dt_out:g} s, repeat = {args.repeat}")
            got = measure(key, build, t_end, dt_out, (False, True) if with_cg else (False,), args.repeat)
            p, res_p = got[False]
            c, res_c = got[True] if with_cg else (None, None)
            print(table("", model_rows(p, c), with_cg))
            entry = {"plain": p, "codegen": c}
            if c is not None:
                if c["codegen_warnings"] or not c["external"]:
                    print("  WARNING: codegen fell back to plain CasADi: " + "; ".join(c["codegen_warnings"]))
                diff = compare(res_p, res_c)
                entry["difference"] = diff
                verdict = "OK" if diff["max_rel"] <= 1e-9 else "LARGER THAN 1e-9"
                print(f"  plain vs codegen over {diff['variables']} variables x {diff['rows'][0]} rows: "
                      f"max |diff| = {diff['max_abs']:.2e} ({diff['worst'] or '-'}), "
                      f"max scaled diff = {diff['max_rel']:.2e}  [{verdict}]"
                      + ("" if diff["rows"][0] == diff["rows"][1] else
                         f"; row counts differ {diff['rows']}"))
                print(f"  C compiler: {c['cc_compiles']} build(s), {fmt_time(c['cc_seconds'])}; "
                      f"2nd model: {c['second_cache_hits']} cache hit(s)")
            if args.profile:
                print(profile_simulate(build, t_end, dt_out, False))
                if with_cg:
                    print(profile_simulate(build, t_end, dt_out, True))
            report["models"][key] = entry
    finally:
        if tmp_cache:
            shutil.rmtree(tmp_cache, ignore_errors=True)
    print(f"\ntotal benchmark time {time.perf_counter() - t_all:.1f} s")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=1, default=float)
        print(f"numbers written to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
