"""ModelicaTest.MultiBody.Joints.JointRRP: a massless JointRRP assembly between the world origin
(frame_a) and Fixed1 at {1.7,0.1,0} (frame_b), rRod1_ia = {1,0.3,0}, rRod2_ib = {-0.5,0.2,0}, default
axes (n_a = {0,0,1}, n_b = {-1,0,0}). A static test of the analytic position solution and of the
internal frames of the MSL structure (jointUSP with prismatic, rod1, rod2, relativePosition,
position_b). Every column is constant.
"""
import vlvl as vl
from vlvl.multibody import Fixed, JointRRP, World

R1 = [1.0, 0.3, 0.0]
R2 = [-0.5, 0.2, 0.0]


class JointRRPTest(vl.Component):
    rRod1_ia = vl.Parameter(R1, unit="m", description="Vector from frame_a to revolute joint in the middle, in frame_ia")
    rRod2_ib = vl.Parameter(R2, unit="m", description="Vector from frame_ib to revolute joint in the middle, in frame_ib")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.Fixed1 = Fixed(r=[1.7, 0.1, 0.0])
        self.jointRRP = JointRRP(rRod1_ia=R1, rRod2_ib=R2)
        self.connect(self.world.frame_b, self.jointRRP.frame_a)
        self.connect(self.jointRRP.frame_b, self.Fixed1.frame_b)


def build():
    return JointRRPTest()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
