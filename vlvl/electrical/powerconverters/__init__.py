"""Power converters (MSL Modelica.Electrical.PowerConverters): two-level inverters and modulators.

Switching is event-driven: the modulators give exact time events at every switching instant, the
ideal semiconductors (:class:`vlvl.electrical.analog.IdealGTOThyristor`, ``IdealDiode``) change
state by exact state events when a current commutates to a freewheeling diode.
"""
from .dcac import Polyphase2Level, SinglePhase2Level
from .control import PWM, SVPWM, IntersectivePWM, SignalPWM

__all__ = ["SinglePhase2Level", "Polyphase2Level", "SignalPWM", "SVPWM", "IntersectivePWM", "PWM"]
