"""Modelica.Mechanics.MultiBody.Examples.Loops.Fourbar_analytic: the four-bar loop of Fourbar2 closed
by a JointSSP assembly with an analytic loop solution (no constraint equations).

world -> j1 (Revolute n = {1,0,0}, phi0 = 0, w0 = 300 deg/s) -> b1 (BodyCylinder r = {0,0.5,0.1},
d = 0.05) -> jointSSP.frame_a; world -> b3 (FixedTranslation {1.2,0,0}) -> jointSSP.frame_b;
jointSSP: rod1Length = |{-1,0.3,0.1}|, n_b = {1,0,0}, s_offset = -0.2, rRod2_ib = {0,0.2,0};
b2 (BodyCylinder r = {0,0.2,0}, d = 0.05) attached at jointSSP.frame_ib.
"""
import math

import vlvl as vl
from vlvl.multibody import BodyCylinder, FixedTranslation, JointSSP, Revolute, World


class Fourbar_analytic(vl.Component):  # noqa: N801 - MSL name
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.j1 = Revolute(n=[1.0, 0.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(5.235987755982989, fixed=True))
        self.b1 = BodyCylinder(r=[0.0, 0.5, 0.1], diameter=0.05)
        self.b2 = BodyCylinder(r=[0.0, 0.2, 0.0], diameter=0.05)
        self.b3 = FixedTranslation(r=[1.2, 0.0, 0.0])
        self.jointSSP = JointSSP(rod1Length=math.sqrt(1.0 + 0.3 ** 2 + 0.1 ** 2), n_b=[1.0, 0.0, 0.0],
                                 s_offset=-0.2, rRod2_ib=[0.0, 0.2, 0.0], positiveBranch=True)
        self.connect(self.world.frame_b, self.j1.frame_a, self.b3.frame_a)
        self.connect(self.j1.frame_b, self.b1.frame_a)
        self.connect(self.b1.frame_b, self.jointSSP.frame_a)
        self.connect(self.b3.frame_b, self.jointSSP.frame_b)
        self.connect(self.jointSSP.frame_ib, self.b2.frame_a)


def build():
    return Fourbar_analytic()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
