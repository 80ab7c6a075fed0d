"""Rotational <-> translational transmissions: IdealGearR2T and the ideal screw (VLVLib paper Eq. 5).

Sign convention: ``flangeR`` is the rotational flange (``phi``, ``tau``), ``flangeT`` the translational
one (``s``, ``f``); both housings are fixed. Power is conserved: ``flangeR.tau*w + flangeT.f*v = 0``.
"""
from __future__ import annotations

import math

from ...core import Component, Parameter, Port
from ..rotational.interfaces import Flange as RotFlange
from .interfaces import Flange


class IdealGearR2T(Component):
    """Rotation to translation: ``flangeR.phi = ratio*flangeT.s``, ``0 = ratio*flangeR.tau + flangeT.f``.

    Ports
    -----
    flangeR : rotational Flange
    flangeT : translational Flange
    Parameters
    ----------
    ratio : rad/m
        Transmission ratio (flangeR.phi/flangeT.s).
    """

    flangeR = Port(RotFlange, "Flange of rotational shaft")
    flangeT = Port(Flange, "Flange of translational rod")
    ratio = Parameter(1.0, unit="rad/m", description="Transmission ratio (flangeR.phi/flangeT.s)")

    def gear_ratio(self):
        return self.ratio

    def equations(self):
        r = self.gear_ratio()
        self.eq(self.flangeR.phi, r * self.flangeT.s)
        self.eq(0.0, r * self.flangeR.tau + self.flangeT.f)


class IdealScrew(IdealGearR2T):
    """Ideal screw (functional roller-screw model, paper Eq. 5): ``F_s = (2*pi/p)*C_m``, ``v_s = (p/(2*pi))*w_m``.

    The nut advances the lead ``p`` per revolution: ``flangeT.s = p/(2*pi)*flangeR.phi``; the force on
    the nut is ``2*pi/p`` times the motor torque.

    Parameters
    ----------
    p : m
        Screw lead (advance per revolution, > 0).
    """

    p = Parameter(0.005, unit="m", min=1e-12, description="Screw lead (advance per revolution)")

    def gear_ratio(self):
        return 2 * math.pi / self.p
