"""Translational sources driven by signals."""
from __future__ import annotations

from ...core import Component, Port, RealInput, Variable
from .interfaces import Flange


class Force(Component):
    """External force ``f`` (signal, N) acting on ``flange`` along +s: ``flange.f = -f``."""

    flange = Port(Flange)
    f = RealInput(unit="N", description="Driving force as input signal")

    def equations(self):
        self.eq(self.flange.f, -self.f)


class Position(Component):
    """Forced movement of ``flange`` to the reference position ``s_ref`` (exact, index-raising).

    The flange position follows the input exactly; velocity and acceleration
    are obtained by differentiation (index reduction).
    """

    flange = Port(Flange)
    s_ref = RealInput(unit="m", description="Reference position of flange")
    s = Variable(unit="m", description="Flange position")

    def equations(self):
        self.eq(self.s, self.s_ref)
        self.eq(self.flange.s, self.s)
