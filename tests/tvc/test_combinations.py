"""Every valid (MPT, EM, PDE) combination runs the 10 mm bench step and settles within 1 %;
pairs of different interface families are refused at construction."""
import importlib

import numpy as np
import pytest

import vlvl as vl
from vlvl.core.errors import SlotError
from vlvl.tvc.assemblies import EmaDrive

from .bench import STEP, run, settling_time

MPTS = ["MptFunctional", "MptBasic", "MptAdvanced"]
PAIRS = [("MotorL1", "PdeL1"), ("MotorL1", "PdeL2"), ("MotorL2", "PdeL3"), ("MotorL2", "PdeL4"),
         ("MotorL3", "PdeL3"), ("MotorL3", "PdeL4")]
MODULE_OF = {"MotorL1": "motor", "MotorL2": "motor_pmsm", "MotorL3": "motor_pmsm", "PdeL1": "pde",
             "PdeL2": "pde", "PdeL3": "pde_foc", "PdeL4": "pde_foc"}


def require(name):
    """The variant class, or skip when its module is not on this branch yet."""
    mod = pytest.importorskip(f"vlvl.tvc.{MODULE_OF[name]}",
                              reason=f"{name} (vlvl/tvc/{MODULE_OF[name]}.py) is not available yet")
    if not hasattr(mod, name):
        pytest.skip(f"{name} is not in vlvl.tvc.{MODULE_OF[name]} yet")
    return getattr(mod, name)


#: PdeL4 switches at 10 kHz (about 24,700 events in the 0.3 s step, 100-200 s of wall each): the suite runs
#: the full step for one of its six combinations; all six are in docs/tvc.md (scripts/tvc_report.py), and
#: the first 3 ms of every one are compared with PdeL3 below.
FULL_PDE_L4 = {("MptFunctional", "MotorL2")}
COMBINATIONS = [(mpt, motor, pde) for mpt in MPTS for motor, pde in PAIRS
                if pde != "PdeL4" or (mpt, motor) in FULL_PDE_L4]


@pytest.mark.parametrize("mpt,motor,pde", COMBINATIONS, ids=lambda x: x)
def test_valid_combination_settles_within_one_percent(mpt, motor, pde):
    require(motor)
    require(pde)
    res = run(mpt=mpt, motor=motor, pde=pde, t_end=0.3)
    x = res["bus.x"]
    assert abs(res.final("bus.x") - STEP) < 0.01 * STEP
    assert settling_time(res.t, x) < 0.22                  # inside the 1 % band for the last 80 ms at least
    assert np.max(x) < 1.15 * STEP and np.min(x) > -0.01 * STEP
    # the actuator force holds the flex seal at the end: K theta / L = K x_load / L^2 (+- damping, friction)
    K, L = 15200.0 * 180 / np.pi, 1.35
    assert res.final("bus.F") == pytest.approx(K * res.final("bus.x_load") / L ** 2, rel=0.02)


@pytest.mark.parametrize("motor", ["MotorL2", "MotorL3"])
@pytest.mark.parametrize("mpt", MPTS)
def test_every_pde_l4_combination_integrates_and_follows_pde_l3(mpt, motor):
    """The first 3 ms of the step (about 230 switching events, through the inverter's first
    commutations) with every MPT and phase-family motor: PdeL4 runs and its stroke follows PdeL3's
    (the average of the PWM voltage is L3's ideal source)."""
    require(motor)
    l4 = run(mpt=mpt, motor=motor, pde="PdeL4", t_end=0.003, dt_out=2e-5)
    l3 = run(mpt=mpt, motor=motor, pde="PdeL3", t_end=0.003, dt_out=2e-5)
    assert l4.stats["events"] > 150                            # it switches (10 kHz, 6 per period)
    x4, x3 = l4.final("bus.x"), l3.final("bus.x")
    assert x3 > 1e-5                                           # moving: about 0.05 mm after 3 ms
    assert x4 == pytest.approx(x3, rel=0.05)


INVALID = [("MotorL1", "PdeL3"), ("MotorL1", "PdeL4"), ("MotorL2", "PdeL1"), ("MotorL2", "PdeL2"),
           ("MotorL3", "PdeL1"), ("MotorL3", "PdeL2")]


@pytest.mark.parametrize("motor,pde", INVALID, ids=lambda x: x)
def test_invalid_pair_is_refused_at_construction(motor, pde):
    M, P = require(motor), require(pde)
    with pytest.raises(SlotError) as err:
        EmaDrive(motor=M(), pde=P())
    msg = str(err.value)
    assert motor in msg and pde in msg and "Levels that fit" in msg


def test_refusal_with_a_phase_pde_stand_in():
    # independent of the other helpers' modules: a minimal phase-family PDE is refused with MotorL1
    from vlvl.tvc.interfaces import PdePhaseContract

    class PhasePdeStandIn(PdePhaseContract):
        partial = False

    with pytest.raises(SlotError, match=r"PhasePdeStandIn \(phase interface\) cannot drive motor MotorL1 "
                                        r"\(torque interface\).*PdeL1 or PdeL2"):
        EmaDrive(pde=PhasePdeStandIn())
