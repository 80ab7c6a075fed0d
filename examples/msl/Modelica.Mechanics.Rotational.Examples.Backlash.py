"""Modelica.Mechanics.Rotational.Examples.Backlash: an inertia on a spring-damper vs. on an ElastoBacklash.

Each inertia J=5 kg.m2 starts at phi0=pi/2, w0=0 and is held by (1) springDamper c=20e3 N.m/rad, d=50
N.m.s/rad to fixed1; (2) elastoBacklash c=20e3, d=50, b=pi/4 (total backlash) to fixed2. The third
branch of the MSL model (ElastoBacklash2) is not in the reference CSV and is omitted.
"""
import math

import vlvl as vl
from vlvl.mechanics.rotational import ElastoBacklash, Fixed, Inertia, SpringDamper


class Backlash(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.fixed1 = Fixed()
        self.springDamper = SpringDamper(c=20e3, d=50.0)
        self.inertia1 = Inertia(J=5.0, w=vl.Start(0.0, fixed=True), phi=vl.Start(math.pi / 2, fixed=True))
        self.fixed2 = Fixed()
        self.elastoBacklash = ElastoBacklash(c=20e3, d=50.0, b=math.pi / 4)
        self.inertia2 = Inertia(J=5.0, w=vl.Start(0.0, fixed=True), phi=vl.Start(math.pi / 2, fixed=True))
        self.connect(self.springDamper.flange_b, self.inertia1.flange_a)
        self.connect(self.elastoBacklash.flange_b, self.inertia2.flange_a)
        self.connect(self.fixed1.flange, self.springDamper.flange_a)
        self.connect(self.fixed2.flange, self.elastoBacklash.flange_a)


def build():
    return Backlash()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
