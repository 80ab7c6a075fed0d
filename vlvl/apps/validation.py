"""Comparison of vlvl results with the Modelica Association's reference results.

The references live in ``tests/data/refdata/msl/<ModelName>/`` (vendored copy of the shared refdata) (CSV with a quoted header,
``comparisonSignals.txt``, ``creation.txt``). A signal passes when every reference sample lies in
a tube around the vlvl result:

* value direction: ``|y(t_k) - r_k| <= tol * scale + floor``, with ``scale`` the larger of the
  signal's range and its largest magnitude (so signals crossing zero are scaled by their range)
  and ``floor`` one tenth of the reference tool's integration tolerance: a reference cannot resolve
  values below its own tolerance (a physically zero rate that Dymola reports as 2e-8 noise);
* time direction: within two reference intervals of an event instant of the reference (rows that
  repeat a time), the best match within that window counts, as in CSV-compare's tube mode.

Rows that repeat a time (left and right limits at events) are dropped before interpolating.
"""
from __future__ import annotations

import csv
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

TOLERANCE = 2e-3


def refdata_root() -> Path:
    """Folder of the vendored reference data: ``<repo>/tests/data/refdata`` (see ``scripts/sync_refdata.py``)."""
    return Path(__file__).resolve().parents[2] / "tests" / "data" / "refdata"


def reference_root() -> Path:
    """Folder of the MSL references: ``$VLVL_REFDATA`` or the vendored ``<repo>/tests/data/refdata/msl``."""
    env = os.environ.get("VLVL_REFDATA")
    if env:
        return Path(env)
    return refdata_root() / "msl"


@dataclass
class Reference:
    """One reference model: time, signals, experiment settings."""

    model: str
    t: np.ndarray
    signals: dict
    compared: list
    start_time: float
    stop_time: float
    interval: float
    tolerance: float


def load_reference(model: str, root: Path | None = None) -> Reference:
    """Read ``<root>/<model>/``: the CSV, the compared signal names and the experiment settings."""
    folder = Path(root or reference_root()) / model
    if not folder.is_dir():
        raise FileNotFoundError(f"no reference folder {folder}")
    csv_file = next(folder.glob("*.csv"))
    with open(csv_file, newline="") as fh:
        reader = csv.reader(fh)
        header = [h.strip() for h in next(reader)]
        rows = np.array([[float(x) for x in row] for row in reader if row], dtype=float)
    data = {h: rows[:, k] for k, h in enumerate(header)}
    tname = "time" if "time" in data else "Time"
    compared = [ln.strip() for ln in (folder / "comparisonSignals.txt").read_text().splitlines()
                if ln.strip() and ln.strip().lower() != "time"]
    text = (folder / "creation.txt").read_text()

    def setting(key, default):
        m = re.search(rf"^{key}=([-+0-9.eE]+)", text, flags=re.M)
        return float(m.group(1)) if m else default

    t = data.pop(tname)
    return Reference(model, t, data, compared, setting("StartTime", float(t[0])),
                     setting("StopTime", float(t[-1])), setting("Interval", float(np.median(np.diff(t)))),
                     setting("Tolerance", 1e-6))


@dataclass
class SignalComparison:
    """Outcome for one signal: worst deviation relative to the tube half-width."""

    name: str
    max_deviation: float     # max |y - r| / scale
    tolerance: float
    passed: bool
    t_worst: float
    scale: float


def _unique_right(t, y):
    """Keep the last of repeated time samples (right limits at events)."""
    keep = np.concatenate([np.diff(t) > 0, [True]])
    return t[keep], y[keep]


def compare_signal(t_res, y_res, t_ref, r, name, tol=TOLERANCE, floor=1e-12) -> SignalComparison:
    t_res, y_res = _unique_right(np.asarray(t_res, float), np.asarray(y_res, float))
    dup = np.concatenate([np.diff(t_ref) <= 0, [False]])
    events = t_ref[dup]
    keep = ~(dup | np.concatenate([[False], dup[:-1]]))
    tk, rk = t_ref[keep], r[keep]
    scale = max(float(np.max(r) - np.min(r)), float(np.max(np.abs(r))), 0.0)
    y = np.interp(tk, t_res, y_res)
    dev = np.abs(y - rk)
    if events.size:
        h = float(np.median(np.diff(tk))) if tk.size > 1 else 0.0
        near = np.min(np.abs(tk[:, None] - events[None, :]), axis=1) <= 2.5 * h
        for k in np.flatnonzero(near):
            window = np.linspace(tk[k] - 2 * h, tk[k] + 2 * h, 9)
            dev[k] = min(dev[k], float(np.min(np.abs(np.interp(window, t_res, y_res) - rk[k]))))
    rel = dev / (scale + floor / tol)         # pass iff rel <= tol (absolute floor included)
    worst = int(np.argmax(rel)) if rel.size else 0
    ok = bool(np.all(rel <= tol))
    return SignalComparison(name, float(rel[worst]) if rel.size else 0.0, tol, ok,
                            float(tk[worst]) if tk.size else 0.0, scale)


def compare(result, reference: Reference, tol=TOLERANCE, rename=None) -> list[SignalComparison]:
    """Compare every compared signal of ``reference`` with ``result`` (a vlvl Result).

    ``rename`` maps a reference signal name to the name recorded in ``result`` where they differ.
    """
    out = []
    for name in reference.compared:
        ours = (rename or {}).get(name, name)
        out.append(compare_signal(result.t, result[ours], reference.t, reference.signals[name], name, tol,
                                  floor=max(0.1 * reference.tolerance, 1e-12)))
    return out


def markdown_table(rows: list[tuple[str, SignalComparison]]) -> str:
    """Rows (model, comparison) as a Markdown table."""
    lines = ["| model | signal | max deviation (rel. to scale) | tolerance | result |",
             "|---|---|---|---|---|"]
    for model, c in rows:
        lines.append(f"| {model} | `{c.name}` | {c.max_deviation:.2e} | {c.tolerance:g} | "
                     f"{'pass' if c.passed else '**FAIL**'} |")
    return "\n".join(lines)
