"""PDE L1/L2 (Eq. 24 step response vs the analytic second-order values) and the level 1 motor."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.mechanics import rotational as rot
from vlvl.tvc import MotorL1, PdeL1, PdeL2


@pytest.mark.parametrize("level", [1, 2])
@pytest.mark.parametrize("xi", [0.3, 0.7])
def test_pde_step_response_eq24(level, xi):
    w_i = 2 * math.pi * 100.0
    pde = PdeL1() if level == 1 else PdeL2(w_i=w_i, xi_i=xi)
    res = vl.compile(pde).simulate(t_end=0.03, dt_out=1e-5, inputs={"tau_ref": 10.0})
    y = res["tau"]
    if level == 1:
        assert np.max(np.abs(y - 10.0)) < 1e-12          # pass-through, no dynamics
        return
    wd = w_i * math.sqrt(1 - xi ** 2)
    # analytic step response of w^2/(s^2 + 2 xi w s + w^2)
    exact = 10.0 * (1 - np.exp(-xi * w_i * res.t) * (np.cos(wd * res.t) + xi / math.sqrt(1 - xi ** 2) * np.sin(wd * res.t)))
    assert np.max(np.abs(y - exact)) < 1e-5
    k = int(np.argmax(y))
    assert (y[k] - 10.0) / 10.0 == pytest.approx(math.exp(-math.pi * xi / math.sqrt(1 - xi ** 2)), rel=1e-4)
    assert res.t[k] == pytest.approx(math.pi / wd, abs=2e-5)        # peak time: damped natural frequency
    assert y[0] == 0.0                                                 # starts from rest (InitialState)


class MotorOnInertia(vl.Component):
    tau_ref = vl.RealInput(unit="N.m")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.pde = PdeL1()
        self.motor = MotorL1(J=2.75e-3, K_t=1.5)
        self.load = rot.Inertia(J=0.01)
        self.connect(self.tau_ref, self.pde.tau_ref)
        self.connect(self.pde.tau, self.motor.tau_ref)
        self.connect(self.motor.flange, self.load.flange_a)


def test_motor_l1_applies_the_torque_to_the_rotor_inertia():
    res = vl.compile(MotorOnInertia()).simulate(t_end=0.1, dt_out=1e-3, inputs={"tau_ref": 2.0})
    alpha = 2.0 / (2.75e-3 + 0.01)
    assert np.max(np.abs(res["motor.w"] - alpha * res.t)) < 1e-9
    assert np.max(np.abs(res["motor.tau_em"] - 2.0)) < 1e-12
    assert np.max(np.abs(res["motor.i_q"] - 2.0 / 1.5)) < 1e-12
    assert res.at("motor.phi", 0.0) == 0.0 and res.at("motor.w", 0.0) == 0.0      # initType "rest"
