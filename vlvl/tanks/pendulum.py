"""Pendulum: one lateral slosh mode as a 3-D pendulum with slowly varying parameters (paper §4.2).

Topology (all frames parallel to the tank frame ``frame_a`` at rest)::

    frame_a (tank bottom) -- hingeSlider (translation h along n) -- frame_hinge
        -- universal (phi_a about e1, phi_b about e2) + hingeTorque (damper, suppression spring)
        -- armSlider (translation l along -n) -- mass (point mass m)

``n`` is the tank axis (from the bottom towards the free surface), ``e1``, ``e2`` two lateral axes
with ``e1 x e2 = n``. The hinge height ``h``, the arm length ``l`` and the mass ``m`` are signals
(interpolated from the fill level by the tank); the two sliders are prescribed prismatic motions
whose velocities ``h_d``, ``l_d`` are inputs too. Their accelerations are taken as zero: the tank
tables are piecewise linear in the liquid mass and the mass flow is taken as piecewise constant
for this term (the neglected acceleration is ``dh/dm_liq * d(mdot)/dt``, negligible for slow
draining).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import BooleanInput, Component, Outer, Parameter, Port, RealInput, RealOutput, Start, Variable
from ..core.errors import ParameterError
from ..multibody import Universal, World
from ..multibody.frames import Frame_a, Frame_b, propagate, set_kinematics, transmit_forces
from ..multibody.parts import newton_euler


def lateral_axes(n) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit tank axis ``n`` and two lateral unit axes ``e1``, ``e2`` with ``e1 x e2 = n``.

    For a coordinate axis the lateral axes are the two other coordinate axes in cyclic order
    (n = z gives e1 = x, e2 = y; n = y gives z, x; n = x gives y, z).
    """
    n = np.asarray(n, dtype=float).reshape(3)
    if not np.all(np.isfinite(n)) or np.linalg.norm(n) == 0:
        raise ParameterError(f"tank axis n = {n} must be a non-zero finite vector")
    n = n / np.linalg.norm(n)
    k = int(np.argmax(np.abs(n)))
    trial = np.zeros(3)
    trial[(k + 1) % 3] = 1.0
    e1 = trial - n * (trial @ n)
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(n, e1)
    return n, e1, e2


class PrescribedTranslation(Component):
    """Massless slider: frame_b at ``s * n`` from frame_a (parallel), ``s`` and ``s_d`` from signals.

    The prismatic motion of the paper's Fig. 14 with the coordinate prescribed by the fill level.
    Unlike :class:`~vlvl.multibody.Prismatic` without axis flange, the axial force is not zero: it
    is whatever keeps the prescribed motion (``f`` output).

    Ports
    -----
    frame_a, frame_b : Frame
    s : RealInput (m)
        Distance from frame_a to frame_b along ``n``.
    s_d : RealInput (m/s)
        Its time derivative (the acceleration is taken as zero).
    Parameters
    ----------
    n : 1 (structural)
        Axis of translation resolved in frame_a, normalized.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    s = RealInput(unit="m", description="Prescribed distance along n")
    s_d = RealInput(unit="m/s", description="Prescribed velocity along n")
    n = Parameter([0.0, 0.0, 1.0], structural=True, description="Axis of translation in frame_a")

    def equations(self):
        n = np.asarray(self.n, float)
        n = ca.DM(n / np.linalg.norm(n))
        Z = ca.SX.zeros(3)
        I3 = ca.SX.eye(3)
        p = n * self.s
        set_kinematics(self, self.frame_b, propagate(self.frame_a, p, n * self.s_d, Z, I3, Z, Z))
        transmit_forces(self, self.frame_a, self.frame_b, p, I3)


class HingeTorque(Component):
    """Torques ``tau_a`` about ``n_a`` and ``tau_b`` about ``n_b`` of a universal joint, applied by
    frame_a's side on frame_b's side (a rotational spring-damper pair at the hinge).

    Ports
    -----
    frame_a, frame_b : Frame
        The universal joint's frames (same origin).
    Parameters
    ----------
    n_a : 1 (structural)
        First universal axis, resolved in frame_a.
    n_b : 1 (structural)
        Second universal axis, resolved in frame_b.
    Variables
    ---------
    tau_a, tau_b : N.m
        Torques about the two axes, written by the enclosing component.
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    n_a = Parameter([1.0, 0.0, 0.0], structural=True, description="Axis 1 in frame_a")
    n_b = Parameter([0.0, 1.0, 0.0], structural=True, description="Axis 2 in frame_b")
    tau_a = Variable(0.0, unit="N.m", description="Torque about n_a on frame_b's side")
    tau_b = Variable(0.0, unit="N.m", description="Torque about n_b on frame_b's side")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        R_rel = fb.R @ fa.R.T
        na = ca.DM(np.asarray(self.n_a, float))
        nb = ca.DM(np.asarray(self.n_b, float))
        T_b = self.tau_b * nb + self.tau_a * (R_rel @ na)   # torque on frame_b's side, in frame_b
        Z = ca.SX.zeros(3)
        self.eq(fb.f, Z)
        self.eq(fa.f, Z)
        self.eq(fb.t, -T_b)
        self.eq(fa.t, R_rel.T @ T_b)


