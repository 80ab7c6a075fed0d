"""Mechanical power transmission of an EMA: roller screw at three fidelity levels (paper §5.2).

=================  ==========================================================================
variant            physics
=================  ==========================================================================
``MptFunctional``  ideal screw, Eq. 5: ``F_s = (2 pi/p) C_m``, ``v_s = (p/(2 pi)) w_m``
``MptBasic``       screw inertia ``J_screw``, viscous friction ``F_p v_r`` on the screw's relative
                   velocity, nut-screw stiffness ``c_ns`` and damping ``d_ns``, nut mass ``m_nut``
``MptAdvanced``    as basic, with Stribeck friction Eq. 6 and exact stick/slip
                   (:class:`StribeckFriction`, MSL friction state machine
                   :func:`vlvl.mechanics.translational.friction_logic`) and a backlash with
                   preload Eqs. 7-8 (:class:`vlvl.tvc.backlash.BacklashPreload`)
=================  ==========================================================================

Structure of the basic and advanced models (all translational positions along the actuator axis)::

    flange_a (rot) -- screwInertia -- screw (ideal, Eq. 5) -- node A (screw thread, x_s)
                                         |                      |  friction (to the housing)
                                      support ------------------+
    node A -- nutScrew (spring-damper / preloaded backlash, x_r = x - x_s) -- nut (m_nut) -- flange_b

Frames and signs: see :mod:`vlvl.tvc.interfaces`. ``x = flange_b.s - support.s`` (stroke at the nut),
``x_s`` the screw-thread position (``p/(2 pi)`` times the shaft angle), ``x_r = x - x_s`` the
nut-screw deflection. The friction force ``F_f`` opposes the relative screw velocity
``v_r = der(x_s)``: ``F_f > 0`` when it brakes a positive ``v_r``. ``F`` is the force the nut exerts
on whatever is connected at ``flange_b``, positive along ``+x``.
"""
from __future__ import annotations

import math

import casadi as ca

from ..core import Parameter, Variable
from ..mechanics import rotational as rot
from ..mechanics.translational import Damper, Mass, PreloadedBacklash, SpringDamper
from ..mechanics.translational.compliant import PartialCompliantWithRelativeStates
from ..mechanics.translational.friction import FORWARD, _FrictionStates, friction_logic
from .backlash import BacklashPreload
from .interfaces import MptContract

INIT_TYPES = ("rest", "none")


def check_init(comp) -> str:
    """The ``initType`` of a TVC component, checked against :data:`INIT_TYPES`."""
    from ..core.errors import ParameterError
    if comp.initType not in INIT_TYPES:
        raise ParameterError(f"{comp._path_or_class('initType')} = {comp.initType!r}; choose one of {INIT_TYPES}")
    return comp.initType


class MptFunctional(MptContract):
    """Functional roller screw (paper Eq. 5): a perfect conversion of torque and speed.

    ``x = (p/(2 pi)) flange_a.phi``; ``F = (2 pi/p) C_m`` with ``C_m = flange_a.tau``; lossless
    (``flange_a.tau*w + flange_b.f*v = 0``); the reaction ``-F`` acts on ``support``.

    Ports
    -----
    flange_a : rotational Flange
        Screw shaft (angle relative to the housing).
    flange_b : translational Flange
        Nut / rod end.
    support : translational Flange
        Housing.
    Parameters
    ----------
    p : m
        Screw lead.
    Variables
    ---------
    x : m
        Stroke ``flange_b.s - support.s``. v : m/s stroke speed.
    F : N
        Force of the nut on the body at ``flange_b`` (``= -flange_b.f``), > 0 along +x.
    """

    partial = False
    level = 1
    x = Variable(0.0, unit="m", description="Stroke (flange_b.s - support.s)")
    v = Variable(0.0, unit="m/s", description="Stroke speed")
    F = Variable(0.0, unit="N", description="Force of the nut on flange_b, > 0 along +x")

    def equations(self):
        k = self.p / (2 * math.pi)
        self.eq(self.x, self.flange_b.s - self.support.s)
        self.eq(self.x, k * self.flange_a.phi)
        self.eq(self.v, self.der(self.x))
        self.eq(self.F, -self.flange_b.f)
        self.eq(self.F * k, self.flange_a.tau)            # Eq. 5: F_s = (2 pi/p) C_m
        self.eq(self.support.f, -self.flange_b.f)


