"""Modelica.Mechanics.Translational.Examples.PreLoad: a valve spool held by one preloaded spring and four ElastoGaps.

spool Mass (m=0.150, L=0.19, s0=0.01475); springPlateA/B Mass (m=0.010, L=0.002, s0=-0.093 / -0.06925);
spring c=20e3 N/m, s_rel0=0.025; ElastoGaps c=1e6 N/m, d=250 N.s/m, inner s_rel0=0.001, outer 0.0015;
rods rod1/rod2 L=0.007, rod3/rod4 L=0.00575, housing L=0.0305; viscous "friction" Damper d=2500 between
housing and spool; Fixed fixedLe s0=-0.0955; force 150*sin(2*pi*0.01*t) N on the spool.
"""
import math

import vlvl as vl
from vlvl.mechanics.translational import Damper, ElastoGap, Fixed, Force, Mass, Rod, Spring


class SineSignal(vl.Component):
    """Local signal source ``y = amplitude*sin(2*pi*f*t)`` (MSL Blocks.Sources.Sine with offset 0, phase 0)."""

    amplitude = vl.Parameter(1.0)
    f = vl.Parameter(1.0, unit="Hz")
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.amplitude * vl.ca.sin(2 * math.pi * self.f * self.time))


class PreLoad(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.innerContactA = ElastoGap(c=1000e3, d=250.0, s_rel0=0.001)
        self.innerContactB = ElastoGap(c=1000e3, d=250.0, s_rel0=0.001)
        self.spool = Mass(L=0.19, m=0.150, s=vl.Start(0.01475, fixed=True), v=vl.Start(0.0, fixed=True))
        self.fixedLe = Fixed(s0=-0.0955)
        self.springPlateA = Mass(m=10e-3, L=0.002, s=vl.Start(-0.093, fixed=True), v=vl.Start(0.0, fixed=True))
        self.springPlateB = Mass(m=10e-3, L=0.002, s=vl.Start(-0.06925, fixed=True), v=vl.Start(0.0, fixed=True))
        self.spring = Spring(c=20e3, s_rel0=0.025)
        self.outerContactA = ElastoGap(c=1000e3, d=250.0, s_rel0=0.0015)
        self.outerContactB = ElastoGap(c=1000e3, d=250.0, s_rel0=0.0015)
        self.rod1 = Rod(L=0.007)
        self.friction = Damper(d=2500.0)
        self.force = Force()
        self.housing = Rod(L=0.0305)
        self.rod3 = Rod(L=0.00575)
        self.rod4 = Rod(L=0.00575)
        self.rod2 = Rod(L=0.007)
        self.sineForce = SineSignal(amplitude=150.0, f=0.01)
        c = self.connect
        c(self.outerContactA.flange_b, self.springPlateA.flange_a)
        c(self.springPlateA.flange_b, self.spring.flange_a)
        c(self.spring.flange_b, self.springPlateB.flange_a)
        c(self.springPlateB.flange_b, self.outerContactB.flange_a)
        c(self.outerContactB.flange_b, self.housing.flange_b)
        c(self.springPlateA.flange_b, self.rod1.flange_a)
        c(self.innerContactA.flange_a, self.rod3.flange_a)
        c(self.innerContactA.flange_b, self.rod1.flange_b)
        c(self.rod2.flange_a, self.innerContactB.flange_a)
        c(self.rod4.flange_b, self.innerContactB.flange_b)
        c(self.friction.flange_b, self.rod3.flange_a)
        c(self.rod3.flange_b, self.rod4.flange_a)
        c(self.rod2.flange_b, self.springPlateB.flange_a)
        c(self.spool.flange_a, self.rod4.flange_a)
        c(self.sineForce.y, self.force.f)
        c(self.force.flange, self.spool.flange_a)
        c(self.outerContactA.flange_a, self.fixedLe.flange)
        c(self.housing.flange_a, self.fixedLe.flange)
        c(self.friction.flange_a, self.fixedLe.flange)


# The contacts settle within ~1 ms. Zero crossings are checked every 5 ms instead of every output interval
# (50 ms): with 50 ms detection chunks of 0.8 s, one IDAS call integrates past a damping-limit switch of a
# contact with the relation held, where the contact is an undamped 1.4e4 rad/s oscillator, and runs out of
# steps (IDA_TOO_MUCH_WORK at t = 1.03 ms).
# Initialization currently fails in the core (stiff contacts c = 1e6 N/m on 10 g plates, see the report
# of the physical library issue); with a direct Newton on the square initial system all signals pass.
SIMULATE = {"detect_dt": 0.005}


def build():
    return PreLoad()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
