"""Connector and partial models of the rotational domain (MSL Mechanics.Rotational.Interfaces)."""
from __future__ import annotations

from ...core import Component, Connector, Flow, Port, Potential, Variable


class Flange(Connector):
    """Rotational flange.

    Variables
    ---------
    phi : rad
        Absolute rotation angle of the flange.
    tau : N.m
        Cut torque into the component, positive about the rotation axis.
    """

    domain = "Rotational"
    phi = Potential(unit="rad", description="Absolute rotation angle of flange")
    tau = Flow(unit="N.m", description="Cut torque in the flange")


class PartialTwoFlanges(Component):
    """Two rotational flanges, ``flange_a`` and ``flange_b``."""

    partial = True
    flange_a = Port(Flange, "Flange of left shaft")
    flange_b = Port(Flange, "Flange of right shaft")


class PartialCompliant(PartialTwoFlanges):
    """Compliant connection: ``phi_rel = flange_b.phi - flange_a.phi``, ``flange_b.tau = tau = -flange_a.tau``.

    Variables
    ---------
    phi_rel : rad
        Relative rotation angle.
    tau : N.m
        Torque between flanges (= flange_b.tau).
    """

    partial = True
    phi_rel = Variable(0.0, unit="rad", description="Relative rotation angle (= flange_b.phi - flange_a.phi)")
    tau = Variable(unit="N.m", description="Torque between flanges (= flange_b.tau)")

    def equations(self):
        self.eq(self.phi_rel, self.flange_b.phi - self.flange_a.phi)
        self.eq(self.flange_b.tau, self.tau)
        self.eq(self.flange_a.tau, -self.tau)


class PartialCompliantWithRelativeStates(PartialCompliant):
    """Compliant connection with ``w_rel = der(phi_rel)`` and ``a_rel = der(w_rel)``."""

    partial = True
    w_rel = Variable(0.0, unit="rad/s", description="Relative angular velocity (= der(phi_rel))")
    a_rel = Variable(0.0, unit="rad/s2", description="Relative angular acceleration (= der(w_rel))")

    def equations(self):
        super().equations()
        self.eq(self.w_rel, self.der(self.phi_rel))
        self.eq(self.a_rel, self.der(self.w_rel))