class StribeckFriction(PartialCompliantWithRelativeStates, _FrictionStates):
    """Friction between two flanges with the Stribeck law of paper Eq. 6 and exact stick/slip.

    Sliding (``v_r = v_rel``)::

        F_f = F_p v_r + sign(v_r) (F_cl + F_st exp(-d_st |v_r| / v_ref))

    Stuck (``v_r = 0``) while the force needed to hold the flanges together stays within
    ``f0_max = peak (F_cl + F_st)``; break-away and sticking are exact events of the MSL friction
    state machine (:func:`vlvl.mechanics.translational.friction_logic`), so the law integrates
    through every velocity reversal. The element is massless: the relative acceleration must be
    fixed by inertias on either side (the screw inertia in the MPT).

    Ports
    -----
    flange_a, flange_b : translational Flange
        ``s_rel = flange_b.s - flange_a.s``; ``f = flange_b.f = -flange_a.f``.
    Parameters
    ----------
    F_cl : N
        Coulomb friction force. F_p : N.s/m viscous coefficient. F_st : N Stribeck force.
    d_st : 1
        Decay of the Stribeck term. v_ref : m/s reference speed.
    peak : 1
        Static over sliding friction at ``v_r = 0`` (>= 1).
    v_small : m/s
        A velocity reversal faster than this restarts sliding without passing through Stuck.
    Variables
    ---------
    s_rel, v_rel, a_rel : m, m/s, m/s2
        Relative motion. f : N friction force (> 0 brakes a positive v_rel).
    mode, locked, startForward, startBackward : discrete
        Friction state (-1 backward, 0 stuck, 1 forward).
    """

    partial = False
    F_cl = Parameter(500.0, unit="N", min=0.0, description="Coulomb friction force")
    F_p = Parameter(2000.0, unit="N.s/m", min=0.0, description="Viscous friction coefficient")
    F_st = Parameter(300.0, unit="N", min=0.0, description="Stribeck force")
    d_st = Parameter(1.0, unit="1", min=0.0, description="Decay of the Stribeck term")
    v_ref = Parameter(0.005, unit="m/s", min=1e-12, description="Stribeck reference speed")
    peak = Parameter(1.0, unit="1", min=1.0, description="Static over sliding friction at v = 0")
    v_small = Parameter(1e-3, unit="m/s", min=0.0, description="Velocity reversal restarting sliding directly")

    def equations(self):
        super().equations()
        v = self.v_rel
        f0 = self.F_cl + self.F_st
        self.eq(self.free, 0.0)
        a_fric, locked = friction_logic(self, v, f0, self.peak * f0, self.v_small)
        self.eq(self.a_rel, a_fric)
        decay = self.d_st / self.v_ref
        fwd = self.F_p * v + self.F_cl + self.F_st * ca.exp(-decay * v)
        bwd = self.F_p * v - self.F_cl - self.F_st * ca.exp(decay * v)
        pm_fwd = ca.eq(self.pre(self.mode), FORWARD)
        sliding = ca.if_else(self.startForward, self.F_p * v + f0, ca.if_else(
            self.startBackward, self.F_p * v - f0, ca.if_else(pm_fwd, fwd, bwd)))
        self.eq(self.f, ca.if_else(locked, self.sa, sliding))


def stribeck_force(v, F_cl, F_p, F_st, d_st, v_ref):
    """Sliding friction force of Eq. 6 (numpy), ``sign(v)`` mirrored: the curve of :class:`StribeckFriction`."""
    import numpy as np
    v = np.asarray(v, dtype=float)
    return F_p * v + np.sign(v) * (F_cl + F_st * np.exp(-d_st * np.abs(v) / v_ref))


