"""Rotational components: Fixed, Inertia, Spring, Damper, SpringDamper."""
from __future__ import annotations

from ...core import Component, Parameter, Port, Variable
from .interfaces import Flange, PartialCompliant, PartialCompliantWithRelativeStates, PartialTwoFlanges


class Fixed(Component):
    """Flange fixed at angle ``phi0``.

    Ports
    -----
    flange : Flange
    Parameters
    ----------
    phi0 : rad
        Fixed offset angle of housing.
    """

    flange = Port(Flange)
    phi0 = Parameter(0.0, unit="rad", description="Fixed offset angle of housing")

    def equations(self):
        self.eq(self.flange.phi, self.phi0)


class Inertia(PartialTwoFlanges):
    """1-D rotational inertia: ``J * der(w) = flange_a.tau + flange_b.tau``.

    Ports
    -----
    flange_a, flange_b : Flange
        Rigidly attached (same angle).
    Parameters
    ----------
    J : kg.m2
        Moment of inertia.
    Variables
    ---------
    phi : rad
        Absolute rotation angle. w : rad/s angular velocity. a : rad/s2 angular acceleration.
    """

    partial = False
    J = Parameter(1.0, unit="kg.m2", min=0.0, min_exclusive=True, description="Moment of inertia")
    phi = Variable(0.0, unit="rad", description="Absolute rotation angle of component")
    w = Variable(0.0, unit="rad/s", description="Absolute angular velocity of component (= der(phi))")
    a = Variable(0.0, unit="rad/s2", description="Absolute angular acceleration of component (= der(w))")

    def equations(self):
        self.eq(self.flange_a.phi, self.phi)
        self.eq(self.flange_b.phi, self.phi)
        self.eq(self.w, self.der(self.phi))
        self.eq(self.a, self.der(self.w))
        self.eq(self.J * self.a, self.flange_a.tau + self.flange_b.tau)


class Spring(PartialCompliant):
    """Linear 1-D rotational spring: ``tau = c * (phi_rel - phi_rel0)``.

    Parameters
    ----------
    c : N.m/rad
        Spring constant. phi_rel0 : rad unstretched spring angle.
    """

    partial = False
    c = Parameter(1.0e5, unit="N.m/rad", min=0.0, description="Spring constant")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")

    def equations(self):
        super().equations()
        self.eq(self.tau, self.c * (self.phi_rel - self.phi_rel0))


class Damper(PartialCompliantWithRelativeStates):
    """Linear 1-D rotational damper: ``tau = d * w_rel``.

    Parameters
    ----------
    d : N.m.s/rad
        Damping constant.
    """

    partial = False
    d = Parameter(0.0, unit="N.m.s/rad", min=0.0, description="Damping constant")

    def equations(self):
        super().equations()
        self.eq(self.tau, self.d * self.w_rel)


class SpringDamper(PartialCompliantWithRelativeStates):
    """Linear spring and damper in parallel: ``tau = c*(phi_rel - phi_rel0) + d*w_rel``."""

    partial = False
    c = Parameter(1.0e5, unit="N.m/rad", min=0.0, description="Spring constant")
    d = Parameter(0.0, unit="N.m.s/rad", min=0.0, description="Damping constant")
    phi_rel0 = Parameter(0.0, unit="rad", description="Unstretched spring angle")

    def equations(self):
        super().equations()
        self.eq(self.tau, self.c * (self.phi_rel - self.phi_rel0) + self.d * self.w_rel)
