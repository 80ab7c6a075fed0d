"""Engine and actuator legs of the 3-D TVC (paper §5.5): ``EngineV1`` (engine inertia on a
spherical joint at the gimbal point, flex-seal stiffness and damping) and ``EngineMultibody`` (one
1-D EMA on a prismatic joint between its anchorage on the structure and its attachment on the
engine), plus the ideal position-servo EMA ``EmaIdealServo``.

Frames (see ``vlvl/tvc/geometry.py``): mount frame ``F_M`` (structure at the gimbal point, parallel
to F_S), engine frame ``F_E`` (origin at the gimbal point, ``z_E`` along the nozzle axis towards the
nose; the vehicle applies the thrust there along ``+z_E``). MSL conventions for frames and flows:
a flow ``f``/``t`` is the load acting on the component at that frame, resolved in the frame.

Closed loops: each actuator leg (universal joint at the anchorage, prismatic joint along the
actuator) closes a loop with the gimbal through a spherical cut at the engine attachment
(:class:`~vlvl.multibody.CutJoint` with ``orientation=False``, placed by the architecture). Per loop
three coordinates are ``dependent`` (``docs/multibody.md``): the two universal angles of the leg, and
one gimbal angle of the engine (``beta1`` for leg 1, ``beta2`` for leg 2, ``EngineV1`` with
``dependentGimbal=True``). The strokes (prismatic joints) and the engine roll are the mechanical
states, so the 1-D EMA sees a rod end whose position and speed are states (its compliance may use
``der(flange_b.s)``), and the loops are index-1 with the position constraints holding at every step.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Bus, Component, Parameter, Port, RealInput, RealOutput, Slot, Start, Variable
from ..core.errors import ParameterError
from ..mechanics.translational.interfaces import Flange as TransFlange
from ..multibody import Body, Prismatic, Revolute
from ..multibody.frames import Frame_a, Frame_b, ddt, vex

ZERO3 = [0.0, 0.0, 0.0]

#: Assumed engine of Callisto (no public source; docs/tvc.md): mass, centre of mass below the gimbal
#: point, inertia about its CoM (engine frame), gimbal bending stiffness/damping and torsional
#: stiffness/damping about the nozzle axis. The bending values are scaled from the public Vega P80
#: flex seal (8.7e5 N.m/rad for a 1400 kg.m2 nozzle, ../shared/refdata/ema/) to the same ratio of
#: stiffness to inertia about the gimbal (about 620 1/s2).
CALLISTO_ENGINE = dict(m=150.0, r_CM=[0.0, 0.0, -0.45], I_11=25.0, I_22=25.0, I_33=8.0,
                       K_bend=3.4e4, D_bend=400.0, K_roll=5.0e5, D_roll=2.8e3)


def _rotation_vector(R_rel):
    """Rotation vector ``phi n`` of frame_b relative to frame_a from ``R_rel = R_b R_a'`` (same
    components in both frames). ``-vex(R_rel) = sin(phi) n``; ``asin(s)/s`` is its even series
    ``1 + u/6 + 3u^2/40 + 5u^3/112`` in ``u = s^2`` (relative error < 1e-9 up to 10 deg, smooth at 0)."""
    sv = -vex(R_rel)
    u = ca.dot(sv, sv)
    return sv * (1.0 + u / 6.0 + 3.0 * u ** 2 / 40.0 + 5.0 * u ** 3 / 112.0)


class FlexSeal(Component):
    """Gimbal stiffness and damping (flex seal) between the structure and the engine.

    Torque on the engine, resolved in the engine frame: ``tau = -K (phi n) - D w_rel`` with the
    rotation vector ``phi n`` of frame_b relative to frame_a, the relative angular velocity ``w_rel``
    (resolved in frame_b) and the diagonal ``K = diag(K_bend, K_bend, K_roll)``,
    ``D = diag(D_bend, D_bend, D_roll)`` (bending about x/y, torsion about the nozzle axis z).
    Frames a and b must share their origin (the gimbal point): the element transmits no force.

    Ports
    -----
    frame_a : Frame
        Structure side (mount frame).
    frame_b : Frame
        Engine side (engine frame).
    Parameters
    ----------
    K_bend, K_roll : N.m/rad
    D_bend, D_roll : N.m.s/rad
    Variables
    ---------
    tau : N.m (3)
        Torque acting on the engine, resolved in frame_b.
    """

    frame_a = Port(Frame_a, "Structure side")
    frame_b = Port(Frame_b, "Engine side")
    K_bend = Parameter(3.4e4, unit="N.m/rad", min=0.0, description="Bending stiffness about x and y")
    D_bend = Parameter(400.0, unit="N.m.s/rad", min=0.0, description="Bending damping about x and y")
    K_roll = Parameter(5.0e5, unit="N.m/rad", min=0.0, description="Torsional stiffness about the engine axis")
    D_roll = Parameter(2.8e3, unit="N.m.s/rad", min=0.0, description="Torsional damping about the engine axis")
    tau = Variable(unit="N.m", shape=(3,), description="Torque on the engine, resolved in frame_b")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        R_rel = fb.R @ fa.R.T
        phi = _rotation_vector(R_rel)
        w_rel = fb.w - R_rel @ fa.w
        K = ca.vertcat(self.K_bend, self.K_bend, self.K_roll)
        D = ca.vertcat(self.D_bend, self.D_bend, self.D_roll)
        self.eq(self.tau, -(K * phi) - D * w_rel, "flex-seal torque law")
        Z = ca.SX.zeros(3)
        self.eq(fb.f, Z)
        self.eq(fa.f, Z)
        self.eq(fb.t, -self.tau)
        self.eq(fa.t, R_rel.T @ self.tau)


class EngineContract(Component):
    """Contract of the engine slot of a TVC architecture.

    Ports
    -----
    frame_a : Frame
        Mount frame (structure at the gimbal point).
    frame_b : Frame
        Engine frame (origin at the gimbal point, ``z`` along the nozzle axis; thrust acts here).
    beta1, beta2 : RealOutput (rad)
        Actual gimbal angles (``vlvl/tvc/geometry.py``), measured from the engine axis.
    mass : RealOutput (kg)
        Engine mass.
    centreOfMass : RealOutput (m, 3)
        Engine centre of mass from the gimbal point, resolved in the mount frame.
    inertia : RealOutput (kg.m2, 6)
        ``{I_11, I_22, I_33, I_21, I_31, I_32}`` about the engine CoM, resolved in the mount frame.
    """

    partial = True
    frame_a = Port(Frame_a, "Mount frame (structure at the gimbal point)")
    frame_b = Port(Frame_b, "Engine frame (thrust acts here)")
    beta1 = RealOutput(unit="rad", description="Actual gimbal angle about x")
    beta2 = RealOutput(unit="rad", description="Actual gimbal angle about y")
    mass = RealOutput(unit="kg", description="Engine mass")
    centreOfMass = RealOutput(shape=(3,), unit="m", description="Engine CoM from the gimbal point, mount frame")  # noqa: N815
    inertia = RealOutput(shape=(6,), unit="kg.m2", description="Engine inertia about its CoM, mount frame")


class EngineV1(EngineContract):
    """Engine inertia on a spherical joint at the gimbal point with flex-seal stiffness and damping
    (paper §5.5: "connected to the rocket structure by means of a spherical joint, on which a
    suitable structural stiffness and damping act").

    The spherical joint is written as its Cardan chain (MSL ``Spherical`` without states; singular
    only at ``beta2 = 90 deg``): ``gimbalX`` (revolute about ``x_M``, angle ``beta1``), ``gimbalY``
    (about the new ``y``, ``beta2``), ``gimbalZ`` (about the nozzle axis, roll), so the joint
    angles *are* the gimbal angles of ``vlvl/tvc/geometry.py``. Inside a TVC architecture the two
    actuator legs close loops through the gimbal; there ``dependentGimbal=True`` makes ``beta1``,
    ``beta2`` dependent coordinates (the strokes are the states). ``seal`` (:class:`FlexSeal`) adds
    the stiffness and damping on the relative rotation; ``body`` carries the engine mass and inertia.
    The thrust is applied by the vehicle on ``frame_b`` along ``z_E``: it follows the actual nozzle
    axis.

    Ports
    -----
    see :class:`EngineContract`.
    Parameters
    ----------
    m : kg
        Engine mass.
    r_CM : m
        Engine centre of mass from the gimbal point, resolved in the engine frame.
    I_11, I_22, I_33 : kg.m2
        Inertia about the engine CoM, engine frame (``I_33`` about the nozzle axis).
    K_bend, D_bend, K_roll, D_roll
        Flex-seal law (:class:`FlexSeal`).
    dependentGimbal : bool (structural)
        ``beta1``/``beta2`` are determined by loop-closing actuator legs (no states of their own).
    beta1_start, beta2_start : rad (structural)
        Initial gimbal angles (a guess when ``dependentGimbal``).
    """

    partial = False
    m = Parameter(150.0, unit="kg", min=0.0, description="Engine mass")
    r_CM = Parameter([0.0, 0.0, -0.45], unit="m", description="Engine CoM from the gimbal point, engine frame")
    I_11 = Parameter(25.0, unit="kg.m2", min=0.0, description="Engine inertia about x_E at its CoM")
    I_22 = Parameter(25.0, unit="kg.m2", min=0.0, description="Engine inertia about y_E at its CoM")
    I_33 = Parameter(8.0, unit="kg.m2", min=0.0, description="Engine inertia about the nozzle axis at its CoM")
    K_bend = Parameter(3.4e4, unit="N.m/rad", min=0.0, description="Flex-seal bending stiffness")
    D_bend = Parameter(400.0, unit="N.m.s/rad", min=0.0, description="Flex-seal bending damping")
    K_roll = Parameter(5.0e5, unit="N.m/rad", min=0.0, description="Flex-seal torsional stiffness")
    D_roll = Parameter(2.8e3, unit="N.m.s/rad", min=0.0, description="Flex-seal torsional damping")
    dependentGimbal = Parameter(False, structural=True,  # noqa: N815
                                description="beta1/beta2 determined by loop-closing actuator legs")
    roll = Parameter(True, structural=True,
                     description="Spherical gimbal (roll about the nozzle axis held by K_roll); False: Cardan (universal)")
    beta1_start = Parameter(0.0, unit="rad", structural=True, description="Initial gimbal angle about x")
    beta2_start = Parameter(0.0, unit="rad", structural=True, description="Initial gimbal angle about y")

    def __init__(self, **kw):
        super().__init__(**kw)
        dep = bool(self.dependentGimbal)
        fix = not dep
        self.gimbalX = Revolute(n=[1.0, 0.0, 0.0], dependent=dep,
                                phi=Start(float(self.beta1_start), fixed=fix), w=Start(0.0, fixed=fix))
        self.gimbalY = Revolute(n=[0.0, 1.0, 0.0], dependent=dep,
                                phi=Start(float(self.beta2_start), fixed=fix), w=Start(0.0, fixed=fix))
        self.seal = FlexSeal(K_bend=self.K_bend, D_bend=self.D_bend, K_roll=self.K_roll, D_roll=self.D_roll)
        self.body = Body(m=self.m, r_CM=self.r_CM, I_11=self.I_11, I_22=self.I_22, I_33=self.I_33)
        self.connect(self.frame_a, self.gimbalX.frame_a, self.seal.frame_a)
        self.connect(self.gimbalX.frame_b, self.gimbalY.frame_a)
        if self.roll:
            self.gimbalZ = Revolute(n=[0.0, 0.0, 1.0], phi=Start(0.0, fixed=True), w=Start(0.0, fixed=True))
            self.connect(self.gimbalY.frame_b, self.gimbalZ.frame_a)
            self.connect(self.gimbalZ.frame_b, self.seal.frame_b, self.body.frame_a, self.frame_b)
        else:
            self.connect(self.gimbalY.frame_b, self.seal.frame_b, self.body.frame_a, self.frame_b)

    def equations(self):
        R_rel = self.frame_b.R @ self.frame_a.R.T      # mount -> engine
        self.eq(self.beta1, self.gimbalX.phi)
        self.eq(self.beta2, self.gimbalY.phi)
        self.eq(self.mass, self.m)
        self.eq(self.centreOfMass, R_rel.T @ self.r_CM)
        Ie = ca.diag(ca.vertcat(self.I_11, self.I_22, self.I_33))
        Im = R_rel.T @ Ie @ R_rel
        self.eq(self.inertia, ca.vertcat(Im[0, 0], Im[1, 1], Im[2, 2], Im[1, 0], Im[2, 0], Im[2, 1]))


class StrokeActuatorContract(Component):
    """A complete 1-D EMA as seen from the actuator leg (``vlvl/tvc/interfaces.py`` conventions).

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command.
    flange_b : translational Flange
        Rod end (towards the engine attachment); stroke ``x = flange_b.s - support.s``, > 0 extends.
    support : translational Flange
        Housing (anchorage side).
    bus : Bus
        EMA signals (``vlvl.tvc.interfaces.EMA_SIGNALS``: at least ``x_load``, ``F``, ``x_ref``).
    """

    partial = True
    x_ref = RealInput(unit="m", description="Stroke command")
    flange_b = Port(TransFlange, "Rod end (engine attachment side)")
    support = Port(TransFlange, "Housing (anchorage side)")
    bus = Port(Bus, "EMA signals")


class EmaIdealServo(StrokeActuatorContract):
    """Ideal position-servo EMA: the nut follows the stroke command as a critically shaped second-order
    closed loop, and drives the rod end through the always-present structural compliance.

    ``der2(x_n) = w_n^2 (x_ref - x_n) - 2 zeta w_n der(x_n)`` (nut position ``x_n``, no saturation,
    no motor); ``F = k_s (x_n - x) + d_s (der(x_n) - der(x))`` is the force on the engine
    attachment (load sensor), ``x = flange_b.s - support.s``. This is the reference "perfect
    actuator" of a TVC loop: it isolates the gimbal/structure dynamics from the EMA's electric and
    transmission levels.

    Parameters
    ----------
    w_n : rad/s
        Natural frequency of the position loop. zeta : 1, its damping ratio.
    k_s : N/m
        Structural compliance stiffness (anchorage + screw-engine connection).
    d_s : N.s/m
        Structural damping.
    Bus
    ---
    ``x`` (nut), ``x_load`` (rod end), ``v`` (nut speed), ``x_ref``, ``F``.
    """

    partial = False
    w_n = Parameter(2.0 * np.pi * 8.0, unit="rad/s", min=0.0, description="Position loop natural frequency")
    zeta = Parameter(0.8, unit="1", min=0.0, description="Position loop damping ratio")
    k_s = Parameter(1.0e7, unit="N/m", min=0.0, description="Structural compliance stiffness")
    d_s = Parameter(6.7e4, unit="N.s/m", min=0.0, description="Structural compliance damping")
    x_n = Variable(0.0, fixed=True, unit="m", description="Nut position (servo output)")
    v_n = Variable(0.0, fixed=True, unit="m/s", description="Nut speed")
    x = Variable(0.0, unit="m", description="Stroke at the rod end, flange_b.s - support.s")
    F = Variable(0.0, unit="N", description="Actuator force on the engine attachment (> 0 pushes, extends)")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.x_out = RealOutput(unit="m", description="Nut stroke (bus x)")
        self.x_load = RealOutput(unit="m", description="Rod-end stroke (bus x_load)")
        self.v_out = RealOutput(unit="m/s", description="Nut speed (bus v)")
        self.x_ref_out = RealOutput(unit="m", description="Stroke command (bus x_ref)")
        self.F_out = RealOutput(unit="N", description="Actuator force (bus F)")
        for sig, port in (("x", self.x_out), ("x_load", self.x_load), ("v", self.v_out),
                          ("x_ref", self.x_ref_out), ("F", self.F_out)):
            self.connect(port, getattr(self.bus, sig))

    def equations(self):
        wn, z = self.w_n, self.zeta
        self.eq(self.der(self.x_n), self.v_n)
        self.eq(self.der(self.v_n), wn ** 2 * (self.x_ref - self.x_n) - 2.0 * z * wn * self.v_n, "servo")
        self.eq(self.x, self.flange_b.s - self.support.s)
        self.eq(self.F, self.k_s * (self.x_n - self.x) + self.d_s * (self.v_n - self.der(self.x)),
                "structural compliance")
        self.eq(self.flange_b.f, -self.F)
        self.eq(self.support.f, self.F)
        self.eq(self.x_out, self.x_n)
        self.eq(self.x_load, self.x)
        self.eq(self.v_out, self.v_n)
        self.eq(self.x_ref_out, self.x_ref)
        self.eq(self.F_out, self.F)


class ActuatorRod(Component):
    """Massless actuator rod of variable length between a universal joint at frame_a and a spherical
    joint at frame_b (a UPS leg as one loop-closing element, after MSL ``UniversalSpherical``).

    The distance of the origins is ``L = L0 + s`` with the stroke ``s`` a state (``v = der(s)``,
    ``a = der(v)``); the element writes the loop constraint ``|r_b - r_a| = L`` with its exact first
    and second time derivatives (``frames.ddt``, the stroke's rates as extra symbols), in the form
    ``p - sqrt(L^2 - q^2) = 0`` with ``p`` the rod's component along its neutral direction ``n``
    (fixed in frame_a) and ``q^2 = |r_b - r_a|^2 - p^2`` (the branch ``p > 0``: the form has a
    non-zero gradient even at a poor initial guess ``r_b = r_a``, where ``|r|^2 - L^2`` has none), so
    one joint coordinate of the loop must be ``dependent`` (one gimbal angle of the engine). Both ends
    are torque free, so the rod carries only its axial force ``f`` (> 0 pushes frame_b away from
    frame_a), which is the force of the 1-D drive on ``axis`` (reaction on ``support``, fixed to the
    housing at frame_a). Compared with a universal joint + :class:`~vlvl.multibody.Prismatic` closed by
    a spherical :class:`~vlvl.multibody.CutJoint` (three constraints, two more dependent angles and a
    3-component cut force per leg), this writes one constraint and one force per leg.

    Ports
    -----
    frame_a : Frame
        Anchorage (universal joint). frame_b : Frame, attachment (spherical joint).
    axis, support : translational Flange
        1-D drive flange (``axis.s = s``, ``axis.f = f``) and housing (``support.s = 0``).
    Parameters
    ----------
    L0 : m
        Length at zero stroke.
    Variables
    ---------
    s : m (stroke, state), v : m/s, a : m/s2, f : N (axial force), L : m (actual distance, output),
    residual : m (``|r_b - r_a| - (L0 + s)``, the loop closure error).
    """

    frame_a = Port(Frame_a, "Anchorage (universal joint)")
    frame_b = Port(Frame_b, "Attachment (spherical joint)")
    axis = Port(TransFlange, "1-D drive flange")
    support = Port(TransFlange, "1-D housing flange")
    L0 = Parameter(None, unit="m", min=1e-9, description="Rod length at zero stroke")
    n = Parameter(None, unit="1", shape=(3,), description="Neutral rod direction a -> b, resolved in frame_a")
    s = Variable(0.0, fixed=True, unit="m", description="Stroke")
    v = Variable(0.0, fixed=True, unit="m/s", description="Stroke speed")
    a = Variable(0.0, unit="m/s2", description="Stroke acceleration")
    f = Variable(0.0, unit="N", description="Axial force, > 0 pushes frame_b away from frame_a")
    residual = Variable(0.0, unit="m", description="Loop closure error |r_b - r_a| - (L0 + s)")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        self.eq(self.v, self.der(self.s))
        self.eq(self.a, self.der(self.v))
        rod = fb.r_0 - fa.r_0
        L = self.L0 + self.s
        extra = ((self.s, self.v), (self.v, self.a))
        pn = ca.dot(self.n / ca.norm_2(self.n), fa.R @ rod)
        g = pn - ca.sqrt(L ** 2 - (ca.dot(rod, rod) - pn ** 2))
        gd = ddt(g, (fa, fb), extra)
        self.eq(g, 0.0, "actuator rod length")
        self.eq(gd, 0.0, "d/dt actuator rod length")
        self.eq(ddt(gd, (fa, fb), extra), 0.0, "d2/dt2 actuator rod length")
        e0 = rod / L
        self.eq(fb.f, -(fb.R @ (self.f * e0)))
        self.eq(fb.t, ca.SX.zeros(3))
        self.eq(fa.f, fa.R @ (self.f * e0))
        self.eq(fa.t, ca.SX.zeros(3))
        self.eq(self.axis.s, self.s)
        self.eq(self.axis.f, self.f)
        self.eq(self.support.s, 0.0)
        rr = ca.dot(rod, rod)
        # |rod| - L written without a kink at rod = 0 (a poor initial guess): NaN-free gradient there
        self.eq(self.residual, (rr - L ** 2) / (ca.sqrt(rr + 1e-30) + L), "loop closure error (output)")


def _perpendicular_axes(e):
    """Two unit axes completing the unit vector ``e`` to a right-handed basis ``(u1, u2, e)``."""
    e = np.asarray(e, float) / np.linalg.norm(e)
    t = np.array([1.0, 0.0, 0.0]) if abs(e[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u1 = np.cross(t, e)
    u1 /= np.linalg.norm(u1)
    return u1, np.cross(e, u1)


class EngineMultibody(Component):
    """One actuator leg of the 3-D TVC: the 1-D EMA on a prismatic joint between the anchorage on
    the structure (``frame_a``) and the attachment on the engine (``frame_b``, the rod end).

    frame_a -- universal joint (``universal1``, ``universal2``: two revolutes perpendicular to the
    actuator, torque free, ``dependent``) -- ``prismatic`` (axis along the actuator, length ``s + L0``,
    the stroke ``s`` is a state; its ``axis``/``support`` flanges are driven by the 1-D EMA in the slot
    ``ema``) -- frame_b. The spherical joint at the engine attachment closes the loop through the
    gimbal; the architecture places it as a spherical :class:`~vlvl.multibody.CutJoint` between
    ``frame_b`` and the engine's attachment point.

    Ports
    -----
    frame_a : Frame
        Anchorage point on the structure (mount orientation).
    frame_b : Frame
        Rod end (kinematics of the leg; at the engine attachment point when the loop is closed).
    x_ref : RealInput (m)
        Stroke command, passed to the EMA.
    Parameters
    ----------
    r_rod : m (structural)
        Vector from the anchorage to the attachment at neutral (zero stroke), resolved in frame_a;
        its length is ``L0``.
    Variables
    ---------
    x : m
        Stroke of the leg (``prismatic.s``; distance anchorage-attachment minus ``L0``).
    f : N
        Force of the leg along the actuator on the engine, > 0 pushes the engine away (extension).
    """

    ema = Slot(StrokeActuatorContract, default=EmaIdealServo, description="1-D electro-mechanical actuator")
    frame_a = Port(Frame_a, "Anchorage on the structure")
    frame_b = Port(Frame_b, "Rod end (engine attachment)")
    x_ref = RealInput(unit="m", description="Stroke command")
    joints = Parameter("prismatic", structural=True,
                       description="'prismatic' (default): universal + Prismatic, closed by a spherical CutJoint in "
                                   "the architecture (3 constraints); 'rod': ActuatorRod (1 constraint)")
    r_rod = Parameter(None, unit="m", structural=True,
                      description="Anchorage -> attachment at neutral, resolved in frame_a")
    x = Variable(0.0, unit="m", description="Stroke (distance minus neutral length)")
    f = Variable(0.0, unit="N", description="Force along the actuator on the engine (> 0 pushes)")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.connect(self.x_ref, self.ema.x_ref)
        self._placed = False
        if self.r_rod is not None:
            self.place(self.r_rod)

    def place(self, r_rod):
        """Build the joints of the leg for the neutral rod vector ``r_rod`` (anchorage -> attachment,
        m, resolved in frame_a). Called by the architecture from its attachment geometry."""
        if self._placed:
            raise ParameterError(f"{self._path_or_class()}: the leg is already placed (r_rod={self.r_rod!r})")
        r = np.asarray(r_rod, float)
        L0 = float(np.linalg.norm(r)) if r.shape == (3,) else 0.0
        if r.shape != (3,) or not np.all(np.isfinite(r)) or L0 < 1e-6:
            raise ParameterError(f"{self._path_or_class()}: r_rod must be a non-zero 3-vector (m), got {r_rod!r}")
        self._param_values["r_rod"] = [float(v) for v in r]
        e = r / L0
        self.L0 = L0
        if self.joints == "rod":
            self.rod = ActuatorRod(L0=L0, n=list(e))
            self.connect(self.frame_a, self.rod.frame_a)
            self.connect(self.rod.frame_b, self.frame_b)
            self.connect(self.rod.axis, self.ema.flange_b)
            self.connect(self.rod.support, self.ema.support)
            self._placed = True
            return
        if self.joints != "prismatic":
            raise ParameterError(f"{self._path_or_class('joints')}: 'rod' or 'prismatic', got {self.joints!r}")
        u1, u2 = _perpendicular_axes(e)
        self.universal1 = Revolute(n=list(u1), dependent=True)
        self.universal2 = Revolute(n=list(u2), dependent=True)
        self.prismatic = Prismatic(n=list(e), s_offset=L0, useAxisFlange=True,
                                   s=Start(0.0, fixed=True), v=Start(0.0, fixed=True))
        self.connect(self.frame_a, self.universal1.frame_a)
        self.connect(self.universal1.frame_b, self.universal2.frame_a)
        self.connect(self.universal2.frame_b, self.prismatic.frame_a)
        self.connect(self.prismatic.frame_b, self.frame_b)
        self.connect(self.prismatic.axis, self.ema.flange_b)
        self.connect(self.prismatic.support, self.ema.support)
        self._placed = True

    def equations(self):
        if not self._placed:
            raise ParameterError(f"{self._path_or_class()}: the leg has no geometry: pass r_rod=... or use it "
                                 f"inside a TvcArchitecture (which places it)")
        joint = self.rod if self.joints == "rod" else self.prismatic
        self.eq(self.x, joint.s)
        self.eq(self.f, joint.f)
