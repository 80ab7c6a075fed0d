"""Modelica.Electrical.Machines.Examples.SynchronousMachines.SMPM_CurrentSource.

A PMSM (SM_PermanentMagnetData defaults) fed by an ideal three-phase current source with
Id, Iq = -53.5, 84.6 A RMS in the rotor frame (DQToThreePhase driven by the measured rotor angle)
accelerates a load inertia J = 0.29 kg.m2 with a quadratic speed dependent load torque
(tau_nominal = -181.4 N.m at w_nominal = 2 pi 50/2 rad/s) from standstill. Source star point and
machine star point (terminal box "Y") are grounded. The RMS sensors and the rotor displacement
angle sensor of the MSL model only measure and are left out.
"""
import math

import vlvl as vl
from vlvl.electrical.analog import Ground
from vlvl.electrical.machines import DQToThreePhase, SM_PermanentMagnet, SM_PermanentMagnetData, TerminalBox
from vlvl.electrical.multiphase import SignalCurrent, Star
from vlvl.mechanics.rotational import Flange, Inertia


# ---- small local stand-ins for Blocks / Rotational parts (kept local on purpose) ------------
class Constant(vl.Component):
    """y = k."""
    k = vl.Parameter(1.0)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k)


class AngleSensor(vl.Component):
    """phi = flange.phi, no torque."""
    flange = vl.Port(Flange)
    phi = vl.RealOutput(unit="rad")

    def equations(self):
        self.eq(self.flange.tau, 0.0)
        self.eq(self.phi, self.flange.phi)


class MultiSensor(vl.Component):
    """Ideal torque, speed and power sensor between flange_a and flange_b."""
    flange_a = vl.Port(Flange)
    flange_b = vl.Port(Flange)
    tau = vl.RealOutput(unit="N.m")
    w = vl.RealOutput(unit="rad/s")
    power = vl.RealOutput(unit="W")

    def equations(self):
        self.eq(self.flange_a.phi, self.flange_b.phi)
        self.eq(self.flange_a.tau + self.flange_b.tau, 0.0)
        self.eq(self.tau, self.flange_a.tau)
        self.eq(self.w, self.der(self.flange_a.phi))
        self.eq(self.power, self.w * self.tau)


class QuadraticSpeedDependentTorque(vl.Component):
    """Torque tau = tau_nominal*(w/w_nominal)^2 acting on the flange (TorqueDirection = true)."""
    flange = vl.Port(Flange)
    tau_nominal = vl.Parameter(-1.0, unit="N.m")
    w_nominal = vl.Parameter(1.0, unit="rad/s")

    def equations(self):
        w = self.der(self.flange.phi)
        self.eq(self.flange.tau, -self.tau_nominal * (w / self.w_nominal) ** 2)


# ---- the example ----------------------------------------------------------------------------
class SMPM_CurrentSource(vl.Component):  # noqa: N801
    def __init__(self, **kw):
        super().__init__(**kw)
        data = SM_PermanentMagnetData()
        Idq = (-53.5, 84.6)
        wNominal = 2 * math.pi * data.fsNominal / data.p
        TLoad, JLoad = 181.4, 0.29
        self.smpm = SM_PermanentMagnet(**data.parameters(),
                                       phiMechanical=vl.Start(0.0, fixed=True),
                                       wMechanical=vl.Start(0.0, fixed=True))
        self.signalCurrent = SignalCurrent(m=3)
        self.star = Star(m=3)
        self.ground = Ground()
        self.dqToThreePhase = DQToThreePhase(p=data.p)
        self.iq = Constant(k=Idq[1])
        self.id = Constant(k=Idq[0])
        self.groundM = Ground()
        self.terminalBox = TerminalBox(terminalConnection="Y")
        self.angleSensor = AngleSensor()
        self.multiSensor = MultiSensor()
        self.inertiaLoad = Inertia(J=JLoad)
        self.quadraticSpeedDependentTorque = QuadraticSpeedDependentTorque(tau_nominal=-TLoad, w_nominal=wNominal)
        self.connect(self.star.pin_n, self.ground.p)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.signalCurrent.plug_p, self.star.plug_p)
        self.connect(self.id.y, self.dqToThreePhase.d)
        self.connect(self.iq.y, self.dqToThreePhase.q)
        self.connect(self.groundM.p, self.terminalBox.starpoint)
        self.connect(self.smpm.flange, self.multiSensor.flange_a)
        self.connect(self.signalCurrent.plug_n, self.terminalBox.plugSupply)
        self.connect(self.dqToThreePhase.y, self.signalCurrent.i)
        self.connect(self.quadraticSpeedDependentTorque.flange, self.inertiaLoad.flange_b)
        self.connect(self.multiSensor.flange_b, self.inertiaLoad.flange_a)
        self.connect(self.smpm.flange, self.angleSensor.flange)
        self.connect(self.angleSensor.phi, self.dqToThreePhase.phi)


def build():
    return SMPM_CurrentSource()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
