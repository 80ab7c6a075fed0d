"""``vlvl campaign SCENARIO``: a Monte-Carlo campaign on Dask (see docs/campaigns.md)."""
from __future__ import annotations

from pathlib import Path

from ..core.errors import VlvlError


def _dist(text: str):
    import argparse
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected PATH=DIST (e.g. vehicle.dryBody.m='normal(2600,26)'), got {text!r}")
    k, v = text.split("=", 1)
    return k.strip(), v.strip()


def _metric(text: str):
    import argparse
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"expected NAME=OP:SIGNAL (e.g. tilt=maxabs:vehicle.bus.kinematics.euler[2]), "
                                         f"got {text!r}")
    k, v = text.split("=", 1)
    return k.strip(), v.strip()


def add_parser(sub):
    p = sub.add_parser(
        "campaign", description="Monte-Carlo campaign of a scenario on Dask: dispersed runs of one compiled model "
        "on an embedded LocalCluster (default) or a Dask scheduler; writes the table (Parquet, CSV), the summary "
        "(JSON, Markdown) and plots to DIR. Started again on the same DIR it resumes (finished runs are kept). "
        "Laws: normal(m,s), uniform(a,b), tnormal(m,s,a,b), choice(v1,...), const(v).")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario name (see 'vlvl scenarios')")
    p.add_argument("--runs", type=int, help="number of runs (default: the file's, else 50)")
    p.add_argument("--seed", type=int, help="seed (default: the file's, else 0); run k draws from (seed, k) only")
    p.add_argument("--workers", type=int, help="local Dask worker processes (default: cores; 0: no Dask)")
    p.add_argument("--scheduler", metavar="ADDR", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    p.add_argument("--set", metavar="PATH=DIST", type=_dist, action="append", default=[],
                   help="disperse a parameter, start value or input; repeatable (adds to the scenario's)")
    p.add_argument("--metric", metavar="NAME=OP:SIGNAL", type=_metric, action="append", default=[],
                   help="per-run metric (OP: final, max, min, maxabs, mean, tmax, event); repeatable")
    p.add_argument("--file", metavar="CAMPAIGN.toml", help="campaign file: runs, seed, [dispersions], [metrics], "
                   "[criteria]")
    p.add_argument("--t-end", metavar="S", type=float, help="end time of each run (default: the scenario's)")
    p.add_argument("--traces", action="store_true", help="keep each run's output bus trace (NPZ)")
    p.add_argument("--out", metavar="DIR", help="output folder (default: ./out/campaign-SCENARIO)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)
    return p


def _load_file(path):
    try:
        import tomllib
    except ImportError:  # Python 3.10
        raise VlvlError("campaign files need Python 3.11 (tomllib)") from None
    try:
        with open(path, "rb") as fh:
            data = tomllib.load(fh)
    except OSError as exc:
        raise VlvlError(f"cannot read campaign file '{path}': {exc.strerror or exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise VlvlError(f"campaign file '{path}': {exc}") from None
    unknown = set(data) - {"runs", "seed", "dispersions", "metrics", "criteria", "t_end"}
    if unknown:
        raise VlvlError(f"campaign file '{path}': unknown keys {', '.join(sorted(unknown))}")
    return data


def run(args, reg) -> int:
    from ..campaign import Campaign
    data = _load_file(args.file) if args.file else {}
    scenario = reg.scenario(args.scenario)
    runs = args.runs if args.runs is not None else int(data.get("runs", 50))
    seed = args.seed if args.seed is not None else int(data.get("seed", 0))
    disp = {**data.get("dispersions", {}), **dict(args.set)}
    metrics = {**data.get("metrics", {}), **dict(args.metric)}
    criteria = dict(data.get("criteria", {}))
    t_end = args.t_end if args.t_end is not None else data.get("t_end")
    out = Path(args.out) if args.out else Path("out") / f"campaign-{scenario.name}"
    camp = Campaign(scenario, disp, runs=runs, seed=seed, metrics=metrics, criteria=criteria, t_end=t_end,
                    out_dir=out, traces=args.traces)
    where = args.scheduler or (f"{args.workers} local worker(s)" if args.workers else "a local Dask cluster")
    if args.workers == 0 and not args.scheduler:
        where = "this process"
    print(f"campaign {scenario.name}: {runs} runs, seed {seed}, on {where}; output in {out}/")
    res = camp.run(workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress)
    s = res.summary()
    print(f"{s['runs']} runs ({s.get('resumed', 0)} resumed): {s['ok']} ok, {s['failed']} failed; wall "
          f"{s.get('wall_time', 0.0):.1f} s")
    if "pass_rate" in s:
        pr = s["pass_rate"]
        print(f"pass rate {pr['value']:.3f} (95 % CI {pr['ci95'][0]:.3f} .. {pr['ci95'][1]:.3f})")
    for name, st in s["metrics"].items():
        print(f"  {name}: mean {st['mean']:.6g}, std {st['std']:.3g}, min {st['min']:.6g}, max {st['max']:.6g}")
    print(f"wrote {out}/campaign.parquet, campaign.csv, summary.json, summary.md and plots")
    return 0