class _MptCompliant(MptContract):
    """Common structure of the basic and advanced MPT (module docstring): screw, friction, nut."""

    partial = True
    J_screw = Parameter(1.5e-3, unit="kg.m2", min=0.0, description="Screw shaft inertia about its axis")
    m_nut = Parameter(5.0, unit="kg", min=0.0, description="Mass of the nut and rod")
    x = Variable(0.0, unit="m", description="Stroke at the nut (flange_b.s - support.s)")
    v = Variable(0.0, unit="m/s", description="Stroke speed at the nut")
    x_s = Variable(0.0, unit="m", description="Screw-thread position (p/(2 pi) * shaft angle)")
    v_r = Variable(0.0, unit="m/s", description="Relative screw velocity der(x_s)")
    x_r = Variable(0.0, unit="m", description="Nut-screw deflection x - x_s")
    F = Variable(0.0, unit="N", description="Force of the nut on flange_b, > 0 along +x")
    F_f = Variable(0.0, unit="N", description="Friction force, > 0 brakes a positive v_r")
    F_ns = Variable(0.0, unit="N", description="Nut-screw force (spring + damper), > 0 in compression "
                                               "when the screw pushes the nut along +x")
    initType = Parameter("rest", structural=True, description="'rest': x_r = 0 and der(x_r) = 0 at start; "
                                                               "'none': no initial equations")

    def build(self, friction, nut_screw):
        self.screwInertia = rot.Inertia(J=self.J_screw)
        self.screw = MptFunctional(p=self.p)
        self.friction = friction
        self.nutScrew = nut_screw
        self.nut = Mass(m=self.m_nut)
        self.connect(self.flange_a, self.screwInertia.flange_a)
        self.connect(self.screwInertia.flange_b, self.screw.flange_a)
        self.connect(self.support, self.screw.support, self.friction.flange_a)
        self.connect(self.screw.flange_b, self.friction.flange_b, self.nutScrew.flange_a)
        self.connect(self.nutScrew.flange_b, self.nut.flange_a)
        self.connect(self.nut.flange_b, self.flange_b)

    def equations(self):
        self.eq(self.x, self.flange_b.s - self.support.s)
        self.eq(self.v, self.der(self.x))
        self.eq(self.x_s, self.screw.x)
        self.eq(self.v_r, self.screw.v)
        self.eq(self.x_r, self.x - self.x_s)
        self.eq(self.F, -self.flange_b.f)
        self.eq(self.F_f, self.friction.f)
        self.eq(self.F_ns, -self.nutScrew.f)
        if check_init(self) == "rest":
            self.initial_eq(self.x_r, 0.0)
            self.initial_eq(self.v - self.v_r, 0.0)


class MptBasic(_MptCompliant):
    """Basic roller screw (paper §5.2.2): inertia, viscous friction, nut-screw stiffness and damping.

    Friction ``F_f = F_p v_r`` (linear in the relative screw velocity); nut-screw force
    ``c_ns x_r + d_ns der(x_r)`` (compression positive); screw inertia ``J_screw`` on the shaft and
    nut mass ``m_nut`` at the rod end.

    Ports
    -----
    flange_a, flange_b, support
        See :class:`~vlvl.tvc.interfaces.MptContract`.
    Parameters
    ----------
    p : m
        Screw lead. J_screw : kg.m2 screw inertia. m_nut : kg nut and rod mass.
    F_p : N.s/m
        Viscous friction coefficient. c_ns : N/m nut-screw stiffness. d_ns : N.s/m its damping.
    initType : {"rest", "none"} (structural)
        ``rest`` (default): the nut-screw link starts undeflected and at rest relative to the screw.
    Variables
    ---------
    x, v : m, m/s
        Stroke and speed at the nut. x_s, v_r : screw-thread position and speed.
    x_r : m
        Nut-screw deflection. F : N force on flange_b. F_f : N friction. F_ns : N nut-screw force.
    """

    partial = False
    level = 2
    F_p = Parameter(2000.0, unit="N.s/m", min=0.0, description="Viscous friction coefficient")
    c_ns = Parameter(5.0e7, unit="N/m", min=0.0, description="Nut-screw stiffness")
    d_ns = Parameter(2.0e4, unit="N.s/m", min=0.0, description="Nut-screw damping")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.build(Damper(d=self.F_p), SpringDamper(c=self.c_ns, d=self.d_ns))


