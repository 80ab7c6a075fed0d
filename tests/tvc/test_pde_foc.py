"""PDE levels 3 and 4 (paper §5.4.3-5.4.4): current loop, Fig. 31 (L3 ~ L4), Fig. 32 (i_sq with PWM ripple)."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

import vlvl as vl
from vlvl.tvc import MotorL2, PdeL3, PdeL4, check_family
from vlvl.tvc.motor_pmsm import TvcPmsmData

sys.path.insert(0, str(Path(__file__).parent))
from _drive_rigs import Drive  # noqa: E402

DATA = TvcPmsmData()
TAU = 10.0
I_REF = TAU / DATA.K_t
W_C = 2 * math.pi * 250.0
T_END = 3e-3          # 30 carrier periods at 10 kHz (~210 switching events)


@pytest.fixture(scope="module")
def l3():
    return vl.compile(Drive(MotorL2(), PdeL3(), tau=TAU)).simulate(t_end=T_END, dt_out=1e-5)


@pytest.fixture(scope="module")
def l4():
    return vl.compile(Drive(MotorL2(), PdeL4(), tau=TAU)).simulate(t_end=T_END, dt_out=1e-5)


def test_l3_current_loop_is_first_order_with_the_design_bandwidth(l3):
    # Kp = L w_c, Ki = Rs w_c cancel the stator pole; with the decoupling of Eqs. 15-16 the loop is
    # i_sq = i* (1 - exp(-w_c t)) exactly (isotropic machine, controller model = motor data)
    expect = I_REF * (1 - np.exp(-W_C * l3.t))
    assert np.max(np.abs(l3["pde.i_sq"] - expect)) < 1e-5 * I_REF
    assert np.max(np.abs(l3["pde.i_sd"])) < 1e-6 * I_REF


def test_fig31_l3_and_l4_almost_identical(l3, l4):
    # same motor and load: the rotor speeds differ by the PWM sampling delay and the ripple only
    w3, w4 = l3["motor.w_m"], np.interp(l3.t, l4.t, l4["motor.w_m"])
    rel = np.max(np.abs(w4 - w3)) / np.max(np.abs(w3))
    assert rel < 0.08
    # the torque (i_sq) follows the same first-order rise, delayed by at most ~1.5 carrier periods
    i3 = l3["pde.i_sq"]
    i4 = np.interp(l3.t, l4.t, l4["pde.i_sq"])
    late = l3.t > 1.5e-3
    assert np.max(np.abs(i4[late] - i3[late])) < 0.1 * I_REF


def test_fig32_l4_isq_tracks_its_setpoint_with_pwm_ripple(l4):
    late = l4.t > 2e-3            # after ~8 current loop time constants
    i_sq = l4["pde.i_sq"][late]
    mean_err = abs(np.mean(i_sq) - I_REF) / I_REF
    ripple = np.max(i_sq) - np.min(i_sq)
    # mean error: a few % (sampled reference, one-period delay); ripple: present, and bounded by
    # the current change 2/3 V_dc T_pwm / (2 L) that half a period of full phase voltage would give
    bound = 2 / 3 * 270.0 * 1e-4 / (2 * DATA.Lq)
    assert mean_err < 0.03
    assert 0.02 * bound < ripple < bound
    assert np.all(l4["pde.i_sq_ref"] == pytest.approx(I_REF))


def test_l4_switches_at_the_carrier_rate(l4):
    # SVPWM at 10 kHz: one sample per period and six leg transitions in a sector without overlap
    assert l4.stats["time_events"] >= 6 * 10e3 * T_END
    fire = l4["pde.inverter.fire_p[1]"]
    edges = np.count_nonzero(np.diff(fire) != 0)
    assert 2 * 10e3 * T_END - 4 <= edges <= 6 * 10e3 * T_END + 2


def test_phase_family_only():
    assert check_family(PdeL4, MotorL2) == "phase"
    motor_l1 = type("MotorL1", (), {"interface": "torque"})
    with pytest.raises(vl.VlvlError, match="PdeL4.*MotorL1"):
        check_family(PdeL4, motor_l1)
