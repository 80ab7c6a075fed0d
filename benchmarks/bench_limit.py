"""vlvl against the hand-written limit: a chain of N pendulums, and Callisto's ideal-cost ratio.

Chain of N pendulums (planar, gravity -y, axes z): link i is a revolute joint (relative angle
``q_i``) followed by a massless rod of length ``L`` carrying a point mass ``m`` with rotational
inertia ``J`` about its centre at the rod's end.

* **by hand**: the equations of motion from the Lagrangian in CasADi SX, written implicitly
  ``M(q) a = f(q, v)`` with ``x = (q, v)``, ``z = a`` and solved by the same CasADi IDAS as vlvl
  (same tolerances, one integrator call over the output grid, integrator built once: only the
  call is timed);
* **vlvl**: ``World``, N x (``Revolute`` + ``BodyShape(r = {L,0,0}, r_CM = r, m, I_33 = J)``),
  compiled once; the steady ``simulate()`` is timed (result included).

Both runs start at the same angles and their final angles are compared. Ratio = vlvl / hand.

Callisto ideal cost: ``simulate wall / (n_res * t_res + n_jac * t_jac)``, with the numbers of
residual and Jacobian evaluations IDAS made in the run and the in-C cost of one ``daeF`` and one
``jacF`` evaluation of the generated library (the rest is IDAS's own linear algebra and vlvl).

Usage::

    python benchmarks/bench_limit.py                 # N = 2, 4, 8, 16, 32; Callisto plain + codegen
    python benchmarks/bench_limit.py --n 2,4 --no-callisto --json limit.json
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

import casadi as ca  # noqa: E402
import numpy as np  # noqa: E402

import vlvl as vl  # noqa: E402
from vlvl.multibody import BodyShape, Revolute, World  # noqa: E402

L_LINK, MASS, J_LINK, G = 0.5, 1.0, 0.01, 9.80665      # G: World default (g_n)
T_END, DT_OUT, RTOL, ATOL = 5.0, 0.01, 1e-8, 1e-10
#: the accelerations (algebraic) out of the error test, as usual for index-1 mechanics: with them in
#: it the hand-written chain of 32 fails (IDA_CONV_FAIL near t = 4.95 s)
SUPPRESS_ALGEBRAIC = True


def q_start(n):
    """Hanging down (-pi/2 from the horizontal x axis), first joint 0.3 rad off, the others 0.1 rad:
    a regular (non-chaotic) swing, so the two final states must agree to the tolerances."""
    return np.array([-np.pi / 2 + 0.3] + [0.1] * (n - 1))


class PendulumChain(vl.Component):
    """N links: Revolute + BodyShape (point mass at the rod end with inertia J)."""

    def __init__(self, n, **kw):
        super().__init__(**kw)
        q0 = q_start(n)
        self.world = World()
        prev = self.world.frame_b
        for i in range(n):
            j = Revolute(phi=vl.Start(float(q0[i]), fixed=True), w=vl.Start(0.0, fixed=True))
            b = BodyShape(r=[L_LINK, 0.0, 0.0], r_CM=[L_LINK, 0.0, 0.0], m=MASS,
                          I_11=J_LINK, I_22=J_LINK, I_33=J_LINK)
            setattr(self, f"joint{i + 1}", j)
            setattr(self, f"link{i + 1}", b)
            self.connect(prev, j.frame_a)
            self.connect(j.frame_b, b.frame_a)
            prev = b.frame_b


def hand_integrator(n):
    """IDAS on the implicit equations of motion M(q) a = f(q, v) derived by hand (Lagrange)."""
    q, v, a = ca.SX.sym("q", n), ca.SX.sym("v", n), ca.SX.sym("a", n)
    phi = ca.cumsum(q)
    x = ca.cumsum(L_LINK * ca.cos(phi))
    y = ca.cumsum(L_LINK * ca.sin(phi))
    xd, yd = ca.jtimes(x, q, v), ca.jtimes(y, q, v)
    phid = ca.cumsum(v)
    T = 0.5 * MASS * ca.sumsqr(xd) + 0.5 * MASS * ca.sumsqr(yd) + 0.5 * J_LINK * ca.sumsqr(phid)
    V = MASS * G * ca.sum1(y)
    Lag = T - V
    dL_dv = ca.gradient(Lag, v)
    M = ca.jacobian(dL_dv, v)
    f = ca.gradient(Lag, q) - ca.jacobian(dL_dv, q) @ v
    dae = {"x": ca.vertcat(q, v), "z": a, "ode": ca.vertcat(v, a), "alg": M @ a - f}
    grid = np.arange(DT_OUT, T_END + 1e-9, DT_OUT)
    integ = ca.integrator("hand", "idas", dae, 0.0, grid,
                          {"abstol": ATOL, "reltol": RTOL, "max_num_steps": 100000, "calc_ic": True,
                           "suppress_algebraic": SUPPRESS_ALGEBRAIC})
    # consistent accelerations at the start (a = M^-1 f): IDACalcIC's line search fails from a = 0
    integ.accelerations = ca.Function("accelerations", [q, v], [ca.solve(M, f)])
    return integ


def bench_chain(n, repeat):
    out = {"n": n}
    integ = hand_integrator(n)
    x0 = np.concatenate([q_start(n), np.zeros(n)])
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = integ(x0=x0, z0=np.asarray(integ.accelerations(x0[:n], x0[n:])).ravel())
        walls.append(time.perf_counter() - t0)
    out["hand"] = min(walls)
    q_hand = np.asarray(r["xf"])[:n, -1]
    st = integ.stats()
    out["hand_steps"] = int(st.get("nsteps", 0))
    for suffix, tearing in (("", False), ("_torn", True)):
        t0 = time.perf_counter()
        model = vl.compile(PendulumChain(n), tearing=tearing, codegen=False)
        out["compile" + suffix] = time.perf_counter() - t0
        model.simulate(t_end=T_END, dt_out=DT_OUT, rtol=RTOL, atol=ATOL)
        walls = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            res = model.simulate(t_end=T_END, dt_out=DT_OUT, rtol=RTOL, atol=ATOL)
            walls.append(time.perf_counter() - t0)
        out["vlvl" + suffix] = min(walls)
        out["vlvl_idas" + suffix] = res.stats["time_in_idas"]
        out["vlvl_steps" + suffix] = res.stats["steps"]
        out["vlvl_implicit" + suffix] = len(model.partition_info(model.default_dummies)["zrem"])
        q_vlvl = np.array([res.final(f"joint{i + 1}.phi") for i in range(n)])
        out["max_angle_difference" + suffix] = float(np.max(np.abs(q_vlvl - q_hand)))
        out["ratio" + suffix] = out["vlvl" + suffix] / out["hand"]
    return out


def ideal_cost(codegen, t_end=None):
    """Callisto-slosh: simulate wall / (evaluations x their in-C cost)."""
    from vlvl.apps.scenarios import get_scenario
    from vlvl.core import codegen as cg
    from vlvl.core.evaluation import Evaluator
    sc = get_scenario("callisto-slosh")
    t_end = sc.t_end if t_end is None else t_end
    model = vl.compile(sc.build(), codegen="wait" if codegen else False)
    kw = dict(t_end=t_end, dt_out=sc.dt_out, inputs=sc.inputs, params=dict(sc.params) or None)
    model.simulate(**kw)
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    wall = time.perf_counter() - t0
    dae = next(v for k, v in model._integrators.items() if isinstance(k, tuple) and k and k[0] == "dae")
    ext = dae if dae.class_name() == "External" else cg.compiled(dae, derivatives=False)
    costs = {}
    for name, ins, outs in cg._IDAS_FACTORIES:
        fn = ext.factory(name, ins, outs)
        ev = Evaluator(fn)
        args = [np.random.default_rng(1).uniform(0.5, 1.5, fn.nnz_in(i)) for i in range(fn.n_in())]
        ev(*args)
        k = 200
        t0 = time.perf_counter()
        for _ in range(k):
            ev(*args)
        costs[name] = (time.perf_counter() - t0) / k
    n_res, n_jac = res.stats["residual_evaluations"], res.stats["jacobian_evaluations"]
    ideal = n_res * costs["daeF"] + n_jac * costs["jacF"]
    return {"codegen": codegen, "wall": wall, "idas": res.stats["time_in_idas"], "n_res": n_res, "n_jac": n_jac,
            "t_res": costs["daeF"], "t_jac": costs["jacF"], "ideal": ideal, "ratio": wall / ideal,
            "rtf": t_end / wall, "wall_over_idas": wall / res.stats["time_in_idas"]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", default="2,4,8,16,32", help="chain lengths")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-callisto", action="store_true")
    ap.add_argument("--callisto-t-end", type=float, default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args(argv)
    rows = [bench_chain(int(n), args.repeat) for n in args.n.split(",")]
    print(f"chain of N pendulums, {T_END} s, rtol {RTOL}, atol {ATOL} (min of {args.repeat})")
    print("vlvl: vl.compile(..., codegen=False) (the CasADi VM, as the hand model); torn: tearing=True; "
          "z: implicit algebraic unknowns")
    print(f"{'N':>4} {'hand':>10} {'vlvl':>10} {'ratio':>7} {'vlvl IDAS':>10} {'steps h/v':>12} {'z':>4} "
          f"{'|dq| end':>10} {'torn':>10} {'ratio':>7} {'steps':>6} {'z':>4} {'|dq| end':>10}")
    for r in rows:
        print(f"{r['n']:>4} {r['hand'] * 1e3:>8.1f}ms {r['vlvl'] * 1e3:>8.1f}ms {r['ratio']:>6.2f}x "
              f"{r['vlvl_idas'] * 1e3:>8.1f}ms {r['hand_steps']:>5}/{r['vlvl_steps']:<6} {r['vlvl_implicit']:>4} "
              f"{r['max_angle_difference']:>10.2e} {r['vlvl_torn'] * 1e3:>8.1f}ms {r['ratio_torn']:>6.2f}x "
              f"{r['vlvl_steps_torn']:>6} {r['vlvl_implicit_torn']:>4} {r['max_angle_difference_torn']:>10.2e}")
    cal = []
    if not args.no_callisto:
        from vlvl.core.codegen import compiler_available
        for cgflag in ([False, True] if compiler_available() else [False]):
            cal.append(ideal_cost(cgflag, args.callisto_t_end))
        print("callisto-slosh: simulate / ideal (residual + Jacobian evaluations x in-C cost)")
        for c in cal:
            print(f"  {'codegen' if c['codegen'] else 'plain':8s} wall {c['wall']:.2f} s (RTF {c['rtf']:.1f}), "
                  f"IDAS {c['idas']:.2f} s, {c['n_res']} residuals x {c['t_res'] * 1e6:.1f} us + "
                  f"{c['n_jac']} Jacobians x {c['t_jac'] * 1e6:.1f} us = ideal {c['ideal']:.3f} s; "
                  f"ratio {c['ratio']:.1f}x; wall/IDAS {c['wall_over_idas']:.2f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"chain": rows, "callisto": cal}, fh, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
