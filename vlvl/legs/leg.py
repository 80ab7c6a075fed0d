"""LegSimple: one deployable landing leg (paper §6, Figs. 22-23)."""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..blocks.logical import Latch, OnDelay
from ..core import BooleanOutput, Parameter, RealOutput, Start
from ..core.errors import ModelDefinitionError
from ..multibody import Body, FixedRotation, FixedTranslation, JointRRP, Revolute
from ..multibody.frames import vec
from .gas_spring import GasSpring
from .strut_damper import CompressionDamper
from .geometry import LegGeometry
from .hinge import DeploymentLock, PushOffSpring
from .interfaces import LEG_BOOLEAN_SIGNALS, LEG_SIGNALS, LegContract


def _inertia_vector(M):
    return ca.vertcat(M[0, 0], M[1, 1], M[2, 2], M[1, 0], M[2, 0], M[2, 1])


def _axis_inertia(It, Ia, axis):
    """Inertia tensor (numpy) of a slender body with transverse ``It`` and axial ``Ia`` about ``axis``."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    return It * (np.eye(3) - np.outer(a, a)) + Ia * np.outer(a, a)


def _body(m, r_CM, I):
    return Body(m=float(m), r_CM=[float(v) for v in r_CM], I_11=float(I[0, 0]), I_22=float(I[1, 1]),
                I_33=float(I[2, 2]), I_21=float(I[1, 0]), I_31=float(I[2, 0]), I_32=float(I[2, 1]))


class LegSimple(LegContract):
    """Deployable landing leg: telescopic primary strut with a pneumatic force, secondary strut, the
    closed loop solved by a :class:`~vlvl.multibody.JointRRP`, push-off spring and latches (paper
    Figs. 22-23). One degree of freedom, the deployment angle ``lambda`` at hinge A.

    Mechanism (leg frame L, see :mod:`vlvl.legs.interfaces` and :mod:`vlvl.legs.geometry`):

    * ``hinge`` (Revolute about ``-y_L`` at A): the **primary strut**'s outer tube (``outerTube``)
      turns by ``lambda``; its axis points along ``-z_L`` when stowed.
    * ``jointRRP`` closes the loop A - C - B analytically: revolute at B (``frame_a``, on the
      structure), the **secondary strut** (rod 1, body ``secondaryStrut`` on ``frame_ia``) to the
      revolute at C, and the prismatic joint along the primary strut between the outer tube
      (``frame_b``, at A) and the inner tube (``frame_ib``, at C, body ``lowerTube`` = inner tube and
      foot pad). Its prismatic coordinate is ``s = c - c0`` with ``c = |AC|``: the **stroke**.
    * ``gasSpring`` (:class:`GasSpring`) on the RRP's ``bearing``/``axis`` flanges: the pneumatic
      force ``F_p(stroke)`` extends the strut; through the loop it opens the leg. When stowed, A, C
      and B are aligned (dead centre): ``d(stroke)/d(lambda) = 0``, neither ``F_p`` nor the weight
      of the strut can start the deployment.
    * ``strutDamper`` (:class:`~vlvl.legs.strut_damper.CompressionDamper`) in parallel: the shock
      absorber, viscous in compression only (``d_strut``), so the deployment stroke is free and the
      touchdown stroke is damped.
    * ``pushOff`` (:class:`PushOffSpring`) at A: torque ``tau0 - c lambda`` while the command is
      latched and ``lambda < lambda_pushoff`` (1 deg).
    * ``lock`` (:class:`DeploymentLock`) at A: holds the stowed leg until the command arrives, then
      latches it at ``lambda_latch`` for good (``latched``).
    * The command ``deployCmd`` is latched (``cmdLatch``) and delayed by ``delay`` (``cmdDelay``):
      ``released`` rises ``delay`` after the first rising edge of ``deployCmd``.
    * ``deployed=True`` starts the leg at the latch angle with the latch engaged (a vehicle standing
      on its legs, or landing with them out): the command then changes nothing.
    * ``frame_ground``: at the foot on the strut axis, ``l_foot`` beyond C, oriented like the outer
      tube (``-z`` of this frame along the strut, towards the foot).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S.
    deployCmd : BooleanInput
        Deployment command (latched inside).
    frame_ground : Frame
        Foot frame for the ground contact; unconnected, the foot is free.
    bus : Bus
        ``lambda``, ``lambda_d``, ``stroke``, ``F_strut``, ``released``, ``latched``, ``r_foot``,
        ``r_foot_0``, ``f_foot``, ``m_leg``, ``r_CM_leg``, ``I_leg`` (same names as outputs).
    Parameters
    ----------
    geometry : LegGeometry (constructor argument)
        Hinge points, strut lengths, masses and the latch angle (structural; default values are the
        assumed CALLISTO-class leg of ``docs/legs.md``).
    azimuth : rad (structural)
        Angle of the leg plane about ``z_S`` from ``x_S``.
    delay : s
        Delay between the rising edge of ``deployCmd`` and the release of this leg.
    A_piston, p0, V0, n_gas, p_amb : m2, Pa, m3, 1, Pa
        Gas spring of the primary strut (:class:`GasSpring`).
    d_strut : N.s/m
        Compression damping of the primary strut (:class:`~vlvl.legs.strut_damper.CompressionDamper`).
    tau_pushoff, c_pushoff, lambda_pushoff : N.m, N.m/rad, rad
        Push-off spring (:class:`PushOffSpring`).
    c_lock, d_lock : N.m/rad, N.m.s/rad
        Hold and latch stiffness/damping (:class:`DeploymentLock`).
    deployed : bool (structural)
        Start at ``lambda_latch`` with the latch engaged (default False: stowed, ``lambda = 0``).
    Variables (outputs)
    -------------------
    lambda : rad
        Deployment angle. lambda_d : rad/s. stroke : m. F_strut : N (pneumatic force).
    released, latched : Boolean
    r_foot : m (3, F_S)
        Foot relative to the F_S origin. r_foot_0 : m (3, world). f_foot : N (3, F_S) load on the foot.
    m_leg : kg, r_CM_leg : m (3, F_S), I_leg : kg.m2 (6, about r_CM_leg, F_S)
        Mass properties of the moving leg.
    """

    partial = False
    azimuth = Parameter(0.0, unit="rad", structural=True, description="Azimuth of the leg plane about z_S")
    delay = Parameter(0.0, unit="s", min=0.0, description="Delay of the deployment command at this leg")
    A_piston = Parameter(1.2566e-3, unit="m2", min=0.0, description="Piston area of the primary strut")
    p0 = Parameter(1.7e6, unit="Pa", min=0.0, description="Stowed gas pressure (absolute)")
    V0 = Parameter(5.0e-4, unit="m3", min=0.0, description="Stowed gas volume")
    n_gas = Parameter(1.4, unit="1", min=1.0, description="Polytropic exponent of the gas")
    p_amb = Parameter(1.01325e5, unit="Pa", min=0.0, description="Ambient pressure")
    d_strut = Parameter(1.0e4, unit="N.s/m", min=0.0,
                        description="Shock-absorber damping of the primary strut in compression (assumed)")
    tau_pushoff = Parameter(200.0, unit="N.m", min=0.0, description="Push-off torque at lambda = 0")
    c_pushoff = Parameter(3000.0, unit="N.m/rad", min=0.0, description="Push-off spring stiffness")
    lambda_pushoff = Parameter(math.radians(1.0), unit="rad", min=0.0, description="End of the push-off window")
    c_lock = Parameter(5.0e6, unit="N.m/rad", min=0.0, description="Stiffness of the stowage hold and final latch")
    d_lock = Parameter(3.0e4, unit="N.m.s/rad", min=0.0, description="Damping of the stowage hold and final latch")
    deployed = Parameter(False, structural=True,
                         description="Start deployed and latched (a vehicle standing on, or landing with, its legs out)")

    def __init__(self, geometry: LegGeometry | None = None, **kw):
        g = geometry if geometry is not None else LegGeometry()
        if not isinstance(g, LegGeometry):
            raise ModelDefinitionError(f"LegSimple: geometry must be a LegGeometry, got {type(g).__name__}")
        super().__init__(**kw)
        g.validate(self._path_or_class("geometry"))
        self.geometry = g
        for name, (unit, shape) in LEG_SIGNALS.items():
            setattr(self, name, RealOutput(shape=shape, unit=unit, description=f"{name} of the leg"))
        self.released = BooleanOutput(description="Deployment command has reached the leg")
        self.latched = BooleanOutput(description="Final latch engaged")

        az = float(self.azimuth)
        self.mount = FixedRotation(n=[0.0, 0.0, 1.0], angle=math.degrees(az))
        self.mountA = FixedTranslation(r=[g.r_A[0], 0.0, g.r_A[1]])
        self.mountB = FixedTranslation(r=[g.r_B[0], 0.0, g.r_B[1]])
        deployed = bool(self.deployed)
        self.hinge = Revolute(n=[0.0, -1.0, 0.0], useAxisFlange=True,
                              phi=Start(g.lambda_latch if deployed else 0.0, fixed=True), w=Start(0.0, fixed=True))
        rod1 = g.rRod_secondary_stowed
        self.jointRRP = JointRRP(n_a=[0.0, -1.0, 0.0], n_b=[0.0, 0.0, -1.0], rRod1_ia=list(rod1),
                                 rRod2_ib=[0.0, 0.0, 0.0], s_offset=g.c0, positiveBranch=False)
        b = g.bodies()
        m, z, It, Ia = b["outer"]
        self.outerTube = _body(m, [0.0, 0.0, -z], _axis_inertia(It, Ia, [0, 0, 1]))
        m, z, It, Ia = b["lower"]
        self.lowerTube = _body(m, [0.0, 0.0, -z], _axis_inertia(It, Ia, [0, 0, 1]))
        m, z, It, Ia = b["secondary"]
        e = rod1 / np.linalg.norm(rod1)
        self.secondaryStrut = _body(m, z * e, _axis_inertia(It, Ia, e))
        self.footPoint = FixedTranslation(r=[0.0, 0.0, -g.l_foot])
        self.gasSpring = GasSpring(A=self.A_piston, p0=self.p0, V0=self.V0, n=self.n_gas, p_amb=self.p_amb)
        self.strutDamper = CompressionDamper(d=self.d_strut)
        self.pushOff = PushOffSpring(tau0=self.tau_pushoff, c=self.c_pushoff, phi_max=self.lambda_pushoff)
        # deployed: at the latch angle with the latch engaged from the start (it never opens)
        self.lock = DeploymentLock(phi_latch=g.lambda_latch, c=self.c_lock, d=self.d_lock,
                                   **({"locked": Start(True)} if deployed else {}))
        self.cmdLatch = Latch()
        self.cmdDelay = OnDelay(delayTime=self.delay)

        self.connect(self.frame_struct, self.mount.frame_a)
        self.connect(self.mount.frame_b, self.mountA.frame_a, self.mountB.frame_a)
        self.connect(self.mountA.frame_b, self.hinge.frame_a)
        self.connect(self.hinge.frame_b, self.outerTube.frame_a, self.jointRRP.frame_b)
        self.connect(self.mountB.frame_b, self.jointRRP.frame_a)
        self.connect(self.jointRRP.frame_ia, self.secondaryStrut.frame_a)
        self.connect(self.jointRRP.frame_ib, self.lowerTube.frame_a, self.footPoint.frame_a)
        self.connect(self.footPoint.frame_b, self.frame_ground)
        self.connect(self.jointRRP.bearing, self.gasSpring.flange_a, self.strutDamper.flange_a)
        self.connect(self.jointRRP.axis, self.gasSpring.flange_b, self.strutDamper.flange_b)
        self.connect(self.hinge.support, self.pushOff.flange_a, self.lock.flange_a)
        self.connect(self.hinge.axis, self.pushOff.flange_b, self.lock.flange_b)
        self.connect(self.deployCmd, self.cmdLatch.u)
        self.connect(self.cmdLatch.y, self.cmdDelay.u)
        self.connect(self.cmdDelay.y, self.pushOff.enable, self.lock.released, self.released)
        self.connect(self.lock.latched, self.latched)
        for name in list(LEG_SIGNALS) + list(LEG_BOOLEAN_SIGNALS):
            self.connect(getattr(self, name), getattr(self.bus, name))

    def leg_bodies(self):
        """The rigid bodies of the leg (outer tube, inner tube with foot, secondary strut)."""
        return [self.outerTube, self.lowerTube, self.secondaryStrut]

    def equations(self):
        fs, fg = self.frame_struct, self.frame_ground
        self.eq(getattr(self, "lambda"), self.hinge.phi)
        self.eq(self.lambda_d, self.hinge.w)
        self.eq(self.stroke, self.jointRRP.s)
        self.eq(self.F_strut, self.gasSpring.F_p)
        self.eq(self.r_foot_0, fg.r_0)
        self.eq(self.r_foot, fs.R @ (fg.r_0 - fs.r_0))
        self.eq(self.f_foot, fs.R @ (fg.R.T @ fg.f))
        # mass properties of the moving leg in F_S
        parts = []
        for body in self.leg_bodies():
            fa = body.frame_a
            R_sb = fs.R @ fa.R.T                                    # body frame -> F_S
            r_cm = fs.R @ (fa.r_0 - fs.r_0) + R_sb @ vec(body.r_CM)
            parts.append((body.m, r_cm, R_sb @ body.inertia() @ R_sb.T))
        m = sum((p[0] for p in parts[1:]), parts[0][0])
        r = sum((p[0] * p[1] for p in parts[1:]), parts[0][0] * parts[0][1]) / m
        E = ca.SX.eye(3)
        I = ca.SX.zeros(3, 3)
        for mk, rk, Ik in parts:
            d = rk - r
            I = I + Ik + mk * (ca.dot(d, d) * E - d @ d.T)
        self.eq(self.m_leg, m)
        self.eq(self.r_CM_leg, r)
        self.eq(self.I_leg, _inertia_vector(I))
