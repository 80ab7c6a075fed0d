"""Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar2: one kinematic loop of four bars closed by a
UniversalSpherical rod (one non-linear constraint).

world -> j1 (Revolute n = {1,0,0}, phi0 = 0, w0 = 300 deg/s) -> b1 (BodyCylinder r = {0,0.5,0.1},
d = 0.05); world -> b0 (FixedTranslation {1.2,0,0}) -> j2 (Prismatic n = {1,0,0}, s0 = -0.2) -> b2
(BodyCylinder r = {0,0.2,0}, d = 0.05); universalSpherical (n1_a = {0,1,0}, rRod_ia = {-1,0.3,0.1})
from b2.frame_b to b1.frame_b.
"""
import vlvl as vl
from vlvl.multibody import BodyCylinder, FixedTranslation, Prismatic, Revolute, World
from vlvl.multibody.joints import UniversalSpherical


class Fourbar2(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.j2 = Prismatic(n=[1.0, 0.0, 0.0], s=vl.Start(-0.2, fixed=False), dependent=True)
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.universalSpherical = UniversalSpherical(n1_a=[0.0, 1.0, 0.0], rRod_ia=[-1.0, 0.3, 0.1])
        self.b0 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.connect(self.j2.frame_b, self.b2.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.world.frame_b, self.j1.frame_a, self.b0.frame_a)
        self.connect(self.b0.frame_b, self.j2.frame_a)
        self.connect(self.b2.frame_b, self.universalSpherical.frame_a)
        self.connect(self.universalSpherical.frame_b, self.b1.frame_b)


def build():
    return Fourbar2()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
