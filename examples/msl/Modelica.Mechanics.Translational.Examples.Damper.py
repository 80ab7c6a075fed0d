"""Modelica.Mechanics.Translational.Examples.Damper: three masses against fixed walls through dampers.

(1) Damper d=25; (2) Damper d=25 in parallel with Spring c=1, s_rel0=1; (3) SpringDamper c=1, d=25,
s_rel0=1. Each mass m=1, L=1, s0=3, v0=10; each wall Fixed s0=4.5.
"""
import vlvl as vl
from vlvl.mechanics.translational import Damper, Fixed, Mass, Spring, SpringDamper


class DamperExample(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)

        def mass():
            return Mass(m=1.0, L=1.0, s=vl.Start(3.0, fixed=True), v=vl.Start(10.0, fixed=True))
        self.mass1, self.mass2, self.mass3 = mass(), mass(), mass()
        self.damper1 = Damper(d=25.0)
        self.damper2 = Damper(d=25.0)
        self.spring2 = Spring(c=1.0, s_rel0=1.0)
        self.springDamper3 = SpringDamper(c=1.0, d=25.0, s_rel0=1.0)
        self.fixed1, self.fixed2, self.fixed3 = Fixed(s0=4.5), Fixed(s0=4.5), Fixed(s0=4.5)
        self.connect(self.mass1.flange_b, self.damper1.flange_a)
        self.connect(self.damper1.flange_b, self.fixed1.flange)
        self.connect(self.mass2.flange_b, self.damper2.flange_a, self.spring2.flange_a)
        self.connect(self.damper2.flange_b, self.spring2.flange_b, self.fixed2.flange)
        self.connect(self.mass3.flange_b, self.springDamper3.flange_a)
        self.connect(self.springDamper3.flange_b, self.fixed3.flange)


def build():
    return DamperExample()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
