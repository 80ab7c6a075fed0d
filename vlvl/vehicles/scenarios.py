"""Named vehicle models and scenarios for ``vlvl run`` / ``vlvl info`` (provider of
``vlvl.apps.scenarios``: dicts ``MODELS`` name -> component factory and ``SCENARIOS`` name ->
``Scenario`` factory).

Models: ``generic-vehicle`` (:class:`GenericVehicle` with its defaults), ``callisto``
(:class:`Callisto`, the reference configuration).

Scenario ``callisto-slosh`` (after paper §8.1, Fig. 27): closed-loop flight of Callisto with the
attitude controller :class:`AttitudeController` (below) closing the loop on the vehicle bus,
phases

=========================  ============  =================================================
phase                      time [s]      what happens
=========================  ============  =================================================
ascent                     0 - 30        full thrust 40 kN, full tanks, at rest 1500 m above
                                         the ground (``START_ALTITUDE``); tilt programme
                                         (references reached in 0.2 s ramps): about ``y_S``
                                         0 -> 4 deg at 5 s, -> -2 deg at 15 s; about ``x_S``
                                         0 -> 3 deg at 8 s, -> 0 at 18 s
engine cut-off             30 - 30.5     thrust ramps down to zero
coast / boostback          30.5 - 40     zero thrust: zero longitudinal (non-gravitational)
                                         acceleration; ``suppressSloshing = true``; RCS turns
                                         the vehicle to -8 deg about ``y_S`` (boostback attitude)
re-ignition                40 - 50       thrust ramps up to 40 kN in 0.5 s; suppression released;
                                         tilt about ``y_S`` -8 -> -4 deg at 44 s
=========================  ============  =================================================

Plots: normalized pendulum angles of the LH2 and LOX tanks about ``x_S`` and ``y_S`` (the suppression
interval 30.5-40 s is named in the title and drawn with the event lines; ``controller.suppressSloshing``
has its own plot), attitude, rates, thrust and the longitudinal sensed acceleration.
"""
from __future__ import annotations

import math

import casadi as ca

from ..core.scenario import Scenario
from ..core import BooleanOutput, Component, Parameter, RealInput, RealOutput
from .callisto import Callisto
from .generic_vehicle import GenericVehicle

DEG = math.pi / 180.0
#: Start altitude of the scenario (m): the assumed vehicle has T/W = 1.02 at lift-off, too little to
#: climb and come back from a coast phase above the ground; there is no ground contact in this scenario.
START_ALTITUDE = 1500.0


def _ramp(t, t0, t1, y0, y1):
    """Linear ramp from ``y0`` (before ``t0``) to ``y1`` (after ``t1``); kinks are time events."""
    s = ca.fmin(ca.fmax((t - t0) / (t1 - t0), 0.0), 1.0)
    return y0 + (y1 - y0) * s


