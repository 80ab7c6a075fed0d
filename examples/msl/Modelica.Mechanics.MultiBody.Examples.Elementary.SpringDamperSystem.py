"""Modelica.Mechanics.MultiBody.Examples.Elementary.SpringDamperSystem.

body1 (m = 1, r_CM = {0,-0.2,0}, I = diag(0.1)) moves freely (own states: r_0, v_0, quaternion, w_a),
r_0(0) = {0.3,-0.2,0}, w_0 = {0,0,0.0349066}; it hangs from bar1.frame_b (world + {0.3,0,0}) by
spring1 (c = 30, s_unstretched = 0.1) and damper1 (d = 2). bar2 (r = {0.6,0,0}) -> p2 (Prismatic
n = {0,-1,0}, s0 = 0.1) -> body2 (m = 1, r_CM = 0) with spring2 (c = 30, s_unstretched = 0.1) in parallel.
"""
import vlvl as vl
from vlvl.multibody import Body, FixedTranslation, Prismatic, World
from vlvl.multibody.forces import Damper, Spring


class SpringDamperSystem(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.body1 = Body(m=1.0, r_CM=[0.0, -0.2, 0.0], I_11=0.1, I_22=0.1, I_33=0.1, free=True,
                          r_0_start=[0.3, -0.2, 0.0], w_0_start=[0.0, 0.0, 0.0349066])
        self.body2 = Body(m=1.0, r_CM=[0.0, 0.0, 0.0])
        self.bar1 = FixedTranslation(r=[0.3, 0.0, 0.0])
        self.bar2 = FixedTranslation(r=[0.6, 0.0, 0.0])
        self.p2 = Prismatic(n=[0.0, -1.0, 0.0], s=vl.Start(0.1, fixed=True), v=vl.Start(0.0, fixed=True))
        self.spring2 = Spring(c=30.0, s_unstretched=0.1)
        self.spring1 = Spring(c=30.0, s_unstretched=0.1)
        self.damper1 = Damper(d=2.0)
        self.connect(self.world.frame_b, self.bar1.frame_a)
        self.connect(self.bar1.frame_b, self.bar2.frame_a, self.damper1.frame_a, self.spring1.frame_a)
        self.connect(self.bar2.frame_b, self.p2.frame_a, self.spring2.frame_a)
        self.connect(self.p2.frame_b, self.body2.frame_a, self.spring2.frame_b)
        self.connect(self.damper1.frame_b, self.body1.frame_a, self.spring1.frame_b)


def build():
    return SpringDamperSystem()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
