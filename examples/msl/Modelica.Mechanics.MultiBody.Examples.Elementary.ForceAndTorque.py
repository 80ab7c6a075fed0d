"""Modelica.Mechanics.MultiBody.Examples.Elementary.ForceAndTorque.

fixed1 (r = {0,-0.5,0}) -> revolute1 (z) -> revolute2 (n = {0,1,0}) -> body (BodyCylinder r = {1,0,0}).
forceAndTorque acts between fixed2 (r = {1.5,0.25,0}, frame_a) and the body tip (frame_b): force
{0,1000,0} N and torque {-100,100,0} N.m resolved in fixedRotation.frame_b (30 deg about z on fixed1).
"""
import vlvl as vl
from vlvl.multibody import BodyCylinder, Fixed, FixedRotation, Revolute, World
from vlvl.multibody.forces import ForceAndTorque as ForceAndTorqueElement
from vlvl.multibody.forces import VectorConstant


class ForceAndTorque(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.body = BodyCylinder(r=[1.0, 0.0, 0.0])
        self.fixed1 = Fixed(r=[0.0, -0.5, 0.0])
        self.fixedRotation = FixedRotation(n=[0.0, 0.0, 1.0], angle=30.0)
        self.forceAndTorque = ForceAndTorqueElement()
        self.revolute2 = Revolute(n=[0.0, 1.0, 0.0], phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.torque = VectorConstant(k=[-100.0, 100.0, 0.0])
        self.revolute1 = Revolute(phi=vl.Start(0.0, fixed=True), w=vl.Start(0.0, fixed=True))
        self.fixed2 = Fixed(r=[1.5, 0.25, 0.0])
        self.force = VectorConstant(k=[0.0, 1000.0, 0.0])
        self.connect(self.revolute2.frame_b, self.body.frame_a)
        self.connect(self.forceAndTorque.frame_b, self.body.frame_b)
        self.connect(self.fixed1.frame_b, self.revolute1.frame_a)
        self.connect(self.revolute1.frame_b, self.revolute2.frame_a)
        self.connect(self.fixed2.frame_b, self.forceAndTorque.frame_a)
        self.connect(self.fixedRotation.frame_a, self.fixed1.frame_b)
        self.connect(self.forceAndTorque.frame_resolve, self.fixedRotation.frame_b)
        self.connect(self.force.y, self.forceAndTorque.force)
        self.connect(self.torque.y, self.forceAndTorque.torque)


def build():
    return ForceAndTorque()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
