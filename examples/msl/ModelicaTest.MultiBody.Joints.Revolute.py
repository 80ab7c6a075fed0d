"""ModelicaTest.MultiBody.Joints.Revolute: body (m = 1, r_CM = 0) on a revolute joint (z axis), phi0 = pi/4."""
import math

import vlvl as vl
from vlvl.multibody import Body, Revolute, World


class RevoluteTest(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.revolute = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(math.pi / 4, fixed=True),
                                 w=vl.Start(0.0, fixed=True))
        self.body = Body(m=1.0, r_CM=[0.0, 0.0, 0.0])
        self.connect(self.world.frame_b, self.revolute.frame_a)
        self.connect(self.revolute.frame_b, self.body.frame_a)


def build():
    return RevoluteTest()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
