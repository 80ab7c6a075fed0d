"""Modelica.Mechanics.Rotational.Examples.Friction: drive train with a clutch and a brake.

torque (with support on fixed) drives inertia3 (J=1, phi0=0, w0=100 rad/s) with
tau = 200*sin(2*pi*(50/pi)*t) for t < 0.5 s and 0 afterwards (sine * step2). clutch (fn_max=160 N,
mu_pos=[0, 0.5], peak=1, cgeo=1, f_normalized=const 1) joins inertia3 to inertia2 (J=0.05, w0=90);
spring = SpringDamper (c=160, d=1) to brake (fn_max=1600 N, support on fixed, f_normalized = step
0 -> 1 at t = 0.5 s) and inertia1 (J=1, w0=90).
"""
import math

import vlvl as vl
from vlvl.mechanics.rotational import Brake, Clutch, Fixed, Inertia, SpringDamper, Torque


class Sine(vl.Component):
    """Local signal source ``y = amplitude*sin(2*pi*f*t)``."""

    amplitude = vl.Parameter(1.0)
    f = vl.Parameter(1.0, unit="Hz")
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.amplitude * vl.ca.sin(2 * math.pi * self.f * self.time))


class Step(vl.Component):
    """Local signal source ``y = offset + (height if t >= startTime else 0)`` (a time event)."""

    height = vl.Parameter(1.0)
    offset = vl.Parameter(0.0)
    startTime = vl.Parameter(0.0, unit="s")
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.offset + vl.ca.if_else(self.time >= self.startTime, self.height, 0.0))


class Constant(vl.Component):
    """Local signal source ``y = k``."""

    k = vl.Parameter(1.0)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k)


class Product(vl.Component):
    """``y = u1*u2``."""

    u1 = vl.RealInput()
    u2 = vl.RealInput()
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.u1 * self.u2)


class Friction(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.torque = Torque(use_support=True)
        self.inertia3 = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(100.0, fixed=True))
        self.clutch = Clutch(fn_max=160.0)
        self.inertia2 = Inertia(J=0.05, phi=vl.Start(0.0, fixed=True), w=vl.Start(90.0, fixed=True))
        self.spring = SpringDamper(c=160.0, d=1.0)
        self.inertia1 = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), w=vl.Start(90.0, fixed=True))
        self.brake = Brake(fn_max=1600.0, use_support=True)
        self.const = Constant(k=1.0)
        self.step = Step(startTime=0.5)
        self.step2 = Step(height=-1.0, offset=1.0, startTime=0.5)
        self.sine = Sine(amplitude=200.0, f=50 / math.pi)
        self.product = Product()
        self.fixed = Fixed()
        c = self.connect
        c(self.torque.flange, self.inertia3.flange_a)
        c(self.inertia3.flange_b, self.clutch.flange_a)
        c(self.clutch.flange_b, self.inertia2.flange_a)
        c(self.inertia2.flange_b, self.spring.flange_a)
        c(self.spring.flange_b, self.brake.flange_a)
        c(self.brake.flange_b, self.inertia1.flange_a)
        c(self.sine.y, self.product.u1)
        c(self.step2.y, self.product.u2)
        c(self.product.y, self.torque.tau)
        c(self.const.y, self.clutch.f_normalized)
        c(self.step.y, self.brake.f_normalized)
        c(self.torque.support, self.fixed.flange)
        c(self.brake.support, self.fixed.flange)


def build():
    return Friction()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
