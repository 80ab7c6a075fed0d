"""Monte-Carlo campaigns: reproducible samples, Dask equals sequential, failures recorded, worker loss,
resume, a real scheduler in subprocesses, laws and bad definitions."""
import json
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import vlvl as vl
from vlvl.campaign import (Campaign, CampaignError, Correlated, DispersionError, MetricError, Normal,
                           TruncatedNormal, Uniform, parse, wilson)

from ..core.models import MassSpringDamper

DISP = {"spring.c": "normal(100, 10)", "mass.m": "uniform(1.5, 2.5)", "mass.s": "tnormal(0.1, 0.02, 0.05, 0.15)"}
METRICS = {"s_end": "final:mass.s", "vmax": "maxabs:mass.v"}


@pytest.fixture(scope="module")
def model():
    return vl.compile(MassSpringDamper())


@pytest.fixture(scope="module")
def client():
    from dask.distributed import Client, LocalCluster
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def _campaign(model, **kw):
    args = dict(runs=20, seed=3, metrics=METRICS, criteria={"vmax": ("<", 0.75)}, t_end=2.0, dt_out=0.01)
    args.update(kw)
    return Campaign(model, dict(DISP), **args)


def _table(res):
    cols = ["run", "status", "spring.c", "mass.m", "mass.s", "s_end", "vmax", "pass"]
    return [[r[c] for c in cols] for r in res.rows]


def test_samples_depend_on_seed_and_index_only(model):
    c = _campaign(model)
    s5 = c.sample(5)
    assert c.sample(5) == s5 and c.sample(6) != s5
    assert _campaign(model, runs=3).sample(5) == s5          # not on the number of runs
    assert _campaign(model, seed=4).sample(5) != s5
    assert 0.05 <= s5["mass.s"] <= 0.15


def test_dask_equals_sequential_and_physics(model, client):
    c = _campaign(model, rtol=1e-8)        # the closed form to 1e-6 (the campaign default is 1e-6)
    seq = c.run(workers=0)
    par = c.run(client=client)
    assert _table(seq) == _table(par)          # bit-identical samples and results
    assert par.info["workers"] == 2
    # physics of every run: the final position of the damped oscillator against its closed form
    for r in seq.rows:
        m, cc, s0 = r["mass.m"], r["spring.c"], r["mass.s"]
        wn, z = np.sqrt(cc / m), 1.0 / (2 * np.sqrt(cc * m))
        wd = wn * np.sqrt(1 - z * z)
        exact = s0 * np.exp(-z * wn * 2.0) * (np.cos(wd * 2.0) + z * wn / wd * np.sin(wd * 2.0))
        assert abs(r["s_end"] - exact) < 1e-6
        assert r["pass"] == (r["vmax"] < 0.75)
    s = seq.summary()
    k = sum(r["pass"] for r in seq.rows)
    assert s["pass_rate"]["value"] == k / 20
    lo, hi = s["pass_rate"]["ci95"]
    assert lo < k / 20 < hi


def test_failed_run_is_recorded_not_fatal(model, client):
    c = Campaign(model, {"spring.c": "choice(100, -5)"}, runs=8, seed=1, metrics=METRICS, t_end=1.0)
    res = c.run(client=client)
    failed = [r for r in res.rows if r["status"] == "failed"]
    ok = [r for r in res.rows if r["status"] == "ok"]
    assert failed and ok
    for r in failed:
        assert r["spring.c"] == -5 and "spring.c" in r["error"] and np.isnan(r["s_end"])
    assert res.summary()["failed"] == len(failed)


def _killer_metric(marker):
    def metric(res):
        if not os.path.exists(marker):
            Path(marker).write_text("killed")
            os._exit(1)            # the worker process dies in the middle of the campaign
        return float(res["mass.s"][-1])
    return metric


def test_worker_killed_mid_campaign_loses_no_run(model, client, tmp_path):
    marker = str(tmp_path / "killed")
    c = Campaign(model, dict(DISP), runs=12, seed=9, metrics={"s_end": _killer_metric(marker)}, t_end=1.0)
    res = c.run(client=client)
    assert Path(marker).exists()                          # a worker did die
    assert [r["run"] for r in res.rows] == list(range(12))
    assert all(r["status"] == "ok" for r in res.rows)
    ref = Campaign(model, dict(DISP), runs=12, seed=9, metrics={"s_end": "final:mass.s"}, t_end=1.0).run(workers=0)
    assert [r["s_end"] for r in res.rows] == [r["s_end"] for r in ref.rows]


