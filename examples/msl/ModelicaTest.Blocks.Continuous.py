"""ModelicaTest.Blocks.Continuous: every continuous block driven by a ramp, initType=InitialState.

Two ramps (height 1, duration 2, offset 0.5, startTime 0.5) drive Integrator, LimIntegrator
(outMax=1), Derivative, FirstOrder (T=1), SecondOrder (w=1, D=1), PI (T=1), PID (Ti=0.5, Td=0.1)
and the setpoint of LimPID (Ti=0.5, Td=0.1, yMax=1; measurement: constant 1.5), TransferFunction
(b={1}, a={1,1}), StateSpace (A=I, B=[1;1], C=[1,1]), LowpassButterworth (f=1) and CriticalDamping
(f=1, normalized=false). A Der block differentiates a 1 Hz sine.
"""
import vlvl as vl
from vlvl.blocks import (PI, PID, Constant, CriticalDamping, Der, Derivative, FirstOrder, Integrator,
                         LimIntegrator, LimPID, LowpassButterworth, Ramp, Replicator, SecondOrder, Sine,
                         StateSpace, TransferFunction)

INIT = "InitialState"


class Continuous(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.integrator = Integrator()
        self.limIntegrator = LimIntegrator(outMax=1.0)
        self.derivative = Derivative(x_start=0.0, initType=INIT)
        self.firstOrder = FirstOrder(T=1.0, initType=INIT)
        self.secondOrder = SecondOrder(w=1.0, D=1.0, initType=INIT)
        self.pI = PI(T=1.0, initType=INIT)
        self.pID = PID(Ti=0.5, Td=0.1, initType=INIT)
        self.limPID = LimPID(Ti=0.5, Td=0.1, yMax=1.0, initType=INIT)
        self.transferFunction = TransferFunction(a=[1.0, 1.0], b=[1.0], initType=INIT)
        self.stateSpace = StateSpace(A=[[1.0, 0.0], [0.0, 1.0]], B=[[1.0], [1.0]], C=[[1.0, 1.0]],
                                     initType=INIT)
        self.lowpassButterworth = LowpassButterworth(f=1.0, initType=INIT)
        self.criticalDamping = CriticalDamping(normalized=False, f=1.0, initType=INIT)
        self.ramp = Ramp(offset=0.5, startTime=0.5, duration=2.0)
        self.ramp1 = Ramp(offset=0.5, startTime=0.5, duration=2.0)
        self.const = Constant(k=1.5)
        self.der1 = Der()
        self.sine = Sine(f=1.0)
        # MSL connects the scalar ramp1.y to the element stateSpace.u[1]; vlvl connects whole
        # ports, so a one-element Replicator stands in for the element connection
        self.stateSpace_u = Replicator(nout=1)
        for blk in (self.integrator, self.limIntegrator, self.derivative, self.firstOrder,
                    self.secondOrder, self.pI, self.pID):
            self.connect(self.ramp.y, blk.u)
        self.connect(self.ramp1.y, self.limPID.u_s)
        for blk in (self.transferFunction, self.lowpassButterworth, self.criticalDamping,
                    self.stateSpace_u):
            self.connect(self.ramp1.y, blk.u)
        self.connect(self.stateSpace_u.y, self.stateSpace.u)
        self.connect(self.const.y, self.limPID.u_m)
        self.connect(self.sine.y, self.der1.u)


def build():
    return Continuous()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
