"""Test rigs shared by the PMSM and FOC tests: one PDE driving one PMSM level on a load inertia."""
import math

import casadi as ca

import vlvl as vl
from vlvl.mechanics.rotational import Flange, Inertia
from vlvl.tvc.interfaces import connect_pde_motor

J_LOAD = 0.02     # kg.m2, load inertia on the rotor (rotor Jr = 2.75e-3 inside the motor)


class TorqueCommand(vl.Component):
    """C*(t): ``amplitude`` from t = 0 (step) or ``amplitude*cos(2 pi f t)`` (f > 0)."""
    amplitude = vl.Parameter(10.0, unit="N.m")
    f = vl.Parameter(0.0, unit="Hz")
    y = vl.RealOutput(unit="N.m")

    def equations(self):
        self.eq(self.y, self.amplitude * ca.cos(2 * math.pi * self.f * self.time))


class ConstantSpeed(vl.Component):
    """Flange driven at a constant speed ``w`` (phi = w t)."""
    flange = vl.Port(Flange)
    w = vl.Parameter(100.0, unit="rad/s")

    def equations(self):
        self.eq(self.flange.phi, self.w * self.time)


class Drive(vl.Component):
    """PDE -> motor -> load inertia (or a constant speed drive if ``speed`` is given)."""

    def __init__(self, motor, pde, tau=10.0, f=0.0, speed=None, **kw):
        super().__init__(**kw)
        self.motor = motor
        self.pde = pde
        self.cmd = TorqueCommand(amplitude=tau, f=f)
        if speed is None:
            self.load = Inertia(J=J_LOAD)
            self.connect(self.motor.flange, self.load.flange_a)
        else:
            self.drive = ConstantSpeed(w=speed)
            self.connect(self.motor.flange, self.drive.flange)
        self.connect(self.cmd.y, self.pde.tau_ref)
        connect_pde_motor(self, self.pde, self.motor)
