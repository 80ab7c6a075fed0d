"""ModelicaTest.MultiBody.Joints.Prismatic: body (m = 1, r_CM = 0) sliding on n = {1,1,0}, s0 = 0.3, v0 = 0."""
import vlvl as vl
from vlvl.multibody import Body, Prismatic, World


class PrismaticTest(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.prismatic = Prismatic(n=[1.0, 1.0, 0.0], s=vl.Start(0.3, fixed=True), v=vl.Start(0.0, fixed=True))
        self.body = Body(m=1.0, r_CM=[0.0, 0.0, 0.0])
        self.connect(self.world.frame_b, self.prismatic.frame_a)
        self.connect(self.prismatic.frame_b, self.body.frame_a)


def build():
    return PrismaticTest()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
