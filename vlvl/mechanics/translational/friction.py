"""Coulomb/Stribeck friction with exact stick-slip (MSL's friction state machine) for 1-D mechanics.

The stuck phase is modelled as in MSL (Otter, Elmqvist, Mattsson 1999): the relative acceleration of
the frictional surfaces is written with a path parameter ``sa``::

    a_relfric = 0            if locked        (then the friction force is f = sa)
              = sa - f0_max  if sliding forward (or starting forward)
              = sa + f0_max  if sliding backward (or starting backward)

and the Integer ``mode`` (-1 backward, 0 stuck, 1 forward, 2 free, 3 unknown before initialization),
the Booleans ``startForward``, ``startBackward`` and ``locked`` change only at events. Sticking starts
when the relative velocity crosses zero; sliding starts when the force needed to stay stuck exceeds
``f0_max``. Every relation is an exact vlvl event.

``friction_logic`` writes these equations for any component (translational or rotational) that
declares ``sa``, ``free``, ``startForward``, ``startBackward``, ``locked`` and ``mode``. MSL's
``initial() and v_rel > 0`` start of sliding is expressed with ``pre(mode) == Unknown`` (true only
in the first pass of the initialization, as ``mode`` starts at Unknown).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ...core import Boolean, Component, Integer, Parameter, Port, RealInput, Variable
from .interfaces import Flange, PartialRigid

BACKWARD, STUCK, FORWARD, FREE, UNKNOWN = -1, 0, 1, 2, 3


def _all(*xs):
    out = xs[0]
    for x in xs[1:]:
        out = ca.logic_and(out, x)
    return out


def _any(*xs):
    out = xs[0]
    for x in xs[1:]:
        out = ca.logic_or(out, x)
    return out


def friction_logic(comp: Component, v_rel, f0, f0_max, v_small, fwd_ok=True, bwd_ok=True):
    """Write the MSL friction state machine on ``comp``; return ``(a_relfric, locked)`` expressions.

    ``locked`` is to be used in the continuous equations instead of the discrete variable: it is
    MSL's locked formula evaluated on the latest discrete values. Between events it equals the
    discrete ``locked``; during the event iteration (a fixed-point iteration in vlvl, where MSL
    tools solve the mixed system) it makes the continuous solve already see a newly stuck element
    as locked, so that ``sa`` is the torque (force) needed to hold it when the break-away tests
    are evaluated. Without it, an element that just stuck would be tested with the ``sa`` of the
    sliding branch and could wrongly start to slide again.

    Parameters
    ----------
    comp : Component
        Declares ``sa``, ``free``, ``startForward``, ``startBackward``, ``locked``, ``mode``.
    v_rel : SX
        Relative velocity of the frictional surfaces.
    f0, f0_max : SX
        Friction force (torque) at zero velocity when sliding, and the maximum static one.
    v_small : SX
        A velocity reversal beyond ``v_small`` restarts sliding without passing through Stuck.
    fwd_ok, bwd_ok : SX or bool
        Extra conditions for forward/backward motion (hard stops of MassWithStopAndFriction).
    """
    pm = comp.pre(comp.mode)
    sa, sf, sb = comp.sa, comp.startForward, comp.startBackward
    fwd_ok = ca.SX(1.0) if fwd_ok is True else fwd_ok
    bwd_ok = ca.SX(1.0) if bwd_ok is True else bwd_ok
    stuck, fwd, bwd = ca.eq(pm, STUCK), ca.eq(pm, FORWARD), ca.eq(pm, BACKWARD)
    first = ca.eq(pm, UNKNOWN)          # initialization (MSL: initial())
    # The break-away tests only matter while stuck: their indicators are held at -1 otherwise, so a
    # sliding element does not raise (meaningless) events each time its acceleration passes zero.
    held = ca.logic_or(stuck, first)
    # While locked the relative velocity is constant only up to the integration error when it is not
    # a state (e.g. a clutch between two inertias): its sign tests are frozen then, so that this drift
    # around zero does not chatter.
    # The same holds while free (no normal force): the mode is Free whatever the velocity, so its sign
    # tests are frozen too (a free contact patch or an open clutch raises no events). Leaving Free is
    # decided on the actual velocity: MSL's ``locked`` is true in the first event iteration after
    # Free, but the velocity then selects Forward/Backward (or Stuck at exactly zero).
    locked_now = _all(ca.logic_not(comp.free), ca.logic_not(_any(fwd, sf, bwd, sb, first)))
    frozen = _any(comp.free, _all(locked_now, ca.logic_not(ca.eq(pm, FREE))))
    v_rel = ca.if_else(frozen, 0.0, v_rel)
    exceeds = lambda x: ca.if_else(held, x, -1.0) > 0        # noqa: E731
    comp.eq(sf, _any(_all(stuck, _any(_all(exceeds(sa - f0_max), fwd_ok),
                                      _all(comp.pre(sf), exceeds(sa - f0), fwd_ok))),
                     _all(bwd, v_rel > v_small), _all(first, v_rel > 0)))
    comp.eq(sb, _any(_all(stuck, _any(_all(exceeds(-f0_max - sa), bwd_ok),
                                      _all(comp.pre(sb), exceeds(-f0 - sa), bwd_ok))),
                     _all(fwd, v_rel < -v_small), _all(first, v_rel < 0)))
    comp.eq(comp.locked, locked_now)
    forward = _all(_any(fwd, ca.eq(pm, FREE), sf), v_rel > 0, fwd_ok)
    backward = _all(_any(bwd, ca.eq(pm, FREE), sb), v_rel < 0, bwd_ok)
    comp.eq(comp.mode, ca.if_else(comp.free, FREE, ca.if_else(forward, FORWARD,
                                                               ca.if_else(backward, BACKWARD, STUCK))))
    a_rel = ca.if_else(locked_now, 0.0, ca.if_else(comp.free, sa, ca.if_else(
        sf, sa - f0_max, ca.if_else(sb, sa + f0_max, ca.if_else(fwd, sa - f0_max, sa + f0_max)))))
    return a_rel, locked_now


def sliding_direction(comp: Component):
    """+1 when the element slides (or starts to slide) forward, else -1 (MSL's table signs)."""
    return ca.if_else(comp.startForward, 1.0, ca.if_else(
        comp.startBackward, -1.0, ca.if_else(ca.eq(comp.pre(comp.mode), FORWARD), 1.0, -1.0)))


def interp_linear(x, table) -> ca.SX:
    """Piecewise-linear interpolation of ``table`` (rows ``[x_i, y_i]``, x increasing) at ``x``.

    Extrapolation through the first two and the last two points (MSL ``LastTwoPoints``); a
    single-row table is a constant. Each interior breakpoint is a kink, hence an event.
    """
    tab = np.atleast_2d(np.asarray(table, dtype=float))
    if tab.shape[0] == 1:
        return ca.SX(float(tab[0, 1]))
    xs, ys = tab[:, 0], tab[:, 1]
    if np.any(np.diff(xs) <= 0):
        raise ValueError("interp_linear: the first table column must be strictly increasing")
    slopes = np.diff(ys) / np.diff(xs)
    out = ys[0] + slopes[0] * (x - xs[0])
    for i in range(1, len(xs) - 1):
        ds = slopes[i] - slopes[i - 1]
        if ds != 0.0:
            out = out + ds * ca.fmax(x - xs[i], 0.0)
    return out


class _FrictionStates(Component):
    """Declarations shared by all friction elements (MSL PartialFriction)."""

    partial = True
    sa = Variable(0.0, unit="1", description="Path parameter of the friction characteristic f = f(a_relfric)")
    free = Boolean(False, description="True if the frictional element is not active")
    startForward = Boolean(False, description="True if v_rel = 0 and start of forward sliding")
    startBackward = Boolean(False, description="True if v_rel = 0 and start of backward sliding")
    locked = Boolean(False, description="True if v_rel = 0 and not sliding")
    mode = Integer(UNKNOWN, description="-1 backward, 0 stuck, 1 forward, 2 free, 3 unknown")


class MassWithStopAndFriction(PartialRigid, _FrictionStates):
    """Sliding mass with Stribeck friction to the ground and hard stops (MSL MassWithStopAndFriction).

    ``m*der(v) = flange_a.f + flange_b.f - f``. Sliding friction (paper Eq. 6 with the MSL signs)
    ``f = F_prop*v + sign(v)*(F_Coulomb + F_Stribeck*exp(-fexp*|v|))``; stuck while the force needed
    to hold the mass stays within ``f0_max = 1.001*(F_Coulomb + F_Stribeck)``. At ``s = smin + L/2``
    or ``smax - L/2`` the position is reset to the stop and the velocity to zero; the mass then sticks
    until the force pulls it away from the stop.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    m : kg
        Mass. L : m length. smax, smin : m right/left stop for the right/left end.
    F_prop : N.s/m
        Velocity dependent friction. F_Coulomb : N Coulomb force. F_Stribeck : N Stribeck effect.
    fexp : s/m
        Exponential decay. v_small : m/s velocity reversal that restarts sliding directly.
    Variables
    ---------
    s : m
        Centre position. v : m/s velocity. a : m/s2 acceleration. f : N friction force (opposes v).
    mode, startForward, startBackward, locked, free : discrete
        Friction state machine (module docstring). stopped : Integer -1 left stop, 0 none, +1 right.
    """

    partial = False
    m = Parameter(1.0, unit="kg", min=0.0, min_exclusive=True, description="Mass")
    F_prop = Parameter(1.0, unit="N.s/m", min=0.0, description="Velocity dependent friction")
    F_Coulomb = Parameter(5.0, unit="N", description="Constant friction: Coulomb force")
    F_Stribeck = Parameter(10.0, unit="N", description="Stribeck effect")
    fexp = Parameter(2.0, unit="s/m", min=0.0, description="Exponential decay")
    smax = Parameter(25.0, unit="m", description="Right stop for (right end of) sliding mass")
    smin = Parameter(-25.0, unit="m", description="Left stop for (left end of) sliding mass")
    v_small = Parameter(1e-3, unit="m/s", description="Relative velocity near to zero")
    v = Variable(0.0, unit="m/s", description="Absolute velocity of flange_a and flange_b")
    a = Variable(0.0, unit="m/s2", description="Absolute acceleration of flange_a and flange_b")
    f = Variable(0.0, unit="N", description="Friction force (positive if directed opposite to v)")
    stopped = Integer(0, description="-1: hard stop at smin, 0: no stop, +1: hard stop at smax")

    def equations(self):
        super().equations()
        s, v = self.s, self.v
        left, right = self.smin + self.L / 2, self.smax - self.L / 2
        f0 = self.F_Coulomb + self.F_Stribeck
        f0_max = 1.001 * f0
        self.eq(v, self.der(s))
        self.eq(self.a, self.der(v))
        self.eq(self.free, _all(f0 <= 0, self.F_prop <= 0, s > left, s < right))
        a_fric, locked = friction_logic(self, v, f0, f0_max, self.v_small, fwd_ok=s < right, bwd_ok=s > left)
        self.eq(self.a, a_fric)
        self.eq(self.m * self.a, self.flange_a.f + self.flange_b.f - self.f)
        pm_fwd = ca.eq(self.pre(self.mode), FORWARD)
        fwd = self.F_prop * v + self.F_Coulomb + self.F_Stribeck * ca.exp(-self.fexp * v)
        bwd = self.F_prop * v - self.F_Coulomb - self.F_Stribeck * ca.exp(self.fexp * v)
        sliding = ca.if_else(self.startForward, self.F_prop * v + f0, ca.if_else(
            self.startBackward, self.F_prop * v - f0, ca.if_else(pm_fwd, fwd, bwd)))
        self.eq(self.f, ca.if_else(locked, self.sa, ca.if_else(self.free, 0.0, sliding)))
        self.eq(self.stopped, ca.if_else(s <= left, -1, ca.if_else(s >= right, 1, 0)))
        self.when(ca.ne(self.stopped, 0),
                  self.reinit(s, ca.if_else(self.stopped < 0, left, right)), self.reinit(v, 0.0),
                  description="hard stop")


class SupportFriction(PartialRigid, _FrictionStates):
    """Coulomb friction between the (rigidly joined) flanges and the ground, from a table.

    ``flange_a.f + flange_b.f = f``; sliding ``f = sign(v)*table(|v|)`` with ``f_pos`` rows
    ``[v, f]`` (v >= 0, linear segments, extrapolated through the last two points); stuck while the
    holding force stays within ``f0_max = peak*f_pos(v=0)``. ``L = 0``: both flanges at ``s``.

    Ports
    -----
    flange_a, flange_b : Flange
    Parameters
    ----------
    f_pos : structural, N vs m/s
        Positive sliding friction characteristic. peak : 1 static over sliding friction at v = 0.
    v_small : m/s
        Velocity reversal that restarts sliding directly.
    Variables
    ---------
    s : m
        Flange position. v : m/s velocity. a : m/s2 acceleration. f : N friction force.
    """

    partial = False
    f_pos = Parameter(((0.0, 1.0),), structural=True, description="Positive sliding friction characteristic")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum friction force at v == 0")
    v_small = Parameter(1e-3, unit="m/s", description="Relative velocity near to zero")
    v = Variable(0.0, unit="m/s", description="Absolute velocity of flange_a and flange_b")
    a = Variable(0.0, unit="m/s2", description="Absolute acceleration of flange_a and flange_b")
    f = Variable(0.0, unit="N", description="Friction force")

    def equations(self):
        super().equations()
        f0 = interp_linear(0.0, self.f_pos)
        self.eq(self.v, self.der(self.s))
        self.eq(self.a, self.der(self.v))
        self.eq(self.free, 0.0)
        a_fric, locked = friction_logic(self, self.v, f0, self.peak * f0, self.v_small)
        self.eq(self.a, a_fric)
        self.eq(self.flange_a.f + self.flange_b.f - self.f, 0.0)
        sgn = sliding_direction(self)
        sliding = ca.if_else(sgn > 0, interp_linear(self.v, self.f_pos), -interp_linear(-self.v, self.f_pos))
        self.eq(self.f, ca.if_else(locked, self.sa, sliding))


class Brake(_FrictionStates):
    """Brake: friction between the rigidly joined flanges and the support, pressed by ``fn = fn_max*f_normalized``
    (MSL ``Translational.Components.Brake``).

    The flanges move together (``flange_a.s = flange_b.s = s + s_support``). Sliding friction
    ``f = cgeo*fn*mu(|v|)*sign(v)`` (``mu_pos`` rows ``[v, mu]``, v >= 0, linear segments, mirrored
    for backward sliding); stuck (``a = 0``, ``f`` the holding force) while ``|f| <= peak*cgeo*fn*mu(0)``;
    free (``f = 0``) when ``fn <= 0``. The input is not clipped (``f_normalized = 2`` doubles ``fn``).
    Stick/slip is the exact MSL state machine (:func:`friction_logic`).

    Ports
    -----
    flange_a, flange_b : Flange
        Rigidly joined flanges. ``f = flange_a.f + flange_b.f`` (the friction force acting on the
        component, positive when it opposes a positive ``v``).
    support : Flange, only with ``use_support=True``
        Housing; reaction ``support.f = -f``. Without it the housing is fixed at ``s = 0``.
    f_normalized : RealInput, 1
        Normalized normal force (the brake is active if > 0).
    Parameters
    ----------
    mu_pos : structural, 1 vs m/s
        Positive sliding friction coefficient, rows ``[v, mu]``.
    peak : 1
        Static over sliding friction at ``v = 0`` (>= 1).
    cgeo : 1
        Geometry constant containing the friction distribution.
    fn_max : N
        Maximum normal force. v_small : m/s velocity reversal that restarts sliding directly.
    use_support : bool (structural)
        Enable the support flange.
    Variables
    ---------
    s : m
        Position of the flanges relative to the support. v : m/s its rate. a : m/s2 its acceleration.
    f : N
        Friction force. fn : N normal force. mode, startForward, startBackward, locked, free : discrete.
    """

    partial = False
    flange_a = Port(Flange, "Left flange of translational component")
    flange_b = Port(Flange, "Right flange of translational component")
    mu_pos = Parameter(((0.0, 0.5),), structural=True, description="Positive sliding friction coefficient vs v")
    peak = Parameter(1.0, unit="1", min=1.0, description="Peak for maximum value of mu at v == 0")
    cgeo = Parameter(1.0, unit="1", min=0.0, description="Geometry constant containing friction distribution")
    fn_max = Parameter(1.0, unit="N", min=0.0, description="Maximum normal force")
    v_small = Parameter(1e-3, unit="m/s", description="Relative velocity near to zero")
    use_support = Parameter(False, structural=True, description="Enable the support flange")
    f_normalized = RealInput(unit="1", description="Normalized force signal 0..1 (brake is active if > 0)")
    s = Variable(0.0, unit="m", description="Position of the flanges relative to the support")
    v = Variable(0.0, unit="m/s", description="Velocity of the flanges relative to the support")
    a = Variable(0.0, unit="m/s2", description="Acceleration of the flanges relative to the support")
    f = Variable(0.0, unit="N", description="Friction force")
    fn = Variable(0.0, unit="N", description="Normal force (= fn_max*f_normalized)")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.use_support:
            self.support = Port(Flange, "Support/housing of component")

    def equations(self):
        s_support = self.support.s if self.use_support else 0.0
        self.eq(self.s, self.flange_a.s - s_support)
        self.eq(self.flange_b.s, self.flange_a.s)
        self.eq(self.v, self.der(self.s))
        self.eq(self.a, self.der(self.v))
        self.eq(self.flange_a.f + self.flange_b.f - self.f, 0.0)
        if self.use_support:
            self.eq(self.support.f, -self.f)
        self.eq(self.fn, self.fn_max * self.f_normalized)
        self.eq(self.free, self.fn <= 0)
        f0 = interp_linear(0.0, self.mu_pos) * self.cgeo * self.fn
        a_fric, locked = friction_logic(self, self.v, f0, self.peak * f0, self.v_small)
        self.eq(self.a, a_fric)
        sgn = sliding_direction(self)
        mu = ca.if_else(sgn > 0, interp_linear(self.v, self.mu_pos), -interp_linear(-self.v, self.mu_pos))
        self.eq(self.f, ca.if_else(locked, self.sa, ca.if_else(self.free, 0.0, self.cgeo * self.fn * mu)))
