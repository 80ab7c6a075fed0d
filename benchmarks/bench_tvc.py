"""TVC benchmark: compile time and real-time factor of every (MPT, EM, PDE) combination on the ``ema-step``
bench, events per simulated second of PDE L4 at 10 kHz PWM, and the cost of the TVC on Callisto.

1. ``ema-step`` (one EMA on the Vega P80 engine load, 10 mm step at t = 0,
   :class:`vlvl.tvc.assemblies.EmaTestBench`): for each of the 3 x 6 = 18 valid combinations, the build,
   compile and first-simulate times, the steady simulate (minimum over ``--repeat``), the real-time factor
   (simulated time / steady wall time), steps, residual and Jacobian evaluations, events. PDE L4 switches at
   the PWM frequency: it runs over ``--t-pwm`` (default 3 ms) instead of ``--t-step`` (default 0.3 s), and
   its line also gives the events per simulated second and per wall second. A combination that fails
   (initialization, IDAS) is listed with its error instead of numbers.
2. Callisto: the ``callisto-tvc`` closed loop over ``--t-callisto`` seconds (default 3 s, the start of the
   ascent) with ``TvcSystemV1`` (EM L1, MPT functional, PDE L2) and with ``TvcSystemIdeal`` (ideal servo
   legs, the gimbal and leg multibody without the EMA levels), against the baseline measured in the same run:
   ``callisto-slosh``, the same flight and controller with ``NoTvc`` (the thrust vector deflected in the
   engine frame). Ratios are wall-time ratios of the steady runs (first runs in brackets: they include the
   failed IDAS attempts before the option fallback that later runs of the same model start with). Goal of
   issue 8: TvcSystemV1 <= 1.5x NoTvc. ``--phases`` also times the full 50 s flight of ``callisto-tvc``
   phase by phase (ascent, cut-off, coast, re-ignition) to show where the time goes.

Nothing here is a test (no timing is asserted anywhere).

Usage::

    python benchmarks/bench_tvc.py                  # all 18 combinations, Callisto 3 s
    python benchmarks/bench_tvc.py --quick          # one MPT (functional) x 6 pairs, shorter runs
    python benchmarks/bench_tvc.py --skip-combinations --t-callisto 5 --phases
    python benchmarks/bench_tvc.py --json tvc.json
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import vlvl as vl  # noqa: E402
from _format import fmt_time  # noqa: E402
import vlvl.tvc as tvc  # noqa: E402
from vlvl.apps.scenarios import get_scenario  # noqa: E402
from vlvl.tvc.assemblies import EmaTestBench  # noqa: E402
from vlvl.tvc.parameters import EmaBenchParameters  # noqa: E402

MPTS = ("MptFunctional", "MptBasic", "MptAdvanced")
PAIRS = (("MotorL1", "PdeL1"), ("MotorL1", "PdeL2"), ("MotorL2", "PdeL3"), ("MotorL2", "PdeL4"),
         ("MotorL3", "PdeL3"), ("MotorL3", "PdeL4"))
GOAL_CALLISTO_RATIO = 1.5
GOAL_PWM_RTF = 0.1
STAT_KEYS = ("steps", "residual_evaluations", "jacobian_evaluations", "events", "integrator_calls",
             "option_fallbacks", "time_in_idas")


def _timed_runs(model, repeat, **kw):
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    first = time.perf_counter() - t0
    walls = []
    for _ in range(max(0, repeat)):
        t0 = time.perf_counter()
        res = model.simulate(**kw)
        walls.append(time.perf_counter() - t0)
    return res, first, (min(walls) if walls else first)


def combination(mpt, motor, pde, t_end, repeat, dt_out=2e-4):
    """Figures of one combination on the bench (dict; ``error`` set when it fails)."""
    out = {"mpt": mpt, "motor": motor, "pde": pde, "t_end": t_end}
    data = EmaBenchParameters()
    try:
        t0 = time.perf_counter()
        bench = EmaTestBench(mpt=getattr(tvc, mpt), motor=getattr(tvc, motor), pde=getattr(tvc, pde), data=data)
        out["build_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        model = vl.compile(bench, codegen=False)
        out["compile_s"] = time.perf_counter() - t0
        out["states"] = len(model.states())
        res, first, steady = _timed_runs(model, repeat, t_end=t_end, dt_out=min(dt_out, t_end / 50),
                                         inputs={"x_ref": data.step})
    except Exception as exc:          # reported, not raised: the table shows every combination
        out["error"] = f"{type(exc).__name__}: {str(exc).splitlines()[0][:110]}"
        return out
    out.update(first_s=first, steady_s=steady, rtf=t_end / steady,
               **{k: res.stats.get(k) for k in STAT_KEYS})
    out["events_per_sim_s"] = out["events"] / t_end
    out["events_per_wall_s"] = out["events"] / steady
    out["x_final"] = float(res.final("bus.x"))
    return out


def combinations_table(rows):
    lines = [f"{'MPT':14s} {'EM':8s} {'PDE':6s} {'t_end':>7s} {'states':>6s} {'compile':>9s} {'first':>9s} "
             f"{'steady':>9s} {'RTF':>9s} {'steps':>7s} {'jac':>6s} {'events':>7s} {'ev/sim s':>9s} {'x_end/step':>10s}"]
    for r in rows:
        head = f"{r['mpt']:14s} {r['motor']:8s} {r['pde']:6s} {r['t_end']:7.3g}"
        if "error" in r:
            lines.append(f"{head}  FAILED {r['error']}")
            continue
        lines.append(f"{head} {r['states']:6d} {fmt_time(r['compile_s']):>9s} {fmt_time(r['first_s']):>9s} "
                     f"{fmt_time(r['steady_s']):>9s} {r['rtf']:9.3g} {r['steps']:7d} {r['jacobian_evaluations']:6d} "
                     f"{r['events']:7d} {r['events_per_sim_s']:9.3g} {r['x_final'] / 0.010:10.4f}")
    ok = [r for r in rows if "error" not in r]
    base = next((r for r in ok if (r["mpt"], r["motor"], r["pde"]) == ("MptFunctional", "MotorL1", "PdeL1")), None)
    if base:
        lines.append(f"ratios against MptFunctional/MotorL1/PdeL1 (compile {fmt_time(base['compile_s'])}, "
                     f"wall per simulated second {fmt_time(base['steady_s'] / base['t_end'])}):")
        for r in ok:
            lines.append(f"  {r['mpt']:14s} {r['motor']:8s} {r['pde']:6s} compile x{r['compile_s'] / base['compile_s']:6.2f}"
                         f"   wall per simulated s x{(r['steady_s'] / r['t_end']) / (base['steady_s'] / base['t_end']):10.1f}")
    pwm = [r for r in ok if r["pde"] == "PdeL4"]
    for r in pwm:
        lines.append(f"PdeL4 10 kHz PWM ({r['mpt']}, {r['motor']}): {r['events_per_sim_s']:.0f} events per simulated s, "
                     f"{r['events_per_wall_s']:.0f} per wall s, RTF {r['rtf']:.3g} (goal >= {GOAL_PWM_RTF})")
        idas = r.get("time_in_idas") or 0.0
        lines.append(f"  where the time goes: {100 * idas / r['steady_s']:.0f} % inside IDAS ({r['steps']} steps), "
                     f"{100 * (1 - idas / r['steady_s']):.0f} % in vlvl's event iteration and restarts "
                     f"({r['steady_s'] / max(r['events'], 1) * 1e3:.2f} ms per event; RTF {GOAL_PWM_RTF} needs "
                     f"{r['events_per_sim_s'] * GOAL_PWM_RTF:.0f} events per wall second)")
    return "\n".join(lines)


def callisto_run(label, build, t_end, repeat, dt_out=0.02, params=None):
    out = {"label": label, "t_end": t_end}
    t0 = time.perf_counter()
    comp = build()
    out["build_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    model = vl.compile(comp, codegen=False)
    out["compile_s"] = time.perf_counter() - t0
    out["states"] = len(model.states())
    res, first, steady = _timed_runs(model, repeat, t_end=t_end, dt_out=dt_out, params=params or None)
    out.update(first_s=first, steady_s=steady, rtf=t_end / steady, **{k: res.stats.get(k) for k in STAT_KEYS})
    return out, model


def callisto_table(rows):
    base = rows[0]
    lines = [f"{'run':34s} {'states':>6s} {'compile':>9s} {'first':>9s} {'steady':>9s} {'RTF':>8s} {'steps':>7s} "
             f"{'res':>7s} {'jac':>6s} {'fallb.':>6s} {'ratio':>14s}"]
    for r in rows:
        ratio = f"{r['steady_s'] / base['steady_s']:.2f}x ({r['first_s'] / base['first_s']:.1f}x)"
        lines.append(f"{r['label']:34s} {r['states']:6d} {fmt_time(r['compile_s']):>9s} {fmt_time(r['first_s']):>9s} "
                     f"{fmt_time(r['steady_s']):>9s} {r['rtf']:8.3g} {r['steps']:7d} {r['residual_evaluations']:7d} "
                     f"{r['jacobian_evaluations']:6d} {r['option_fallbacks']:6d} {ratio:>14s}")
    v1 = next((r for r in rows if "V1" in r["label"]), None)
    if v1:
        lines.append(f"TvcSystemV1 / NoTvc steady wall ratio {v1['steady_s'] / base['steady_s']:.2f} "
                     f"(goal <= {GOAL_CALLISTO_RATIO}); compile ratio {v1['compile_s'] / base['compile_s']:.2f}")
    return "\n".join(lines)


PHASES = ((0.0, 5.0, "ascent, no tilt"), (5.0, 30.0, "ascent with tilts"), (30.0, 30.5, "cut-off ramp"),
          (30.5, 40.0, "coast (RCS, engine off)"), (40.0, 50.0, "re-ignition"))


def phase_profile(model, dt_out=0.02):
    """One full ``callisto-tvc`` flight with every IDAS call timed (a wrapper around the simulator's
    private ``Simulation._call``: profiling only), summed per flight phase by the call's start time: wall
    time in calls that succeeded and in attempts that failed (the simulator then retries with its
    fallback option sets or a shorter stretch), calls, steps of the successful calls."""
    from vlvl.core import simulator as S
    log = []
    orig = S.Simulation._call

    def timed(self, t, w, d, pts, opts=None):
        t0 = time.perf_counter()
        steps0 = self.stats["steps"]
        try:
            W = orig(self, t, w, d, pts, opts)
        except RuntimeError:
            log.append((float(t), time.perf_counter() - t0, False, 0))
            raise
        log.append((float(t), time.perf_counter() - t0, True, self.stats["steps"] - steps0))
        return W

    S.Simulation._call = timed
    failure = None
    t_start = time.perf_counter()
    try:
        res = model.simulate(t_end=PHASES[-1][1], dt_out=dt_out)
        stats = res.stats
    except (vl.VlvlError, RuntimeError) as exc:   # reported: the profile up to the failure is the answer
        failure = str(exc).splitlines()[0]
        stats = getattr(getattr(exc, "result", None), "stats", None) or {}
    finally:
        S.Simulation._call = orig
    total = time.perf_counter() - t_start
    rows = []
    for t0, t1, name in PHASES:
        sel = [e for e in log if t0 <= e[0] < t1 or (t1 == PHASES[-1][1] and e[0] >= t1)]
        rows.append(dict(phase=name, t0=t0, t1=t1, ok_s=sum(e[1] for e in sel if e[2]),
                         failed_s=sum(e[1] for e in sel if not e[2]), calls=sum(1 for e in sel if e[2]),
                         failed=sum(1 for e in sel if not e[2]), steps=sum(e[3] for e in sel)))
    return rows, total, stats, failure


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true",
                    help="MptFunctional only (6 pairs), ema-step 0.1 s, PdeL4 1 ms, Callisto 2 s, no repeat")
    ap.add_argument("--t-step", type=float, default=0.3, help="ema-step simulated time (s)")
    ap.add_argument("--t-pwm", type=float, default=3e-3, help="simulated time of the PdeL4 runs (s)")
    ap.add_argument("--t-callisto", type=float, default=3.0, help="callisto-tvc simulated time (s)")
    ap.add_argument("--repeat", type=int, default=1, help="steady simulates after the first (minimum reported)")
    ap.add_argument("--skip-combinations", action="store_true")
    ap.add_argument("--skip-callisto", action="store_true")
    ap.add_argument("--phases", action="store_true", help="time the full 50 s callisto-tvc flight by phase")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    mpts = MPTS
    if args.quick:
        mpts = ("MptFunctional",)
        args.t_step, args.t_pwm, args.t_callisto, args.repeat = 0.1, 1e-3, 2.0, 0
    out = {"combinations": [], "callisto": [], "phases": []}
    print(f"vlvl {vl.__version__} - TVC benchmark")
    if not args.skip_combinations:
        print(f"\nema-step bench: 10 mm step, {args.t_step} s simulated ({args.t_pwm * 1e3:g} ms with PdeL4)")
        for mpt in mpts:
            for motor, pde in PAIRS:
                t_end = args.t_pwm if pde == "PdeL4" else args.t_step
                r = combination(mpt, motor, pde, t_end, args.repeat)
                out["combinations"].append(r)
                print(f"  done {mpt}/{motor}/{pde}", file=sys.stderr, flush=True)
        print(combinations_table(out["combinations"]))
    if not args.skip_callisto:
        from vlvl.tvc.architecture import TvcSystemIdeal, TvcSystemV1
        from vlvl.vehicles.scenarios_tvc import CallistoTvcFlight
        t = args.t_callisto
        print(f"\nCallisto closed loop, {t} s of the ascent (baseline: callisto-slosh, NoTvc, same guidance)")
        slosh = get_scenario("callisto-slosh")
        runs = [("callisto-slosh (NoTvc)", slosh.build, dict(slosh.params)),
                ("callisto-tvc TvcSystemIdeal", lambda: CallistoTvcFlight(tvc=TvcSystemIdeal), None),
                ("callisto-tvc TvcSystemV1", lambda: CallistoTvcFlight(tvc=TvcSystemV1), None)]
        model_v1 = None
        for label, build, params in runs:
            r, model = callisto_run(label, build, t, args.repeat, params=params)
            out["callisto"].append(r)
            if "V1" in label:
                model_v1 = model
        print(callisto_table(out["callisto"]))
        if args.phases and model_v1 is not None:
            print("\ncallisto-tvc (TvcSystemV1), full 50 s flight, IDAS calls by phase "
                  "(failed = attempts that IDAS gave up, retried by the simulator):")
            rows, total, st, failure = phase_profile(model_v1)
            print(f"{'phase':26s} {'t [s]':>11s} {'ok calls':>9s} {'wall ok':>9s} {'failed':>7s} "
                  f"{'wall failed':>11s} {'steps':>8s} {'wall/sim s':>10s}")
            for p in rows:
                out["phases"].append(p)
                print(f"{p['phase']:26s} {p['t0']:5.1f}-{p['t1']:<5.1f} {p['calls']:9d} {fmt_time(p['ok_s']):>9s} "
                      f"{p['failed']:7d} {fmt_time(p['failed_s']):>11s} {p['steps']:8d} "
                      f"{fmt_time((p['ok_s'] + p['failed_s']) / (p['t1'] - p['t0'])):>10s}")
            if failure:
                print(f"FAILED after {fmt_time(total)}: {failure}")
            else:
                print(f"total wall {fmt_time(total)} for 50 s (RTF {50.0 / total:.3g}); steps {st.get('steps')}, "
                      f"events {st.get('events')}, option fallbacks {st.get('option_fallbacks')}")
            out["phases_total_s"], out["phases_failure"] = total, failure
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1, default=str)
    return out


if __name__ == "__main__":
    main()
