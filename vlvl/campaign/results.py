"""The result of a campaign: the table of runs, summary statistics and plots."""
from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..core.errors import VlvlError
from .metrics import wilson

FIXED = ("run", "status", "error", "fail_time", "fail_component", "wall_time")


class CampaignResult:
    """Rows of a campaign (one per run, in run order) with summary, exports and plots.

    Attributes
    ----------
    rows : list of dict
        ``run``, ``status`` (ok / failed), ``error``, ``fail_time`` (model time, s), ``fail_component``,
        ``wall_time`` (s), one column per dispersed target, one per metric, ``pass`` with criteria.
    info : dict
        Workers, scheduler address, resumed runs, wall time of the campaign.
    """

    def __init__(self, campaign, rows, info):
        self.name = campaign.name
        self.seed = campaign.seed
        self.targets = [t.path for targets, _ in campaign.spec.dispersions for t in targets]
        self.metrics = list(campaign.spec.metrics)
        self.criteria = dict(campaign.spec.criteria)
        self.rows = list(rows)
        self.info = dict(info)

    @property
    def columns(self):
        cols = list(FIXED) + self.targets + self.metrics
        if self.criteria:
            cols.append("pass")
        return cols

    def column(self, name) -> np.ndarray:
        if name not in self.columns:
            raise VlvlError(f"'{name}' is not a column of this campaign; columns: {', '.join(self.columns)}")
        vals = [r.get(name) for r in self.rows]
        if name in ("status", "error", "fail_component"):
            return np.array(vals, dtype=object)
        return np.array([np.nan if v is None else float(v) for v in vals])

    @property
    def table(self):
        """The rows as a ``pyarrow.Table``."""
        import pyarrow as pa
        data = {}
        for c in self.columns:
            if c in ("status", "error", "fail_component"):
                data[c] = pa.array([str(r.get(c, "")) for r in self.rows])
            elif c == "run":
                data[c] = pa.array([int(r["run"]) for r in self.rows], pa.int64())
            elif c == "pass":
                data[c] = pa.array([bool(r.get("pass", False)) for r in self.rows])
            else:
                data[c] = pa.array(self.column(c), pa.float64())
        return pa.table(data)

    # ---------------------------------------------------------------- statistics
    def summary(self) -> dict:
        n = len(self.rows)
        ok = [r for r in self.rows if r["status"] == "ok"]
        out = {"campaign": self.name, "seed": self.seed, "runs": n, "ok": len(ok), "failed": n - len(ok),
               "failure_reasons": _count(r["error"].split(":")[0][:120] for r in self.rows if r["status"] != "ok"),
               "metrics": {}, **{k: v for k, v in self.info.items()}}
        lo, hi = wilson(len(ok), n)
        out["success_rate"] = {"value": len(ok) / n if n else float("nan"), "ci95": [lo, hi]}
        for m in self.metrics:
            y = self.column(m)
            y = y[np.isfinite(y)]
            if y.size:
                out["metrics"][m] = {"n": int(y.size), "mean": float(np.mean(y)),
                                     "std": float(np.std(y, ddof=1)) if y.size > 1 else 0.0,
                                     "min": float(np.min(y)), "p05": float(np.percentile(y, 5)),
                                     "p50": float(np.percentile(y, 50)), "p95": float(np.percentile(y, 95)),
                                     "max": float(np.max(y))}
        if self.criteria:
            k = int(sum(bool(r.get("pass")) for r in self.rows))
            lo, hi = wilson(k, n)
            out["pass_rate"] = {"value": k / n if n else float("nan"), "ci95": [lo, hi],
                                "criteria": {m: f"{op} {v:g}" for m, (op, v) in self.criteria.items()}}
        return out

    def influence(self, flag: str | None = None):
        """Dispersed targets ranked by |correlation| with ``flag`` (default: pass, else the first metric)."""
        if flag is None:
            flag = "pass" if self.criteria else None
            if flag is not None and np.nanstd(self.column(flag)) == 0 and self.metrics:
                flag = self.metrics[0]          # every run passed (or none): rank by the first metric
            elif flag is None and self.metrics:
                flag = self.metrics[0]
        if flag is None:
            return []
        self.influence_flag = flag
        y = self.column(flag)
        out = []
        for t in self.targets:
            x = self.column(t)
            m = np.isfinite(x) & np.isfinite(y)
            if m.sum() > 2 and np.std(x[m]) > 0 and np.std(y[m]) > 0:
                out.append((t, float(abs(np.corrcoef(x[m], y[m])[0, 1]))))
            else:
                out.append((t, 0.0))
        return sorted(out, key=lambda e: -e[1])

    # ---------------------------------------------------------------- exports
    def to_csv(self, path):
        path = Path(path)
        try:
            with open(path, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(self.columns)
                for r in self.rows:
                    w.writerow([_cell(r.get(c)) for c in self.columns])
        except OSError as exc:
            raise VlvlError(f"cannot write '{path}': {exc.strerror or exc}") from None
        return path

    def to_parquet(self, path):
        import pyarrow.parquet as pq
        path = Path(path)
        try:
            pq.write_table(self.table, path)
        except OSError as exc:
            raise VlvlError(f"cannot write '{path}': {exc}") from None
        return path

    def plots(self, out_dir) -> list[Path]:
        """Histograms of the metrics, a scatter of the first two metrics, and a pass/fail map over the two
        most influential dispersions (PNG files)."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        out_dir = Path(out_dir)
        files = []
        ok = np.array([r["status"] == "ok" for r in self.rows])
        if self.metrics:
            n = len(self.metrics)
            fig, axes = plt.subplots(1, n, figsize=(4 * n, 3.2), squeeze=False)
            for ax, m in zip(axes[0], self.metrics):
                y = self.column(m)
                y = y[np.isfinite(y)]
                ax.hist(y, bins=max(5, min(40, int(np.sqrt(max(len(y), 1))) * 2)))
                ax.set_title(m, fontsize=9)
                if m in self.criteria:
                    ax.axvline(self.criteria[m][1], color="r", ls="--", label=f"{self.criteria[m][0]} limit")
                    ax.legend(fontsize=7)
            fig.suptitle(f"{self.name}: {len(self.rows)} runs (seed {self.seed})", fontsize=10)
            fig.tight_layout()
            files.append(_save(fig, out_dir / "histograms.png"))
            plt.close(fig)
        if len(self.metrics) >= 2:
            a, b = self.metrics[:2]
            fig, ax = plt.subplots(figsize=(5.5, 4.5))
            colors = _pass_colors(self.rows, self.criteria)
            ax.scatter(self.column(a), self.column(b), c=colors, s=14)
            ax.set_xlabel(a)
            ax.set_ylabel(b)
            ax.set_title(f"{self.name}: dispersion of {a} and {b}", fontsize=9)
            ax.grid(True, alpha=0.3)
            fig.tight_layout()
            files.append(_save(fig, out_dir / "scatter.png"))
            plt.close(fig)
        ranked = self.influence()
        if len(ranked) >= 2:
            (ta, _), (tb, _) = ranked[:2]
            fig, ax = plt.subplots(figsize=(5.5, 4.5))
            colors = _pass_colors(self.rows, self.criteria)
            ax.scatter(self.column(ta), self.column(tb), c=colors, s=14)
            ax.scatter(self.column(ta)[~ok], self.column(tb)[~ok], marker="x", c="k", s=30, label="failed run")
            ax.set_xlabel(ta)
            ax.set_ylabel(tb)
            what = "pass (green) / no pass (red)" if self.criteria else "runs"
            ax.set_title(f"{what} over the two dispersions most correlated with "
                         f"{getattr(self, 'influence_flag', 'the outcome')}", fontsize=9)
            if (~ok).any():
                ax.legend(fontsize=7)
            ax.grid(True, alpha=0.3)
            fig.tight_layout()
            files.append(_save(fig, out_dir / "map.png"))
            plt.close(fig)
        return files

    def write(self, out_dir):
        """Table (Parquet and CSV), summary (JSON and Markdown) and plots into ``out_dir``."""
        out_dir = Path(out_dir)
        files = [self.to_parquet(out_dir / "campaign.parquet"), self.to_csv(out_dir / "campaign.csv")]
        summ = self.summary()
        (out_dir / "summary.json").write_text(json.dumps(summ, indent=2, allow_nan=True))
        (out_dir / "summary.md").write_text(_markdown(summ))
        files += [out_dir / "summary.json", out_dir / "summary.md"]
        files += self.plots(out_dir)
        return files

    def __len__(self):
        return len(self.rows)

    def __repr__(self):
        s = self.summary()
        return f"<CampaignResult {self.name}: {s['runs']} runs, {s['ok']} ok, {s['failed']} failed>"


def _count(items):
    out = {}
    for i in items:
        out[i] = out.get(i, 0) + 1
    return out


def _cell(v):
    if isinstance(v, float):
        return repr(v)
    return "" if v is None else v


def _save(fig, path):
    try:
        fig.savefig(path, dpi=100)
    except OSError as exc:
        raise VlvlError(f"cannot write '{path}': {exc.strerror or exc}") from None
    return path


def _pass_colors(rows, criteria):
    if not criteria:
        return ["tab:blue"] * len(rows)
    return ["tab:green" if r.get("pass") else "tab:red" for r in rows]


def _markdown(s):
    lines = [f"# Campaign {s['campaign']} (seed {s['seed']})", "",
             f"{s['runs']} runs: {s['ok']} ok, {s['failed']} failed "
             f"(success rate {s['success_rate']['value']:.3f}, 95 % CI {s['success_rate']['ci95'][0]:.3f} .. "
             f"{s['success_rate']['ci95'][1]:.3f}); wall time {s.get('wall_time', float('nan')):.1f} s on "
             f"{s.get('workers', 0)} worker(s).", ""]
    if "pass_rate" in s:
        pr = s["pass_rate"]
        lines += [f"Pass rate {pr['value']:.3f} (95 % CI {pr['ci95'][0]:.3f} .. {pr['ci95'][1]:.3f}); criteria: " +
                  ", ".join(f"{m} {c}" for m, c in pr["criteria"].items()), ""]
    if s["metrics"]:
        lines += ["| metric | n | mean | std | min | p05 | p50 | p95 | max |", "|---|---|---|---|---|---|---|---|---|"]
        for m, v in s["metrics"].items():
            lines.append(f"| {m} | {v['n']} | " + " | ".join(f"{v[k]:.6g}" for k in
                                                              ("mean", "std", "min", "p05", "p50", "p95", "max")) + " |")
    if s["failure_reasons"]:
        lines += ["", "Failures:"] + [f"- {n} x {r}" for r, n in s["failure_reasons"].items()]
    return "\n".join(lines) + "\n"


def _isnan(v):
    return isinstance(v, float) and math.isnan(v)
