"""Modelica.Blocks.Examples.PID_Controller: speed control of a drive train with a limited PI controller.

LimPID ``PI`` (PI, k=100, Ti=0.1, yMax=12, Ni=0.1, initType=SteadyState) drives a Torque on
inertia1 (J=1, phi=0 and a=0 at start), which is coupled by a SpringDamper (c=1e4, d=100,
w_rel=0 and der(w_rel)=0 at start) to inertia2 (J=2) loaded by a ConstantTorque of 10 N.m. The
speed setpoint is the integral of KinematicPTP (startTime=0.5, deltaq=pi/2, qd_max=1, qdd_max=1).
"""
import math

import vlvl as vl
from vlvl.blocks import Element, Integrator, KinematicPTP, LimPID
from vlvl.mechanics.rotational import Flange, Inertia, SpringDamper

try:  # written concurrently in vlvl.mechanics.rotational; small local versions otherwise
    from vlvl.mechanics.rotational import ConstantTorque, SpeedSensor, Torque
except ImportError:
    class Torque(vl.Component):
        """Input signal acting as external torque on ``flange``: ``flange.tau = -tau``."""

        flange = vl.Port(Flange)
        tau = vl.RealInput(unit="N.m", description="Accelerating torque acting at flange")

        def equations(self):
            self.eq(self.flange.tau, -self.tau)

    class ConstantTorque(vl.Component):
        """Constant torque acting on ``flange`` (accelerating for positive values)."""

        flange = vl.Port(Flange)
        tau_constant = vl.Parameter(1.0, unit="N.m", description="Constant torque")
        tau = vl.Variable(unit="N.m", description="Accelerating torque acting at flange")

        def equations(self):
            self.eq(self.tau, -self.flange.tau)
            self.eq(self.tau, self.tau_constant)

    class SpeedSensor(vl.Component):
        """Ideal sensor of the absolute angular velocity of ``flange``: ``w = der(flange.phi)``."""

        flange = vl.Port(Flange)
        w = vl.RealOutput(unit="rad/s", description="Absolute angular velocity of flange")

        def equations(self):
            self.eq(self.w, self.der(self.flange.phi))
            self.eq(self.flange.tau, 0.0)


class SpringDamperWithInitialRest(SpringDamper):
    """The example's ``initial equation der(spring.w_rel) = 0``, attached to the spring."""

    def equations(self):
        super().equations()
        self.initial_eq(self.der(self.w_rel), 0.0)


class PID_Controller(vl.Component):
    driveAngle = vl.Parameter(1.570796326794897, unit="rad", description="Reference distance to move")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.PI = LimPID(k=100.0, Ti=0.1, yMax=12.0, Ni=0.1, initType="SteadyState",
                         controllerType="PI", Td=0.1)
        self.inertia1 = Inertia(J=1.0, phi=vl.Start(0.0, fixed=True), a=vl.Start(0.0, fixed=True))
        self.torque = Torque()
        self.spring = SpringDamperWithInitialRest(c=1e4, d=100.0, w_rel=vl.Start(0.0, fixed=True))
        self.inertia2 = Inertia(J=2.0)
        self.kinematicPTP = KinematicPTP(startTime=0.5, deltaq=[math.pi / 2], qd_max=[1.0], qdd_max=[1.0])
        self.integrator = Integrator(initType="InitialState")
        self.speedSensor = SpeedSensor()
        self.loadTorque = ConstantTorque(tau_constant=10.0)
        self.connect(self.spring.flange_b, self.inertia2.flange_a)
        self.connect(self.inertia1.flange_b, self.spring.flange_a)
        self.connect(self.torque.flange, self.inertia1.flange_a)
        # MSL: connect(kinematicPTP.y[1], integrator.u); vlvl connects whole ports
        self.kinematicPTP_y1 = Element(nin=1, index=1)
        self.connect(self.kinematicPTP.y, self.kinematicPTP_y1.u)
        self.connect(self.kinematicPTP_y1.y, self.integrator.u)
        self.connect(self.speedSensor.flange, self.inertia1.flange_b)
        self.connect(self.loadTorque.flange, self.inertia2.flange_b)
        self.connect(self.PI.y, self.torque.tau)
        self.connect(self.speedSensor.w, self.PI.u_m)
        self.connect(self.integrator.y, self.PI.u_s)


def build():
    return PID_Controller()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
