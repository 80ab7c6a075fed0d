"""Shared runs of the single-EMA bench for the TVC tests (cached per session: several tests read one run)."""
from __future__ import annotations

import functools

import numpy as np

import vlvl as vl
from vlvl.tvc.assemblies import EmaTestBench
from vlvl.tvc.parameters import EmaBenchParameters

STEP = 0.010


@functools.lru_cache(maxsize=None)
def run(mpt="MptFunctional", motor="MotorL1", pde="PdeL1", t_end=0.3, forceFeedback=False, dt_out=2e-4,
        **overrides):
    """Simulate the 10 mm step on the bench with variants given by class name (module ``vlvl.tvc``)."""
    import vlvl.tvc as tvc
    data = EmaBenchParameters(**overrides)
    bench = EmaTestBench(mpt=getattr(tvc, mpt), motor=getattr(tvc, motor), pde=getattr(tvc, pde),
                         forceFeedback=forceFeedback, data=data)
    return vl.compile(bench).simulate(t_end=t_end, dt_out=dt_out, inputs={"x_ref": STEP})


def settling_time(t, x, target=STEP, band=0.01):
    """Last time the signal is outside ``target*(1 +- band)`` (0 if never)."""
    out = np.flatnonzero(np.abs(x - target) > band * abs(target))
    return float(t[out[-1]]) if out.size else 0.0


def overshoot(x, target=STEP):
    """Peak overshoot as a fraction of the step."""
    return float(np.max(x) - target) / target


def rise_time(t, x, level, target=STEP):
    """First time the signal reaches ``level*target``."""
    k = np.flatnonzero(x >= level * target)
    return float(t[k[0]]) if k.size else float("inf")


def uniform(t, y, dt):
    """Resample on a uniform grid (event rows repeat times)."""
    tt = np.arange(t[0], t[-1], dt)
    keep = np.concatenate([np.diff(t) > 0, [True]])
    return tt, np.interp(tt, t[keep], y[keep])


def decay_damping(t, y, period, t0=0.0):
    """Damping ratio of the oscillation riding on ``y`` (log decrement of its peaks).

    The smooth trend is removed with a moving average over one ``period``; the peaks of the residual
    after ``t0`` give ``delta = ln(A_k / A_{k+1})`` (mean over the first peaks),
    ``zeta = delta / sqrt(4 pi^2 + delta^2)``.
    """
    dt = period / 50.0
    tt, yy = uniform(t, y, dt)
    n = 50
    trend = np.convolve(yy, np.ones(n) / n, mode="same")
    res = (yy - trend)[n:-n]
    tt = tt[n:-n]
    k = tt > t0
    res, tt = res[k], tt[k]
    peaks = [i for i in range(1, len(res) - 1) if res[i] > res[i - 1] and res[i] >= res[i + 1] and res[i] > 0]
    amps = res[peaks]
    if len(amps) < 3:
        raise AssertionError(f"fewer than 3 oscillation peaks ({len(amps)}) to measure the damping")
    deltas = np.log(amps[:-1] / amps[1:])[:3]
    delta = float(np.mean(deltas))
    return delta / np.sqrt(4 * np.pi ** 2 + delta ** 2), amps
