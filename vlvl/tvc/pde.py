"""Power drive electronics of the torque family, levels 1 and 2 (paper §5.4.1-5.4.2).

Both hand a torque signal to a :class:`~vlvl.tvc.motor.MotorL1`. The field-oriented levels 3 and 4
(3-phase plug to a PMSM) are in :mod:`vlvl.tvc.pde_foc`.
"""
from __future__ import annotations

from ..blocks.continuous import SecondOrder
from ..core import Parameter
from .interfaces import PdeTorqueContract


class PdeL1(PdeTorqueContract):
    """Level 1 PDE: the demanded torque is passed through, ``tau = tau_ref`` (no dynamics).

    Ports
    -----
    tau_ref : RealInput (N.m)
        ``C*`` from the EMA controller.
    tau : RealOutput (N.m)
        Torque to the motor.
    """

    partial = False
    level = 1

    def equations(self):
        self.eq(self.tau, self.tau_ref)


class PdeL2(PdeTorqueContract):
    """Level 2 PDE: second-order torque dynamics of the current loop (paper Eq. 24)::

        C_em(s) = w_i^2 / (s^2 + 2 xi_i w_i s + w_i^2) C*(s)

    (the paper prints ``s + 2 xi_i w_i s``; the denominator of a second-order lag is meant).
    Unit static gain; for ``xi_i < 1`` the step response overshoots by ``exp(-pi xi_i/sqrt(1-xi_i^2))``
    and oscillates at ``w_i sqrt(1 - xi_i^2)``.

    Ports
    -----
    tau_ref : RealInput (N.m)
        ``C*`` from the EMA controller.
    tau : RealOutput (N.m)
        Torque to the motor (``C_em``).
    Parameters
    ----------
    w_i : rad/s
        Natural frequency of the current loop. xi_i : 1 its damping ratio.
    Variables
    ---------
    lag.y, lag.yd : N.m, N.m/s
        Output torque and its derivative (states, zero at start).
    """

    partial = False
    level = 2
    w_i = Parameter(628.3185307179587, unit="rad/s", min=1e-12, description="Current loop natural frequency")
    xi_i = Parameter(0.7, unit="1", min=0.0, description="Current loop damping ratio")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.lag = SecondOrder(k=1.0, w=self.w_i, D=self.xi_i, initType="InitialState")
        self.connect(self.tau_ref, self.lag.u)
        self.connect(self.lag.y, self.tau)
