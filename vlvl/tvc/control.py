"""EMA position controller (paper §5.1, Fig. 18) and its gain design on the synthesis model (Eq. 3).

Control law (all signals along the actuator axis, signs of :mod:`vlvl.tvc.interfaces`)::

    w_ref = K_x (x_ref - x)                                  outer loop, proportional on the stroke
    e_w   = w_ref - w_m
    C*    = K_w e_w + K_i integral(e_w) + K_ff x_ref - K_F H(s) F
                                                             inner loop on the motor speed, static
                                                             load compensation, force feedback

``H(s)`` is a band-pass (default) or a notch filter on the load-sensor force ``F`` (the force the
actuator applies to the engine, > 0 pushing along +x); a positive ``K_F`` lowers the demanded
torque while the rod is compressed in the band of the structural mode, which lets the motor side
yield to the load and damps the mode (paper ref. [39]).

Gain design (:func:`ema_gains`). The synthesis model of the EMA (Eq. 3) is the rigid transmission
driving the total reflected mass, from the motor torque to the motor speed::

    G(s) = (4 pi^2 / p^2) / ((M_m + M_s) s),   M_m = J_m (2 pi/p)^2,   M_s = J_engine / L^2

With the stroke ``x = (p/(2 pi)) w_m / s`` the loop of Fig. 18 (``K_i = 0``) is the second-order
system ``s^2 + a K_w s + a b K_w K_x`` (``a = 4 pi^2/(p^2 M)``, ``b = p/(2 pi)``): imposing the damping
ratio ``zeta`` and natural frequency ``omega_n`` gives ``K_w = 2 zeta omega_n / a`` and
``K_x = omega_n / (2 zeta b)``. A spring load (the flex seal) leaves a static error with purely
proportional loops; the optional integral action of the speed loop removes it, and the gains then
place the poles of the loop, with the load spring and damper included, at the roots of
``(s^2 + 2 zeta omega_n s + omega_n^2)(s + omega_i)`` exactly.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..core import Component, Parameter, RealInput, RealOutput, Variable
from ..core.errors import ParameterError

FILTERS = ("bandpass", "notch")


@dataclass(frozen=True)
class EmaGains:
    """Gains of the EMA controller (units of :class:`EmaController`).

    Attributes
    ----------
    K_x : rad/(s.m)
        Position loop gain (motor speed demanded per metre of stroke error).
    K_w : N.m.s/rad
        Speed loop proportional gain.
    K_i : N.m/rad
        Speed loop integral gain (0 without integral action).
    K_ff : N.m/m
        Static load compensation: torque fed forward per metre of stroke command (``(p/(2 pi)) K_s``
        for a modelled load spring ``K_s``; 0 without).
    """

    K_x: float
    K_w: float
    K_i: float = 0.0
    K_ff: float = 0.0

    def as_params(self) -> dict:
        """``{"K_x": ..., "K_w": ..., "K_i": ..., "K_ff": ...}`` for :class:`EmaController`."""
        return {"K_x": self.K_x, "K_w": self.K_w, "K_i": self.K_i, "K_ff": self.K_ff}


def reflected_mass(J: float, p: float) -> float:
    """Mass (kg) reflected at the screw by a rotating inertia ``J`` (kg.m2) through a lead ``p`` (m)."""
    return J * (2.0 * math.pi / p) ** 2


def ema_gains(zeta: float, omega_n: float, p: float, J_m: float, M_s: float, omega_i: float = 0.0,
              K_s: float = 0.0, D_s: float = 0.0) -> EmaGains:
    """Controller gains giving the imposed closed-loop poles on the synthesis model (paper Eq. 3).

    The synthesis model is the rigid EMA driving the reflected mass ``M = M_m + M_s``; with
    ``K_s = D_s = 0`` it is exactly the paper's ``G(s)`` (Eq. 3). A load spring and damper at the
    actuator (the flex seal seen through the lever arm, ``K/L^2`` and ``D/L^2``) can be included:
    ``M x'' + D_s x' + K_s x = (2 pi/p) C``. The closed loop with the controller of
    :class:`EmaController` has the characteristic polynomial::

        s^3 + (a K_w + D_s/M) s^2 + (K_s/M + a b K_w K_x + a K_i) s + a b K_i K_x

    (``a = 4 pi^2/(p^2 M)``, ``b = p/(2 pi)``; for ``K_i = 0`` one root is 0 and the rest is the
    second-order loop of Fig. 18). The gains make it ``(s^2 + 2 zeta omega_n s + omega_n^2)(s + omega_i)``.

    Parameters
    ----------
    zeta : 1
        Damping ratio of the closed loop (> 0).
    omega_n : rad/s
        Natural frequency of the closed loop (> 0).
    p : m
        Roller screw lead.
    J_m : kg.m2
        Rotating inertia on the motor shaft (rotor, plus the screw if it is modelled).
    M_s : kg
        Mass reflecting the engine's inertia at the actuator (``J_engine / L^2``).
    omega_i : rad/s, optional
        Third (real) pole, from the integral action of the speed loop; 0 (default) gives the
        paper's purely proportional loops.
    K_s : N/m, optional
        Load stiffness at the actuator. D_s : N.s/m, optional, load damping at the actuator.

    Returns
    -------
    EmaGains
        ``K_x``, ``K_w``, ``K_i`` and the static load compensation ``K_ff = (p/(2 pi)) K_s``
        (the torque that holds the load spring at the commanded stroke: with it the static gain
        from ``x_ref`` to ``x`` is 1 for the synthesis model even without integral action; the
        feedforward adds a zero, not a pole).

    Raises
    ------
    ParameterError
        Non-positive inputs, or poles that no real gains reach (``omega_i`` too large, or a load
        spring/damper stiffer than the imposed loop).
    """
    for name, val in (("zeta", zeta), ("omega_n", omega_n), ("p", p), ("M_s + M_m", reflected_mass(J_m, p) + M_s)):
        if not (val > 0.0):
            raise ParameterError(f"ema_gains: {name} must be > 0, got {val}")
    for name, val in (("omega_i", omega_i), ("J_m", J_m), ("M_s", M_s), ("K_s", K_s), ("D_s", D_s)):
        if val < 0.0:
            raise ParameterError(f"ema_gains: {name} must be >= 0, got {val}")
    M = reflected_mass(J_m, p) + M_s
    a = (2.0 * math.pi / p) ** 2 / M            # G(s) = a / s
    b = p / (2.0 * math.pi)                    # x = b w / s
    A = 2.0 * zeta * omega_n + omega_i - D_s / M        # a K_w
    S = omega_n ** 2 + 2.0 * zeta * omega_n * omega_i - K_s / M
    P = omega_n ** 2 * omega_i
    if A <= 0.0 or S <= 0.0:
        raise ParameterError(f"ema_gains: the load (K_s = {K_s} N/m, D_s = {D_s} N.s/m on M = {M:.4g} kg) is "
                             f"stiffer or more damped than the imposed loop (zeta = {zeta}, omega_n = {omega_n} rad/s)")
    disc = S * S - 4.0 * P * A
    if disc < 0.0:
        raise ParameterError(f"ema_gains: omega_i = {omega_i} rad/s is too large for real gains with "
                             f"zeta = {zeta}, omega_n = {omega_n} rad/s (choose omega_i well below omega_n)")
    u = (S - math.sqrt(disc)) / 2.0            # a K_i (the smaller root: the slower integral action)
    y = S - u                                  # a b K_w K_x
    K_w = A / a
    return EmaGains(K_x=y / (a * b * K_w), K_w=K_w, K_i=u / a, K_ff=b * K_s)


class EmaController(Component):
    """EMA controller of Fig. 18: outer P loop on the stroke, inner P(I) loop on the motor speed,
    switchable force feedback from the load sensor injected into ``C*``.

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command.
    x : RealInput (m)
        Measured stroke (screw/nut position of the EMA).
    w_m : RealInput (rad/s)
        Measured motor speed.
    F : RealInput (N)
        Load-sensor force at the screw-engine connection (> 0 pushes the engine along +x); used
        only with ``forceFeedback=True``.
    tau_ref : RealOutput (N.m)
        ``C*``, the torque demanded from the PDE.
    Parameters
    ----------
    K_x : rad/(s.m)
        Position gain. K_w : N.m.s/rad speed gain. K_i : N.m/rad speed integral gain.
        K_ff : N.m/m static load compensation. (:func:`ema_gains` computes them.)
    forceFeedback : bool (structural)
        Add the force feedback path.
    K_F : N.m/N
        Force feedback gain. w_f : rad/s centre frequency of the filter. zeta_f : 1 its damping
        (band width ``2 zeta_f w_f``).
    filter : {"bandpass", "notch"} (structural)
        ``bandpass``: ``H = 2 zeta_f w_f s / (s^2 + 2 zeta_f w_f s + w_f^2)`` (passes the structural
        mode only); ``notch``: ``1 - bandpass`` (passes all but the band).
    Variables
    ---------
    w_ref : rad/s
        Motor speed demand. e_w : rad/s speed error. I_w : rad integral of the speed error.
    F_f, F_fd : N, N/s
        Low-pass state of the filter and its derivative (with force feedback), at steady state on
        the initial force.
    tau_F : N.m
        Torque injected by the force feedback (``-K_F H F``).
    """

    x_ref = RealInput(unit="m", description="Stroke command")
    x = RealInput(unit="m", description="Measured stroke")
    w_m = RealInput(unit="rad/s", description="Measured motor speed")
    F = RealInput(unit="N", description="Load-sensor force (> 0 pushes the engine along +x)")
    tau_ref = RealOutput(unit="N.m", description="Torque demanded from the PDE (C*)")
    K_x = Parameter(1.0e4, unit="rad/(s.m)", description="Position loop gain")
    K_w = Parameter(0.3, unit="N.m.s/rad", min=0.0, description="Speed loop proportional gain")
    K_i = Parameter(0.0, unit="N.m/rad", min=0.0, description="Speed loop integral gain")
    K_ff = Parameter(0.0, unit="N.m/m", description="Static load compensation (torque per metre of command)")
    forceFeedback = Parameter(False, structural=True, description="Use the force feedback path")  # noqa: N815
    K_F = Parameter(0.0, unit="N.m/N", description="Force feedback gain")
    w_f = Parameter(200.0, unit="rad/s", min=1e-9, description="Centre frequency of the force filter")
    zeta_f = Parameter(0.5, unit="1", min=1e-9, description="Damping of the force filter")
    filter = Parameter("bandpass", structural=True, description="'bandpass' or 'notch'")
    w_ref = Variable(0.0, unit="rad/s", description="Motor speed demand")
    e_w = Variable(0.0, unit="rad/s", description="Motor speed error")
    I_w = Variable(0.0, unit="rad", description="Integral of the speed error")
    tau_F = Variable(0.0, unit="N.m", description="Torque injected by the force feedback")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.filter not in FILTERS:
            raise ParameterError(f"{self._path_or_class('filter')} = {self.filter!r}; choose one of {FILTERS}")
        if self.forceFeedback:
            self.F_f = Variable(0.0, unit="N", description="Low-pass state of the force filter")
            self.F_fd = Variable(0.0, unit="N/s", description="Derivative of F_f")

    def equations(self):
        self.eq(self.w_ref, self.K_x * (self.x_ref - self.x))
        self.eq(self.e_w, self.w_ref - self.w_m)
        self.eq(self.der(self.I_w), self.e_w)
        self.initial_eq(self.I_w, 0.0)
        if self.forceFeedback:
            wf, zf = self.w_f, self.zeta_f
            self.eq(self.der(self.F_f), self.F_fd)
            self.eq(self.der(self.F_fd), wf * wf * (self.F - self.F_f) - 2.0 * zf * wf * self.F_fd)
            self.initial_eq(self.F_f, self.F)          # filter at steady state on the initial load
            self.initial_eq(self.F_fd, 0.0)
            band = 2.0 * zf / wf * self.F_fd
            filtered = band if self.filter == "bandpass" else self.F - band
            self.eq(self.tau_F, -self.K_F * filtered)
        else:
            self.eq(self.tau_F, 0.0)
        self.eq(self.tau_ref, self.K_w * self.e_w + self.K_i * self.I_w + self.K_ff * self.x_ref + self.tau_F)
