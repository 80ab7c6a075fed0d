"""Relative translational sensors and a constant force source."""
from __future__ import annotations

from ...core import Component, Parameter, Port, RealOutput, Variable
from .interfaces import Flange


class RelPositionSensor(Component):
    """Relative position ``s_rel = flange_b.s - flange_a.s`` (m); draws no force."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    s_rel = RealOutput(unit="m", description="Distance between two flanges (= flange_b.s - flange_a.s)")

    def equations(self):
        self.eq(self.s_rel, self.flange_b.s - self.flange_a.s)
        self.eq(self.flange_a.f, 0.0)
        self.eq(self.flange_b.f, 0.0)


class RelSpeedSensor(Component):
    """Relative velocity ``v_rel = der(flange_b.s - flange_a.s)`` (m/s); draws no force."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    v_rel = RealOutput(unit="m/s", description="Relative velocity (= der(flange_b.s - flange_a.s))")

    def equations(self):
        self.eq(self.v_rel, self.der(self.flange_b.s - self.flange_a.s))
        self.eq(self.flange_a.f, 0.0)
        self.eq(self.flange_b.f, 0.0)


class ConstantForce(Component):
    """Constant force ``f = f_constant`` acting on ``flange`` along +s (``flange.f = -f``); fixed housing.

    Parameters
    ----------
    f_constant : N
        Nominal force (if negative, the force acts as a load).
    """

    flange = Port(Flange)
    f_constant = Parameter(1.0, unit="N", description="Nominal force (if negative, force is acting as load)")
    f = Variable(0.0, unit="N", description="Accelerating force acting at flange (= -flange.f)")

    def equations(self):
        self.eq(self.f, self.f_constant)
        self.eq(self.flange.f, -self.f)
