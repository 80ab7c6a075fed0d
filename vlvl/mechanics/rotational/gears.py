"""Ideal rotational transmission (MSL Rotational.Components.IdealGear)."""
from __future__ import annotations

from ...core import Parameter, Port
from .interfaces import Flange
from .sources import PartialSupport


class IdealGear(PartialSupport):
    """Ideal gear without inertia and losses: ``phi_a = ratio*phi_b``, ``0 = ratio*flange_a.tau + flange_b.tau``.

    Angles are measured against the support (fixed unless ``use_support=True``); power is conserved,
    ``flange_a.tau*w_a + flange_b.tau*w_b = 0``.

    Ports
    -----
    flange_a, flange_b : Flange
        Input and output shaft. support : Flange, only with use_support=True.
    Parameters
    ----------
    ratio : 1
        Transmission ratio (flange_a.phi/flange_b.phi).
    """

    partial = False
    flange_a = Port(Flange, "Flange of left shaft")
    flange_b = Port(Flange, "Flange of right shaft")
    ratio = Parameter(1.0, unit="1", description="Transmission ratio (flange_a.phi/flange_b.phi)")

    def equations(self):
        ps = self.support_angle()
        self.eq(self.flange_a.phi - ps, self.ratio * (self.flange_b.phi - ps))
        self.eq(0.0, self.ratio * self.flange_a.tau + self.flange_b.tau)
        self.support_torque(-self.flange_a.tau - self.flange_b.tau)