class AttitudeController(Component):
    """Attitude controller of the ``callisto-slosh`` scenario (continuous PD, documented here).

    Reads the vehicle bus (``bus.kinematics.euler`` = {psi, theta, phi} 3-2-1 and
    ``bus.kinematics.w``, F_S) through its inputs and writes the vehicle's commands.

    * Guidance (open loop in time): thrust magnitude ``T(t)`` and tilt references
      ``theta_ref(t)`` (about ``y_S``), ``phi_ref(t)`` (about ``x_S``), piecewise linear (see the
      module docstring); roll reference ``psi_ref = 0``.
    * Powered phases, TVC: required torques ``tau_y = I_lat (-kp (theta - theta_ref) - kd w_2)``,
      ``tau_x = I_lat (-kp (phi - phi_ref) - kd w_1)``; the gimbal point is ``d`` below the centre of
      mass, a lateral thrust ``F_x`` gives ``tau_y = -d F_x`` and ``F_y`` gives ``tau_x = d F_y``, so
      the gimbal angles are ``delta = delta_max tanh(tau / (d T_ref delta_max))`` (smooth
      saturation at ``delta_max``) and ``Thrust = T {-sin(delta_y), sin(delta_x), cos(delta_x) cos(delta_y)}``.
    * Coast, RCS: ``T_rcs = tau_max tanh(I (-kp e - kd w) / tau_max)`` on all three axes
      (``tau_max`` per axis), only while the engine is off; roll is held by the RCS in every phase.
    * ``suppressSloshing`` is true during the coast (between cut-off and re-ignition).

    Inputs: ``euler`` (rad, 3), ``w`` (rad/s, 3). Outputs: ``Thrust`` (N, 3), ``T_rcs`` (N.m, 3),
    ``suppressSloshing`` (Boolean), ``thrustMagnitude`` (N), ``theta_ref``, ``phi_ref`` (rad).
    """

    euler = RealInput(shape=(3,), unit="rad", description="Euler angles 3-2-1 from the bus")
    w = RealInput(shape=(3,), unit="rad/s", description="Angular rate in F_S from the bus")
    Thrust = RealOutput(shape=(3,), unit="N", description="Thrust command in the engine frame")
    T_rcs = RealOutput(shape=(3,), unit="N.m", description="RCS torque command in F_S")
    suppressSloshing = BooleanOutput(description="True during the coast phase")  # noqa: N815
    thrustMagnitude = RealOutput(unit="N", description="Commanded thrust magnitude")  # noqa: N815
    theta_ref = RealOutput(unit="rad", description="Tilt reference about y_S")
    phi_ref = RealOutput(unit="rad", description="Tilt reference about x_S")

    T_ascent = Parameter(40.0e3, unit="N", description="Ascent thrust")
    T_reignition = Parameter(40.0e3, unit="N", description="Thrust after re-ignition")
    t_cutoff = Parameter(30.0, unit="s", description="Engine cut-off (start of the ramp down)")
    t_reignition = Parameter(40.0, unit="s", description="Re-ignition (start of the ramp up)")
    t_ramp = Parameter(0.5, unit="s", min=1e-3, description="Thrust ramp duration")
    t_tilt = Parameter(0.2, unit="s", min=1e-3, description="Duration of the tilt reference ramps")
    theta_ascent = Parameter(4.0 * DEG, unit="rad", description="Tilt about y_S from 5 s")
    theta_dogleg = Parameter(-2.0 * DEG, unit="rad", description="Tilt about y_S from 15 s")
    phi_ascent = Parameter(3.0 * DEG, unit="rad", description="Tilt about x_S between 8 s and 18 s")
    theta_boostback = Parameter(-8.0 * DEG, unit="rad", description="Tilt about y_S for boostback")
    theta_final = Parameter(-4.0 * DEG, unit="rad", description="Tilt about y_S from 4 s after re-ignition")
    I_lat = Parameter(35000.0, unit="kg.m2", description="Lateral inertia used by the controller")
    I_roll = Parameter(500.0, unit="kg.m2", description="Roll inertia used by the controller")
    d_gimbal = Parameter(3.0, unit="m", description="Distance gimbal point - centre of mass")
    T_ref = Parameter(40.0e3, unit="N", description="Thrust used to scale the gimbal command")
    kp = Parameter(4.0, unit="1/s2", description="Proportional gain (omega_n^2: omega_n = 2 rad/s)")
    kd = Parameter(3.2, unit="1/s", description="Derivative gain (2 zeta omega_n: zeta = 0.8)")
    delta_max = Parameter(5.0 * DEG, unit="rad", description="Gimbal angle limit")
    tau_max = Parameter(600.0, unit="N.m", description="RCS torque limit per axis")

    def equations(self):
        t = self.time
        tc, tr, dt = self.t_cutoff, self.t_reignition, self.t_ramp
        T = ca.if_else(t < tr, _ramp(t, tc, tc + dt, self.T_ascent, 0.0),
                       _ramp(t, tr, tr + dt, 0.0, self.T_reignition))
        coast = ca.logic_and(t >= tc + dt, t < tr)
        tt = self.t_tilt
        theta_r = ca.if_else(
            t < tc, _ramp(t, 5.0, 5.0 + tt, 0.0, self.theta_ascent)
            + _ramp(t, 15.0, 15.0 + tt, 0.0, self.theta_dogleg - self.theta_ascent),
            _ramp(t, tc + dt, tc + dt + 3.0, self.theta_dogleg, self.theta_boostback)
            + _ramp(t, tr + 4.0, tr + 4.0 + tt, 0.0, self.theta_final - self.theta_boostback))
        phi_r = ca.if_else(t < tc, _ramp(t, 8.0, 8.0 + tt, 0.0, self.phi_ascent)
                           - _ramp(t, 18.0, 18.0 + tt, 0.0, self.phi_ascent), 0.0)
        psi, theta, phi = self.euler[0], self.euler[1], self.euler[2]
        w = self.w
        tau_x = self.I_lat * (-self.kp * (phi - phi_r) - self.kd * w[0])
        tau_y = self.I_lat * (-self.kp * (theta - theta_r) - self.kd * w[1])
        tau_z = self.I_roll * (-self.kp * psi - self.kd * w[2])
        scale = self.d_gimbal * self.T_ref * self.delta_max
        d_x = self.delta_max * ca.tanh(tau_x / scale)      # F_y = T sin(d_x): tau_x = d F_y
        d_y = self.delta_max * ca.tanh(tau_y / scale)      # F_x = -T sin(d_y): tau_y = -d F_x
        self.eq(self.Thrust, T * ca.vertcat(-ca.sin(d_y), ca.sin(d_x), ca.cos(d_x) * ca.cos(d_y)))
        tm = self.tau_max
        rcs_lat = ca.if_else(coast, 1.0, 0.0)
        self.eq(self.T_rcs, ca.vertcat(rcs_lat * tm * ca.tanh(tau_x / tm), rcs_lat * tm * ca.tanh(tau_y / tm),
                                       tm * ca.tanh(tau_z / tm)))
        self.eq(self.suppressSloshing, coast)
        self.eq(self.thrustMagnitude, T)
        self.eq(self.theta_ref, theta_r)
        self.eq(self.phi_ref, phi_r)


