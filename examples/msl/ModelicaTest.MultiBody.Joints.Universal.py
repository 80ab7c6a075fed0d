"""ModelicaTest.MultiBody.Joints.Universal: body (m = 1, r_CM = {0.5,0,0}) on a universal joint,
n_a = {0,0,1}, n_b = {0,1,0}, phi_a0 = pi/2, phi_b0 = pi/4, at rest."""
import math

import vlvl as vl
from vlvl.multibody import Body, Universal, World


class UniversalTest(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.universal = Universal(n_a=[0.0, 0.0, 1.0], n_b=[0.0, 1.0, 0.0],
                                   phi_a=vl.Start(math.pi / 2, fixed=True), phi_b=vl.Start(math.pi / 4, fixed=True),
                                   w_a=vl.Start(0.0, fixed=True), w_b=vl.Start(0.0, fixed=True))
        self.body = Body(m=1.0, r_CM=[0.5, 0.0, 0.0])
        self.connect(self.world.frame_b, self.universal.frame_a)
        self.connect(self.universal.frame_b, self.body.frame_a)


def build():
    return UniversalTest()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
