"""Electric motor of an EMA, level 1 (paper §5.3.1): the demanded torque on the rotor inertia.

The level 2 and 3 PMSM models (space phasors, losses) are in :mod:`vlvl.tvc.motor_pmsm`.
Frames and signs: :mod:`vlvl.tvc.interfaces` (rotor angle and speed relative to the housing; a
positive torque extends the actuator).
"""
from __future__ import annotations

from ..core import Parameter, Variable
from .interfaces import MotorTorqueContract
from .mpt import check_init


class MotorL1(MotorTorqueContract):
    """Level 1 motor: ``J der(w) = tau_em + flange.tau`` with ``tau_em = tau_ref`` (no electrics).

    The PDE's torque acts directly on the rotor inertia; the stator reaction goes to the housing.
    ``i_q = tau_em / K_t`` is the quadrature current a PMSM with torque constant ``K_t`` would
    draw for that torque (reported on the bus, no electrical dynamics).

    Ports
    -----
    flange : rotational Flange
        Rotor shaft (to the screw).
    tau_ref : RealInput (N.m)
        Torque delivered by the PDE.
    tau_em : RealOutput (N.m)
        Electromagnetic torque (``= tau_ref``).
    i_q : RealOutput (A)
        Equivalent quadrature current ``tau_em / K_t``.
    Parameters
    ----------
    J : kg.m2
        Rotor inertia.
    K_t : N.m/A
        Torque constant used for ``i_q`` (``1.5 n_p Psi_pm`` of the PMSM it stands for).
    initType : {"rest", "none"} (structural)
        ``rest`` (default): ``phi = 0`` (mid-stroke) and ``w = 0`` at start.
    Variables
    ---------
    phi : rad
        Rotor angle relative to the housing. w : rad/s rotor speed. a : rad/s2 acceleration.
    """

    partial = False
    level = 1
    J = Parameter(2.75e-3, unit="kg.m2", min=0.0, description="Rotor inertia")
    K_t = Parameter(1.5, unit="N.m/A", min=1e-12, description="Torque constant (for the equivalent current)")
    phi = Variable(0.0, unit="rad", description="Rotor angle relative to the housing")
    w = Variable(0.0, unit="rad/s", description="Rotor speed relative to the housing")
    a = Variable(0.0, unit="rad/s2", description="Rotor angular acceleration")
    initType = Parameter("rest", structural=True, description="'rest': phi = 0, w = 0 at start; 'none'")

    def equations(self):
        self.eq(self.phi, self.flange.phi)
        self.eq(self.w, self.der(self.phi))
        self.eq(self.a, self.der(self.w))
        self.eq(self.tau_em, self.tau_ref)
        self.eq(self.i_q, self.tau_em / self.K_t)
        self.eq(self.J * self.a, self.tau_em + self.flange.tau)
        if check_init(self) == "rest":
            self.initial_eq(self.phi, 0.0)
            self.initial_eq(self.w, 0.0)
