"""Monte-Carlo campaigns on Dask: one compiled model, many dispersed runs.

The compiled :class:`~vlvl.Model` is immutable and picklable; a campaign sends it to each Dask
worker once (``Client.scatter(..., broadcast=True)``) and every run is an independent task that
reads it. Scheduling, transport, retries of tasks whose worker died: Dask's. Each finished run is
written at once to ``out_dir/runs/run_<k>.json``; a campaign started again on the same folder skips
them (resume).
"""
from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.errors import VlvlError
from .dispersions import Correlated, DispersionError, parse
from .metrics import check_criteria, check_metric, evaluate, passes

KINDS = ("param", "start", "input", "scale")


class CampaignError(VlvlError):
    """A campaign is ill-defined (dispersion targets, output folder of another campaign, ...)."""


@dataclass
class Target:
    kind: str          # param | start | input | scale
    path: str


@dataclass
class RunSpec:
    """Everything a worker needs for one run, besides the model (small, picklable)."""

    t_end: float
    dt_out: float | None
    inputs: dict
    params: dict
    start: dict
    rtol: float
    atol: float
    seed: int
    dispersions: list            # [(tuple of Target, Dispersion)]
    metrics: dict
    criteria: dict
    trace_dir: str | None = None
    trace_names: list | None = None
    max_wall: float | None = None
    ic_horizon: float | None = None


def _classify(model, key: str) -> Target:
    for kind in KINDS:
        if key.startswith(kind + ":"):
            path = key[len(kind) + 1:]
            _check_target(model, kind, path, key)
            return Target(kind, path)
    params = model.parameters()
    if key in params or any(p.startswith(key + "[") for p in params):
        return Target("param", key)
    inputs = model.inputs()
    if key in inputs or any(n.startswith(key + "[") for n in inputs):
        return Target("input", key)
    _check_target(model, "start", key, key)
    return Target("start", key)


def _check_target(model, kind, path, key):
    if kind == "param":
        params = model.parameters()
        if not (path in params or any(p.startswith(path + "[") for p in params)):
            raise CampaignError(f"dispersion '{key}': '{path}' is not a tunable parameter of {model.name}")
    elif kind in ("input", "scale"):
        ins = model.inputs()
        if not (path in ins or any(n.startswith(path + "[") for n in ins)):
            raise CampaignError(f"dispersion '{key}': '{path}' is not an input of {model.name}; inputs: "
                                f"{', '.join(ins) or '(none)'}")
    else:
        from ..core.initialization import start_vector
        try:
            start_vector(model, {path: 0.0})
        except VlvlError:
            raise CampaignError(f"dispersion '{key}': '{path}' is neither a tunable parameter, an input nor a "
                                f"variable with a start value of {model.name}") from None


def _scaled(spec, factor):
    if callable(spec):
        return lambda t, f=spec: factor * np.asarray(f(t), dtype=float)
    if isinstance(spec, tuple) and len(spec) == 2:
        return (spec[0], factor * np.asarray(spec[1], dtype=float))
    return factor * np.asarray(spec, dtype=float)


def draw_sample(spec: RunSpec, k: int) -> dict:
    """The sample of run ``k``: target path -> value; depends on (seed, k) only."""
    rng = np.random.default_rng(np.random.SeedSequence([int(spec.seed), int(k)]))
    out = {}
    for targets, disp in spec.dispersions:
        val = disp.draw(rng)
        vals = np.atleast_1d(np.asarray(val, dtype=float)) if len(targets) > 1 else [val]
        for tgt, v in zip(targets, vals):
            out[f"{tgt.kind}:{tgt.path}"] = float(v)
    return out