def test_resume_skips_finished_runs(model, tmp_path):
    out = tmp_path / "camp"
    first = _campaign(model, runs=6, out_dir=out).run(workers=0)
    for k in (1, 4):
        (out / "runs" / f"run_{k:06d}.json").unlink()
    (out / "runs" / "run_000002.json").write_text('{"run": 2, "status": "o')   # cut by an interruption
    again = _campaign(model, runs=8, out_dir=out).run(workers=0)
    assert again.info["resumed"] == 3                        # runs 0, 3, 5 kept
    assert _table(again)[:6] == _table(first)
    assert len(again) == 8
    for name in ("campaign.parquet", "campaign.csv", "summary.json", "summary.md", "histograms.png", "scatter.png",
                 "map.png"):
        assert (out / name).stat().st_size > 0
    import pyarrow.parquet as pq
    table = pq.read_table(out / "campaign.parquet")
    assert table.num_rows == 8 and table.column("s_end").to_pylist() == [r["s_end"] for r in again.rows]
    with pytest.raises(CampaignError, match="another campaign"):
        _campaign(model, runs=8, seed=99, out_dir=out).run(workers=0)


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_real_scheduler_in_subprocesses(model):
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(Path(__file__).resolve().parents[2]),
                                                         os.environ.get("PYTHONPATH", "")]))
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    sched = subprocess.Popen(dask + ["--host", "127.0.0.1", "--port", str(port), "--no-dashboard"], env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    worker = subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", addr, "--nworkers", "2",
                               "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        from dask.distributed import Client
        deadline = time.time() + 120
        with Client(addr, timeout=60) as cl:
            while len(cl.scheduler_info()["workers"]) < 2 and time.time() < deadline:
                time.sleep(0.5)
            assert len(cl.scheduler_info()["workers"]) == 2
        c = _campaign(model, runs=10)
        remote = c.run(scheduler=addr)
        local = c.run(workers=0)
        assert _table(remote) == _table(local)
        assert remote.info["scheduler"] == addr and remote.info["workers"] == 2
    finally:
        for p in (worker, sched):
            p.terminate()
        for p in (worker, sched):
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()


def test_laws_and_their_text_form():
    rng = np.random.default_rng(0)
    x = np.array([TruncatedNormal(0.0, 1.0, -0.5, 2.0).draw(rng) for _ in range(4000)])
    assert x.min() >= -0.5 and x.max() <= 2.0
    from scipy.stats import truncnorm
    assert abs(x.mean() - truncnorm.mean(-0.5, 2.0)) < 0.03
    y = np.array([Normal(3.0, 2.0).draw(rng) for _ in range(4000)])
    assert abs(y.mean() - 3.0) < 0.1 and abs(y.std() - 2.0) < 0.1
    cov = [[1.0, 0.8], [0.8, 1.0]]
    z = np.array([Correlated((0.0, 0.0), tuple(map(tuple, cov))).draw(rng) for _ in range(4000)])
    assert abs(np.corrcoef(z.T)[0, 1] - 0.8) < 0.03
    assert parse("uniform(1, 2)") == Uniform(1.0, 2.0)
    assert parse("tnormal(0, 1, -1, 1)") == TruncatedNormal(0.0, 1.0, -1.0, 1.0)
    c = parse("correlated(237, 43; 23.7, 4.3; 1)")            # text form: means; stds; rho
    assert isinstance(c, Correlated)
    np.testing.assert_allclose(c.cov, [[23.7 ** 2, 23.7 * 4.3], [23.7 * 4.3, 4.3 ** 2]])
    w = np.array([c.draw(rng) for _ in range(2000)])
    np.testing.assert_allclose(w[:, 1] / w[:, 0], 43 / 237, rtol=1e-9)   # rho = 1: one common factor
    for bad in ("gauss(1, 2)", "normal(1)", "normal(1, -2)", "uniform(2, 1)", "normal(a, 1)", "choice()",
                "correlated(1, 2; 1; 0)", "correlated(1, 2; 1, 1)", "correlated(1, 2; 1, 1; 1.5)",
                "correlated(1, 2, 3; 1, 1, 1; -0.9)"):
        with pytest.raises(DispersionError):
            parse(bad)
    lo, hi = wilson(45, 50)
    assert 0.78 < lo < 0.79 and 0.95 < hi < 0.97      # Wilson interval of 45/50


def test_bad_definitions_name_the_problem(model):
    with pytest.raises(CampaignError, match="nosuch"):
        Campaign(model, {"nosuch.p": "normal(1, 1)"}, runs=2, t_end=1.0)
    with pytest.raises(CampaignError, match="runs"):
        Campaign(model, DISP, runs=0, t_end=1.0)
    with pytest.raises(MetricError, match="bogus"):
        Campaign(model, DISP, runs=2, t_end=1.0, metrics={"bogus": "median:mass.s"})
    with pytest.raises(MetricError, match="vmax"):
        Campaign(model, DISP, runs=2, t_end=1.0, criteria={"vmax": ("<", 1)})
    with pytest.raises(DispersionError, match="Correlated"):
        Campaign(model, {("spring.c", "mass.m"): "normal(1, 1)"}, runs=2, t_end=1.0)
    c = Campaign(model, {("spring.c", "mass.m"): Correlated((100.0, 2.0), ((4.0, 0.1), (0.1, 0.01)))}, runs=2,
                 t_end=0.5, metrics=METRICS)
    assert set(c.sample(0)) == {"spring.c", "mass.m"}
