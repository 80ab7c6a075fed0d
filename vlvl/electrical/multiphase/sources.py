"""Polyphase sources: SignalVoltage, SignalCurrent, SineVoltage (m phases)."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...core import Parameter, Port, RealInput
from .interfaces import MultiPhaseComponent, OnePort, Plug, vector


def symmetric_orientation(m: int) -> np.ndarray:
    """Orientation of the phases of a symmetric m-phase system (rad): ``(k-1)*2*pi/m``.

    For m = 3 this is {0, 2 pi/3, 4 pi/3}; a symmetric sine system is ``sin(w t - orientation)``.
    (MSL's ``symmetricOrientation`` for odd m; even m use the same equidistant layout here.)
    """
    return np.array([k * 2 * math.pi / m for k in range(m)])


class SignalVoltage(MultiPhaseComponent):
    """m voltage sources driven by signals: ``plug_p.v - plug_n.v = v``.

    Ports
    -----
    plug_p, plug_n : Plug
    v[m] : RealInput, V
        Voltages between the plugs as input signals.
    Variables
    ---------
    i[m] : A
        Currents flowing from plug_p to plug_n through the sources.
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _per_phase = {"i": ("variable", None, "A", "Currents flowing from plug_p to plug_n")}
    _per_phase_signals = {"v": lambda m: RealInput(shape=m, unit="V", description="Voltage as input signal")}

    def equations(self):
        self.eq(self.v, self.plug_p.v - self.plug_n.v)
        self.eq(self.plug_p.i + self.plug_n.i, 0.0)
        self.eq(self.i, self.plug_p.i)


class SignalCurrent(MultiPhaseComponent):
    """m current sources driven by signals: ``plug_p.i = i = -plug_n.i`` (from p to n through the source).

    Ports
    -----
    plug_p, plug_n : Plug
    i[m] : RealInput, A
        Currents flowing from plug_p to plug_n as input signals.
    Variables
    ---------
    v[m] : V
        Voltage drops between the plugs.
    """

    partial = False
    plug_p = Port(Plug, "Positive polyphase electrical plug")
    plug_n = Port(Plug, "Negative polyphase electrical plug")
    _per_phase = {"v": ("variable", None, "V", "Voltage drops between the two plugs")}
    _per_phase_signals = {"i": lambda m: RealInput(shape=m, unit="A", description="Current as input signal")}

    def equations(self):
        self.eq(self.v, self.plug_p.v - self.plug_n.v)
        self.eq(self.plug_p.i + self.plug_n.i, 0.0)
        self.eq(self.i, self.plug_p.i)


class SineVoltage(OnePort):
    """m sine voltage sources: ``v[k] = offset[k] + (time < startTime[k] ? 0 : V[k] sin(2 pi f[k] (time - startTime[k]) + phase[k]))``.

    The default phases form a symmetric system, ``phase = -symmetric_orientation(m)``.

    Parameters
    ----------
    m : int
        Number of phases.
    V[m] : V
        Amplitudes. f[m] : Hz frequencies. phase[m] : rad phases.
    offset[m] : V
        Voltage offsets. startTime[m] : s time offsets.
    """

    partial = False
    _per_phase = {**OnePort._per_phase,
                  "V": ("parameter", 1.0, "V", "Amplitudes of sine waves"),
                  "f": ("parameter", 1.0, "Hz", "Frequencies of sine waves"),
                  "offset": ("parameter", 0.0, "V", "Voltage offsets"),
                  "startTime": ("parameter", 0.0, "s", "Time offsets")}

    def __init__(self, **kw):
        m = int(kw.get("m", 3))
        phase = kw.pop("phase", -symmetric_orientation(m))
        super().__init__(**kw)
        self.phase = Parameter(vector(phase, m, self._path_or_class("phase")), unit="rad",
                               description="Phases of sine waves")

    def equations(self):
        super().equations()
        t = self.time
        for k in range(int(self.m)):
            wave = self.V[k] * ca.sin(2 * math.pi * self.f[k] * (t - self.startTime[k]) + self.phase[k])
            self.eq(self.v[k], self.offset[k] + ca.if_else(t < self.startTime[k], 0.0, wave))
