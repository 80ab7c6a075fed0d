"""ModelicaTest.MultiBody.Joints.Spherical: body (m = 1, r_CM = 0) on a spherical joint with
quaternion states, angles_start = {pi/4, pi/4, pi/4} (sequence 1-2-3), at rest."""
import math

import vlvl as vl
from vlvl.multibody import Body, Spherical, World


class SphericalTest(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.spherical = Spherical(angles_start=[math.pi / 4] * 3)
        self.body = Body(m=1.0, r_CM=[0.0, 0.0, 0.0], quaternion_output=True)
        self.connect(self.world.frame_b, self.spherical.frame_a)
        self.connect(self.spherical.frame_b, self.body.frame_a)


def build():
    return SphericalTest()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
