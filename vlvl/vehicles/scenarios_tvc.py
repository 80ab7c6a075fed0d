"""Scenario ``callisto-tvc`` (provider of ``vlvl.apps.scenarios``): the closed-loop flight of
``callisto-slosh`` (ascent with the tilt programme, cut-off, coast with RCS and suppressSloshing,
re-ignition) with the thrust vectored by the engine gimbal: the attitude controller's gimbal commands
go through the TVC (``Callisto(enable_tvc=True)``: two EMAs driving the engine on its gimbal), and the
thrust acts along the actual nozzle axis.

Controller (:class:`TvcAttitudeController`): the PD law of
:class:`~vlvl.vehicles.scenarios.AttitudeController` (same gains, limits and guidance); instead of
deflecting the thrust vector in the engine frame it outputs the gimbal angles
``beta1 = -delta_x``, ``beta2 = -delta_y``, zero during the coast (the gimbal is centred while the engine
is off) (engine axis ``{sin beta2, -sin beta1 cos beta2,
cos beta1 cos beta2}`` = the NoTvc thrust direction ``{-sin delta_y, sin delta_x cos delta_y, ...}``;
``vlvl/tvc/geometry.py``) and the thrust ``{0, 0, T}`` along the engine axis.

Plots: commanded vs actual gimbal angles, stroke commands vs strokes, actuator forces, motor currents
(EMAs with a motor), attitude and references, rates, thrust.
"""
from __future__ import annotations

import casadi as ca

from ..core.scenario import Scenario
from ..core import Component, RealInput, RealOutput
from .callisto import Callisto
from .scenarios import START_ALTITUDE, AttitudeController


class TvcAttitudeController(AttitudeController):
    """:class:`~vlvl.vehicles.scenarios.AttitudeController` with gimbal outputs.

    Outputs in addition: ``beta1``, ``beta2`` (rad, gimbal commands about the engine frame's x and y,
    ``-delta_x`` and ``-delta_y`` of the PD law in the powered phases and the thrust ramps, zero during
    the coast (``suppressSloshing`` true, engine off): the EMAs centre the engine while it is off instead
    of swinging it against the RCS) and ``ThrustEngine`` (N, 3: ``{0, 0, T}``, the thrust
    along the engine axis). ``Thrust`` keeps the NoTvc meaning (thrust vector deflected in F_S).
    """

    def __init__(self, **kw):
        super().__init__(**kw)
        self.beta1 = RealOutput(unit="rad", description="Gimbal command about x_E (= -delta_x)")
        self.beta2 = RealOutput(unit="rad", description="Gimbal command about y_E (= -delta_y)")
        self.ThrustEngine = RealOutput(shape=(3,), unit="N", description="Thrust along the engine axis")

    def equations(self):
        super().equations()
        # the PD law and smooth saturation of AttitudeController.equations (same expressions)
        w = self.w
        phi, theta = self.euler[2], self.euler[1]
        tau_x = self.I_lat * (-self.kp * (phi - self.phi_ref) - self.kd * w[0])
        tau_y = self.I_lat * (-self.kp * (theta - self.theta_ref) - self.kd * w[1])
        scale = self.d_gimbal * self.T_ref * self.delta_max
        # the gimbal is centred during the coast (engine off, the RCS holds the attitude): zero commands
        # while suppressSloshing is true (from the end of the cut-off ramp to the re-ignition)
        coast = self.suppressSloshing
        self.eq(self.beta1, ca.if_else(coast, 0.0, -self.delta_max * ca.tanh(tau_x / scale)))
        self.eq(self.beta2, ca.if_else(coast, 0.0, -self.delta_max * ca.tanh(tau_y / scale)))
        self.eq(self.ThrustEngine, ca.vertcat(0.0, 0.0, self.thrustMagnitude))


class CallistoTvcFlight(Component):
    """Closed loop of ``callisto-tvc``: ``vehicle`` (Callisto with its TVC and the suppressSloshing
    input) and ``controller`` (:class:`TvcAttitudeController`). No top-level inputs; legs not deployed.

    Parameters (constructor keywords)
    ---------------------------------
    tvc : TVC variant for the vehicle's slot
        Default :class:`~vlvl.tvc.architecture.TvcSystemV1` (EM L1, MPT functional, PDE L2).
    vehicle : dict, optional
        Further :class:`~vlvl.vehicles.Callisto` keywords (e.g. ``angles_start``, ``tanksAssembly``);
        ``suppressSloshingInput``, ``tvc`` and ``r_0_start`` (``START_ALTITUDE`` above the origin)
        are set here unless given.
    """

    def __init__(self, tvc=None, vehicle=None, **kw):
        super().__init__(**kw)
        from ..blocks.sources import BooleanConstant
        from ..multibody import VectorConstant
        vk = dict(suppressSloshingInput=True, r_0_start=[0.0, 0.0, START_ALTITUDE])
        vk.update(vehicle or {})
        if tvc is None:
            vk["enable_tvc"] = True         # TvcSystemV1
        else:
            vk["tvc"] = tvc
        self.vehicle = Callisto(**vk)
        self.controller = TvcAttitudeController()
        self.noDeploy = BooleanConstant(k=False)
        self.noRcsForce = VectorConstant(k=[0.0, 0.0, 0.0])
        v, c = self.vehicle, self.controller
        self.connect(v.bus.kinematics.euler, c.euler)
        self.connect(v.bus.kinematics.w, c.w)
        self.connect(c.ThrustEngine, v.Thrust)
        self.connect(c.T_rcs, v.T_rcs)
        self.connect(c.suppressSloshing, v.suppressSloshing)
        self.connect(c.beta1, v.beta1)
        self.connect(c.beta2, v.beta2)
        self.connect(self.noDeploy.y, v.deployCmd)
        self.connect(self.noRcsForce.y, v.F_rcs)


def _tvc_plots():
    t = "vehicle.tvc"
    return [
        ("Gimbal angle 1 (about x_E): command vs actual", [f"{t}.beta1_cmd", f"{t}.beta1_act"]),
        ("Gimbal angle 2 (about y_E): command vs actual", [f"{t}.beta2_cmd", f"{t}.beta2_act"]),
        ("EMA strokes: commands (exact inverse kinematics) vs actual", [f"{t}.x_ref1", f"{t}.x1", f"{t}.x_ref2",
                                                                        f"{t}.x2"]),
        ("Actuator forces on the engine (> 0 pushes)", [f"{t}.F1", f"{t}.F2"]),
        ("Motor quadrature currents", [f"{t}.i_q1", f"{t}.i_q2"]),
        ("Attitude: Euler 3-2-1 (psi, theta, phi) and references",
         ["vehicle.bus.kinematics.euler", "controller.theta_ref", "controller.phi_ref"]),
        ("Angular rate in F_S", ["vehicle.bus.kinematics.w"]),
        ("Thrust magnitude (along the engine axis)", ["controller.thrustMagnitude"]),
    ]


def _callisto_tvc() -> Scenario:
    return Scenario(
        name="callisto-tvc",
        description="Callisto closed-loop flight with the TVC: gimbal commands through the EMAs (ascent, coast, "
                    "re-ignition); commanded vs actual gimbal angles and strokes, actuator forces, motor currents",
        build=CallistoTvcFlight,
        t_end=50.0,
        dt_out=0.02,
        plots=_tvc_plots(),
        shade="controller.suppressSloshing",
    )


SCENARIOS = {
    "callisto-tvc": _callisto_tvc,
}