class CallistoSloshFlight(Component):
    """Closed loop of the ``callisto-slosh`` scenario: ``vehicle`` (Callisto with the
    ``suppressSloshing`` input) and ``controller`` (:class:`AttitudeController`) reading the bus.
    No top-level inputs; the legs are not deployed, the TVC gimbal commands are zero (the
    controller deflects the thrust vector itself, NoTvc)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        from ..blocks.sources import BooleanConstant, Constant
        from ..multibody import VectorConstant
        self.vehicle = Callisto(suppressSloshingInput=True, r_0_start=[0.0, 0.0, START_ALTITUDE])
        self.controller = AttitudeController()
        self.zeroAngle = Constant(k=0.0)
        self.noDeploy = BooleanConstant(k=False)
        self.noRcsForce = VectorConstant(k=[0.0, 0.0, 0.0])
        v, c = self.vehicle, self.controller
        self.connect(v.bus.kinematics.euler, c.euler)
        self.connect(v.bus.kinematics.w, c.w)
        self.connect(c.Thrust, v.Thrust)
        self.connect(c.T_rcs, v.T_rcs)
        self.connect(c.suppressSloshing, v.suppressSloshing)
        self.connect(self.zeroAngle.y, v.beta1, v.beta2)
        self.connect(self.noDeploy.y, v.deployCmd)
        self.connect(self.noRcsForce.y, v.F_rcs)


def _slosh_plots():
    sup = "controller.suppressSloshing"
    plots = []
    tanks_bus = "vehicle.tanksAssembly.bus"
    for k, tank in enumerate(("LOX", "LH2"), start=1):
        plots.append((f"{tank} pendulum angles about x_S, y_S / theta_max (shaded: suppressSloshing)",
                      [f"{tanks_bus}.theta1_norm[{k},1]", f"{tanks_bus}.theta1_norm[{k},2]"]))
    plots += [
        ("suppressSloshing (1 = pendula held at neutral)", [sup]),
        ("Attitude: Euler 3-2-1 (psi, theta, phi) and references",
         ["vehicle.bus.kinematics.euler", "controller.theta_ref", "controller.phi_ref"]),
        ("Angular rate in F_S", ["vehicle.bus.kinematics.w"]),
        ("Thrust command (engine frame) and magnitude", ["controller.Thrust", "controller.thrustMagnitude"]),
        ("Sensed acceleration in F_S (a[3] longitudinal)", ["vehicle.bus.kinematics.a"]),
        ("Position (world)", ["vehicle.bus.kinematics.r_0"]),
        ("Mass", ["vehicle.bus.mass.m"]),
    ]
    return plots


#: Default dispersions of ``vlvl campaign callisto-slosh`` (assumed 1-sigma values, not CALLISTO data):
#: dry mass and its centre of mass, ascent thrust, controller gain, cut-off time.
_SLOSH_CAMPAIGN = {
    "dispersions": {
        "vehicle.dryBody.m": "normal(2600, 26)",
        "vehicle.dryBody.r_CM[3]": "normal(4.0, 0.05)",
        "controller.T_ascent": "tnormal(40000, 400, 38800, 41200)",
        "controller.kp": "uniform(3.2, 4.8)",
        "controller.t_cutoff": "uniform(29.0, 31.0)",
    },
    "metrics": {
        "max_slosh_norm": "maxabs:vehicle.tanksAssembly.bus.theta1_norm",
        "max_tilt": "maxabs:vehicle.bus.kinematics.euler[2]",
        "apogee": "max:vehicle.bus.kinematics.r_0[3]",
        "final_mass": "final:vehicle.bus.mass.m",
    },
    "criteria": {"max_slosh_norm": ("<", 1.0)},
}


def _callisto_slosh() -> Scenario:
    return Scenario(
        name="callisto-slosh",
        description="Callisto closed-loop flight (paper Fig. 27): ascent, cut-off, coast/boostback with "
                    "suppressSloshing, re-ignition; LH2/LOX pendulum angles",
        build=CallistoSloshFlight,
        t_end=50.0,
        dt_out=0.02,
        plots=_slosh_plots(),
        shade="controller.suppressSloshing",
        campaign=_SLOSH_CAMPAIGN,
    )


MODELS = {
    "generic-vehicle": GenericVehicle,
    "callisto": Callisto,
}

SCENARIOS = {
    "callisto-slosh": _callisto_slosh,
}
