"""Small models with closed-form solutions, shared by the core tests."""
import numpy as np

import vlvl as vl
from vlvl.mechanics.translational import Damper, Fixed, Mass, Spring


class MassSpringDamper(vl.Component):
    """Mass on a spring and damper to ground, released from s0."""

    def __init__(self, m=2.0, c=100.0, d=1.0, s0=0.1, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.spring = Spring(c=c)
        self.damper = Damper(d=d)
        self.mass = Mass(m=m, s=vl.Start(s0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.connect(self.fixed.flange, self.spring.flange_a, self.damper.flange_a)
        self.connect(self.spring.flange_b, self.damper.flange_b, self.mass.flange_a)


def msd_solution(t, m=2.0, c=100.0, d=1.0, s0=0.1):
    wn = np.sqrt(c / m)
    z = d / (2 * np.sqrt(c * m))
    wd = wn * np.sqrt(1 - z * z)
    return s0 * np.exp(-z * wn * t) * (np.cos(wd * t) + z * wn / wd * np.sin(wd * t))


class BouncingMass(vl.Component):
    """Point mass falling on the ground with coefficient of restitution e."""

    e = vl.Parameter(0.8, min=0.0, max=1.0, description="Coefficient of restitution")
    g = vl.Parameter(9.81, unit="m/s2", description="Gravity")
    h = vl.Variable(1.0, unit="m", fixed=True, description="Height")
    v = vl.Variable(0.0, unit="m/s", fixed=True, description="Vertical velocity")

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -self.g)
        self.when(self.h < 0, self.reinit(self.v, -self.e * self.pre(self.v)), description="impact")


def bounce_times(n, h0=1.0, e=0.8, g=9.81):
    t = [np.sqrt(2 * h0 / g)]
    v = g * t[0]
    for _ in range(n - 1):
        v *= e
        t.append(t[-1] + 2 * v / g)
    return np.array(t)


class CartesianPendulum(vl.Component):
    """Index-3 pendulum in Cartesian coordinates with a Lagrange multiplier."""

    m = vl.Parameter(1.0, unit="kg")
    L = vl.Parameter(1.0, unit="m")
    g = vl.Parameter(9.81, unit="m/s2")
    x = vl.Variable(np.sin(1.0), unit="m", fixed=True)
    y = vl.Variable(-np.cos(1.0), unit="m")
    vx = vl.Variable(0.0, unit="m/s", fixed=True)
    vy = vl.Variable(0.0, unit="m/s")
    lam = vl.Variable(0.0, unit="N/m", description="Constraint force per unit length")

    def equations(self):
        self.eq(self.der(self.x), self.vx)
        self.eq(self.der(self.y), self.vy)
        self.eq(self.m * self.der(self.vx), -self.lam * self.x)
        self.eq(self.m * self.der(self.vy), -self.lam * self.y - self.m * self.g)
        self.eq(self.x ** 2 + self.y ** 2, self.L ** 2)
