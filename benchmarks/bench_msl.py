#!/usr/bin/env python3
"""Compile and simulation times of selected MSL reference models (component library benchmark).

Prints, per model: equations before/after reduction, states, compile time by stage, simulate wall
time, real-time factor and solver statistics, and the ratio to the first model measured in the same
run. Default models: DoublePendulum, Fourbar2, SMPM_CurrentSource.

Usage: python benchmarks/bench_msl.py [--models SUBSTR ...] [--repeat 2]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "examples" / "msl"))

import _runner  # noqa: E402

import vlvl  # noqa: E402
from vlvl.apps.validation import load_reference  # noqa: E402

DEFAULT = ["Elementary.DoublePendulum", "Loops.Fourbar2", "SMPM_CurrentSource"]


def measure(path, repeat):
    mod = _runner.load_example(path)
    ref = load_reference(Path(path).stem)
    t0 = time.perf_counter()
    model = vlvl.compile(mod.build(), codegen=False)
    compile_s = time.perf_counter() - t0
    kw = dict(t_start=ref.start_time, t_end=ref.stop_time, dt_out=ref.interval, rtol=1e-8, atol=1e-10)
    kw.update(getattr(mod, "SIMULATE", {}))
    walls, res = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = model.simulate(**kw)
        walls.append(time.perf_counter() - t0)
    return model, res, compile_s, walls, ref


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--models", nargs="*", default=DEFAULT)
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)
    files = [p for p in _runner.example_files() if any(m in p.stem for m in args.models)]
    base = None
    print(f"vlvl {vlvl.__version__}; rtol 1e-8; wall = min over {args.repeat} runs (first run includes "
          f"integrator construction)")
    hdr = f"{'model':42s} {'eqs flat/red':>13s} {'states':>6s} {'compile':>8s} {'1st sim':>8s} {'sim':>8s} " \
          f"{'RTF':>7s} {'steps':>7s} {'events':>6s} {'ratio':>6s}"
    print(hdr)
    print("-" * len(hdr))
    for path in files:
        model, res, c, walls, ref = measure(path, args.repeat)
        best = min(walls)
        base = base or best
        st = model._stats
        print(f"{path.stem.split('.')[-1]:42s} {st['flat_equations']:>6d}/{len(model.reduced.equations):<6d} "
              f"{len(model.states()):>6d} {c:>7.2f}s {walls[0]:>7.2f}s {best:>7.2f}s "
              f"{(ref.stop_time - ref.start_time) / best:>7.2f} {res.stats['steps']:>7d} {res.stats['events']:>6d} "
              f"{best / base:>6.2f}")
        stages = ", ".join(f"{k} {v:.3f}s" for k, v in model._timings.items() if k != "total")
        print(f"{'':42s}   compile stages: {stages}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
