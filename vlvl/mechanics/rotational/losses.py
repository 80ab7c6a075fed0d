"""Speed-dependent friction loss of a machine (VLVLib paper Eqs. 20-21, MSL Electrical.Machines.Losses.Friction).

``tau`` is the torque the loss applies to the shaft (``flange.tau = -tau``, reaction on the support),
so ``tau*w <= 0`` and the dissipated power is ``lossPower = -tau*w >= 0``.
"""
from __future__ import annotations

import casadi as ca

from ...core import Parameter, Port, Variable
from .interfaces import Flange
from .sources import PartialSupport


class SpeedDependentFrictionLoss(PartialSupport):
    """Friction torque ``|tau|/tau_ref = (|w|/w_ref)^power_w`` opposing the speed, linear near zero speed.

    Paper Eqs. 20-21: ``tau/tau_ref = -(+w/w_ref)^a`` for ``w > +w_lin`` and
    ``-tau/tau_ref = -(-w/w_ref)^a`` for ``w < -w_lin`` (the torque acts against the motion), with
    ``tau_ref = PRef/wRef`` (friction loss ``PRef`` at ``wRef``) and ``w_lin = linear*wRef``; for
    ``|w| <= w_lin`` the torque is the straight line ``-tau_lin*w/w_lin`` through the two branch ends,
    ``tau_lin = tau_ref*(w_lin/w_ref)^a``. Continuous at ``+-w_lin``; each branch change is an event.

    Ports
    -----
    flange : Flange
        Shaft. support : Flange, only with use_support=True.
    Parameters
    ----------
    PRef : W
        Friction loss at reference speed (>= 0). wRef : rad/s reference speed (> 0).
    power_w : 1
        Exponent of the speed dependency (ventilation: about 2). linear : 1 linear range as a fraction of wRef.
    Variables
    ---------
    phi : rad
        Shaft angle against support. w : rad/s speed. tau : N.m torque on the shaft. lossPower : W.
    """

    partial = False
    flange = Port(Flange, "Shaft flange")
    PRef = Parameter(0.0, unit="W", min=0.0, description="Reference friction losses at wRef")
    wRef = Parameter(1.0, unit="rad/s", min=0.0, min_exclusive=True, description="Reference angular velocity that the PRef refer to")
    power_w = Parameter(2.0, unit="1", min=0.0, min_exclusive=True, description="Exponent of friction torque w.r.t. angular velocity")
    linear = Parameter(0.001, unit="1", min=0.0, min_exclusive=True, description="Linear angular velocity range with respect to wRef")
    phi = Variable(0.0, unit="rad", description="Shaft angle with respect to support")
    w = Variable(0.0, unit="rad/s", description="Shaft speed with respect to support")
    tau = Variable(0.0, unit="N.m", description="Friction torque acting on the shaft")
    lossPower = Variable(0.0, unit="W", description="Dissipated power (= -tau*w)")

    def equations(self):
        tau_ref = self.PRef / self.wRef
        w_lin = self.linear * self.wRef
        tau_lin = tau_ref * ca.constpow(w_lin / self.wRef, self.power_w)
        w = self.w
        pos = ca.constpow(ca.if_else(w > w_lin, w, w_lin) / self.wRef, self.power_w)
        neg = ca.constpow(ca.if_else(w < -w_lin, -w, w_lin) / self.wRef, self.power_w)
        self.eq(self.phi, self.flange.phi - self.support_angle())
        self.eq(w, self.der(self.phi))
        self.eq(self.tau, ca.if_else(w > w_lin, -tau_ref * pos,
                                     ca.if_else(w < -w_lin, tau_ref * neg, -tau_lin * w / w_lin)))
        self.eq(self.flange.tau, -self.tau)
        self.support_torque(self.tau)
        self.eq(self.lossPower, -self.tau * w)
