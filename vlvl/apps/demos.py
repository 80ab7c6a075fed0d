"""Small demonstration models used by the built-in scenarios.

``BouncingMass`` shows a state event with ``reinit``; ``Oscillator`` is an
acausal assembly of translational components (fixed - spring + damper - mass).
"""
from __future__ import annotations

from ..core import Component, Parameter, Start, Variable
from ..mechanics.translational import Damper, Fixed, Mass, Spring


class BouncingMass(Component):
    """Point mass falling on a rigid ground, bouncing back with restitution ``e``.

    Parameters
    ----------
    e : 1
        Coefficient of restitution (ratio of velocities after/before impact).
    g : m/s2
        Gravitational acceleration.

    Variables
    ---------
    h : m
        Height above the ground, h(0) = 1 (fixed).
    v : m/s
        Vertical velocity, positive upwards, v(0) = 0 (fixed).
    """

    e = Parameter(0.8, min=0.0, max=1.0, description="Coefficient of restitution")
    g = Parameter(9.81, unit="m/s2", description="Gravitational acceleration")
    h = Variable(1.0, unit="m", fixed=True, description="Height above the ground")
    v = Variable(0.0, unit="m/s", fixed=True, description="Vertical velocity, positive upwards")

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -self.g)
        self.when(self.h < 0, self.reinit(self.v, -self.e * self.pre(self.v)), description="impact")


class Oscillator(Component):
    """Mass on a spring and a damper in parallel to a fixed point, released from ``s0`` at rest.

    Parameters (constructor; ``mass.m``, ``spring.c`` and ``damper.d`` stay tunable)
    ----------
    m : kg
        Mass. c : N/m spring constant. d : N.s/m damping constant. s0 : m release position.
    """

    def __init__(self, m: float = 1.0, c: float = 40.0, d: float = 0.5, s0: float = 0.1, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.spring = Spring(c=c)
        self.damper = Damper(d=d)
        self.mass = Mass(m=m, s=Start(s0, fixed=True), v=Start(0.0, fixed=True))
        self.connect(self.fixed.flange, self.spring.flange_a, self.damper.flange_a)
        self.connect(self.spring.flange_b, self.damper.flange_b, self.mass.flange_a)
