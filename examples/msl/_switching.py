"""Comparison of switched (piecewise constant) reference signals: switching instants and levels.

A tube compare on a signal that jumps at every PWM edge only measures where the output rows fall
relative to the edges (a pulse shorter than an output interval, sampled by an output row, is
interpolated against a neighbour on the other level). MODELS.md asks instead to check such
signals "by their switching instants (the duplicate-time rows) and by their values at rows away
from events"; this module does exactly that:

* instants (pulses narrower than ``t_tol`` and events at the stop time dropped on both sides): every jump of the reference (a repeated time whose two rows differ by more than half
  the signal's range) must have a jump of the result of the same sign within ``t_tol``, and vice
  versa (no missing, no extra switching);
* levels: at every reference row farther than ``t_tol`` from any jump of either side, the value
  must lie in the 2e-3 tube (relative to the signal's scale, as in the tube compare).

The returned :class:`SignalComparison` passes iff both hold; ``max_deviation`` is the larger of
the worst level deviation and ``tol * (worst instant error / t_tol)``.
"""
from __future__ import annotations

import numpy as np

from vlvl.apps.validation import TOLERANCE, SignalComparison


def jumps(t, y, threshold, t_tol=0.0):
    """(times, signs) of the jumps of a recorded signal (rows that repeat a time, or a step
    larger than ``threshold`` between consecutive rows). A pulse narrower than ``t_tol`` (two
    opposite jumps within ``t_tol``, e.g. the zero-width pulse a tool writes when a duty cycle of
    1e-16 is compared with a carrier) carries no volt-seconds at this resolution and is dropped."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    dy = np.diff(y)
    k = np.flatnonzero(np.abs(dy) > threshold)
    te, sg = list(t[k + 1]), list(np.sign(dy[k]))
    out_t, out_s = [], []
    for ti, si in zip(te, sg):
        if out_t and si == -out_s[-1] and ti - out_t[-1] <= t_tol:
            out_t.pop()
            out_s.pop()
            continue
        out_t.append(ti)
        out_s.append(si)
    return np.array(out_t), np.array(out_s)


def piecewise_interp(t, y, tq):
    """Linear interpolation of a result with repeated times at events: between the right limit at
    the last row ``<= tq`` and the left limit at the first row ``> tq`` (never across a jump)."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    i = np.clip(np.searchsorted(t, tq, side="right") - 1, 0, len(t) - 2)
    t0, t1 = t[i], t[i + 1]
    w = np.where(t1 > t0, (tq - t0) / np.where(t1 > t0, t1 - t0, 1.0), 0.0)
    return y[i] + np.clip(w, 0.0, 1.0) * (y[i + 1] - y[i])


def compare_switched(t_res, y_res, t_ref, r, name, interval, tol=TOLERANCE, t_tol=None):
    """Instants-and-levels comparison of one switched signal (see the module docstring)."""
    scale = max(float(np.max(r) - np.min(r)), float(np.max(np.abs(r))))
    thr = 0.5 * (float(np.max(r) - np.min(r)))
    t_tol = 2e-3 * interval if t_tol is None else t_tol
    te_ref, s_ref = jumps(t_ref, r, thr, t_tol)
    te_res, s_res = jumps(t_res, y_res, thr, t_tol)
    # an event at the stop time (the reference's doubled last row) has no right side in a result
    t_stop = min(float(t_ref[-1]), float(t_res[-1])) - t_tol
    s_ref, te_ref = s_ref[te_ref < t_stop], te_ref[te_ref < t_stop]
    s_res, te_res = s_res[te_res < t_stop], te_res[te_res < t_stop]
    worst_dt = 0.0
    for te_a, s_a, te_b, s_b in ((te_ref, s_ref, te_res, s_res), (te_res, s_res, te_ref, s_ref)):
        for te, s in zip(te_a, s_a):
            same = te_b[s_b == s]
            dt = float(np.min(np.abs(same - te))) if same.size else np.inf
            worst_dt = max(worst_dt, dt)
    # levels away from the jumps
    all_jumps = np.concatenate([te_ref, te_res])
    keep = np.concatenate([np.diff(t_ref) > 1e-12, [True]])     # last row of (nearly) repeated times
    tk, rk = t_ref[keep], r[keep]
    if all_jumps.size:
        far = np.min(np.abs(tk[:, None] - np.sort(all_jumps)[None, :]), axis=1) > t_tol
    else:
        far = np.ones(tk.size, bool)
    far &= tk < t_stop
    dev = np.abs(piecewise_interp(t_res, y_res, tk[far]) - rk[far]) / scale if far.any() else np.zeros(1)
    level = float(np.max(dev)) if dev.size else 0.0
    rel_dt = tol * worst_dt / t_tol
    worst = max(level, rel_dt)
    t_worst = float(tk[far][int(np.argmax(dev))]) if far.any() and dev.size else 0.0
    return SignalComparison(name, worst, tol, bool(level <= tol and worst_dt <= t_tol), t_worst, scale)


def switching_summary(t_res, y_res, t_ref, r, t_tol):
    """Numbers for reports: (jumps in the reference, jumps in the result, worst instant error in s)."""
    thr = 0.5 * (float(np.max(r) - np.min(r)))
    te_ref, s_ref = jumps(t_ref, r, thr, t_tol)
    te_res, s_res = jumps(t_res, y_res, thr, t_tol)
    t_stop = min(float(t_ref[-1]), float(t_res[-1])) - t_tol      # as in compare_switched
    s_ref, te_ref = s_ref[te_ref < t_stop], te_ref[te_ref < t_stop]
    s_res, te_res = s_res[te_res < t_stop], te_res[te_res < t_stop]
    worst = 0.0
    for te, s in zip(te_ref, s_ref):
        same = te_res[s_res == s]
        worst = max(worst, float(np.min(np.abs(same - te))) if same.size else np.inf)
    return len(te_ref), len(te_res), worst
