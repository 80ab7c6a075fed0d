"""Tests of vlvl.blocks (MSL Modelica.Blocks): closed-form responses, events, sampled and logical blocks.

Shared helpers: a sine source without a startTime relation (to test the continuous blocks in
isolation) and a probe for a core defect that makes models with several relations, at least one
of them on time alone, fail in ``Simulation._next_time_relation`` (see ``time_events``).
"""
import math

import pytest

import vlvl as vl
from vlvl.blocks import SO


class PlainSine(SO):
    """``y = amplitude * sin(2 pi f time)``: no relation, so no event."""

    amplitude = vl.Parameter(1.0)
    f = vl.Parameter(1.0, unit="Hz")

    def equations(self):
        self.eq(self.y, self.amplitude * vl.ca.sin(2 * math.pi * self.f * self.time))


class _TwoTimeRelations(vl.Component):
    y = vl.Variable(0.0)

    def equations(self):
        self.eq(self.y, vl.ca.if_else(self.time < 0.3, 0.0, 1.0) + vl.ca.if_else(self.time < 0.6, 0.0, 1.0))


def _time_relations_broken() -> bool:
    """True while the core fails on models with two relations on time (ValueError: broadcast)."""
    try:
        vl.compile(_TwoTimeRelations()).simulate(t_end=1.0, dt_out=0.1)
    except ValueError as err:
        return "broadcast" in str(err)
    return False


TIME_RELATIONS_BROKEN = _time_relations_broken()

#: Marker for tests whose models have several relations with at least one on time alone:
#: vlvl/core/simulator.py ``_next_time_relation`` calls ``self._signs(G[i])`` on a 65-point row,
#: which broadcasts ``self.strict`` (one entry per relation) against it.
time_events = pytest.mark.xfail(TIME_RELATIONS_BROKEN, raises=ValueError, strict=True,
                                reason="core: _next_time_relation broadcasts strict[nr] against 65 samples")
