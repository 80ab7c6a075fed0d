"""GroundForce: penalty contact of one contact point with the :class:`~vlvl.contact.Ground` (paper §7.1,
Figs 25-26, ``GroundForce_v1``).

The paper connects the contact element to the ground frame through six joints (three prismatic,
three revolute: every degree of freedom free) and puts force laws on the prismatic joints. Since the
contact point's motion is already defined by the vehicle, the same free connection is written here
as a force element: the relative position ``p = R_G (r_c - r_G)`` of the contact point in the
ground frame ``F_G`` and its exact time derivatives (``v_rel``, ``a_rel``, taken in ``F_G``) are
computed from the point's frame and the ground's prescribed motion, and the forces of the two laws
act on the point (and their reaction on the ground, whose motion is prescribed):

* **off-ground axis** (ElastoGap): penetration ``delta = -p_off``; in contact (``delta > 0``) the
  normal force is ``f_n = c*delta^n + f_d`` with the damping ``f_d = d*der(delta)`` limited to
  ``|f_d| <= c*delta^n`` (``dampingLaw="limited"``, MSL ElastoGap), so ``0 <= f_n <= 2*c*delta^n``: it
  never pulls and is continuous at touchdown. ``dampingLaw="linear"`` is the textbook linear
  spring-damper (``f_n = c*delta + d*der(delta)``, which pulls just before lift-off) for validation.
* **on-ground axes** (two MSL Brakes, ``brake_n1``, ``brake_n2``): the normalized force is on while in
  contact, ``f_normalized = f_n/fn_max`` (the paper switches it between 0 and 1; here the brake is
  pressed by the actual normal force, so the friction limit is ``mu*f_n``, Coulomb's law), off
  otherwise. Sliding friction ``mu(|v|)*f_n`` against the sliding velocity, stuck while the holding
  force stays within ``peak*mu(0)*f_n``, with the exact MSL stick/slip state machine. The two axes
  are independent (as the paper's two brakes): the friction limit is a square, not a circle.

Tangential formulation (structural ``tangential``):

``"rigid"``
    The brakes act on the contact point itself: stuck means ``a_rel`` along the axis is zero, an
    algebraic (acceleration-level) constraint on the body that carries the point, with the friction
    force as its multiplier. Exact, and right for one contact point per body. Several stuck points
    on one rigid body over-constrain it (a statically indeterminate table): use ``"compliant"``.
``"regularized"``
    No brakes and no states: isotropic Coulomb friction regularized at low speed,
    ``f_t = -mu(0) f_n v_t / sqrt(|v_t|^2 + v_reg^2)`` (a circle, not the brakes' square). It has
    no stick phase (a point under a tangential load creeps at a speed of order ``v_reg``) and no
    events, and costs almost nothing while out of contact: meant for the many body points of a
    vehicle that touch only when it tips over (:class:`~vlvl.contact.ContactPoints` uses it there).
``"compliant"`` (default)
    Each point has a contact patch on the surface: two position states ``q`` and velocities ``u``
    (in ``F_G``), mass ``m_patch`` (inertia only, no weight), tied to the point by a tangential
    spring-damper ``f_tie = c_t*(q - p_t) + d_t*(u - v_t)``; the brakes act on the patch. Stuck
    patches are independent 1-D constraints, so any number of points may stick at once. The tie is
    critically damped by default (``d_t = 2*sqrt(c_t*m_patch)``).

Signs: forces on the contact point, resolved in ``F_G``: ``+f_n`` along the off-ground axis,
``f_t[i]`` along on-ground axis ``i`` (``f_t = -brake.f`` for the rigid form, ``f_tie`` for the
compliant one). ``frame_a.f = -R_a R_G' f_G`` (MSL cut force), no torque (point contact).

Ports
-----
frame_a : Frame
    The contact point (``frame_contactElement`` in the paper).
contact : BooleanOutput
    True while the point is below the surface.
f_n : RealOutput (N)
    Normal force (>= 0 with the limited law).
f_t : RealOutput (N, 2)
    Tangential force on the point along the two on-ground axes.
penetration : RealOutput (m)
    ``delta`` (negative: height above the surface).
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanOutput, Component, Outer, Parameter, Port, RealOutput, Variable
from ..core.errors import ParameterError
from ..mechanics.translational.friction import _FrictionStates, friction_logic, interp_linear, sliding_direction
from ..multibody.frames import Frame_a, ddt
from .ground import Ground

DAMPING_LAWS = ("limited", "linear")
TANGENTIAL = ("compliant", "rigid", "regularized")


class GroundBrake(_FrictionStates):
    """One on-ground axis of :class:`GroundForce`: the MSL ``Translational.Components.Brake`` law on a
    velocity ``v`` and acceleration ``a`` written by the owner.

    Variables
    ---------
    v : m/s
        Sliding velocity along the axis. a : m/s2 its rate.
    fn : N
        Normal force pressing the brake (``fn_max*f_normalized``; free when <= 0).
    f : N
        Friction force, positive when it opposes a positive ``v``. mode, locked, ... : discrete.
    Parameters
    ----------
    mu_pos : structural
        Rows ``[v, mu]`` (v >= 0). peak : 1. v_small : m/s.
    """

    partial = False
    mu_pos = Parameter(((0.0, 0.5),), structural=True, description="Positive sliding friction coefficient vs v")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum value of mu at v == 0")
    v_small = Parameter(1e-3, unit="m/s", description="Relative velocity near to zero")
    v = Variable(0.0, unit="m/s", description="Sliding velocity")
    a = Variable(0.0, unit="m/s2", description="Sliding acceleration")
    fn = Variable(0.0, unit="N", description="Normal force")
    f = Variable(0.0, unit="N", description="Friction force (opposes positive v)")

    def equations(self):
        self.eq(self.free, self.fn <= 0)
        f0 = interp_linear(0.0, self.mu_pos) * self.fn
        a_fric, locked = friction_logic(self, self.v, f0, self.peak * f0, self.v_small)
        self.eq(self.a, a_fric)
        sgn = sliding_direction(self)
        mu = ca.if_else(sgn > 0, interp_linear(self.v, self.mu_pos), -interp_linear(-self.v, self.mu_pos))
        self.eq(self.f, ca.if_else(locked, self.sa, ca.if_else(self.free, 0.0, self.fn * mu)))


class GroundForce(Component):
    """Penalty contact of ``frame_a``'s origin with the ground; see the module docstring.

    Parameters
    ----------
    c : N/m^n
        Normal contact stiffness. d : N.s/m normal contact damping. n : 1 stiffness exponent
        (structural; 1 linear, 1.5 Hertzian).
    dampingLaw : structural
        ``"limited"`` (default, ElastoGap) or ``"linear"``.
    mu_pos : structural
        Friction coefficient vs sliding speed, rows ``[v, mu]``. peak : 1 static over sliding friction.
    fn_max : N
        Normal force that corresponds to ``f_normalized = 1`` (scale of the brake input only).
    v_small : m/s
        Brake velocity reversal threshold (MSL).
    tangential : structural
        ``"compliant"`` (default), ``"rigid"`` or ``"regularized"``.
    v_reg : m/s
        Regularization speed of the regularized form.
    m_patch : kg, c_t : N/m, d_t : N.s/m
        Patch mass and tangential tie of the compliant form (``d_t`` < 0: critical damping).
    Variables
    ---------
    p : m (3)
        Contact point in ``F_G``. v_rel : m/s (3) its velocity in ``F_G``.
    q, u : m, m/s (2)
        Patch position and velocity on the surface (compliant form).
    """

    ground = Outer(Ground)
    frame_a = Port(Frame_a, "Contact point")
    c = Parameter(1.0e6, unit="N/m", min=0.0, description="Normal contact stiffness")
    d = Parameter(1.0e4, unit="N.s/m", min=0.0, description="Normal contact damping")
    n = Parameter(1.0, unit="1", min=1.0, structural=True, description="Exponent of the contact spring force")
    dampingLaw = Parameter("limited", structural=True, description="'limited' (ElastoGap) or 'linear'")  # noqa: N815
    mu_pos = Parameter(((0.0, 0.5),), structural=True, description="Friction coefficient vs sliding speed")
    peak = Parameter(1.0, unit="1", min=1.0, description="Static over sliding friction at v = 0")
    fn_max = Parameter(1.0e4, unit="N", min=0.0, description="Normal force at f_normalized = 1")
    v_small = Parameter(1e-3, unit="m/s", description="Relative velocity near to zero (brakes)")
    tangential = Parameter("compliant", structural=True, description="'compliant' (patch), 'rigid' or 'regularized'")
    m_patch = Parameter(0.1, unit="kg", min=0.0, description="Patch mass (compliant form)")
    c_t = Parameter(1.0e6, unit="N/m", min=0.0, description="Tangential tie stiffness (compliant form)")
    d_t = Parameter(-1.0, unit="N.s/m", description="Tangential tie damping (< 0: critical)")
    v_reg = Parameter(0.01, unit="m/s", min=0.0, description="Regularization speed (regularized form)")

    p = Variable(unit="m", shape=(3,), description="Contact point in the ground frame")
    v_rel = Variable(unit="m/s", shape=(3,), description="Velocity of the contact point in the ground frame")
    contact = BooleanOutput(description="True while the point is below the ground surface")
    f_n = RealOutput(unit="N", description="Normal contact force")
    f_t = RealOutput(shape=(2,), unit="N", description="Tangential force on the point (on-ground axes)")
    penetration = RealOutput(unit="m", description="Penetration (negative: height above the surface)")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.dampingLaw not in DAMPING_LAWS:
            raise ParameterError(f"{self._path_or_class('dampingLaw')}: {self.dampingLaw!r}; choose one of "
                                 f"{DAMPING_LAWS}")
        if self.tangential not in TANGENTIAL:
            raise ParameterError(f"{self._path_or_class('tangential')}: {self.tangential!r}; choose one of "
                                 f"{TANGENTIAL}")
        if self.tangential != "regularized":
            brake = dict(mu_pos=self.mu_pos, peak=self.peak, v_small=self.v_small)
            self.brake_n1 = GroundBrake(**brake)
            self.brake_n2 = GroundBrake(**brake)
        if self.tangential == "compliant":
            m_p = self.parameter_value("m_patch")
            if isinstance(m_p, (int, float)) and m_p <= 0.0:
                raise ParameterError(f"{self._path_or_class('m_patch')}: the compliant form needs a patch mass > 0 "
                                     f"(got {m_p}); use tangential='rigid' for a massless contact")
            self.q = Variable(0.0, unit="m", shape=(2,), description="Patch position on the surface")
            self.u = Variable(0.0, unit="m/s", shape=(2,), description="Patch velocity on the surface")

    def equations(self):
        fa = self.frame_a
        t = self.time
        g = self.ground.kinematics(t)
        off, on1, on2 = self.ground.axes
        p = g["R"] @ (fa.r_0 - g["r_0"])
        extra = [(t, 1.0)]
        v_rel = ddt(p, (fa,), extra)
        self.eq(self.p, p)
        self.eq(self.v_rel, v_rel)
        # normal law (ElastoGap on the off-ground axis)
        delta = -self.p[off]
        ddelta = -self.v_rel[off]
        inside = delta > 0
        self.eq(self.contact, inside)
        self.eq(self.penetration, delta)
        # n is structural: the linear law has no power of delta (its derivatives at delta = 0 are exact)
        pen = ca.fmax(delta, 0.0)
        f_c = ca.if_else(inside, self.c * (pen if float(self.n) == 1.0 else ca.constpow(pen, float(self.n))), 0.0)
        # out of contact the damping term is zero, so that its clipping relations raise no events
        # while the point moves in the air
        f_d = ca.if_else(inside, self.d * ddelta, 0.0)
        if self.dampingLaw == "limited":
            f_d = ca.if_else(f_d > f_c, f_c, ca.if_else(f_d < -f_c, -f_c, f_d))
        self.eq(self.f_n, ca.if_else(inside, f_c + f_d, 0.0))
        if self.tangential == "regularized":
            mu0 = float(interp_linear(0.0, self.mu_pos))
            vt = ca.vertcat(self.v_rel[on1], self.v_rel[on2])
            f_t = -mu0 * self.f_n * vt / ca.sqrt(ca.dot(vt, vt) + self.v_reg ** 2)
            self._write_forces(fa, g, off, on1, on2, f_t)
            return
        # tangential laws: two brakes pressed by the normal force while in contact
        f_normalized = ca.if_else(self.contact, self.f_n / self.fn_max, 0.0)
        brakes = (self.brake_n1, self.brake_n2)
        for b in brakes:
            self.eq(b.fn, self.fn_max * f_normalized)
        if self.tangential == "rigid":
            a_rel = ddt(v_rel, (fa,), extra)
            for b, ax in zip(brakes, (on1, on2)):
                self.eq(b.v, self.v_rel[ax])
                self.eq(b.a, a_rel[ax])
            f_t = ca.vertcat(-self.brake_n1.f, -self.brake_n2.f)
        else:
            q, u = self.q, self.u
            d_t = ca.if_else(self.d_t < 0, 2.0 * ca.sqrt(self.c_t * self.m_patch), self.d_t)
            pt = ca.vertcat(self.p[on1], self.p[on2])
            vt = ca.vertcat(self.v_rel[on1], self.v_rel[on2])
            f_tie = self.c_t * (q - pt) + d_t * (u - vt)
            self.eq(self.der(q), u)
            for i, b in enumerate(brakes):
                self.eq(b.v, u[i])
                self.eq(b.a, self.der(u[i]))
                self.eq(self.m_patch * b.a, -f_tie[i] - b.f)
            # in the air the patch only follows the point (its tie force does not load the point,
            # which would otherwise carry a stiff little mass on a spring through every manoeuvre)
            f_t = ca.if_else(self.contact, f_tie, ca.SX.zeros(2))
        self._write_forces(fa, g, off, on1, on2, f_t)

    def _write_forces(self, fa, g, off, on1, on2, f_t):
        """Tangential force output and the cut force/torque of ``frame_a`` (see the module docstring)."""
        self.eq(self.f_t, f_t)
        e = [ca.SX.zeros(3) for _ in range(3)]
        for k in range(3):
            e[k][k] = 1.0
        f_G = self.f_n * e[off] + self.f_t[0] * e[on1] + self.f_t[1] * e[on2]
        self.eq(fa.f, -(fa.R @ (g["R"].T @ f_G)))
        self.eq(fa.t, ca.SX.zeros(3))
