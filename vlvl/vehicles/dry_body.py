"""DryBody: the propellant-free structure of a vehicle (paper §3: structural mass and inertia)."""
from __future__ import annotations

import casadi as ca

from ..buses.mass_properties import MassPart
from ..core import Component, Parameter, Port, RealOutput
from ..multibody import Body
from ..multibody.frames import Frame_a


class DryBody(Component):
    """Rigid structural mass of the vehicle (everything but the propellant), attached to F_S.

    The mass properties are parameters (tunable without recompiling). They are also written to
    outputs so that the vehicle can sum them with the liquid on the bus.

    Ports
    -----
    frame_a : Frame
        The structure frame F_S.
    mass : RealOutput (kg)
        Dry mass ``m``.
    centreOfMass : RealOutput (m, 3)
        Dry centre of mass ``r_CM`` resolved in F_S.
    inertia : RealOutput (kg.m2, 6)
        ``{I_11, I_22, I_33, I_21, I_31, I_32}`` about the dry centre of mass, resolved in F_S.
    Parameters
    ----------
    m : kg
        Dry mass.
    r_CM : m
        Vector from the F_S origin to the dry centre of mass, resolved in F_S.
    I_11, I_22, I_33, I_21, I_31, I_32 : kg.m2
        Inertia tensor elements about the dry centre of mass, resolved in F_S.
    """

    frame_a = Port(Frame_a, "Structure frame F_S")
    m = Parameter(1000.0, unit="kg", min=0.0, description="Dry mass")
    r_CM = Parameter([0.0, 0.0, 2.0], unit="m", description="Dry centre of mass from the F_S origin, in F_S")
    I_11 = Parameter(1500.0, unit="kg.m2", min=0.0, description="Dry inertia (1,1) about the dry CoM")
    I_22 = Parameter(1500.0, unit="kg.m2", min=0.0, description="Dry inertia (2,2) about the dry CoM")
    I_33 = Parameter(150.0, unit="kg.m2", min=0.0, description="Dry inertia (3,3) about the dry CoM")
    I_21 = Parameter(0.0, unit="kg.m2", description="Dry inertia (2,1) about the dry CoM")
    I_31 = Parameter(0.0, unit="kg.m2", description="Dry inertia (3,1) about the dry CoM")
    I_32 = Parameter(0.0, unit="kg.m2", description="Dry inertia (3,2) about the dry CoM")
    mass = RealOutput(unit="kg", description="Dry mass")
    centreOfMass = RealOutput(shape=(3,), unit="m", description="Dry centre of mass in F_S")  # noqa: N815
    inertia = RealOutput(shape=(6,), unit="kg.m2", description="Dry inertia about the dry CoM, F_S")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.body = Body(m=self.m, r_CM=self.r_CM, I_11=self.I_11, I_22=self.I_22, I_33=self.I_33,
                         I_21=self.I_21, I_31=self.I_31, I_32=self.I_32)
        self.connect(self.frame_a, self.body.frame_a)

    def mass_parts(self) -> list:
        """The dry structure as one mass part (:mod:`vlvl.buses.mass_properties`)."""
        return [MassPart(self.path or "dryBody", self.mass, self.centreOfMass, self.inertia)]

    def equations(self):
        self.eq(self.mass, self.m)
        self.eq(self.centreOfMass, self.r_CM)
        self.eq(self.inertia, ca.vertcat(self.I_11, self.I_22, self.I_33, self.I_21, self.I_31, self.I_32))
