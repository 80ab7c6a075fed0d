"""Modelica.Mechanics.Translational.Examples.ElastoGap: a mass between two spring-dampers vs. between two gaps.

mass1 (m=1, L=0, s0=2, v0=0) sits between springDamper1/2 (c=10, d=1.5, s_rel0=1), mass2 (same) between
elastoGap1/2 (c=10, d=1.5, s_rel0=1.5). The outer flanges are rod1/rod2 (L=2) on either side of a Fixed at
0, so at -2 m and +2 m. mass2 moves freely while -0.5 m < s < 0.5 m.
"""
import vlvl as vl
from vlvl.mechanics.translational import ElastoGap, Fixed, Mass, Rod, SpringDamper


class ElastoGapExample(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.rod1 = Rod(L=2.0)
        self.rod2 = Rod(L=2.0)
        self.springDamper1 = SpringDamper(c=10.0, d=1.5, s_rel0=1.0, s_rel=vl.Guess(1.0))
        self.springDamper2 = SpringDamper(c=10.0, d=1.5, s_rel0=1.0, s_rel=vl.Guess(1.0))
        self.mass1 = Mass(m=1.0, L=0.0, s=vl.Start(2.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.elastoGap1 = ElastoGap(c=10.0, d=1.5, s_rel0=1.5, s_rel=vl.Guess(1.5))
        self.elastoGap2 = ElastoGap(c=10.0, d=1.5, s_rel0=1.5, s_rel=vl.Guess(1.5))
        self.mass2 = Mass(m=1.0, L=0.0, s=vl.Start(2.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.connect(self.rod1.flange_b, self.fixed.flange)
        self.connect(self.fixed.flange, self.rod2.flange_a)
        self.connect(self.springDamper1.flange_a, self.rod1.flange_a)
        self.connect(self.springDamper2.flange_b, self.rod2.flange_b)
        self.connect(self.springDamper1.flange_b, self.mass1.flange_a)
        self.connect(self.mass1.flange_b, self.springDamper2.flange_a)
        self.connect(self.rod1.flange_a, self.elastoGap1.flange_a)
        self.connect(self.rod2.flange_b, self.elastoGap2.flange_b)
        self.connect(self.elastoGap1.flange_b, self.mass2.flange_a)
        self.connect(self.mass2.flange_b, self.elastoGap2.flange_a)


def build():
    return ElastoGapExample()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
