"""Causal signal blocks (MSL Modelica.Blocks): math, continuous, sources, discrete and logical blocks."""
from .interfaces import (INIT_PID_TYPES, INIT_TYPES, MIMO, MISO, MO, SI2SO, SISO, SO, Block, BooleanSISO,
                         BooleanSO, DiscreteBlock, DiscreteSISO, SignalSource)
from .math import (Abs, Add, Add3, Division, Element, Feedback, Gain, MatrixGain, Max, Min, Product, Replicator,
                   Sign, Sqrt, Sum)
from .sources import (BooleanConstant, BooleanPulse, BooleanStep, Constant, Cosine, KinematicPTP, Pulse,
                      Ramp, SampleTrigger, Sine, Step, TimeTable)
from .continuous import (PI, PID, CriticalDamping, DeadZone, Der, Derivative, Filter, FirstOrder, Integrator,
                         LimIntegrator, Limiter, LimPID, LowpassButterworth, Notch, RateLimiter,
                         SecondOrder, SlewRateLimiter, StateSpace, TransferFunction)
from .discrete import PWM, Sampler, ZeroOrderHold
from .logical import (And, GreaterThreshold, Hysteresis, Latch, LessThreshold, Not, OnDelay, Or,
                      RSFlipFlop, Switch)

__all__ = [
    "INIT_PID_TYPES", "INIT_TYPES", "MIMO", "MISO", "MO", "SI2SO", "SISO", "SO", "Block", "BooleanSISO",
    "BooleanSO", "DiscreteBlock", "DiscreteSISO", "SignalSource",
    "Abs", "Add", "Add3", "Division", "Element", "Feedback", "Gain", "MatrixGain", "Max", "Min", "Product",
    "Replicator", "Sign", "Sqrt", "Sum",
    "BooleanConstant", "BooleanPulse", "BooleanStep", "Constant", "Cosine", "KinematicPTP", "Pulse", "Ramp",
    "SampleTrigger", "Sine", "Step", "TimeTable",
    "PI", "PID", "CriticalDamping", "DeadZone", "Der", "Derivative", "Filter", "FirstOrder", "Integrator",
    "LimIntegrator", "Limiter", "LimPID", "LowpassButterworth", "Notch", "RateLimiter", "SecondOrder",
    "SlewRateLimiter", "StateSpace", "TransferFunction",
    "PWM", "Sampler", "ZeroOrderHold",
    "And", "GreaterThreshold", "Hysteresis", "Latch", "LessThreshold", "Not", "OnDelay", "Or", "RSFlipFlop",
    "Switch",
]
