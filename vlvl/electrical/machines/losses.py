"""Loss laws of MSL ``Modelica.Electrical.Machines.Losses``, written so that IDAS integrates through
a speed reversal and through zero current.

MSL's laws (friction, stray load, permanent magnet) are power laws ``(|w|/wRef)^power_w`` and
``(iRMS/IRef)^power_I``. Taken literally they break a Newton iteration at ``w = 0`` or ``i = 0``:

* for ``power < 1`` the slope is infinite at 0 (stray load and PM losses: MSL has no linear region
  for them);
* for any exponent held as a *parameter symbol*, the derivative of ``x^p`` contains ``log(x)``,
  which is ``-inf`` at ``x = 0``: ``0 * -inf`` is NaN in every Jacobian column, so IDAS sees
  "repeated recoverable residual errors" exactly at the reversal.

The laws here keep MSL's law unchanged outside a tiny region around 0 and use a C1 polynomial
inside it (value and slope match at the border, the border crossing is an event):

* speed law ``sign(w)*(|w|/wRef)^p`` for ``|w| > w_lin``; inside, the odd cubic
  ``A*(a*x + b*x^3)``, ``x = w/w_lin``, ``A = (w_lin/wRef)^p``, ``a = (3 - p)/2``, ``b = (p - 1)/2``
  (exactly linear for p = 1; dissipative, ``w*f(w) >= 0``, for 0 <= p <= 3);
* current law ``(iRMS/IRef)^p`` for ``iRMS > i_lin``; inside, in ``y = (iRMS/i_lin)^2``,
  ``B*y*(2 - p/2 + (p/2 - 1)*y)``, ``B = (i_lin/IRef)^p`` (exactly the law for p = 2; >= 0 for
  p <= 4; smooth in the phase currents at 0);
* friction keeps MSL's own linear region ``|w| <= w_linear = 0.001*wRef`` (``tauLinear*w/w_linear``).

The power law is evaluated on ``w*w`` (see :func:`_magnitude_power`): a branch kept by a held
relation is never evaluated at a negative or zero argument. With ``w_lin = 1e-3*wRef`` the difference
from MSL's law is below ``1e-3^p`` of the reference torque and only inside ``|w| < w_lin``.
"""
from __future__ import annotations

import casadi as ca

#: Half width of the regularized region, relative to the reference speed / current.
LINEAR_FRACTION = 1e-3


def _above(x, border):
    """The relation ``x > border`` with its indicator scaled by ``1e-6/border``.

    The laws are C1 at their borders, so where exactly the event lands does not matter; the
    simulator's hysteresis band on an indicator (1e-12) then spans 1e-6 of the border value, so the
    re-solve after the event (which moves ``x`` by round-off) cannot flip the relation back.
    """
    k = 1e-6 / border
    return k * x > k * border


def _magnitude_power(w, w_ref, power, w_lin):
    """``(|w|/w_ref)^power`` evaluated on ``w*w`` (never negative, no relation).

    Between events a relation keeps its value, so a branch chosen for ``|w| > w_lin`` is also
    evaluated at IDAS trial points on the other side of the border; ``w*w`` stays >= 0 there
    (``abs`` would be rewritten into a held relation and go negative, ``x^p`` then is NaN).
    The offset ``(1e-9*w_lin)^2`` keeps the argument away from 0 (relative change < 1e-18).
    """
    return ((w * w + (1e-9 * w_lin) ** 2) / (w_ref * w_ref)) ** (power / 2)


def speed_law(w, w_ref, power, w_lin=None):
    """``sign(w)*(|w|/w_ref)^power`` with the C1 odd cubic below ``|w| = w_lin``.

    ``w_lin`` defaults to ``LINEAR_FRACTION*w_ref``. Events at ``w = +-w_lin``.
    """
    w_lin = LINEAR_FRACTION * w_ref if w_lin is None else w_lin
    mag = _magnitude_power(w, w_ref, power, w_lin)
    edge = (w_lin / w_ref) ** power
    x = w / w_lin
    inside = edge * x * ((3 - power) / 2 + (power - 1) / 2 * x * x)
    return ca.if_else(_above(w, w_lin), mag, ca.if_else(_above(-w, w_lin), -mag, inside))


def current_law(irms2, i_ref, power, i_lin=None):
    """``(iRMS/i_ref)^power`` from ``irms2 = iRMS^2`` with the C1 polynomial below ``iRMS = i_lin``.

    ``i_lin`` defaults to ``LINEAR_FRACTION*i_ref``. Event at ``iRMS = i_lin``.
    """
    i_lin = LINEAR_FRACTION * i_ref if i_lin is None else i_lin
    i_lin2 = i_lin * i_lin
    outside = ((irms2 + (1e-9 * i_lin) ** 2) / i_ref ** 2) ** (power / 2)
    edge = (i_lin / i_ref) ** power
    y = irms2 / i_lin2
    inside = edge * y * (2 - power / 2 + (power / 2 - 1) * y)
    return ca.if_else(_above(irms2, i_lin2), outside, inside)


def friction_torque(w, p_ref, w_ref, power):
    """MSL ``Losses.Friction``: torque on the rotor (opposes ``w``).

    ``tau = -tauRef*sign(w)*(|w|/wRef)^power`` for ``|w| > w_linear``, ``-tauLinear*w/w_linear``
    inside, ``tauRef = PRef/wRef``, ``w_linear = 0.001*wRef``, ``tauLinear = tauRef*(w_linear/wRef)^power``.
    """
    tau_ref = p_ref / w_ref
    w_lin = 0.001 * w_ref
    tau_lin = tau_ref * (w_lin / w_ref) ** power
    mag = tau_ref * _magnitude_power(w, w_ref, power, w_lin)
    return -ca.if_else(_above(w, w_lin), mag, ca.if_else(_above(-w, w_lin), -mag, tau_lin * w / w_lin))


def stray_load_torque(w, irms2, p_ref, i_ref, w_ref, power_w, w_lin=None):
    """MSL ``Losses.StrayLoad``: ``-PRef/wRef*(iRMS/IRef)^2*sign(w)*(|w|/wRef)^power_w`` (regularized speed law)."""
    return -p_ref / w_ref * irms2 / i_ref ** 2 * speed_law(w, w_ref, power_w, w_lin)


def permanent_magnet_torque(w, irms2, p_ref, c, i_ref, power_i, w_ref, power_w, w_lin=None):
    """MSL ``Losses.PermanentMagnetLosses`` (Eq. 23): ``-PRef/wRef*(c + (1-c)*(iRMS/IRef)^power_I)*sign(w)*(|w|/wRef)^power_w``."""
    cur = current_law(irms2, i_ref, power_i)
    return -p_ref / w_ref * (c + (1 - c) * cur) * speed_law(w, w_ref, power_w, w_lin)
