"""Tests of vlvl.blocks (MSL Modelica.Blocks): closed-form responses, events, sampled and logical blocks.

Shared helper: a sine source without a startTime relation, to test the continuous blocks in
isolation from the event machinery.
"""
import math

import vlvl as vl
from vlvl.blocks import SO


class PlainSine(SO):
    """``y = amplitude * sin(2 pi f time)``: no relation, so no event."""

    amplitude = vl.Parameter(1.0)
    f = vl.Parameter(1.0, unit="Hz")

    def equations(self):
        self.eq(self.y, self.amplitude * vl.ca.sin(2 * math.pi * self.f * self.time))
