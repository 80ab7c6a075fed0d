"""Touchdown scenarios of Callisto on its landing legs (paper §8.4, Figs 35-36): provider of
``vlvl.apps.scenarios`` (``SCENARIOS`` name -> ``Scenario`` factory).

Vehicle: :class:`~vlvl.vehicles.Callisto` with its legs (``enable_legs=True``: four ``LegSimple`` at
0, 90, 180, 270 deg), the default tanks (LOX and LH2, one slosh mode each, ``LOAD`` = 20 % of the lift-off
load), ``NoTvc`` (ideal gimbal) and :class:`~vlvl.contact.ContactPoints`: one contact point per foot (the
legs' ``frame_ground``) and body points (a ring of 8 on the aft skirt, and 4 lines between the legs
at 4, 8 and 12.5 m), on a :class:`~vlvl.contact.Ground` through the world origin, flat by default; its
slopes about x and y are the tunable ``vehicle.ground.roll_amplitude`` and ``pitch_amplitude`` (rad: the
deck form of Ground at zero frequency and phase pi/2), dispersed by the default campaign.

Sequence (both scenarios): the vehicle descends at ``v_descent`` with the engine holding its weight
along the world vertical (``TouchdownSequencer``: the thrust vector ``R (0, 0, m g)`` in F_S with ``m``
from the bus, ``R`` from the Euler angles, and the RCS torque that cancels its moment about the centre
of mass, so the vehicle keeps its attitude and its lateral velocity), the deployment command is on
from ``t = 0`` (the legs latch in about 0.9 s), attitude uncontrolled; at the first foot contact the
engine and the RCS are cut (``touchdown``, latched) and the vehicle settles on its legs with no
thrust. ``tippedOver`` (latched) records the instant the tilt of ``z_S`` from the vertical exceeds
``tilt_tipped``.

=====================  ====================================================================
``callisto-touchdown``  nominal: tilt 2 deg about x_S and 1.5 deg about y_S, lateral velocity
                        0.3 m/s, descent 1.5 m/s: the vehicle touches on one or two legs,
                        wobbles on two legs and stays upright, the rocking decaying
``callisto-tipover``    dispersed: tilt 6 deg, lateral velocity 3 m/s across the legs, and the
                        thrust along the tilted axis (``thrust_along_body``): it accelerates
                        sideways during the descent (about 5.4 m/s at touchdown), the foot
                        sticks, the vehicle pivots over it and tips over; the run ends at
                        4.7 s (about 60 deg), before the body reaches the ground: integrating
                        on through the next seconds stalls in the solver (open defect)
=====================  ====================================================================
"""
from __future__ import annotations

import math

import casadi as ca

from ..core.scenario import Scenario
from ..blocks.sources import BooleanConstant, Constant
from ..contact import ContactPoints, Ground, skirt_and_side_points
from ..core import BooleanInput, BooleanOutput, Component, Parameter, RealInput, RealOutput
from ..multibody import VectorConstant
from .callisto import callisto_legs, CALLISTO_DIAMETER, Callisto, propellant_load

