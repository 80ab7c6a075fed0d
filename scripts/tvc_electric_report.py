"""Generate the "Electrical levels" section of docs/tvc.md from runs (EM L2/L3, PDE L3/L4, MSL converters).

Usage: ``PYTHONPATH=. python scripts/tvc_electric_report.py [--no-msl]`` from the repository root.
The section between the markers ``<!-- tvc-electric:begin -->`` and ``<!-- tvc-electric:end -->``
at the end of ``docs/tvc.md`` is replaced (appended if absent); every number in it comes from the
runs below. Wall times depend on the machine load; the events per wall second are the measure of
the event machinery cost.
"""
from __future__ import annotations

import math
import sys
import time
from dataclasses import fields
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "examples" / "msl"))
sys.path.insert(0, str(ROOT / "tests" / "tvc"))

import vlvl as vl  # noqa: E402
from vlvl.electrical.machines import SM_PermanentMagnetData  # noqa: E402
from vlvl.tvc import MotorL2, MotorL3, PdeL3, PdeL4  # noqa: E402
from vlvl.tvc.motor_pmsm import TvcPmsmData  # noqa: E402

from _drive_rigs import J_LOAD, Drive  # noqa: E402

BEGIN, END = "<!-- tvc-electric:begin -->", "<!-- tvc-electric:end -->"
TAU = 10.0


def timed(model, **kw):
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    return res, time.perf_counter() - t0


def data_table():
    d, base = TvcPmsmData(), SM_PermanentMagnetData()
    rows = ["| field | TVC default | MSL record default |", "|---|---|---|"]
    for f in fields(TvcPmsmData):
        a, b = getattr(d, f.name), getattr(base, f.name)
        if a != b:
            rows.append(f"| `{f.name}` | {a:.6g} | {b:.6g} |")
    rows.append(f"| derived `psi_pm` | {d.psi_pm:.6g} Wb | {base.psi_pm:.6g} Wb |")
    rows.append(f"| derived `K_t = 3/2 p psi_pm` | {d.K_t:.6g} N.m/A | {1.5 * base.p * base.psi_pm:.6g} N.m/A |")
    return "\n".join(rows)


def motor_section():
    d = TvcPmsmData()
    runs = {}
    for name, motor in (("L2", MotorL2()), ("L3", MotorL3())):
        m = vl.compile(Drive(motor, PdeL3(), tau=TAU))
        runs[name], _ = timed(m, t_end=0.05, dt_out=2.5e-4)
    j = d.Jr + J_LOAD
    w1 = TAU * 0.05 / j
    w2, w3 = runs["L2"]["motor.w_m"][-1], runs["L3"]["motor.w_m"][-1]
    lag = (w1 - w2) / (TAU / j)
    lines = [
        f"Torque step C* = {TAU:g} N.m through PDE L3 on a load inertia {J_LOAD:g} kg.m2 (rotor {d.Jr:g}), 50 ms "
        "(`tests/tvc/test_motor_pmsm.py`, Fig. 30 at motor level):",
        "",
        "| level | speed at 50 ms [rad/s] | vs EM L1 |",
        "|---|---|---|",
        f"| EM L1 (C* on the inertia, exact) | {w1:.5f} | 0 |",
        f"| EM L2 (PMSM, FOC current loop) | {w2:.5f} | {100 * (w2 - w1) / w1:+.3f} % |",
        f"| EM L3 (L2 + losses) | {w3:.5f} | {100 * (w3 - w1) / w1:+.3f} % |",
        "",
        f"EM L2 lags EM L1 by {1e3 * lag:.4f} ms, the current loop time constant 1/w_c = "
        f"{1e3 / (2 * math.pi * 250):.4f} ms; EM L3 is {100 * (w2 - w3) / w2:.3f} % slower than EM L2 "
        "(friction, core, stray load and PM losses), the paper's 'small difference'.",
    ]
    return "\n".join(lines)


