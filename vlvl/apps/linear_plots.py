"""Plots of a :class:`~vlvl.core.linear_system.LinearSystem`: Bode diagram of one channel and the pole map."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.errors import VlvlError


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    path = Path(path)
    try:
        fig.savefig(path, dpi=110)
    except OSError as exc:
        raise VlvlError(f"cannot write '{path}': {exc.strerror or exc}") from None
    return path


def bode_plot(lin, path, inp=0, out=0, omega=None):
    """Magnitude (dB) and phase (deg) of the channel ``inp`` -> ``out`` over ``omega`` (rad/s); PNG."""
    plt = _pyplot()
    if omega is None:
        mags = np.abs(lin.poles())
        mags = mags[mags > 1e-6]
        lo = max(1e-3, (mags.min() if mags.size else 1.0) / 30)
        hi = (mags.max() if mags.size else 1.0) * 30
        omega = np.logspace(np.log10(lo), np.log10(hi), 800)
        # resolve lightly damped poles and zeros (slosh pairs): dense points around each
        try:
            zs = lin.zeros(inp, out)
        except Exception:  # noqa: BLE001 - zeros are only for the grid
            zs = np.zeros(0)
        for r in np.concatenate([lin.poles(), zs]):
            if r.imag > 1e-9:
                wn = abs(r)
                zeta = max(-r.real / wn, 1e-6)
                width = max(20 * zeta, 0.02)
                omega = np.union1d(omega, wn * np.linspace(1 - width, 1 + width, 201))
    H = lin.frequency_response(omega, inp, out)
    i, o = lin._io(inp, out)
    fig, (a1, a2) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    a1.semilogx(omega, 20 * np.log10(np.maximum(np.abs(H), 1e-300)))
    a1.set_ylabel("magnitude [dB]")
    a1.grid(True, which="both", alpha=0.3)
    a1.set_title(f"{lin.model_name}: {lin.input_names[i]} -> {lin.output_names[o]} (t = {lin.t:g} s)")
    a2.semilogx(omega, np.degrees(np.unwrap(np.angle(H))))
    a2.set_ylabel("phase [deg]")
    a2.set_xlabel("angular frequency [rad/s]")
    a2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    out_path = _save(fig, path)
    plt.close(fig)
    return out_path


def pole_map(lin, path, inp=None, out=None):
    """Poles (x) and, for one channel, transmission zeros (o) in the complex plane; PNG."""
    plt = _pyplot()
    p = lin.poles()
    fig, ax = plt.subplots(figsize=(7, 6))
    ax.plot(p.real, p.imag, "x", ms=9, label="poles")
    if inp is not None and out is not None:
        z = lin.zeros(inp, out)
        ax.plot(z.real, z.imag, "o", mfc="none", ms=9, label="zeros")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("real [1/s]")
    ax.set_ylabel("imaginary [rad/s]")
    ax.set_title(f"{lin.model_name}: poles at t = {lin.t:g} s")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    out_path = _save(fig, path)
    plt.close(fig)
    return out_path