DEG = math.pi / 180.0
G0 = 9.80665
#: Body contact points of Callisto (F_S): ring on the aft skirt, lines between the legs.
SIDE_HEIGHTS = (4.0, 8.0, 12.5)
#: Solver tolerances of the touchdown scenarios (rtol, atol): the penalty laws make the default
#: 1e-8/1e-10 resolve millimetre penetrations to the nanometre at many times the cost.
SOLVER_TOL = (1e-6, 1e-6)
#: IDACalcIC horizon of the touchdown runs (output intervals; ``Model.simulate(ic_horizon=...)``): with
#: IDAS's default CalcIC's line search fails on consistent points after contact events.
IC_HORIZON = 1e-3
#: Propellant on board at the start of the touchdown scenarios, fraction of the lift-off load (assumed).
LOAD = 0.2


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
    r_CM : RealInput (m, 3)
        Centre of mass from the bus (F_S).
    Thrust : RealOutput (N, 3)
        The weight along the world vertical, resolved in F_S, before touchdown; zero after (engine
        frame = F_S with NoTvc). T_rcs : RealOutput (N.m, 3) minus its moment about the centre of mass.
    Parameters
    ----------
    r_gimbal : m (3)
        Point where the thrust acts (the vehicle's ``r_gimbal``).
    thrustAlongBody : bool (structural)
        Thrust ``m g`` along ``z_S`` instead of the world vertical (a vehicle that does not correct
        its thrust direction: tilted, it accelerates sideways at ``g tan(tilt)``).
    touchdown : BooleanOutput
        Latched at the first foot contact. tippedOver : BooleanOutput latched when the tilt
        ``acos(cos(theta) cos(phi))`` exceeds ``tilt_tipped``. tilt : RealOutput (rad).
    """

    nFeet = Parameter(4, structural=True, description="Number of feet")  # noqa: N815
    g = Parameter(G0, unit="m/s2", description="Gravity used for the hover thrust")
    tilt_tipped = Parameter(45.0 * DEG, unit="rad", description="Tilt beyond which the vehicle has tipped over")

    r_gimbal = Parameter((0.0, 0.0, 0.0), unit="m", shape=(3,), description="Thrust point in F_S")
    thrustAlongBody = Parameter(False, structural=True,  # noqa: N815
                                description="Thrust m g along z_S instead of the world vertical")

    def __init__(self, **kw):
        super().__init__(**kw)
        n = int(self.nFeet)
        self.m = RealInput(unit="kg", description="Vehicle mass")
        self.r_CM = RealInput(shape=(3,), unit="m", description="Centre of mass in F_S")
        self.T_rcs = RealOutput(shape=(3,), unit="N.m", description="RCS torque cancelling the thrust moment (F_S)")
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
        theta, phi = self.euler[1], self.euler[2]
        # third column of R = R_x(phi) R_y(theta) R_z(psi) (world to F_S): the world vertical in F_S
        up = ca.vertcat(-ca.sin(theta), ca.sin(phi) * ca.cos(theta), ca.cos(phi) * ca.cos(theta))
        cos_tilt = up[2]
        # atan2(|up x e_z|, up . e_z), with a 1e-30 floor under the root: acos(cos_tilt) and a plain
        # norm have an infinite derivative at zero tilt (a NaN Newton step from an upright start)
        self.eq(self.tilt, ca.atan2(ca.sqrt(up[0] ** 2 + up[1] ** 2 + 1e-30), cos_tilt))
        self.eq(self.tippedOver, ca.logic_or(self.pre(self.tippedOver), cos_tilt < ca.cos(self.tilt_tipped)))
        if self.thrustAlongBody:          # a tilted vehicle then accelerates sideways: g tan(tilt)
            up = ca.vertcat(0.0, 0.0, 1.0)
        T = ca.if_else(self.touchdown, 0.0, self.m * self.g) * up
        self.eq(self.Thrust, T)
        self.eq(self.T_rcs, -ca.cross(self.r_gimbal - self.r_CM, T))


class CallistoTouchdown(Component):
    """Callisto on its legs with ground contact, driven by :class:`TouchdownSequencer`.

    Parameters (structural)
    -----------------------
    h0 : m
        Initial height of the F_S origin (base of the vehicle) above the ground.
    v0 : m/s (3)
        Initial velocity (world). angles0 : rad (3) initial Euler angles 3-2-1. w0 : rad/s (3, world).
    load : 1
        Propellant on board at the start, as a fraction of the lift-off load (assumed 0.2: a
        landing keeps a margin; with full tanks the touchdown sets LOX sloshing at 25 deg).
    thrust_along_body : bool
        :class:`TouchdownSequencer` thrusts along ``z_S`` (default: along the world vertical).
    legs_deployed : bool
        Start with the legs deployed and latched (``LegSimple.deployed``): the vehicle can start
        just above the ground, skipping the deployment phase.
    """

    h0 = Parameter(4.5, structural=True, description="Initial height of the vehicle base")
    v0 = Parameter((0.3, 0.0, -1.5), structural=True, description="Initial velocity (world)")
    angles0 = Parameter((0.0, 1.5 * DEG, 2.0 * DEG), structural=True, description="Initial Euler angles 3-2-1")
    w0 = Parameter((0.0, 0.0, 0.0), structural=True, description="Initial angular velocity (world)")
    load = Parameter(LOAD, structural=True, description="Propellant on board, fraction of the lift-off load")
    thrust_along_body = Parameter(False, structural=True, description="Sequencer thrust along z_S")
    legs_deployed = Parameter(False, structural=True, description="Start with the legs deployed and latched")

    def __init__(self, contact=None, **kw):
        super().__init__(**kw)
        # the deck form of Ground at zero frequency: roll(t) = roll_amplitude, pitch(t) = pitch_amplitude
        # (tunable slopes about x and y, default flat), so a campaign can disperse the slope
        ground = Ground(moving=True, roll_phase=math.pi / 2, pitch_phase=math.pi / 2)
        self.vehicle = Callisto(enable_legs=True, load=float(self.load), ground=ground,
                                legsAssembly=callisto_legs(deployed=bool(self.legs_deployed)),
                                contact=contact if contact is not None else callisto_contact(),
                                r_0_start=[0.0, 0.0, float(self.h0)], v_0_start=list(self.v0),
                                angles_start=list(self.angles0), w_0_start=list(self.w0))
        self.sequencer = TouchdownSequencer(nFeet=4, thrustAlongBody=bool(self.thrust_along_body),
                                            r_gimbal=list(map(float, self.vehicle.parameter_value("r_gimbal"))))
        self.deploy = BooleanConstant(k=True)
        self.zeroAngle = Constant(k=0.0)
        self.noRcs = VectorConstant(k=[0.0, 0.0, 0.0])
        v, s = self.vehicle, self.sequencer
        self.connect(v.bus.mass.m, s.m)
        self.connect(v.bus.contact.footContact, s.footContact)
        self.connect(v.bus.kinematics.euler, s.euler)
        self.connect(v.bus.mass.r_CM, s.r_CM)
        self.connect(s.Thrust, v.Thrust)
        self.connect(s.T_rcs, v.T_rcs)
        self.connect(self.deploy.y, v.deployCmd)
        self.connect(self.zeroAngle.y, v.beta1, v.beta2)
        self.connect(self.noRcs.y, v.F_rcs)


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


#: Default dispersions of ``vlvl campaign callisto-touchdown`` (assumed 1-sigma values, not CALLISTO data),
#: about the nominal start: descent and lateral velocity of F_S, attitude through the quaternion start
#: (``Q[1]``, ``Q[2]`` ~ sin of half the roll and pitch angles; the orientation is ``from_Q(Q)/|Q|^2``, exact
#: for any norm), body rates, the propellant load (LOX and LH2 together: one common factor, rho = 1), the
#: ground slope about x and y (the deck's roll and pitch amplitudes at zero frequency) and each leg's
#: deployment delay.
_Q1, _Q2 = math.sin(1.0 * DEG), math.sin(0.75 * DEG)     # nominal roll 2 deg, pitch 1.5 deg (half angles)
_LOAD = propellant_load(LOAD)
_TOUCHDOWN_CAMPAIGN = {
    "dispersions": {
        "vehicle.body.v_0[3]": "tnormal(-1.5, 0.25, -2.5, -0.5)",
        "vehicle.body.v_0[1]": "normal(0.3, 0.3)",
        "vehicle.body.v_0[2]": "normal(0.0, 0.3)",
        "vehicle.body.Q[1]": f"normal({_Q1:.6g}, {math.sin(0.5 * DEG):.6g})",
        "vehicle.body.Q[2]": f"normal({_Q2:.6g}, {math.sin(0.5 * DEG):.6g})",
        "vehicle.body.w_a[1]": "normal(0, 0.01)",
        "vehicle.body.w_a[2]": "normal(0, 0.01)",
        ("vehicle.tanksAssembly.tank[1].tables.m_liq", "vehicle.tanksAssembly.tank[2].tables.m_liq"):
            (f"correlated({_LOAD['LOX']:g}, {_LOAD['LH2']:g}; {0.1 * _LOAD['LOX']:g}, {0.1 * _LOAD['LH2']:g}; 1)"),
        "vehicle.ground.roll_amplitude": f"normal(0, {1.0 * DEG:.6g})",
        "vehicle.ground.pitch_amplitude": f"normal(0, {1.0 * DEG:.6g})",
        **{f"vehicle.legsAssembly.leg[{k}].delay": "uniform(0, 0.2)" for k in range(1, 5)},
    },
    "metrics": {
        "touchdown_vz": "min:vehicle.bus.kinematics.v_0[3]",
        "max_tilt": "max:sequencer.tilt",
        "tipped_over": "final:sequencer.tippedOver",
        "max_foot_force": "max:vehicle.contact.bus.footForce",
        "max_stroke": "max:vehicle.legsAssembly.bus.stroke",
        "max_body_force": "max:vehicle.contact.bus.bodyForce",
        "final_x": "final:vehicle.bus.kinematics.r_0[1]",
        "final_y": "final:vehicle.bus.kinematics.r_0[2]",
    },
    "criteria": {"tipped_over": ("<", 0.5), "max_tilt": ("<", 10.0 * DEG)},
}


def _scenario(name, description, build, t_end, shade="sequencer.touchdown", **kw) -> Scenario:
    """A touchdown scenario: the common output grid, plots and solver options of the family."""
    return Scenario(name=name, description=description, build=build, t_end=t_end, dt_out=0.01, plots=_plots(),
                    shade=shade, rtol=SOLVER_TOL[0], atol=SOLVER_TOL[1], ic_horizon=IC_HORIZON, **kw)


def _touchdown() -> Scenario:
    return _scenario("callisto-touchdown",
                     "Callisto touchdown on four legs (paper Figs 35-36): tilt 2.5 deg, lateral 0.3 m/s, descent "
                     "1.5 m/s; wobbles on two legs, the rocking decaying",
                     CallistoTouchdown, 8.0, campaign=_TOUCHDOWN_CAMPAIGN)


def _tipover() -> Scenario:
    return _scenario("callisto-tipover",
                     "Callisto dispersed touchdown (tilt 6 deg, lateral 3 m/s, thrust along the tilted axis: "
                     "about 5.4 m/s sideways at touchdown): pivots over one foot and tips over (event "
                     "sequencer.tippedOver at 45 deg); the run ends at 4.7 s (about 60 deg), before the body "
                     "reaches the ground",
                     lambda: CallistoTouchdown(v0=(3.0, 0.0, -1.5), angles0=(0.0, 6.0 * DEG, 0.0),
                                               thrust_along_body=True),
                     4.7, shade="sequencer.tippedOver")


#: Start of ``callisto-standing``: feet this far above the ground, descending at this speed (m, m/s).
STANDING_CLEARANCE, STANDING_DESCENT = 0.01, 0.2


def standing_start_height(clearance: float = STANDING_CLEARANCE) -> float:
    """Height of the F_S origin that puts the deployed, unloaded feet ``clearance`` above the ground
    (closed form of the leg loop at the latch angle, :meth:`~vlvl.legs.LegGeometry.foot`)."""
    from ..legs import LegGeometry
    g = LegGeometry()
    return -float(g.foot(g.lambda_latch)[1]) + float(clearance)


def _standing() -> Scenario:
    return _scenario("callisto-standing",
                     f"Callisto with its legs deployed and latched from the start, upright, feet "
                     f"{STANDING_CLEARANCE * 100:g} cm above the ground at {STANDING_DESCENT:g} m/s, engine cut at "
                     f"the first foot contact: it settles on its legs within a second (the rest state: foot forces "
                     f"= weight, static penetrations)",
                     lambda: CallistoTouchdown(h0=standing_start_height(), v0=(0.0, 0.0, -STANDING_DESCENT),
                                               angles0=(0.0, 0.0, 0.0), legs_deployed=True),
                     2.0)


SCENARIOS = {
    "callisto-touchdown": _touchdown,
    "callisto-tipover": _tipover,
    "callisto-standing": _standing,
}
