"""Modelica.Electrical.Machines.Examples.SynchronousMachines.SMPM_Braking.

A PMSM (SM_PermanentMagnetData defaults) with a load inertia J = 0.29 kg.m2 starts at nominal speed
(phiMechanical = 0, wMechanical = 2 pi 50/2 rad/s, stator currents 0) and brakes by feeding a
three-phase diode bridge (DiodeBridge2mPulse, ideal diodes Ron = 1e-5 Ohm, Goff = 1e-5 S) into a
variable resistor R = pi^2/8 * limiter(0.1 .. 10)(w/wNominal * 1 Ohm): the resistance falls with
the induced voltage so that current and torque stay roughly constant. The machine star point is
grounded through 1 MOhm; the DC minus rail is grounded. The RMS sensors of the MSL model only
measure and are left out (the current sensor is a short circuit, the voltage sensor draws no
current).

Status: the model is complete but does not run through with the current core: the post-event
algebraic re-solve (``Model.zsolver``, unscaled Newton) fails at the first diode commutation
(t = 4.41 ms; Jacobian condition 1e16 unscaled, 1.6e7 after row/column equilibration), and
``Simulation._localize`` calls IDAS without the fallbacks of ``_integrate``. With those two points
patched (a scaled Newton, the fallbacks in ``_localize``, plus the fallback calc_ic=False with
suppress_algebraic) the run with the settings below takes about 42 s (1.45e6 IDAS steps, 98 % of
them in event localization; 142 diode events, the reference has 147 rows at events) and all six
signals lie inside the 2e-3 tube (max deviation 6.9e-5).

atol: the zero-sequence and blocked-diode leakage currents are ~1e-10 A, so the runner's default
atol = 1e-10 asks IDAS to resolve them relatively; 1e-6 A is far below the compared signals.
"""
import math

import casadi as ca

import vlvl as vl
from vlvl.electrical.analog import Ground, Resistor, VariableResistor
from vlvl.electrical.machines import SM_PermanentMagnet, SM_PermanentMagnetData, TerminalBox
from vlvl.electrical.multiphase import DiodeBridge2mPulse
from vlvl.mechanics.rotational import Flange, Inertia


# ---- small local stand-ins for Blocks / Rotational sensors (kept local on purpose) ----------
class SpeedSensor(vl.Component):
    """w = der(flange.phi), no torque."""
    flange = vl.Port(Flange)
    w = vl.RealOutput(unit="rad/s")

    def equations(self):
        self.eq(self.flange.tau, 0.0)
        self.eq(self.w, self.der(self.flange.phi))


class Gain(vl.Component):
    """y = k*u."""
    k = vl.Parameter(1.0)
    u = vl.RealInput()
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k * self.u)


class Limiter(vl.Component):
    """y = min(max(u, uMin), uMax) (the corners are events)."""
    uMax = vl.Parameter(1.0)
    uMin = vl.Parameter(-1.0)
    u = vl.RealInput()
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, ca.if_else(self.u > self.uMax, self.uMax,
                                   ca.if_else(self.u < self.uMin, self.uMin, self.u)))


SIMULATE = {"rtol": 1e-8, "atol": 1e-6}


class SMPM_Braking(vl.Component):  # noqa: N801
    def __init__(self, **kw):
        super().__init__(**kw)
        data = SM_PermanentMagnetData()
        R = 1.0
        wNominal = 2 * math.pi * data.fsNominal / data.p
        JLoad = 0.29
        self.smpm = SM_PermanentMagnet(**data.parameters(),
                                       phiMechanical=vl.Start(0.0, fixed=True),
                                       wMechanical=vl.Start(wNominal, fixed=True))
        self.ground = Ground()
        self.terminalBox = TerminalBox(terminalConnection="Y")
        self.inertiaLoad = Inertia(J=JLoad)
        self.speedSensor = SpeedSensor()
        self.diodeBridge2mPulse = DiodeBridge2mPulse(m=3)
        self.variableResistor = VariableResistor()
        self.gain = Gain(k=R / wNominal)          # unitK*R/wNominal with unitK = 1 rad/(s.Ohm)
        self.limiter = Limiter(uMin=0.1, uMax=10.0)
        self.ac2dc = Gain(k=math.pi ** 2 / 8)
        self.grounding = Resistor(R=1e6)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.diodeBridge2mPulse.ac, self.terminalBox.plugSupply)
        self.connect(self.variableResistor.p, self.diodeBridge2mPulse.dc_p)
        self.connect(self.variableResistor.n, self.diodeBridge2mPulse.dc_n)
        self.connect(self.smpm.flange, self.inertiaLoad.flange_a)
        self.connect(self.gain.u, self.speedSensor.w)
        self.connect(self.limiter.u, self.gain.y)
        self.connect(self.limiter.y, self.ac2dc.u)
        self.connect(self.ac2dc.y, self.variableResistor.R)
        self.connect(self.smpm.flange, self.speedSensor.flange)
        self.connect(self.ground.p, self.variableResistor.n)
        self.connect(self.ground.p, self.grounding.n)
        self.connect(self.terminalBox.starpoint, self.grounding.p)

    def equations(self):
        # MSL: initial equation smpm.is[1:2] = zeros(2); smpm.i_0_s = 0
        i_s = getattr(self.smpm, "is")
        self.initial_eq(i_s[0], 0.0)
        self.initial_eq(i_s[1], 0.0)
        self.initial_eq(self.smpm.i_0_s, 0.0)


def build():
    return SMPM_Braking()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
