"""Campaign benchmark: per-run overhead of vlvl.campaign over a bare simulate, speed-up from 1 to 2 Dask
workers, projected time of 1,000 dispersed runs.

Usage::

    python benchmarks/bench_campaign.py                  # callisto-slosh, 48 runs of 50 s (about 7 min)
    python benchmarks/bench_campaign.py --runs 8 --t-end 10     # quick look (start-up not amortized)
    python benchmarks/bench_campaign.py --scenario NAME

Figures (all measured in this run):

* ``bare``: the same sampled runs done with ``model.simulate`` in a loop (the baseline);
* ``campaign, in process``: ``Campaign.run(workers=0)`` without an output folder: sampling, simulate,
  metrics, rows; overhead = campaign / bare - 1 (goal <= 5 %); the output folder (per-run JSON rows, Parquet,
  CSV, summary, plots) is timed separately;
* ``dask 1 worker`` and ``dask 2 workers``: embedded ``LocalCluster`` (worker start-up excluded, model transfer
  and per-worker integrator build included); speed-up = t(1) / t(2) (goal >= 1.8 on 2 cores);
* projected 1,000 runs = per-run wall of the 2-worker campaign x 1,000 (+ start-up).

Goals are for an otherwise idle machine with as many cores as workers.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="callisto-slosh")
    # defaults: the regime of a real campaign, where each worker's start-up and the last run's tail are
    # amortized (the speed-up goal is stated for it; 16 runs gave 1.72, 48 runs 1.82 here)
    ap.add_argument("--runs", type=int, default=48)
    ap.add_argument("--t-end", type=float, default=50.0)
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    import vlvl
    from vlvl.apps.scenarios import Registry
    from vlvl.campaign import Campaign
    from vlvl.campaign.campaign import draw_sample

    sc = Registry().scenario(args.scenario)
    t0 = time.perf_counter()
    camp = Campaign(sc, runs=args.runs, seed=1, t_end=args.t_end)
    t_build = time.perf_counter() - t0
    model, spec = camp.model, camp.spec
    model.simulate(t_end=min(args.t_end, 0.5), dt_out=spec.dt_out, params=spec.params or None,
                   inputs=spec.inputs or None, rtol=spec.rtol, atol=spec.atol)   # integrators built once

    # baseline: bare simulate of the same samples
    t0 = time.perf_counter()
    for k in range(args.runs):
        params, start, inputs = dict(spec.params), dict(spec.start), dict(spec.inputs)
        for key, v in draw_sample(spec, k).items():
            kind, path = key.split(":", 1)
            {"param": params, "start": start, "input": inputs}[kind][path] = v
        model.simulate(t_end=spec.t_end, dt_out=spec.dt_out, inputs=inputs or None, params=params or None,
                       start=start or None, rtol=spec.rtol, atol=spec.atol)
    t_bare = time.perf_counter() - t0

    t0 = time.perf_counter()
    camp.run(workers=0)                 # per-run work only: sample, simulate, metrics, row
    t_seq = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        c = Campaign(sc, runs=args.runs, seed=1, t_end=args.t_end, out_dir=os.path.join(tmp, "seq"))
        c.model = model
        t0 = time.perf_counter()
        c.run(workers=0)
        t_files = time.perf_counter() - t0 - t_seq   # + per-run JSON rows, table, summary, plots

    times, busy = {}, {}
    for n in (1, 2):
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
        t0 = time.perf_counter()
        res = camp.run(client=client)
        times[n] = time.perf_counter() - t0
        busy[n] = sum(r["wall_time"] for r in res.rows) / n       # per worker, inside run_one
        client.close()
        cluster.close()
        assert res.summary()["ok"] == args.runs

    per_run = times[2] / args.runs
    print(f"vlvl {vlvl.__version__} campaign benchmark: {args.scenario}, {args.runs} runs of {args.t_end:g} s, "
          f"{os.cpu_count()} cores")
    print(f"{'figure':<42}{'wall [s]':>12}{'ratio':>12}")
    print(f"{'compile (once)':<42}{t_build:>12.2f}")
    print(f"{'bare simulate loop (baseline)':<42}{t_bare:>12.2f}{1.0:>12.3f}")
    print(f"{'campaign, in process (workers=0)':<42}{t_seq:>12.2f}{t_seq / t_bare:>12.3f}"
          f"   overhead {100 * (t_seq / t_bare - 1):+.1f} % (goal <= 5 %)")
    print(f"{'  + output folder (rows, table, plots)':<42}{t_files:>12.2f}")
    print(f"{'dask, 1 worker':<42}{times[1]:>12.2f}{times[1] / t_bare:>12.3f}")
    print(f"{'dask, 2 workers':<42}{times[2]:>12.2f}{times[2] / t_bare:>12.3f}"
          f"   speed-up 1->2 workers {times[1] / times[2]:.2f} (goal >= 1.8)")
    for n in (1, 2):
        print(f"  {n} worker(s): runs {busy[n]:.2f} s per worker, the rest {times[n] - busy[n]:.2f} s (model transfer, "
              f"scheduling, the last run's tail)")
    print("  (the first run on each worker also builds its integrators; start-up and tail are amortized over "
          "more runs: --runs 48)")
    print(f"projected 1,000 runs on 2 workers: {1000 * per_run / 60:.1f} min "
          f"({per_run:.2f} s per run, real-time factor {args.t_end / per_run:.2f} per run and worker pair)")


if __name__ == "__main__":
    main()
