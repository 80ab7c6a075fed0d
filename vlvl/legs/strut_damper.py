"""Shock absorber of the primary strut: viscous damping in compression only (one-way orifice)."""
from __future__ import annotations

import casadi as ca

from ..core import Parameter, Variable
from ..mechanics.translational.interfaces import PartialCompliant


class CompressionDamper(PartialCompliant):
    """Viscous damper that acts when the strut shortens and lets it extend freely.

    ``f = d v_rel s(v_rel)`` with ``s(v) = (1 - v / sqrt(v^2 + v_eps^2)) / 2``: ``f = d v_rel`` in
    compression (``v_rel << -v_eps``), zero in extension (``v_rel >> v_eps``), smooth and zero at
    ``v_rel = 0`` (no event, no force at rest). A landing-leg shock absorber with a check valve:
    the deployment stroke (extension, driven by the gas spring) is not braked, the touchdown stroke
    (compression) is damped.

    Ports
    -----
    flange_a, flange_b : Translational.Flange
        Cylinder and rod side; ``s_rel = flange_b.s - flange_a.s`` (the stroke), ``v_rel`` its rate.
    Parameters
    ----------
    d : N.s/m
        Damping constant in compression.
    v_eps : m/s
        Width of the smooth transition between the two regimes.
    Variables
    ---------
    v_rel : m/s
        Stroke rate.
    f : N
        Tension force (MSL sign; negative: the damper resists compression).
    """

    partial = False
    d = Parameter(1.0e4, unit="N.s/m", min=0.0, description="Damping constant in compression")
    v_eps = Parameter(1.0e-3, unit="m/s", min=0.0, min_exclusive=True, description="Transition width of the one-way law")
    v_rel = Variable(0.0, unit="m/s", description="Stroke rate (= der(s_rel))")

    def equations(self):
        super().equations()
        self.eq(self.v_rel, self.der(self.s_rel))
        v = self.v_rel
        self.eq(self.f, self.d * v * 0.5 * (1.0 - v / ca.sqrt(v * v + self.v_eps ** 2)))
