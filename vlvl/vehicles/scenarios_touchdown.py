"""Touchdown scenarios of Callisto on its landing legs (paper §8.4, Figs 35-36): provider of
``vlvl.apps.scenarios`` (``SCENARIOS`` name -> ``Scenario`` factory).

Vehicle: :class:`~vlvl.vehicles.Callisto` with its legs (``enable_legs=True``: four ``LegSimple`` at
0, 90, 180, 270 deg), the default tanks (LOX and LH2, one slosh mode each), ``NoTvc`` (the TVC
library is a later issue) and :class:`~vlvl.contact.ContactPoints`: one contact point per foot (the
legs' ``frame_ground``) and body points (a ring of 8 on the aft skirt, and 4 lines between the legs
at 4, 8 and 12.5 m), on a flat :class:`~vlvl.contact.Ground` through the world origin.

Sequence (both scenarios): the vehicle descends at ``v_descent`` with the thrust holding its weight
(``TouchdownSequencer``: ``Thrust = m g`` along ``z_S``, ``m`` from the bus), the deployment command
is on from ``t = 0`` (the legs latch in about 1.1 s), attitude uncontrolled; at the first foot
contact the engine is cut (``touchdown``, latched) and the vehicle settles on its legs with no
thrust. ``tippedOver`` (latched) records the instant the tilt of ``z_S`` from the vertical exceeds
``tilt_tipped``.

=====================  ====================================================================
``callisto-touchdown``  nominal: tilt 2 deg about x_S and 1.5 deg about y_S, lateral velocity
                        0.3 m/s, descent 1.5 m/s: the vehicle touches on one or two legs,
                        wobbles on two legs and comes to rest upright
``callisto-tipover``    dispersed: tilt 6 deg, lateral velocity 3 m/s across the legs: the
                        feet stick, the vehicle pivots over two legs and lands on its body
=====================  ====================================================================
"""
from __future__ import annotations

import math

import casadi as ca

from ..apps.scenarios import Scenario
from ..blocks.sources import BooleanConstant, Constant
from ..contact import ContactPoints, skirt_and_side_points
from ..core import BooleanInput, BooleanOutput, Component, Parameter, RealInput, RealOutput
from ..multibody import VectorConstant
from .callisto import CALLISTO_DIAMETER, Callisto

DEG = math.pi / 180.0
G0 = 9.80665
#: Body contact points of Callisto (F_S): ring on the aft skirt, lines between the legs.
SIDE_HEIGHTS = (4.0, 8.0, 12.5)


def callisto_contact(**kw):
    """Contact variant of Callisto: four feet and the body points (``SIDE_HEIGHTS``)."""
    pts = skirt_and_side_points(CALLISTO_DIAMETER / 2, n_ring=8, z_ring=0.0, side_heights=SIDE_HEIGHTS, n_side=4)
    kw.setdefault("nFeet", 4)
    return ContactPoints(r_points=pts, **kw)


class TouchdownSequencer(Component):
    """Engine command of the touchdown scenarios: hold the weight until the first foot contact, then cut.

    Ports
    -----
    m : RealInput (kg)
        Vehicle mass from the bus. footContact : BooleanInput (nFeet). euler : RealInput (rad, 3).
    Thrust : RealOutput (N, 3)
        ``{0, 0, m g}`` before touchdown, zero after (engine frame = F_S with NoTvc).
    touchdown : BooleanOutput
        Latched at the first foot contact. tippedOver : BooleanOutput latched when the tilt
        ``acos(cos(theta) cos(phi))`` exceeds ``tilt_tipped``. tilt : RealOutput (rad).
    """

    nFeet = Parameter(4, structural=True, description="Number of feet")  # noqa: N815
    g = Parameter(G0, unit="m/s2", description="Gravity used for the hover thrust")
    tilt_tipped = Parameter(45.0 * DEG, unit="rad", description="Tilt beyond which the vehicle has tipped over")

    def __init__(self, **kw):
        super().__init__(**kw)
        n = int(self.nFeet)
        self.m = RealInput(unit="kg", description="Vehicle mass")
        self.footContact = BooleanInput(shape=(n,), description="Foot contact flags")
        self.euler = RealInput(shape=(3,), unit="rad", description="Euler angles 3-2-1")
        self.Thrust = RealOutput(shape=(3,), unit="N", description="Thrust command (engine frame)")
        self.tilt = RealOutput(unit="rad", description="Angle between z_S and the vertical")
        self.touchdown = BooleanOutput(description="First foot contact (latched)")
        self.tippedOver = BooleanOutput(description="Tilt beyond tilt_tipped (latched)")

    def equations(self):
        anyc = self.footContact[0]
        for k in range(1, int(self.nFeet)):
            anyc = ca.logic_or(anyc, self.footContact[k])
        self.eq(self.touchdown, ca.logic_or(self.pre(self.touchdown), anyc))
        cos_tilt = ca.cos(self.euler[1]) * ca.cos(self.euler[2])
        self.eq(self.tilt, ca.acos(ca.fmin(ca.fmax(cos_tilt, -1.0), 1.0)))
        self.eq(self.tippedOver, ca.logic_or(self.pre(self.tippedOver), cos_tilt < ca.cos(self.tilt_tipped)))
        T = ca.if_else(self.touchdown, 0.0, self.m * self.g)
        self.eq(self.Thrust, ca.vertcat(0.0, 0.0, T))


