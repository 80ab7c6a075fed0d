"""Modelica.Mechanics.MultiBody.Examples.Elementary.Pendulum: body on a revolute joint with a damped axis.

world -> rev (n = {0,0,1}, axis flange; Rotational.Damper d = 0.1 between support and axis) ->
body (m = 1, r_CM = {0.5,0,0}, default inertia 0.001).
"""
import vlvl as vl
from vlvl.mechanics.rotational import Damper
from vlvl.multibody import Body, Revolute, World


class Pendulum(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.damper = Damper(d=0.1)
        self.rev = Revolute(n=[0.0, 0.0, 1.0], useAxisFlange=True, phi=vl.Start(0.0, fixed=True),
                            w=vl.Start(0.0, fixed=True))
        self.body = Body(m=1.0, r_CM=[0.5, 0.0, 0.0])
        self.connect(self.world.frame_b, self.rev.frame_a)
        self.connect(self.rev.frame_b, self.body.frame_a)
        self.connect(self.damper.flange_b, self.rev.axis)
        self.connect(self.rev.support, self.damper.flange_a)


def build():
    return Pendulum()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
