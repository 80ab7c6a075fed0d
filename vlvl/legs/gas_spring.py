"""Pneumatic force of the primary strut (paper §6.1: "a telescopic rod ... which operates thanks to a
pneumatic force F_p"; CALLISTO uses a helium-based system, footnote 20)."""
from __future__ import annotations

import casadi as ca

from ..core import Parameter, Variable
from ..mechanics.translational.interfaces import PartialCompliant


class GasSpring(PartialCompliant):
    """Closed gas volume pushing a piston: polytropic gas spring between two translational flanges.

    The gas is compressed or expanded polytropically from its stowed state ``(p0, V0)``: with
    ``x = s_rel - s_rel0`` the extension from the stowed length,

        V = V0 + A x,    p = p0 (V0 / V)^n,    F_p = A (p - p_amb),

    and the flanges are pushed apart by ``F_p`` (``flange_b.f = f = -F_p``, MSL sign: ``f`` is the
    tension). Isothermal gas is ``n = 1``, adiabatic helium ``n = 5/3``; a fast deployment stroke
    lies in between. There is no gas flow and no friction; the model is valid while ``V > 0``.

    Ports
    -----
    flange_a, flange_b : Translational.Flange
        Bearing (cylinder) and rod (piston) side; ``s_rel = flange_b.s - flange_a.s``.
    Parameters
    ----------
    A : m2
        Piston area.
    p0 : Pa
        Absolute gas pressure at the stowed length.
    V0 : m3
        Gas volume at the stowed length (the accumulator and the cylinder).
    n : 1
        Polytropic exponent.
    p_amb : Pa
        Ambient pressure acting on the other side of the piston.
    s_rel0 : m
        Stowed length (``s_rel`` at which ``V = V0``).
    Variables
    ---------
    x : m
        Extension from the stowed length. V : m3 gas volume. p : Pa gas pressure.
    F_p : N
        Pneumatic force (positive: extends the strut).
    """

    partial = False
    A = Parameter(1.2566e-3, unit="m2", min=0.0, description="Piston area")
    p0 = Parameter(1.7e6, unit="Pa", min=0.0, description="Absolute gas pressure at the stowed length")
    V0 = Parameter(5.0e-4, unit="m3", min=0.0, description="Gas volume at the stowed length")
    n = Parameter(1.4, unit="1", min=1.0, description="Polytropic exponent")
    p_amb = Parameter(1.01325e5, unit="Pa", min=0.0, description="Ambient pressure")
    s_rel0 = Parameter(0.0, unit="m", description="Stowed length (V = V0)")
    x = Variable(0.0, unit="m", description="Extension from the stowed length")
    V = Variable(5.0e-4, unit="m3", nominal=1.0e-3, description="Gas volume")
    p = Variable(1.7e6, unit="Pa", nominal=1.0e6, description="Gas pressure (absolute)")
    F_p = Variable(0.0, unit="N", nominal=1.0e3, description="Pneumatic force, positive when it extends the strut")

    def equations(self):
        super().equations()
        self.eq(self.x, self.s_rel - self.s_rel0)
        # written in ratios of the stowed state (residuals of order one, whatever the units)
        self.eq(self.V / self.V0, 1.0 + self.A * self.x / self.V0)
        self.eq(self.p / self.p0, (self.V0 / self.V) ** self.n, "polytropic law p V^n = p0 V0^n")
        self.eq(self.F_p, self.A * (self.p - self.p_amb))
        self.eq(self.f, -self.F_p)

    @staticmethod
    def force(x, A, p0, V0, n, p_amb):
        """Closed form ``F_p(x)`` (numpy or float), the same law as the equations."""
        return A * (p0 * (V0 / (V0 + A * x)) ** n - p_amb)