class CallistoTouchdown(Component):
    """Callisto on its legs with ground contact, driven by :class:`TouchdownSequencer`.

    Parameters (structural)
    -----------------------
    h0 : m
        Initial height of the F_S origin (base of the vehicle) above the ground.
    v0 : m/s (3)
        Initial velocity (world). angles0 : rad (3) initial Euler angles 3-2-1. w0 : rad/s (3, world).
    """

    h0 = Parameter(4.5, structural=True, description="Initial height of the vehicle base")
    v0 = Parameter((0.3, 0.0, -1.5), structural=True, description="Initial velocity (world)")
    angles0 = Parameter((0.0, 1.5 * DEG, 2.0 * DEG), structural=True, description="Initial Euler angles 3-2-1")
    w0 = Parameter((0.0, 0.0, 0.0), structural=True, description="Initial angular velocity (world)")

    def __init__(self, contact=None, **kw):
        super().__init__(**kw)
        self.vehicle = Callisto(enable_legs=True, contact=contact if contact is not None else callisto_contact(),
                                r_0_start=[0.0, 0.0, float(self.h0)], v_0_start=list(self.v0),
                                angles_start=list(self.angles0), w_0_start=list(self.w0))
        self.sequencer = TouchdownSequencer(nFeet=4)
        self.deploy = BooleanConstant(k=True)
        self.zeroAngle = Constant(k=0.0)
        self.noRcs = VectorConstant(k=[0.0, 0.0, 0.0])
        v, s = self.vehicle, self.sequencer
        self.connect(v.bus.mass.m, s.m)
        self.connect(v.bus.contact.footContact, s.footContact)
        self.connect(v.bus.kinematics.euler, s.euler)
        self.connect(s.Thrust, v.Thrust)
        self.connect(self.deploy.y, v.deployCmd)
        self.connect(self.zeroAngle.y, v.beta1, v.beta2)
        self.connect(self.noRcs.y, v.F_rcs, v.T_rcs)


def _plots():
    c = "vehicle.contact.bus"
    return [
        ("Attitude: Euler 3-2-1 (psi, theta, phi)", ["vehicle.bus.kinematics.euler"]),
        ("Angular rate in F_S (paper Figs 35-36)", ["vehicle.bus.kinematics.w"]),
        ("Leg-ground distance (minus the foot penetration)", [f"{c}.footPenetration"]),
        ("Normal force on each foot", [f"{c}.footForce"]),
        ("Tilt of z_S from the vertical", ["sequencer.tilt"]),
        ("Body contact force (tip-over)", [f"{c}.bodyForce"]),
        ("Deployment angle per leg", ["vehicle.legsAssembly.bus.lambda"]),
        ("Height of the vehicle base", ["vehicle.bus.kinematics.r_0[3]"]),
    ]


def _touchdown() -> Scenario:
    return Scenario(
        name="callisto-touchdown",
        description="Callisto touchdown on four legs (paper Figs 35-36): tilt 2 deg, lateral 0.3 m/s, descent "
                    "1.5 m/s; wobbles on two legs and comes to rest",
        build=CallistoTouchdown,
        t_end=8.0,
        dt_out=0.01,
        plots=_plots(),
        shade="sequencer.touchdown",
    )


def _tipover() -> Scenario:
    return Scenario(
        name="callisto-tipover",
        description="Callisto dispersed touchdown (tilt 6 deg, lateral 3 m/s): tips over onto its body "
                    "(event sequencer.tippedOver)",
        build=lambda: CallistoTouchdown(v0=(3.0, 0.0, -1.5), angles0=(0.0, 6.0 * DEG, 0.0)),
        t_end=6.0,
        dt_out=0.01,
        plots=_plots(),
        shade="sequencer.tippedOver",
    )


SCENARIOS = {
    "callisto-touchdown": _touchdown,
    "callisto-tipover": _tipover,
}
