"""The paper's EMA results (§8.2) reproduced on the bench, with numbers.

Fig. 28: finite nut-screw stiffness, screw and load positions differ and oscillate; force feedback
raises the damping. Fig. 29 / 33: richer friction -> less overshoot; backlash x0 = 0.1 mm -> a later
load response and chattering; basic vs advanced MPT. Fig. 31: PDE L1 differs from L2.
"""
import numpy as np
import pytest

from vlvl.tvc.assemblies import structural_mode_frequency
from vlvl.tvc.parameters import EmaBenchParameters

from .bench import STEP, decay_damping, overshoot, rise_time, run, uniform

FIG28 = dict(t_end=0.2, d_struct=0.0)          # paper: no structural damping in this figure only


def test_fig28_finite_nut_screw_stiffness_screw_and_load_differ_and_oscillate():
    rigid = run(mpt="MptFunctional", **FIG28)
    basic = run(mpt="MptBasic", **FIG28)
    xs, xl = basic["drive.ema.emaBody.mpt.x_s"], basic["bus.x_load"]
    # rigid transmission: the screw thread is the nut; compliant: thread and load differ dynamically
    assert np.max(np.abs(rigid["bus.x"] - rigid["drive.ema.emaBody.mpt.x"])) == 0.0
    assert np.max(np.abs(xs - xl)) > 0.03 * STEP
    period = 2 * np.pi / structural_mode_frequency(EmaBenchParameters())
    zeta, amps = decay_damping(basic.t, xs - xl, period)
    assert len(amps) >= 3 and zeta < 0.3            # a lightly damped structural oscillation


def test_fig28_force_feedback_raises_the_damping():
    period = 2 * np.pi / structural_mode_frequency(EmaBenchParameters())
    off = run(mpt="MptBasic", **FIG28)
    on = run(mpt="MptBasic", forceFeedback=True, **FIG28)
    z_off, _ = decay_damping(off.t, off["drive.ema.emaBody.mpt.x_s"] - off["bus.x_load"], period)
    z_on, _ = decay_damping(on.t, on["drive.ema.emaBody.mpt.x_s"] - on["bus.x_load"], period)
    assert z_on > 1.5 * z_off
    assert abs(on.final("bus.x") - STEP) < 0.02 * STEP          # the band-pass leaves the static response


def test_fig29_richer_friction_less_overshoot():
    no_friction = run(mpt="MptBasic", F_p=0.0)
    basic = run(mpt="MptBasic")
    advanced = run(mpt="MptAdvanced", t_end=0.25, x0=0.0)        # Stribeck/Coulomb, no backlash
    os0, os1, os2 = (overshoot(r["bus.x"]) for r in (no_friction, basic, advanced))
    assert os0 > os1 > os2 > 0.0


def test_fig29_backlash_delays_the_load_and_chatters():
    tight = run(mpt="MptAdvanced", t_end=0.25, x0=0.0)
    loose = run(mpt="MptAdvanced", t_end=0.25)                   # x0 = 0.1 mm
    t_tight = rise_time(tight.t, tight["bus.x_load"], 0.1)
    t_loose = rise_time(loose.t, loose["bus.x_load"], 0.1)
    assert t_loose > t_tight                                      # the load starts later
    # chattering: force content above ~500 Hz (residual of a 2 ms moving average)
    def hf_rms(res):
        _, F = uniform(res.t, res["bus.F"], 1e-4)
        hf = F - np.convolve(F, np.ones(21) / 21, mode="same")
        return float(np.sqrt(np.mean(hf[20:-20] ** 2)))
    assert hf_rms(loose) > 3.0 * hf_rms(tight)
    xr = loose["drive.ema.emaBody.mpt.x_r"]
    assert np.min(xr) < -1.0e-4                                   # the nut left the preload zone


def test_fig33_basic_vs_advanced_mpt():
    basic = run(mpt="MptBasic")
    advanced = run(mpt="MptAdvanced", t_end=0.25)
    t = np.linspace(0.0, 0.25, 501)
    diff = np.interp(t, basic.t, basic["bus.x"]) - np.interp(t, advanced.t, advanced["bus.x"])
    assert np.max(np.abs(diff)) > 1e-3 * STEP                     # the models differ ...
    assert np.max(np.abs(diff)) < 0.1 * STEP                      # ... but describe the same actuator
    assert np.any(advanced["drive.ema.emaBody.mpt.friction.mode"] == 0)    # advanced sticks


def test_fig31_pde_l1_differs_from_l2():
    l1 = run(mpt="MptBasic", pde="PdeL1")
    l2 = run(mpt="MptBasic", pde="PdeL2")
    t = np.linspace(0.0, 0.3, 601)
    x1, x2 = (np.interp(t, r.t, r["bus.x"]) for r in (l1, l2))
    assert np.max(np.abs(x1 - x2)) > 1e-3 * STEP
    # the torque loop lags: C_em trails C* with L2, equals it with L1
    assert np.max(np.abs(l1["bus.tau_em"] - l1["bus.tau_cmd"])) < 1e-9
    assert np.max(np.abs(l2["bus.tau_em"] - l2["bus.tau_cmd"])) > 1.0
