"""Modelica.Electrical.Machines.Examples.SynchronousMachines.SMPM_NoLoad.

PMSM (SM_PermanentMagnetData defaults) at no load: star connected through the terminal box with
the star point grounded, the terminals open (only a potential sensor). The shaft is driven by an
exact speed source following Ramp(height = 4 pi fsNominal/p, duration = 0.16, offset =
-2 pi fsNominal/p, startTime = 0.08), so over the reference window (0..0.04 s) the speed is
-157.08 rad/s. phiMechanical starts (fixed) at pi/p, where the flux linkage of phase 1 is at its
maximum. toPolar gives the length (sqrt(2)*VsOpenCircuit) and the angle of the terminal voltage
space phasor; hallSensor the electrical rotor angle wrapped to [0, 2 pi).
"""
import math

import casadi as ca

import vlvl as vl
from vlvl.electrical.analog import Ground
from vlvl.electrical.machines import HallSensor, SM_PermanentMagnet, SM_PermanentMagnetData, TerminalBox, \
    ToPolar, ToSpacePhasor
from vlvl.electrical.multiphase import PotentialSensor
from vlvl.mechanics.rotational import Flange


# ---- small local stand-ins for Blocks / Rotational sources (kept local on purpose) ----------
class Ramp(vl.Component):
    """y = offset + (time < startTime ? 0 : time < startTime + duration ? (time - startTime)*height/duration : height)."""
    height = vl.Parameter(1.0)
    duration = vl.Parameter(1.0, min=0.0)
    offset = vl.Parameter(0.0)
    startTime = vl.Parameter(0.0, unit="s")
    y = vl.RealOutput()

    def equations(self):
        t = self.time
        rising = (t - self.startTime) * self.height / self.duration
        self.eq(self.y, self.offset + ca.if_else(t < self.startTime, 0.0,
                                                 ca.if_else(t < self.startTime + self.duration, rising, self.height)))


class Speed(vl.Component):
    """Forced movement of a flange with the reference speed w_ref (exact = true)."""
    flange = vl.Port(Flange)
    w_ref = vl.RealInput(unit="rad/s")
    phi = vl.Variable(0.0, unit="rad")
    w = vl.Variable(0.0, unit="rad/s")

    def equations(self):
        self.eq(self.phi, self.flange.phi)
        self.eq(self.w, self.der(self.phi))
        self.eq(self.w, self.w_ref)


class SMPM_NoLoad(vl.Component):  # noqa: N801
    def __init__(self, **kw):
        super().__init__(**kw)
        data = SM_PermanentMagnetData()
        m = 3
        self.smpm = SM_PermanentMagnet(**data.parameters(),
                                       phiMechanical=vl.Start((math.pi + 0 * 2 * math.pi / m) / data.p, fixed=True))
        self.terminalBox = TerminalBox(terminalConnection="Y", m=m)
        self.ground = Ground()
        self.potentialSensor = PotentialSensor(m=m)
        self.toSpacePhasor = ToSpacePhasor(m=m)
        self.toPolar = ToPolar()
        self.hallSensor = HallSensor(p=data.p)
        self.speed = Speed()
        self.ramp = Ramp(height=4 * math.pi * data.fsNominal / data.p, duration=0.16,
                         offset=-2 * math.pi * data.fsNominal / data.p, startTime=0.08)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.ground.p, self.terminalBox.starpoint)
        self.connect(self.potentialSensor.plug_p, self.terminalBox.plugSupply)
        self.connect(self.potentialSensor.phi, self.toSpacePhasor.u)
        self.connect(self.speed.flange, self.smpm.flange)
        self.connect(self.smpm.flange, self.hallSensor.flange)
        self.connect(self.toSpacePhasor.y, self.toPolar.u)
        self.connect(self.ramp.y, self.speed.w_ref)


def build():
    return SMPM_NoLoad()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
