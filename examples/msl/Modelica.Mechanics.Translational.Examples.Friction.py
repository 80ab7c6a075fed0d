"""Modelica.Mechanics.Translational.Examples.Friction: Stribeck friction, hard stops and table friction.

1) stop1 = MassWithStopAndFriction (L=1, m=1, smax=25, smin=-25, F_prop=1, F_Coulomb=5, F_Stribeck=10,
   fexp=2, s0=0, v0=0) driven by force = sineForce (amplitude 25 N, f=0.25 Hz).
2) mass (m=1, L=1, s0=0, v0=0) on supportFriction, whose table is the same Stribeck curve sampled at
   50 points on 0..12 m/s (MSL GenerateStribeckFrictionTable), driven by force2 = the same sine.
3) stop2 = MassWithStopAndFriction (L=1, m=1, smax=0.9, smin=-0.9, F_Coulomb=3, F_Stribeck=5, F_prop=1,
   fexp=2, s0=0, v0=-5 m/s) on spring (c=500 N/m, s_rel0=1) to fixed2 (s0=-1.75).
"""
import math

import numpy as np

import vlvl as vl
from vlvl.mechanics.translational import (Fixed, Force, Mass, MassWithStopAndFriction, Spring,
                                          SupportFriction)


class SineSignal(vl.Component):
    """Local signal source ``y = amplitude*sin(2*pi*f*t)`` (MSL Blocks.Sources.Sine with offset 0, phase 0)."""

    amplitude = vl.Parameter(1.0)
    f = vl.Parameter(1.0, unit="Hz")
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.amplitude * vl.ca.sin(2 * math.pi * self.f * self.time))


def stribeck_table(F_prop, F_Coulomb, F_Stribeck, fexp, v_max, n_table):
    """Rows [v, F_Coulomb + F_prop*v + F_Stribeck*exp(-fexp*v)] for v = 0 .. v_max in n_table points."""
    v = v_max * np.arange(n_table) / (n_table - 1)
    return np.column_stack([v, F_Coulomb + F_prop * v + F_Stribeck * np.exp(-fexp * v)])


class Friction(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.stop1 = MassWithStopAndFriction(L=1.0, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True),
                                             smax=25.0, smin=-25.0, m=1.0, F_prop=1.0, F_Coulomb=5.0,
                                             F_Stribeck=10.0, fexp=2.0)
        self.force = Force()
        self.sineForce = SineSignal(amplitude=25.0, f=0.25)
        self.stop2 = MassWithStopAndFriction(L=1.0, smax=0.9, smin=-0.9, F_Coulomb=3.0, F_Stribeck=5.0,
                                             s=vl.Start(0.0, fixed=True), m=1.0, F_prop=1.0, fexp=2.0,
                                             v=vl.Start(-5.0, fixed=True))
        self.spring = Spring(s_rel0=1.0, c=500.0)
        self.fixed2 = Fixed(s0=-1.75)
        self.force2 = Force()
        self.mass = Mass(m=1.0, L=1.0, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.supportFriction = SupportFriction(f_pos=stribeck_table(1.0, 5.0, 10.0, 2.0, 12.0, 50))
        self.connect(self.spring.flange_b, self.stop2.flange_a)
        self.connect(self.sineForce.y, self.force.f, self.force2.f)
        self.connect(self.spring.flange_a, self.fixed2.flange)
        self.connect(self.force.flange, self.stop1.flange_a)
        self.connect(self.force2.flange, self.mass.flange_a)
        self.connect(self.mass.flange_b, self.supportFriction.flange_a)


def build():
    return Friction()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
