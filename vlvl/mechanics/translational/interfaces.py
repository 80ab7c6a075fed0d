"""Connector and partial models of the translational domain."""
from __future__ import annotations

from ...core import Component, Connector, Flow, Parameter, Port, Potential, Variable


class Flange(Connector):
    """Translational flange.

    Variables
    ---------
    s : m
        Absolute position of the flange.
    f : N
        Cut force into the component, positive along ``s``.
    """

    domain = "Translational"
    s = Potential(unit="m", description="Absolute position of flange")
    f = Flow(unit="N", description="Cut force directed into flange")


class PartialTwoFlanges(Component):
    """Two flanges, ``flange_a`` and ``flange_b``."""

    partial = True
    flange_a = Port(Flange, "Left flange")
    flange_b = Port(Flange, "Right flange")


class PartialCompliant(PartialTwoFlanges):
    """Compliant connection: ``s_rel = flange_b.s - flange_a.s``, ``flange_b.f = f = -flange_a.f``.

    Variables
    ---------
    s_rel : m
        Relative distance.
    f : N
        Force between flanges, positive when it pushes flange_b away (tension negative).
    """

    partial = True
    s_rel = Variable(0.0, unit="m", description="Relative distance (= flange_b.s - flange_a.s)")
    f = Variable(unit="N", description="Force between flanges (= flange_b.f)")

    def equations(self):
        self.eq(self.s_rel, self.flange_b.s - self.flange_a.s)
        self.eq(self.flange_b.f, self.f)
        self.eq(self.flange_a.f, -self.f)


class PartialRigid(PartialTwoFlanges):
    """Rigid connection of two flanges around a centre ``s`` with length ``L``."""

    partial = True
    s = Variable(0.0, unit="m", description="Absolute position of centre of component")
    L = Parameter(0.0, unit="m", min=0.0, description="Length of component, from left to right flange")

    def equations(self):
        self.eq(self.flange_a.s, self.s - self.L / 2)
        self.eq(self.flange_b.s, self.s + self.L / 2)