class MptAdvanced(_MptCompliant):
    """Advanced roller screw (paper §5.2.3): Stribeck friction with stick/slip, backlash with preload.

    Friction Eq. 6 with exact stick/slip (:class:`StribeckFriction`); nut-screw link Eqs. 7-8:
    by default as printed in the paper (:class:`~vlvl.tvc.backlash.BacklashPreload`: ``2 k_e x_r``
    inside ``|x_r| <= x0``, ``k_e (x_r -+ x0)`` beyond, so the force drops at the zone edge), or with
    ``backlashLaw="continuous"`` the two-preloaded-springs form
    (:class:`~vlvl.mechanics.translational.PreloadedBacklash`, ``k_e (x_r +- x0)`` beyond); damping
    ``d_e v_e`` outside the zone only, never larger than the elastic force.

    Ports
    -----
    flange_a, flange_b, support
        See :class:`~vlvl.tvc.interfaces.MptContract`.
    Parameters
    ----------
    p : m
        Screw lead. J_screw : kg.m2. m_nut : kg.
    F_cl, F_p, F_st, d_st, v_ref, peak, v_small
        Friction, see :class:`StribeckFriction`.
    k_e : N/m
        Stiffness of each preloaded spring. d_e : N.s/m damping. x0 : m backlash.
    backlashLaw : {"paper", "continuous"} (structural)
    Variables
    ---------
    As :class:`MptBasic`; ``friction.mode``/``friction.locked`` show stick/slip.
    """

    partial = False
    level = 3
    F_cl = Parameter(500.0, unit="N", min=0.0, description="Coulomb friction force")
    F_p = Parameter(2000.0, unit="N.s/m", min=0.0, description="Viscous friction coefficient")
    F_st = Parameter(300.0, unit="N", min=0.0, description="Stribeck force")
    d_st = Parameter(1.0, unit="1", min=0.0, description="Decay of the Stribeck term")
    v_ref = Parameter(0.005, unit="m/s", min=1e-12, description="Stribeck reference speed")
    peak = Parameter(1.0, unit="1", min=1.0, description="Static over sliding friction at v = 0")
    v_small = Parameter(1e-3, unit="m/s", min=0.0, description="Velocity reversal restarting sliding directly")
    k_e = Parameter(5.0e7, unit="N/m", min=0.0, description="Stiffness of each preloaded spring")
    d_e = Parameter(2.0e4, unit="N.s/m", min=0.0, description="Nut-screw damping (outside the backlash)")
    x0 = Parameter(1.0e-4, unit="m", min=0.0, description="Backlash (half width of the preload zone)")
    backlashLaw = Parameter("paper", structural=True,  # noqa: N815
                            description="'paper': Eqs. 7-8 as printed (BacklashPreload); 'continuous': "
                                        "two preloaded springs (mechanics PreloadedBacklash)")

    def __init__(self, **kw):
        super().__init__(**kw)
        friction = StribeckFriction(F_cl=self.F_cl, F_p=self.F_p, F_st=self.F_st, d_st=self.d_st,
                                    v_ref=self.v_ref, peak=self.peak, v_small=self.v_small)
        if self.backlashLaw == "paper":
            link = BacklashPreload(c=self.k_e, d=self.d_e, s0=self.x0)
        elif self.backlashLaw == "continuous":
            link = PreloadedBacklash(c=self.k_e, d=self.d_e, s0=self.x0)
        else:
            from ..core.errors import ParameterError
            raise ParameterError(f"{self._path_or_class('backlashLaw')} = {self.backlashLaw!r}; "
                                 f"choose 'paper' or 'continuous'")
        self.build(friction, link)
