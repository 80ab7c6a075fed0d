"""Translational components: Fixed, Mass, Spring, Damper, SpringDamper."""
from __future__ import annotations

from ...core import Component, Parameter, Port, Variable
from .interfaces import Flange, PartialCompliant, PartialRigid


class Fixed(Component):
    """Flange fixed at position ``s0``.

    Ports
    -----
    flange : Flange
    Parameters
    ----------
    s0 : m
        Fixed offset position.
    """

    flange = Port(Flange)
    s0 = Parameter(0.0, unit="m", description="Fixed offset position of housing")

    def equations(self):
        self.eq(self.flange.s, self.s0)


class Mass(PartialRigid):
    """Sliding mass with inertia: ``m * der(v) = flange_a.f + flange_b.f``.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    m : kg
        Mass of the sliding body.
    L : m
        Length of component, from left to right flange.
    Variables
    ---------
    s : m
        Position of the centre. v : m/s velocity. a : m/s2 acceleration.
    """

    partial = False
    m = Parameter(1.0, unit="kg", min=0.0, min_exclusive=True, description="Mass of the sliding mass")
    v = Variable(0.0, unit="m/s", description="Absolute velocity of component")
    a = Variable(0.0, unit="m/s2", description="Absolute acceleration of component")

    def equations(self):
        super().equations()
        self.eq(self.v, self.der(self.s))
        self.eq(self.a, self.der(self.v))
        self.eq(self.m * self.a, self.flange_a.f + self.flange_b.f)


class Spring(PartialCompliant):
    """Linear 1-D spring: ``f = c * (s_rel - s_rel0)``.

    Parameters
    ----------
    c : N/m
        Spring constant. s_rel0 : m unstretched length.
    """

    partial = False
    c = Parameter(1.0, unit="N/m", min=0.0, description="Spring constant")
    s_rel0 = Parameter(0.0, unit="m", description="Unstretched spring length")

    def equations(self):
        super().equations()
        self.eq(self.f, self.c * (self.s_rel - self.s_rel0))


class Damper(PartialCompliant):
    """Linear 1-D damper: ``f = d * der(s_rel)``.

    Parameters
    ----------
    d : N.s/m
        Damping constant.
    Variables
    ---------
    v_rel : m/s
        Relative velocity.
    """

    partial = False
    d = Parameter(0.0, unit="N.s/m", min=0.0, description="Damping constant")
    v_rel = Variable(0.0, unit="m/s", description="Relative velocity (= der(s_rel))")

    def equations(self):
        super().equations()
        self.eq(self.v_rel, self.der(self.s_rel))
        self.eq(self.f, self.d * self.v_rel)


class SpringDamper(PartialCompliant):
    """Linear spring and damper in parallel: ``f = c*(s_rel - s_rel0) + d*v_rel``."""

    partial = False
    c = Parameter(1.0, unit="N/m", min=0.0, description="Spring constant")
    d = Parameter(0.0, unit="N.s/m", min=0.0, description="Damping constant")
    s_rel0 = Parameter(0.0, unit="m", description="Unstretched spring length")
    v_rel = Variable(0.0, unit="m/s", description="Relative velocity (= der(s_rel))")

    def equations(self):
        super().equations()
        self.eq(self.v_rel, self.der(self.s_rel))
        self.eq(self.f, self.c * (self.s_rel - self.s_rel0) + self.d * self.v_rel)
