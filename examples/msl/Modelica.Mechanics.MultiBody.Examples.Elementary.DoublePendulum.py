"""Modelica.Mechanics.MultiBody.Examples.Elementary.DoublePendulum: two boxes on revolute joints.

world -> revolute1 (z axis, Rotational.Damper d = 0.1 on its axis) -> boxBody1 (BodyBox r = {0.5,0,0},
width 0.06) -> revolute2 -> boxBody2 (BodyBox r = {0.5,0,0}, width 0.06); steel, phi0 = w0 = 0.
"""
import vlvl as vl
from vlvl.mechanics.rotational import Damper
from vlvl.multibody import BodyBox, Revolute, World


class DoublePendulum(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.damper = Damper(d=0.1)
        self.revolute1 = Revolute(useAxisFlange=True, phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.boxBody1 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.revolute2 = Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.boxBody2 = BodyBox(r=[0.5, 0.0, 0.0], width=0.06)
        self.connect(self.damper.flange_b, self.revolute1.axis)
        self.connect(self.revolute1.support, self.damper.flange_a)
        self.connect(self.world.frame_b, self.revolute1.frame_a)
        self.connect(self.revolute1.frame_b, self.boxBody1.frame_a)
        self.connect(self.boxBody1.frame_b, self.revolute2.frame_a)
        self.connect(self.revolute2.frame_b, self.boxBody2.frame_a)


def build():
    return DoublePendulum()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
