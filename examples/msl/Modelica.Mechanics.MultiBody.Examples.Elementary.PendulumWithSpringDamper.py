"""Modelica.Mechanics.MultiBody.Examples.Elementary.PendulumWithSpringDamper.

world -> bar1 (FixedTranslation r = {0.3,0,0}) -> revolute (z) -> prismatic (n = {1,0,0}, s0 = 0.5) ->
body (m = 1, I = diag(1,1,1), r_CM = 0); a line Spring (c = 20, s_unstretched = 0.2) and Damper
(d = 1) in parallel between bar1.frame_b and prismatic.frame_b.
"""
import vlvl as vl
from vlvl.multibody import Body, FixedTranslation, Prismatic, Revolute, World
from vlvl.multibody.forces import Damper, Spring


class PendulumWithSpringDamper(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.body = Body(m=1.0, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=1.0, I_33=1.0)
        self.bar1 = FixedTranslation(r=[0.3, 0.0, 0.0])
        self.revolute = Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.prismatic = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(0.5, fixed=True), v=vl.Start(0.0, fixed=True))
        self.spring = Spring(c=20.0, s_unstretched=0.2)
        self.damper = Damper(d=1.0)
        self.connect(self.world.frame_b, self.bar1.frame_a)
        self.connect(self.bar1.frame_b, self.revolute.frame_a, self.spring.frame_a, self.damper.frame_a)
        self.connect(self.revolute.frame_b, self.prismatic.frame_a)
        self.connect(self.prismatic.frame_b, self.body.frame_a, self.spring.frame_b, self.damper.frame_b)


def build():
    return PendulumWithSpringDamper()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