def run_one(model, spec: RunSpec, k: int) -> dict:
    """Run ``k`` of a campaign (executed on a worker): sample, simulate, metrics; never raises for a
    failed simulation (the row records the status, reason, model time and component)."""
    t0 = time.perf_counter()
    sample = draw_sample(spec, k)
    params, start, inputs = dict(spec.params), dict(spec.start), dict(spec.inputs)
    for key, v in sample.items():
        kind, path = key.split(":", 1)
        if kind == "param":
            params[path] = v
        elif kind == "start":
            start[path] = v
        elif kind == "input":
            inputs[path] = v
        else:
            if path not in inputs:
                raise CampaignError(f"scale:{path}: the campaign has no base profile for input '{path}'")
            inputs[path] = _scaled(inputs[path], v)
    row = {"run": int(k), "status": "ok", "error": "", "fail_time": float("nan"), "fail_component": ""}
    row.update({key.split(":", 1)[1]: v for key, v in sample.items()})
    res = None
    try:
        res = model.simulate(t_end=spec.t_end, dt_out=spec.dt_out, inputs=inputs or None, params=params or None,
                             start=start or None, rtol=spec.rtol, atol=spec.atol,
                             ic_horizon=spec.ic_horizon)
    except VlvlError as exc:
        row.update(status="failed", error=str(exc).splitlines()[0][:500],
                   fail_time=float(getattr(exc, "time", None) if getattr(exc, "time", None) is not None
                                   else float("nan")),
                   fail_component=str(getattr(exc, "component", "") or ""))
        res = getattr(exc, "result", None)
    for name, mspec in spec.metrics.items():
        try:
            row[name] = evaluate(mspec, res) if row["status"] == "ok" else float("nan")
        except VlvlError as exc:
            row[name] = float("nan")
            row.update(status="failed", error=f"metric '{name}': {exc}"[:500])
        except Exception as exc:  # noqa: BLE001 - a user's metric callable failing is recorded, not fatal
            row[name] = float("nan")
            row.update(status="failed", error=f"metric '{name}': {type(exc).__name__}: {exc}"[:500])
    if spec.criteria:
        row["pass"] = bool(row["status"] == "ok" and passes(row, spec.criteria))
    if spec.trace_dir and res is not None:
        names = spec.trace_names or [n for n in res.names() if n.startswith("bus.") or ".bus." in n] or res.names()
        np.savez_compressed(Path(spec.trace_dir) / f"run_{k:06d}.npz", time=res.t,
                            **{n: res[n] for n in names if n in res})
    row["wall_time"] = time.perf_counter() - t0
    return row


class _Progress:
    def __init__(self, total, enabled):
        self.total, self.enabled, self.done, self.failed = total, enabled, 0, 0
        self.t0 = time.perf_counter()

    def update(self, row):
        self.done += 1
        self.failed += row["status"] != "ok"
        if self.enabled:
            el = time.perf_counter() - self.t0
            eta = el / self.done * (self.total - self.done)
            w = 30
            bar = "#" * int(w * self.done / max(self.total, 1))
            sys.stderr.write(f"\r  [{bar:<{w}}] {self.done}/{self.total} runs, {self.failed} failed, "
                             f"{el:.0f} s, eta {eta:.0f} s ")
            sys.stderr.flush()

    def close(self):
        if self.enabled and self.total:
            sys.stderr.write("\n")