class PointMass(Component):
    """Point mass whose mass is a signal (no inertia), at frame_a's origin.

    Ports
    -----
    frame_a : Frame
    m : RealInput (kg)
    """

    world = Outer(World)
    frame_a = Port(Frame_a)
    m = RealInput(unit="kg", description="Mass")

    def equations(self):
        fa = self.frame_a
        Z = ca.SX.zeros(3)
        newton_euler(self, fa, self.m, Z, ca.SX.zeros(3, 3), self.world.gravity_acceleration(), fa.a_0, fa.w, fa.z)


class Pendulum(Component):
    """One slosh mode: spherical pendulum on a universal joint with fill-dependent parameters.

    The hinge sits at height ``h`` above the tank bottom (frame_a) on the tank axis ``n``; the mass
    ``m`` hangs at the arm length ``l`` from it. Two rotational degrees of freedom (``phi_a`` about
    ``e1``, ``phi_b`` about ``e2``), so the mass moves in 3-D (no planar assumption, paper req. 2).
    A rotational damper acts on both universal angles with

        ``C_theta = 2 zeta m l^2 omega``,  ``omega = sqrt(a / l)``,

    where ``a`` is the current axial specific force at the hinge, ``a = n_0 . (a_hinge - g)`` (the
    longitudinal acceleration that settles the liquid), made positive smoothly:
    ``a_pos = (a + sqrt(a^2 + a_eps^2)) / 2``. The frequency follows ``a`` by construction; with
    ``zetaExponent = p > 0`` the damping ratio does too: ``zeta_eff = zeta (g_ref / a_z)^p`` with
    ``a_z = sqrt(a_pos^2 + (0.01 g_ref)^2)`` (held below 1 % of ``g_ref``, where the correlations
    for a settled liquid end; this also keeps the damper smooth in zero g)
    (the input ``zeta`` is the value at the axial acceleration ``g_ref``; the Mikishev-Dorozhkin
    correlations scale as ``g^-1/4`` for cylinders, ``g^-0.18`` for spheres). While ``suppressSloshing`` is true, a rotational spring
    ``K_s = m l^2 omega_s^2`` (``omega_s = 10 / tSuppress``) and the damper
    ``C_s = 2 m l^2 sqrt(omega_s^2 + a_pos / l)`` (critical damping of the spring plus the gravity
    pendulum) replace ``0`` and ``C_theta``: the pendulum returns to ``theta = 0`` (deflection
    reduced by ``(1 + 10) e^-10 = 5e-4`` after ``tSuppress`` from rest) and is held there; the
    original values return when the flag clears.

    Ports
    -----
    frame_a : Frame
        Tank bottom frame (the pendulum's reference).
    h : RealInput (m)
        Hinge height above the tank bottom. h_d : RealInput (m/s) its rate.
    l : RealInput (m)
        Arm length. l_d : RealInput (m/s) its rate.
    m : RealInput (kg)
        Pendulum (slosh) mass.
    zeta : RealInput (1)
        Damping ratio of the mode (at the axial acceleration ``g_ref`` when ``zetaExponent > 0``).
    suppressSloshing : BooleanInput
        Drive the pendulum to neutral and hold it while true.
    theta : RealOutput (rad, 2)
        ``{phi_a, phi_b}``, deflection about ``e1`` and ``e2``.
    f_slosh : RealOutput (N, 3)
        Force of the pendulum on frame_a (transmitted through the hinge), resolved in frame_a.
    t_slosh : RealOutput (N.m, 3)
        Torque of the pendulum on frame_a about frame_a's origin, resolved in frame_a.
    r_m : RealOutput (m, 3)
        Position of the pendulum mass relative to frame_a, resolved in frame_a.
    Parameters
    ----------
    n : 1 (structural)
        Tank axis resolved in frame_a (bottom to surface); lateral axes from :func:`lateral_axes`.
    theta_start, w_start : rad, rad/s (structural, 2)
        Initial angles and angle rates (fixed starts).
    tSuppress : s
        Settling time of the suppression spring-damper.
    a_eps : m/s2
        Smoothing of the positive part of the axial acceleration.
    zetaExponent : 1 (structural)
        Exponent ``p`` of the damping-ratio scaling with the axial acceleration (0: none).
    g_ref : m/s2
        Axial acceleration at which ``zeta`` is given.
    Variables
    ---------
    a_axial : m/s2
        Axial specific force at the hinge. omega : rad/s. C_theta : N.m.s/rad (current damper).
    K_theta : N.m/rad
        Current spring (zero unless suppressed).
    """

    world = Outer(World)
    frame_a = Port(Frame_a, "Tank bottom frame")
    h = RealInput(unit="m", description="Hinge height above the tank bottom", start=1.0)
    h_d = RealInput(unit="m/s", description="Rate of the hinge height")
    l = RealInput(unit="m", description="Pendulum arm length", start=1.0)  # noqa: E741
    l_d = RealInput(unit="m/s", description="Rate of the arm length")
    m = RealInput(unit="kg", description="Pendulum mass", start=1.0)
    zeta = RealInput(unit="1", description="Damping ratio")
    suppressSloshing = BooleanInput(description="Drive the pendulum to neutral and hold it")  # noqa: N815
    theta = RealOutput(shape=(2,), unit="rad", description="Angles about the lateral axes e1, e2")
    f_slosh = RealOutput(shape=(3,), unit="N", description="Force of the pendulum on frame_a, in frame_a")
    t_slosh = RealOutput(shape=(3,), unit="N.m", description="Torque of the pendulum on frame_a, in frame_a")
    r_m = RealOutput(shape=(3,), unit="m", description="Pendulum mass position relative to frame_a, in frame_a")
    n = Parameter([0.0, 0.0, 1.0], structural=True, description="Tank axis in frame_a")
    theta_start = Parameter([0.0, 0.0], structural=True, description="Initial angles (rad)")
    w_start = Parameter([0.0, 0.0], structural=True, description="Initial angle rates (rad/s)")
    tSuppress = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Settling time of the suppression")  # noqa: N815
    a_eps = Parameter(1e-3, unit="m/s2", min=0.0, min_exclusive=True, description="Smoothing of the positive axial acceleration")
    zetaExponent = Parameter(0.0, structural=True,  # noqa: N815
                             description="p of zeta_eff = zeta (g_ref / a)^p (0: zeta used as given)")
    g_ref = Parameter(9.80665, unit="m/s2", min=0.0, min_exclusive=True, description="Axial acceleration the input zeta is for")
    a_axial = Variable(0.0, unit="m/s2", description="Axial specific force at the hinge")
    omega = Variable(0.0, unit="rad/s", description="Pendulum natural frequency sqrt(a/l)")
    C_theta = Variable(0.0, unit="N.m.s/rad", description="Current rotational damping coefficient")
    K_theta = Variable(0.0, unit="N.m/rad", description="Current rotational spring stiffness")

    def __init__(self, **kw):
        super().__init__(**kw)
        n, e1, e2 = lateral_axes(self.n)
        self._axes = (n, e1, e2)
        th0 = np.asarray(self.theta_start, float).reshape(2)
        w0 = np.asarray(self.w_start, float).reshape(2)
        self.hingeSlider = PrescribedTranslation(n=list(n))
        self.universal = Universal(n_a=list(e1), n_b=list(e2),
                                   phi_a=Start(float(th0[0]), fixed=True), phi_b=Start(float(th0[1]), fixed=True),
                                   w_a=Start(float(w0[0]), fixed=True), w_b=Start(float(w0[1]), fixed=True))
        self.hingeTorque = HingeTorque(n_a=list(e1), n_b=list(e2))
        self.armSlider = PrescribedTranslation(n=list(-n))
        self.mass = PointMass()
        self.connect(self.frame_a, self.hingeSlider.frame_a)
        self.connect(self.hingeSlider.frame_b, self.universal.frame_a, self.hingeTorque.frame_a)
        self.connect(self.universal.frame_b, self.hingeTorque.frame_b, self.armSlider.frame_a)
        self.connect(self.armSlider.frame_b, self.mass.frame_a)
        self.connect(self.h, self.hingeSlider.s)
        self.connect(self.h_d, self.hingeSlider.s_d)
        self.connect(self.l, self.armSlider.s)
        self.connect(self.l_d, self.armSlider.s_d)
        self.connect(self.m, self.mass.m)

    def equations(self):
        n, _, _ = self._axes
        fa = self.frame_a
        hinge = self.hingeSlider.frame_b
        u = self.universal
        n_0 = fa.R.T @ ca.DM(n)
        self.eq(self.a_axial, ca.dot(n_0, hinge.a_0 - self.world.gravity_acceleration()))
        a_pos = 0.5 * (self.a_axial + ca.sqrt(self.a_axial ** 2 + self.a_eps ** 2))
        ml2 = self.m * self.l ** 2
        self.eq(self.omega, ca.sqrt(a_pos / self.l))
        w_s = 10.0 / self.tSuppress
        p = float(self.zetaExponent)
        # the correlations hold for a settled liquid: below 1 % of g_ref (coast, zero g) the scaling
        # is held at its value there (smoothly), which also keeps the damper bounded and smooth
        a_floor = 0.01 * self.g_ref
        zeta = self.zeta if p == 0.0 else self.zeta * (self.g_ref / ca.sqrt(a_pos ** 2 + a_floor ** 2)) ** p
        c_free = 2.0 * zeta * ml2 * self.omega
        c_supp = 2.0 * ml2 * ca.sqrt(w_s ** 2 + a_pos / self.l)
        supp = self.suppressSloshing
        self.eq(self.C_theta, ca.if_else(supp, c_supp, c_free))
        self.eq(self.K_theta, ca.if_else(supp, ml2 * w_s ** 2, 0.0))
        self.eq(self.hingeTorque.tau_a, -(self.C_theta * u.w_a + self.K_theta * u.phi_a))
        self.eq(self.hingeTorque.tau_b, -(self.C_theta * u.w_b + self.K_theta * u.phi_b))
        self.eq(self.theta, ca.vertcat(u.phi_a, u.phi_b))
        self.eq(self.f_slosh, -fa.f)
        self.eq(self.t_slosh, -fa.t)
        self.eq(self.r_m, fa.R @ (self.mass.frame_a.r_0 - fa.r_0))