def pde_section():
    i_ref = TAU / TvcPmsmData().K_t
    m3 = vl.compile(Drive(MotorL2(), PdeL3(), tau=TAU))
    r3, wall3 = timed(m3, t_end=3e-3, dt_out=1e-5)
    m4 = vl.compile(Drive(MotorL2(), PdeL4(), tau=TAU))
    r4, wall4 = timed(m4, t_end=3e-3, dt_out=1e-5)
    w3, w4 = r3["motor.w_m"], np.interp(r3.t, r4.t, r4["motor.w_m"])
    rel_w = np.max(np.abs(w4 - w3)) / np.max(np.abs(w3))
    late = r4.t > 2e-3
    i_sq = r4["pde.i_sq"][late]
    ev = r4.stats["events"]
    lines = [
        f"Torque step C* = {TAU:g} N.m (i_sq* = {i_ref:.4f} A), EM L2 on the load inertia, 3 ms; PDE L4: SVPWM "
        "10 kHz on 270 V, two-level inverter with freewheeling diodes (`tests/tvc/test_pde_foc.py`):",
        "",
        "| quantity | value |",
        "|---|---|",
        f"| Fig. 31: max speed difference L4 vs L3 (relative to the L3 peak) | {100 * rel_w:.3f} % |",
        f"| Fig. 32: mean i_sq over 2-3 ms vs setpoint | {100 * (np.mean(i_sq) - i_ref) / i_ref:+.3f} % |",
        f"| Fig. 32: i_sq ripple peak-to-peak over 2-3 ms | {np.max(i_sq) - np.min(i_sq):.4f} A |",
        f"| PDE L4 events in 3 ms (time / state) | {ev} ({r4.stats['time_events']} / {r4.stats['state_events']}) |",
        f"| PDE L4 wall time, 3 ms | {wall4:.2f} s (PDE L3: {wall3:.2f} s) |",
        f"| **PDE L4 events per wall second** | **{ev / wall4:.1f}** |",
        f"| PDE L4 real-time factor | {3e-3 / wall4:.2e} |",
    ]
    return "\n".join(lines)


def msl_section():
    import _runner
    from _switching import switching_summary
    out = ["| model | signal | max deviation | result |", "|---|---|---|---|"]
    notes = []
    for path in _runner.example_files():
        if "PowerConverters" not in path.name:
            continue
        comps, res, tm = _runner.run(path)
        ref = _runner.load_reference(path.stem, _runner.reference_folder(path))
        ref = _runner.truncate_reference(ref, float(res.t[-1]))
        short = path.stem.split(".")[-1]
        for c in comps:
            out.append(f"| {short} | `{c.name}` | {c.max_deviation:.2e} | {'pass' if c.passed else '**FAIL**'} |")
        mod = _runner.load_example(path)
        for name in getattr(mod, "SWITCHED", ()):
            n_ref, n_res, worst = switching_summary(res.t, res[name], ref.t, ref.signals[name], 2e-3 * ref.interval)
            notes.append(f"- {short} `{name}`: {n_ref} switchings in the reference, {n_res} in vlvl, worst instant "
                         f"difference {worst:.2e} s")
        ev = res.stats["events"]
        notes.append(f"- {short}: span 0-{res.t[-1]:g} s, {ev} events, simulate {tm['simulate']:.1f} s wall, "
                     f"{ev / tm['simulate']:.1f} events per wall second")
    return "\n".join(out + [""] + notes)


def main():
    parts = [
        BEGIN,
        "",
        "## Electrical levels",
        "",
        "*Generated by `scripts/tvc_electric_report.py`; owned by the tvc-electric work "
        "(EM L2/L3 in `vlvl/tvc/motor_pmsm.py`, PDE L3/L4 in `vlvl/tvc/pde_foc.py`, converters in "
        "`vlvl/electrical/powerconverters/`).*",
        "",
        "### PMSM data set (assumed: the motor electrical data are not public)",
        "",
        "`TvcPmsmData` is one record-like `SM_PermanentMagnetData` shared by the motor and its FOC. Sized from the "
        "public bench figures (rotor inertia 2.75e-3 kg.m2, 10 mm lead direct drive, 48 kN, 0.22 m/s); "
        "K_t equals the 1.5 N.m/A of EM L1. Fields that differ from the MSL record:",
        "",
        data_table(),
        "",
        "### EM L2 / L3 (Fig. 30)",
        "",
        motor_section(),
        "",
        "### PDE L3 / L4 (Figs. 31, 32)",
        "",
        pde_section(),
        "",
    ]
    if "--no-msl" not in sys.argv:
        parts += ["### MSL power converter references (2e-3 tube; switched signals by instants and levels)", "",
                  msl_section(), ""]
    parts += [END, ""]
    text = "\n".join(parts)
    doc = ROOT / "docs" / "tvc.md"
    old = doc.read_text() if doc.exists() else ""
    if BEGIN in old and END in old:
        new = old[:old.index(BEGIN)] + text + old[old.index(END) + len(END) + 1:]
    else:
        new = (old.rstrip() + "\n\n" if old.strip() else "") + text
    doc.write_text(new)
    print(text)


if __name__ == "__main__":
    main()
