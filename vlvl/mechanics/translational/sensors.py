"""Ideal translational sensors (no flow)."""
from __future__ import annotations

from ...core import Component, Port, RealOutput
from .interfaces import Flange


class PositionSensor(Component):
    """Outputs the absolute position ``s`` of ``flange`` (m)."""

    flange = Port(Flange)
    s = RealOutput(unit="m")

    def equations(self):
        self.eq(self.s, self.flange.s)
        self.eq(self.flange.f, 0.0)


class SpeedSensor(Component):
    """Outputs the absolute velocity ``v`` of ``flange`` (m/s)."""

    flange = Port(Flange)
    v = RealOutput(unit="m/s")

    def equations(self):
        self.eq(self.v, self.der(self.flange.s))
        self.eq(self.flange.f, 0.0)


class ForceSensor(Component):
    """Outputs the cut force ``f`` from flange_a to flange_b (N)."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    f = RealOutput(unit="N")

    def equations(self):
        self.eq(self.flange_a.s, self.flange_b.s)
        self.eq(self.flange_a.f, self.f)
        self.eq(self.flange_b.f, -self.f)
