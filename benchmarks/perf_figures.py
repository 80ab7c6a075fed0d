"""Measure the figures of docs/performance.md for the vlvl tree on ``sys.path`` (prints JSON).

Self-contained: it uses only the public API (``vl.compile``, ``Model.simulate``, ``Result``)
and wraps ``Model.integrator`` to time the IDAS calls, so the same file measures the current
tree and a baseline tree exported from git (``scripts/performance_report.py --baseline REF``).

Figures (each a dict in the JSON output):

* ``callisto_plain`` / ``callisto_codegen``: steady ``simulate()`` of ``callisto-slosh`` (median
  of ``--repeat``), wall inside IDAS calls, real-time factor, solver counters;
  ``callisto_torn_plain`` / ``callisto_torn_codegen`` (``--only torn``): the same compiled with
  ``tearing=True``;
* ``table_vs_callable``: the thrust-like input of a mass-spring-damper as a 3,001-row linear
  table and as a callable (same signal), wall and events of each;
* ``events_sampled`` / ``events_pwm`` (``benchmarks/event_models.py``, when importable): events
  per wall second;
* ``cold_start`` (``--only cold``): compile + first simulate of ``callisto-slosh`` with codegen on
  a fresh cache directory (no compiled model, no library), and a warm-cache compile (the model
  cache, :mod:`vlvl.core.model_cache`, where the tree has it) + first simulate.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
import warnings

HERE = os.path.dirname(os.path.abspath(__file__))


class _TimedIntegrator:
    """Proxy of a CasADi integrator that accumulates the wall time of its calls."""

    total = 0.0

    def __init__(self, integ):
        self._integ = integ

    def __call__(self, *a, **kw):
        t0 = time.perf_counter()
        try:
            return self._integ(*a, **kw)
        finally:
            _TimedIntegrator.total += time.perf_counter() - t0

    def __getattr__(self, name):
        return getattr(self._integ, name)


def _instrument():
    from vlvl.core.model import Model
    if getattr(Model, "_perf_wrapped", False):
        return
    orig = Model.integrator

    def integrator(self, *a, **kw):
        return _TimedIntegrator(orig(self, *a, **kw))
    Model.integrator = integrator
    Model._perf_wrapped = True


def callisto(codegen, repeat, t_end=None, tearing=False):
    import vlvl as vl
    from vlvl.apps.scenarios import get_scenario
    sc = get_scenario("callisto-slosh")
    t_end = sc.t_end if t_end is None else t_end
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            model = vl.compile(sc.build(), codegen="wait" if codegen else False,
                               **({"tearing": True} if tearing else {}))
        except Exception:      # noqa: BLE001 - the baseline knows only codegen=True (blocking)
            model = vl.compile(sc.build(), codegen=bool(codegen))
        kw = dict(t_end=t_end, dt_out=sc.dt_out, inputs=sc.inputs, params=dict(sc.params) or None)
        model.simulate(**kw)
        walls, idas, res = [], [], None
        for _ in range(repeat):
            _TimedIntegrator.total = 0.0
            t0 = time.perf_counter()
            res = model.simulate(**kw)
            walls.append(time.perf_counter() - t0)
            # the simulator's own account where it keeps one (it calls IDAS through a function
            # buffer, past this proxy); the proxy's total in trees without it
            idas.append(res.stats.get("time_in_idas") or _TimedIntegrator.total)
    k = sorted(range(len(walls)), key=lambda i: walls[i])[len(walls) // 2]
    st = res.stats
    return {"wall": walls[k], "walls": walls, "idas": idas[k], "wall_over_idas": walls[k] / idas[k],
            "rtf": t_end / walls[k], "t_end": t_end, "rows": len(res.t), "events": len(res.events),
            "steps": st.get("steps"), "integrator_calls": st.get("integrator_calls"),
            "robust_calls": st.get("robust_calls"), "option_fallbacks": st.get("option_fallbacks"),
            "residual_evaluations": st.get("residual_evaluations"),
            "jacobian_evaluations": st.get("jacobian_evaluations")}


def table_vs_callable(repeat):
    import numpy as np
    import vlvl as vl
    from vlvl.mechanics.translational import Damper, Fixed, Force, Mass, Spring

    class Driven(vl.Component):
        u = vl.RealInput(unit="N")

        def __init__(self, **kw):
            super().__init__(**kw)
            self.fixed = Fixed()
            self.spring = Spring(c=400.0)
            self.damper = Damper(d=4.0)
            self.mass = Mass(m=1.0, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
            self.force = Force()
            self.connect(self.fixed.flange, self.spring.flange_a, self.damper.flange_a)
            self.connect(self.spring.flange_b, self.damper.flange_b, self.mass.flange_a, self.force.flange)
            self.connect(self.u, self.force.f)

    model = vl.compile(Driven(), codegen=False)
    name = model.inputs()[0]
    t_end = 10.0

    def thrust(t):
        return 40.0 * (1.0 + 0.2 * np.sin(0.7 * t) + 0.05 * np.sin(5.3 * t))

    tt = np.linspace(0.0, t_end, 3001)
    cases = {"table_3001": (tt, thrust(tt)), "table_12": (np.linspace(0, t_end, 12), thrust(np.linspace(0, t_end, 12))),
             "callable": thrust}
    out = {}
    for key, spec in cases.items():
        model.simulate(t_end=t_end, dt_out=0.01, inputs={name: spec})
        walls = []
        for _ in range(repeat):
            t0 = time.perf_counter()
            res = model.simulate(t_end=t_end, dt_out=0.01, inputs={name: spec})
            walls.append(time.perf_counter() - t0)
        out[key] = {"wall": statistics.median(walls), "events": len(res.events), "rows": len(res.t),
                    "final_s": float(res.final("mass.s"))}
    out["ratio_table_3001_over_callable"] = out["table_3001"]["wall"] / out["callable"]["wall"]
    return out


def events(repeat):
    sys.path.insert(0, HERE)
    try:
        import event_models as em
    except ImportError:
        return None
    out = {}
    for key, fac, t_end, dt in (("sampled", em.SampledLag, 1.0, 0.01), ("pwm", em.BuckLeg, 0.01, 1e-4)):
        r = em.events_per_second(fac, t_end, dt, repeat=repeat)
        r.pop("result")
        out[key] = r
    return out


def cold_start():
    import vlvl as vl
    from vlvl.apps.scenarios import get_scenario
    from vlvl.core import codegen as cg
    sc = get_scenario("callisto-slosh")
    kw = dict(t_end=sc.t_end, dt_out=sc.dt_out, inputs=sc.inputs, params=dict(sc.params) or None)
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["VLVL_CACHE_DIR"] = tmp
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t0 = time.perf_counter()
            model = vl.compile(sc.build(), codegen=True)
            out["compile"] = time.perf_counter() - t0
            model.simulate(**kw)
            out["compile_and_first_simulate"] = time.perf_counter() - t0
            if hasattr(model, "refresh_codegen"):
                model.refresh_codegen(wait=True)
            out["library_ready"] = time.perf_counter() - t0          # gcc started at the end of the run
            out["cc_seconds"] = cg.stats()["compile_seconds"]
            t1 = time.perf_counter()
            model.simulate(**kw)
            out["second_simulate"] = time.perf_counter() - t1
            t0 = time.perf_counter()
            model2 = vl.compile(sc.build(), codegen=True)
            t_c = time.perf_counter() - t0
            model2.simulate(**kw)
            out["warm_compile"] = t_c
            out["warm_compile_and_first_simulate"] = time.perf_counter() - t0
            dae = [v for k, v in model2._integrators.items() if isinstance(k, tuple) and k and k[0] == "dae"]
            out["warm_external"] = bool(dae) and dae[0].class_name() == "External"
            timings = model2.compile_timings() if hasattr(model2, "compile_timings") else {}
            out["warm_model_cache_hit"] = bool(timings.get("cache_hit", False))
        del os.environ["VLVL_CACHE_DIR"]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", default="callisto,table,events",
                    help="comma list: callisto (plain and codegen), callisto_plain, torn (callisto with "
                         "tearing, plain and codegen), table, events, cold")
    ap.add_argument("--callisto-t-end", type=float, default=None)
    args = ap.parse_args(argv)
    _instrument()
    import vlvl
    want = set(args.only.split(","))
    fig = {"vlvl_file": vlvl.__file__}
    from vlvl.core import codegen as cg
    if "callisto" in want or "callisto_plain" in want:
        fig["callisto_plain"] = callisto(False, args.repeat, args.callisto_t_end)
        if "callisto" in want and cg.compiler_available():
            fig["callisto_codegen"] = callisto(True, args.repeat, args.callisto_t_end)
    if "torn" in want:
        fig["callisto_torn_plain"] = callisto(False, args.repeat, args.callisto_t_end, tearing=True)
        if cg.compiler_available():
            fig["callisto_torn_codegen"] = callisto(True, args.repeat, args.callisto_t_end, tearing=True)
    if "table" in want:
        fig["table_vs_callable"] = table_vs_callable(args.repeat)
    if "events" in want:
        fig["events"] = events(max(1, args.repeat - 1))
    if "cold" in want and cg.compiler_available():
        fig["cold_start"] = cold_start()
    print("FIGURES " + json.dumps(fig))
    return 0


if __name__ == "__main__":
    sys.exit(main())
