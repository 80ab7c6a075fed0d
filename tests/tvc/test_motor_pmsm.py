"""EM level 2 and 3 (paper §5.3.2-5.3.3): Eq. 19 torque, Eqs. 20-23 losses, Fig. 30, reversals."""
import sys
from pathlib import Path

import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical.machines import to_space_phasor
from vlvl.tvc import MotorL2, MotorL3
from vlvl.tvc.motor_pmsm import TvcPmsmData
from vlvl.tvc.pde_foc import PdeL3

sys.path.insert(0, str(Path(__file__).parent))
from _drive_rigs import J_LOAD, Drive  # noqa: E402

DATA = TvcPmsmData()
TAU = 10.0


def test_data_set_gives_the_em_l1_torque_constant():
    assert DATA.psi_pm == pytest.approx(0.25, rel=1e-12)
    assert DATA.K_t == pytest.approx(1.5, rel=1e-12)          # 3/2 p psi_pm, the K_t of MotorL1
    assert DATA.Ld == pytest.approx(1e-3) and DATA.Lq == pytest.approx(1e-3)


@pytest.fixture(scope="module")
def step_runs():
    out = {}
    for name, motor in (("L2", MotorL2()), ("L3", MotorL3())):
        out[name] = vl.compile(Drive(motor, PdeL3(), tau=TAU)).simulate(t_end=0.05, dt_out=2.5e-4)
    return out


def test_eq19_torque_is_three_halves_p_psi_isq(step_runs):
    res = step_runs["L2"]
    i_q = res["motor.i_q"]
    assert np.allclose(res["motor.tau_em"], 1.5 * DATA.p * DATA.psi_pm * i_q, rtol=1e-9, atol=1e-9)
    # FOC: i_sd held at 0, i_sq at C*/K_t once the current loop has settled (5 time constants)
    late = res.t > 30 / (2 * np.pi * 250.0)     # the current loop has settled (30 time constants)
    assert np.max(np.abs(res["motor.smpm.idq_sr[1]"][late])) < 1e-6 * TAU / DATA.K_t
    assert np.allclose(i_q[late], TAU / DATA.K_t, rtol=1e-6)


def test_fig30_em_l2_l3_slower_than_l1_small_difference_l2_l3(step_runs):
    # EM L1 (torque straight onto the rotor): w = C* t / J exactly
    j = DATA.Jr + J_LOAD
    t = step_runs["L2"].t
    w1 = TAU * t / j
    w2, w3 = step_runs["L2"]["motor.w_m"], step_runs["L3"]["motor.w_m"]
    k = -1
    assert w2[k] < w1[k] and w3[k] < w2[k]
    # L2 lags L1 by the current loop time constant 1/w_c (first-order loop, pole-zero cancellation)
    lag = (w1[k] - w2[k]) / (TAU / j)
    assert lag == pytest.approx(1 / (2 * np.pi * 250.0), rel=0.02)
    # the losses of L3 slow it down a little more: below 5 % at 50 ms
    rel = (w2[k] - w3[k]) / w2[k]
    assert 1e-4 < rel < 0.05


def test_eqs20_to_23_losses_match_the_closed_forms():
    w = 100.0
    res = vl.compile(Drive(MotorL3(initType="none"), PdeL3(), tau=TAU, speed=w)).simulate(t_end=0.01, dt_out=1e-4)
    k = -1
    d = DATA
    i_s = np.array([res[f"motor.smpm.is[{n}]"][k] for n in (1, 2, 3)])
    irms2 = np.sum(i_s ** 2) / 3
    # Eqs. 20-21 friction, MSL stray load, Eq. 23 permanent magnet (loss power = -tau*w)
    assert res["motor.smpm.lossPowerFriction"][k] == pytest.approx(
        d.friction_PRef * (w / d.friction_wRef) ** (d.friction_power_w + 1), rel=1e-9)
    assert res["motor.smpm.lossPowerStrayLoad"][k] == pytest.approx(
        d.strayLoad_PRef * irms2 / d.strayLoad_IRef ** 2 * (w / d.strayLoad_wRef) ** (d.strayLoad_power_w + 1),
        rel=1e-9)
    assert res["motor.smpm.lossPowerPermanentMagnet"][k] == pytest.approx(
        d.pm_PRef * (d.pm_c + (1 - d.pm_c) * (irms2 / d.pm_IRef ** 2) ** (d.pm_power_I / 2))
        * (w / d.pm_wRef) ** (d.pm_power_w + 1), rel=1e-9)
    # Eq. 22 core losses P = PRef (V/VRef)^2, V the RMS inner voltage (phase voltage minus Rs drop)
    v_s = np.array([res[f"motor.smpm.vs[{n}]"][k] for n in (1, 2, 3)])
    v_sp, _ = to_space_phasor(v_s - d.Rs * i_s, 3)
    v_rms = np.linalg.norm(np.asarray(v_sp, float).ravel()) / np.sqrt(2)
    assert res["motor.smpm.lossPowerStatorCore"][k] == pytest.approx(d.statorCore_PRef * (v_rms / d.statorCore_VRef) ** 2,
                                                                     rel=1e-9)
    # the losses brake: less shaft torque than electromagnetic torque at the same current
    assert res["motor.smpm.tauShaft"][k] < res["motor.tau_em"][k]


def test_l3_integrates_through_speed_reversals_and_zero_current_at_default_tolerances():
    # C* = 10 cos(2 pi 20 t): speed and currents cross zero several times; default tolerances
    res = vl.compile(Drive(MotorL3(), PdeL3(), tau=TAU, f=20.0)).simulate(t_end=0.1, dt_out=2.5e-4)
    w = res["motor.w_m"]
    i_q = res["motor.i_q"]
    assert res.t[-1] == pytest.approx(0.1)
    assert np.count_nonzero(np.diff(np.sign(w[np.abs(w) > 1e-6]))) >= 3
    assert np.count_nonzero(np.diff(np.sign(i_q[np.abs(i_q) > 1e-6]))) >= 3
    assert res["motor.smpm.lossPowerFriction"].min() >= -1e-12


def test_bad_data_set_is_refused_with_the_path():
    with pytest.raises(vl.VlvlError, match="data"):
        MotorL2(data={"Rs": 1.0})
    with pytest.raises(vl.VlvlError, match="initType"):
        MotorL3(initType="spinning")
