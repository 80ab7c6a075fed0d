"""ModelicaTest.MultiBody.Joints.CheckConstaintTorqueUniversalJoint: world -> universal (defaults) ->
BodyCylinder r = {1,0,0}; a WorldTorque {2,3,4} N.m (world-resolved) acts at the cylinder's frame_a."""
import vlvl as vl
from vlvl.multibody import BodyCylinder, Universal, World
from vlvl.multibody.forces import VectorConstant, WorldTorque


class CheckConstaintTorqueUniversalJoint(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.universal = Universal(phi_a=vl.Start(0.0, fixed=True), phi_b=vl.Start(0.0, fixed=True),
                                   w_a=vl.Start(0.0, fixed=True), w_b=vl.Start(0.0, fixed=True))
        self.bodyCylinder = BodyCylinder(r=[1.0, 0.0, 0.0])
        self.torque = WorldTorque()
        self.const = VectorConstant(k=[2.0, 3.0, 4.0])
        self.connect(self.world.frame_b, self.universal.frame_a)
        self.connect(self.universal.frame_b, self.bodyCylinder.frame_a)
        self.connect(self.torque.frame_b, self.bodyCylinder.frame_a)
        self.connect(self.const.y, self.torque.torque)


def build():
    return CheckConstaintTorqueUniversalJoint()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
