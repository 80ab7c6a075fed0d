"""Touchdown benchmark: compile time and real-time factor of the legs and touchdown scenarios, and the
cost of the penalty contact stiffness.

1. Scenarios ``callisto-legs`` and ``callisto-touchdown`` (each only if registered, i.e. when the legs
   library is present): compile time, first and steady simulate, real-time factor (simulated time /
   steady wall time), steps, events, Jacobian evaluations. ``--t-end`` shortens the runs.
2. Penalty stiffness vs wall time: a 10 kg point mass dropped at 1 m/s on one ``GroundForce``
   (limited law, damping ratio 0.3, rigid tangential form) for 0.5 s, ``c`` from 1e4 to 1e8 N/m:
   contact duration, steps, events and wall time per simulated second.

The goal of the performance issue for the flagship touchdown model is RTF >= 100; the figures are
printed with the goal next to them. Nothing here is a test (no timing is asserted anywhere).

Usage::

    python benchmarks/bench_touchdown.py                  # both parts
    python benchmarks/bench_touchdown.py --t-end 2 --skip-scenarios
    python benchmarks/bench_touchdown.py --json touchdown.json
    python benchmarks/bench_touchdown.py --codegen --t-end 2 --skip-sweep   # + compiled to C (rows "(C)")
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if ROOT not in sys.path:
    sys.path.insert(0, ROOT)

import vlvl as vl  # noqa: E402
from vlvl.apps.scenarios import Registry  # noqa: E402
from vlvl.contact import Ground, GroundForce  # noqa: E402
from vlvl.multibody import Body, World  # noqa: E402

GOAL_RTF = 100.0


def scenario_figures(name, t_end=None, repeat=1, codegen=False):
    reg = Registry()
    names = {s.name for s in reg.scenarios()}
    if name not in names:
        return None
    sc = reg.scenario(name)
    t_end = sc.t_end if t_end is None else min(t_end, sc.t_end)
    t0 = time.perf_counter()
    model = vl.compile(sc.build(), codegen=codegen)      # "wait": the compiled library from run 1
    t_compile = time.perf_counter() - t0
    kw = dict(t_end=t_end, dt_out=sc.dt_out, inputs=sc.inputs, params=sc.params, **sc.solver_options())
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    t_first = time.perf_counter() - t0
    steady = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = model.simulate(**kw)
        steady.append(time.perf_counter() - t0)
    st = res.stats
    return dict(name=name, codegen=bool(codegen), t_end=t_end, compile_s=t_compile, first_s=t_first, steady_s=min(steady),
                rtf=t_end / min(steady), steps=st["steps"], events=st["events"],
                jacobians=st["jacobian_evaluations"], integrator_calls=st["integrator_calls"],
                states=len(getattr(model, "state_names", []) or []))


class _Drop(vl.Component):
    def __init__(self, c, **kw):
        super().__init__(**kw)
        m, zeta = 10.0, 0.3
        self.world = World(n=[0.0, 0.0, -1.0])
        self.ground = Ground()
        self.body = Body(free=True, m=m, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=1.0, I_33=1.0,
                         r_0_start=[0.0, 0.0, 0.01], v_0_start=[0.0, 0.0, -1.0])
        self.groundForce = GroundForce(c=c, d=2 * zeta * math.sqrt(c * m), tangential="rigid")
        self.connect(self.body.frame_a, self.groundForce.frame_a)


def stiffness_sweep(stiffnesses=(1e4, 1e5, 1e6, 1e7, 1e8), t_end=0.5):
    rows = []
    for c in stiffnesses:
        model = vl.compile(_Drop(c), codegen=False)
        t0 = time.perf_counter()
        res = model.simulate(t_end=t_end, dt_out=1e-3, rtol=1e-6, atol=1e-9)
        wall = time.perf_counter() - t0
        contact = res["groundForce.contact"] > 0.5
        t_first = res.t[contact][0] if contact.any() else float("nan")
        rows.append(dict(c=c, omega=math.sqrt(c / 10.0), steps=res.stats["steps"], events=res.stats["events"],
                         wall_s=wall, rtf=t_end / wall, first_contact_s=t_first,
                         pen_max=float(res["groundForce.penetration"].max())))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=None, help="Shorten the scenario runs (s)")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--skip-scenarios", action="store_true")
    ap.add_argument("--skip-sweep", action="store_true")
    ap.add_argument("--codegen", action="store_true",
                    help="also run each scenario compiled to C (codegen='wait'; gcc time in 'compile')")
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    out = {"scenarios": [], "sweep": []}
    if not args.skip_scenarios:
        print(f"{'scenario':20s} {'t_end':>6s} {'compile':>8s} {'first':>8s} {'steady':>8s} {'RTF':>8s} "
              f"{'goal':>5s} {'steps':>7s} {'events':>6s} {'jac':>6s}")
        runs = [(n, cg) for n in ("callisto-legs", "callisto-touchdown", "callisto-tipover")
                for cg in ((False, "wait") if args.codegen else (False,))]
        for name, cg in runs:
            r = scenario_figures(name, args.t_end, args.repeat, codegen=cg)
            if r is None:
                print(f"{name:20s} (not registered: the legs library is not present)")
                continue
            out["scenarios"].append(r)
            label = name + (" (C)" if cg else "")
            print(f"{label:20s} {r['t_end']:6.2f} {r['compile_s']:8.2f} {r['first_s']:8.2f} {r['steady_s']:8.2f} "
                  f"{r['rtf']:8.3f} {GOAL_RTF:5.0f} {r['steps']:7d} {r['events']:6d} {r['jacobians']:6d}")
    if not args.skip_sweep:
        print("\npenalty stiffness vs wall time (10 kg at 1 m/s, zeta = 0.3, 0.5 s simulated)")
        print(f"{'c [N/m]':>10s} {'w_n [rad/s]':>11s} {'max pen [m]':>11s} {'steps':>7s} {'events':>6s} "
              f"{'wall [s]':>9s} {'RTF':>8s}")
        for r in stiffness_sweep():
            out["sweep"].append(r)
            print(f"{r['c']:10.0e} {r['omega']:11.1f} {r['pen_max']:11.3e} {r['steps']:7d} {r['events']:6d} "
                  f"{r['wall_s']:9.3f} {r['rtf']:8.3f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)
    return out


if __name__ == "__main__":
    main()