class Campaign:
    """A Monte-Carlo campaign: ``runs`` dispersed simulations of one compiled model.

    Parameters
    ----------
    model : Model, Component, Scenario or str
        A compiled model, a component (compiled once here), a :class:`~vlvl.apps.scenarios.Scenario`
        or a scenario name (its model, inputs, span and default campaign definition are used).
    dispersions : dict
        Target -> law. Target: a dotted path, classified as tunable parameter, input (constant value)
        or start value, or written ``param:``/``start:``/``input:``/``scale:`` path (``scale:`` multiplies
        the base profile of an input). A tuple of paths with a :class:`~vlvl.campaign.Correlated` law
        is a correlated group. Law: a :class:`~vlvl.campaign.dispersions.Dispersion` or its text form
        ``normal(m, s)``, ``uniform(a, b)``, ``tnormal(m, s, a, b)``, ``choice(v1, ...)``.
    runs : int
        Number of runs. Run ``k`` draws from ``(seed, k)`` only.
    seed : int
    metrics : dict
        Column name -> ``"OP:NAME"`` or callable (see :mod:`vlvl.campaign.metrics`).
    criteria : dict
        Metric -> (op, value); gives the ``pass`` column and pass-rate confidence intervals.
    t_end, dt_out, inputs, params, start, rtol, atol
        As in :meth:`vlvl.Model.simulate` (a scenario supplies defaults).
    out_dir : path, optional
        Folder of the per-run rows (resume), the table, the summary and the plots.
    traces : bool or list of str
        Keep each run's trace (NPZ under ``out_dir/traces``): True for the output bus, or names.
    """

    def __init__(self, model, dispersions=None, runs: int = 100, seed: int = 0, *, metrics=None, criteria=None,
                 t_end=None, dt_out=None, inputs=None, params=None, start=None, rtol: float | None = None,
                 atol: float | None = None, out_dir=None, traces=False, codegen: bool = False):
        from ..apps.scenarios import Registry, Scenario
        from ..core import Component, Model, compile as compile_model
        scenario = None
        ic_horizon = None
        if isinstance(model, str):
            scenario = Registry().scenario(model)
        elif isinstance(model, Scenario):
            scenario = model
        base = dict(getattr(scenario, "campaign", None) or {}) if scenario is not None else {}
        if scenario is not None:
            self.model = compile_model(scenario.build(), codegen=codegen)
            t_end = scenario.t_end if t_end is None else t_end
            dt_out = scenario.dt_out if dt_out is None else dt_out
            inputs = {**scenario.inputs, **(inputs or {})}
            params = {**scenario.params, **(params or {})}
            rtol = scenario.rtol if rtol is None else rtol
            atol = scenario.atol if atol is None else atol
            ic_horizon = scenario.ic_horizon
        elif isinstance(model, Model):
            self.model = model
        elif isinstance(model, Component):
            self.model = compile_model(model, codegen=codegen)
        else:
            raise CampaignError(f"Campaign needs a Model, a Component, a Scenario or a scenario name, got "
                                f"{type(model).__name__}")
        self.name = scenario.name if scenario is not None else self.model.name
        rtol = 1e-6 if rtol is None else rtol
        atol = 1e-8 if atol is None else atol
        if not isinstance(runs, (int, np.integer)) or isinstance(runs, bool) or runs < 1:
            raise CampaignError(f"runs must be a positive integer, got {runs!r}")
        if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or seed < 0:
            raise CampaignError(f"seed must be a non-negative integer, got {seed!r}")
        self.runs, self.seed = int(runs), int(seed)
        disp = {**base.get("dispersions", {}), **(dispersions or {})}
        if not disp:
            raise CampaignError("a campaign needs at least one dispersion")
        self.dispersion_text = {(" & ".join(k) if isinstance(k, tuple) else k): str(v) for k, v in disp.items()}
        items = []
        for key, law in disp.items():
            law = parse(law)
            keys = key if isinstance(key, tuple) else (key,)
            if isinstance(law, Correlated) != (len(keys) > 1):
                raise DispersionError(f"dispersion {key!r}: a group of targets takes a Correlated law and a "
                                      f"Correlated law takes a tuple of targets")
            if isinstance(law, Correlated) and len(law.mean) != len(keys):
                raise DispersionError(f"dispersion {key!r}: {len(keys)} targets, {len(law.mean)} means")
            items.append((tuple(_classify(self.model, k) for k in keys), law))
        mets = {**base.get("metrics", {}), **(metrics or {})}
        for name, m in mets.items():
            check_metric(name, m)
        crit = check_criteria({**base.get("criteria", {}), **(criteria or {})}, mets)
        if t_end is None:
            raise CampaignError("t_end is required for a campaign on a model (a scenario gives its own)")
        self.out_dir = Path(out_dir) if out_dir is not None else None
        trace_dir = None
        if traces and self.out_dir is not None:
            trace_dir = str(self.out_dir / "traces")
        elif traces:
            raise CampaignError("traces need an out_dir")
        self.spec = RunSpec(t_end=float(t_end), dt_out=dt_out, inputs=dict(inputs or {}), params=dict(params or {}),
                            start=dict(start or {}), rtol=float(rtol), atol=float(atol), seed=self.seed,
                            dispersions=items, metrics=mets, criteria=crit, trace_dir=trace_dir,
                            trace_names=list(traces) if isinstance(traces, (list, tuple)) else None,
                            ic_horizon=ic_horizon)

    # ---------------------------------------------------------------- single runs
    def sample(self, k: int) -> dict:
        """The dispersed values of run ``k`` (target path -> value)."""
        return {key.split(":", 1)[1]: v for key, v in draw_sample(self.spec, k).items()}

    def run_one(self, k: int) -> dict:
        """Run ``k`` alone, in this process (reproduces a campaign's row)."""
        return run_one(self.model, self.spec, k)

    # ---------------------------------------------------------------- bookkeeping
    def _identity(self):
        return {"name": self.name, "model": self.model.name, "seed": self.seed,
                "dispersions": self.dispersion_text, "t_end": self.spec.t_end,
                "metrics": {k: v if isinstance(v, str) else f"<callable {getattr(v, '__name__', '?')}>"
                            for k, v in self.spec.metrics.items()}}

    def _prepare_out(self):
        if self.out_dir is None:
            return {}
        runs_dir = self.out_dir / "runs"
        try:
            runs_dir.mkdir(parents=True, exist_ok=True)
            if self.spec.trace_dir:
                Path(self.spec.trace_dir).mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CampaignError(f"cannot create the campaign folder '{self.out_dir}': {exc.strerror or exc}") from None
        ident_path = self.out_dir / "campaign.json"
        ident = self._identity()
        if ident_path.exists():
            old = json.loads(ident_path.read_text())
            if {k: old.get(k) for k in ("model", "seed", "dispersions", "t_end")} != \
                    {k: ident[k] for k in ("model", "seed", "dispersions", "t_end")}:
                raise CampaignError(f"'{self.out_dir}' holds another campaign (model, seed, dispersions or span "
                                    f"differ): choose another --out or remove it")
        ident_path.write_text(json.dumps(ident, indent=2))
        done = {}
        for f in runs_dir.glob("run_*.json"):
            try:
                row = json.loads(f.read_text())
            except (OSError, ValueError):
                continue       # a row cut by an interruption: the run is done again
            done[int(row["run"])] = row
        return done

    def _store(self, row):
        if self.out_dir is not None:
            path = self.out_dir / "runs" / f"run_{row['run']:06d}.json"
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(row, allow_nan=True))
            tmp.replace(path)

    # ---------------------------------------------------------------- execution
    def run(self, workers: int | None = None, scheduler: str | None = None, client=None, progress: bool = False,
            retries: int = 3):
        """Run the campaign; returns a :class:`~vlvl.campaign.CampaignResult`.

        ``workers=0`` runs in this process (no Dask). Otherwise Dask: an existing ``client``, a
        scheduler address (``tcp://host:8786``), or an embedded ``LocalCluster`` with ``workers``
        processes (default: the number of cores). Runs already in ``out_dir`` are not done again.
        """
        from .results import CampaignResult
        done = self._prepare_out()
        todo = [k for k in range(self.runs) if k not in done]
        rows = dict(done)
        bar = _Progress(len(todo), progress)
        t0 = time.perf_counter()
        info = {"workers": 0, "scheduler": None, "resumed": len(done)}
        if todo and workers == 0 and client is None and scheduler is None:
            for k in todo:
                row = run_one(self.model, self.spec, k)
                self._store(row)
                rows[k] = row
                bar.update(row)
        elif todo:
            own = None
            try:
                if client is None:
                    from dask.distributed import Client, LocalCluster
                    if scheduler:
                        try:
                            client = own = Client(scheduler, timeout=30)
                        except (OSError, TimeoutError) as exc:
                            raise CampaignError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from None
                    else:
                        import os
                        n = workers or os.cpu_count() or 1
                        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                               dashboard_address=None, silence_logs=40)
                        client = own = Client(cluster)
                info["workers"] = len(client.scheduler_info().get("workers", {}))
                info["scheduler"] = scheduler or client.scheduler.address
                rows.update(self._run_dask(client, todo, bar, retries))
            finally:
                if own is not None:
                    cluster = getattr(own, "cluster", None)
                    own.close()
                    if cluster is not None and not scheduler:
                        cluster.close()
        bar.close()
        info["wall_time"] = time.perf_counter() - t0
        ordered = [rows[k] for k in sorted(rows)]
        result = CampaignResult(self, ordered, info)
        if self.out_dir is not None:
            result.write(self.out_dir)
        return result

    def _run_dask(self, client, todo, bar, retries):
        from dask.distributed import as_completed
        model_f = client.scatter(self.model, broadcast=True, hash=False)
        spec_f = client.scatter(self.spec, broadcast=True, hash=False)
        futs = client.map(run_one, [model_f] * len(todo), [spec_f] * len(todo), todo, pure=False,
                          retries=retries, key=[f"vlvl-run-{self.seed}-{k}-{id(self)}" for k in todo])
        out = {}
        for fut in as_completed(futs):
            try:
                row = fut.result()
            except Exception as exc:  # noqa: BLE001 - a task that Dask gave up on is recorded, never fatal
                k = todo[futs.index(fut)]
                row = {"run": k, "status": "failed", "error": f"task lost: {type(exc).__name__}: {exc}"[:500],
                       "fail_time": float("nan"), "fail_component": "", "wall_time": float("nan")}
                row.update(self.sample(k))
                for name in self.spec.metrics:
                    row[name] = float("nan")
                if self.spec.criteria:
                    row["pass"] = False
            self._store(row)
            out[row["run"]] = row
            bar.update(row)
        return out
