"""TVC architectures (paper §5.5, Figs. 20-21): the complete 3-D TVC + engine system that fills the
``tvc`` slot of :class:`~vlvl.vehicles.GenericVehicle`.

``TvcArchitecture`` implements :class:`~vlvl.tvc.interfaces.TvcContract` (``frame_mount``,
``frame_engine``, ``beta1``, ``beta2``, ``bus``). Contents:

* ``strokeCommand`` (:class:`StrokeCommand`): the gimbal commands become stroke commands through
  the exact inverse kinematics of the attachment geometry (``vlvl/tvc/geometry.py``);
* ``engine`` (slot, :class:`~vlvl.tvc.engine.EngineContract`, default
  :class:`~vlvl.tvc.engine.EngineV1` with ``dependentGimbal=True``): engine inertia on the gimbal,
  its frame ``frame_b`` is ``frame_engine``, where the vehicle applies the thrust;
* ``ema1``, ``ema2`` (slots, :class:`~vlvl.tvc.engine.EngineMultibody`): the actuator legs, each
  a 1-D EMA (its slot ``ema``) on a prismatic joint from its anchorage ``anchor<i>`` (a fixed
  translation from the gimbal point on the structure) to its attachment point ``attach<i>`` (a
  fixed translation from the gimbal point on the engine), closed by ``nozzleAttachment<i>``, a
  spherical :class:`~vlvl.multibody.CutJoint` (the paper's ``spherical_ema<i>NozzleAttachment``);
* the bus (``bus.tvc`` of the vehicle; recorded as ``tvc.<signal>`` under the vehicle):

  ===================  =======  ======================================================
  signal               unit     meaning
  ===================  =======  ======================================================
  ``beta1_cmd``,       rad      gimbal angle commands
  ``beta2_cmd``
  ``beta1``, ``beta2`` rad      actual gimbal angles (engine joint angles)
  ``x_ref1``, ``2``    m        stroke commands (exact inverse kinematics)
  ``x1``, ``x2``       m        actual strokes of the legs (rod end, prismatic joints)
  ``F1``, ``F2``       N        actuator forces on the engine (> 0 pushes, extends)
  ``loopResidual1``,   m (3)    position error ``r_b - r_a`` of the spherical cuts (world)
  ``loopResidual2``
  ===================  =======  ======================================================

  EMAs with a motor add ``i_q1``, ``i_q2`` (A) and ``tau_em1``, ``tau_em2`` (N.m).

Extra ports for the vehicle (not in the contract): ``engineMass``, ``engineCentreOfMass`` (from the
gimbal point, mount frame), ``engineInertia`` (about the engine CoM, mount frame), so that the
vehicle's mass bus counts the moving engine.

Variants: ``TvcSystemIdeal`` (ideal position-servo EMAs, :class:`~vlvl.tvc.engine.EmaIdealServo`);
``TvcSystemEma`` (complete EMAs, :class:`EmaStrokeActuator`: controller, PDE, motor, MPT and structural
compliance of the chosen levels on each leg) with its two named configurations ``TvcSystemV1`` (EM L1, MPT
functional, PDE L2, paper Fig. 21) and ``TvcSystemV2`` (EM L3, MPT advanced, PDE L4, the most detailed).

EMA data on the vehicle: the motor, screw, friction, compliance and PDE values are those of the
``ema-step`` bench (:class:`~vlvl.tvc.parameters.EmaBenchParameters`: the public Vega P80 EMA and its
documented assumptions; Callisto's own EMA is not public). The controller gains are designed
(:func:`~vlvl.tvc.control.ema_gains`, Eq. 3) for the load each leg actually drives: the engine's
inertia about the gimbal axis of that leg, ``J = I_ii + m |r_CM x e_i|^2``, and the flex-seal bending
stiffness and damping, reflected at the leg through its lever arm ``L_i = |dx_i/dbeta_i|`` at neutral
(:func:`leg_loads`); the imposed loop is the bench's (``zeta = 0.7``, ``omega_n = 40.3 rad/s``).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Component, Parameter, RealInput, RealOutput, Slot
from ..core.errors import ParameterError
from ..multibody import CutJoint, FixedTranslation
from .assemblies import EmaDrive, bench_gains, build_variant, rotating_inertia, variant_values
from .compliance import StructuralCompliance
from .control import EmaController
from .interfaces import TvcContract
from .engine import EmaIdealServo, EngineContract, EngineMultibody, EngineV1, StrokeActuatorContract
from .parameters import EmaBenchParameters
from .geometry import CALLISTO_ANCHOR1, CALLISTO_ANCHOR2, CALLISTO_ATTACH1, CALLISTO_ATTACH2, TvcGeometry


class StrokeCommand(Component):
    """Gimbal angle commands -> stroke commands, exact inverse kinematics of the attachment geometry
    (``x_i = |R_ME' B_i - A_i| - |B_i - A_i|``, :meth:`~vlvl.tvc.geometry.TvcGeometry.strokes`).

    Ports
    -----
    beta1, beta2 : RealInput (rad)
    x_ref1, x_ref2 : RealOutput (m)
    Parameters
    ----------
    anchor1, anchor2, attach1, attach2 : m (structural)
        Attachment geometry (:class:`~vlvl.tvc.geometry.TvcGeometry`).
    """

    beta1 = RealInput(unit="rad", description="Gimbal angle command about x")
    beta2 = RealInput(unit="rad", description="Gimbal angle command about y")
    x_ref1 = RealOutput(unit="m", description="Stroke command of actuator 1")
    x_ref2 = RealOutput(unit="m", description="Stroke command of actuator 2")
    anchor1 = Parameter(list(CALLISTO_ANCHOR1), unit="m", structural=True, description="Anchorage of actuator 1")
    anchor2 = Parameter(list(CALLISTO_ANCHOR2), unit="m", structural=True, description="Anchorage of actuator 2")
    attach1 = Parameter(list(CALLISTO_ATTACH1), unit="m", structural=True, description="Attachment of actuator 1")
    attach2 = Parameter(list(CALLISTO_ATTACH2), unit="m", structural=True, description="Attachment of actuator 2")
    twist = Parameter("tilt", structural=True, description="Engine orientation of the angles: 'tilt' or 'cardan'")

    def geometry(self) -> TvcGeometry:
        return TvcGeometry(anchor1=tuple(self.anchor1), anchor2=tuple(self.anchor2),
                           attach1=tuple(self.attach1), attach2=tuple(self.attach2), twist=str(self.twist))

    def equations(self):
        x1, x2 = self.geometry().strokes(self.beta1, self.beta2)
        self.eq(self.x_ref1, x1, "inverse kinematics, actuator 1")
        self.eq(self.x_ref2, x2, "inverse kinematics, actuator 2")


def _default_engine():
    return EngineV1(dependentGimbal=True)


class TvcArchitecture(TvcContract):
    """The 3-D TVC + engine architecture (paper Fig. 20); see the module docstring for contents,
    bus and frames. Complete with its defaults (ideal servo EMAs, :class:`EngineV1`).

    Slots
    -----
    engine : EngineContract
        Default ``EngineV1(dependentGimbal=True)``.
    ema1, ema2 : EngineMultibody
        Actuator legs (their ``ema`` slot holds the 1-D EMA); placed between the anchorage and the
        attachment points by the architecture.
    Parameters
    ----------
    anchor1, anchor2 : m (structural)
        Anchorage points on the structure, from the gimbal point, mount frame.
    attach1, attach2 : m (structural)
        Attachment points on the engine, from the gimbal point, engine frame.
    """

    partial = False
    engine = Slot(EngineContract, default=_default_engine, description="Engine on its gimbal")
    ema1 = Slot(EngineMultibody, default=EngineMultibody, description="Actuator leg 1 (beta1)")
    ema2 = Slot(EngineMultibody, default=EngineMultibody, description="Actuator leg 2 (beta2)")
    anchor1 = Parameter(list(CALLISTO_ANCHOR1), unit="m", structural=True, description="Anchorage of actuator 1 (mount frame)")
    anchor2 = Parameter(list(CALLISTO_ANCHOR2), unit="m", structural=True, description="Anchorage of actuator 2 (mount frame)")
    attach1 = Parameter(list(CALLISTO_ATTACH1), unit="m", structural=True, description="Attachment of actuator 1 (engine frame)")
    attach2 = Parameter(list(CALLISTO_ATTACH2), unit="m", structural=True, description="Attachment of actuator 2 (engine frame)")

    def __init__(self, **kw):
        super().__init__(**kw)
        g = self.geometry()          # validates the geometry (ParameterError naming the field)
        self.strokeCommand = StrokeCommand(anchor1=list(g.anchor1), anchor2=list(g.anchor2),
                                           attach1=list(g.attach1), attach2=list(g.attach2), twist=g.twist)
        self.connect(self.beta1, self.strokeCommand.beta1)
        self.connect(self.beta2, self.strokeCommand.beta2)
        self.connect(self.frame_mount, self.engine.frame_a)
        self.connect(self.engine.frame_b, self.frame_engine)
        for i, leg in ((1, self.ema1), (2, self.ema2)):
            A, B = g.anchor(i), g.attach(i)
            leg.place(list(B - A))
            anchor = FixedTranslation(r=list(A))
            attach = FixedTranslation(r=list(B))
            setattr(self, f"anchor{i}Mount", anchor)
            setattr(self, f"attach{i}Nozzle", attach)
            self.connect(self.frame_mount, anchor.frame_a)
            self.connect(anchor.frame_b, leg.frame_a)
            self.connect(self.engine.frame_b, attach.frame_a)
            if leg.joints == "rod":
                self.connect(leg.frame_b, attach.frame_b)
            else:
                cut = CutJoint(orientation=False)
                setattr(self, f"nozzleAttachment{i}", cut)
                self.connect(leg.frame_b, cut.frame_a)
                self.connect(cut.frame_b, attach.frame_b)
            self.connect(getattr(self.strokeCommand, f"x_ref{i}"), leg.x_ref)
        # bus and vehicle outputs
        sig = {
            "beta1_cmd": ("rad", "Gimbal angle command about x"), "beta2_cmd": ("rad", "Gimbal angle command about y"),
            "beta1_act": ("rad", "Actual gimbal angle about x"), "beta2_act": ("rad", "Actual gimbal angle about y"),
            "x_ref1": ("m", "Stroke command 1"), "x_ref2": ("m", "Stroke command 2"),
            "x1": ("m", "Actual stroke 1"), "x2": ("m", "Actual stroke 2"),
            "F1": ("N", "Actuator force 1 on the engine"), "F2": ("N", "Actuator force 2 on the engine"),
        }
        for i in (1, 2):
            out = RealOutput(shape=(3,), unit="m", description=f"Position error r_b - r_a of the spherical cut {i} (world)")
            setattr(self, f"loopResidual{i}", out)
            self.connect(getattr(self, f"loopResidual{i}"), getattr(self.bus, f"loopResidual{i}"))
        for name, (unit, desc) in sig.items():
            setattr(self, name, RealOutput(unit=unit, description=desc))
            bus_name = {"beta1_act": "beta1", "beta2_act": "beta2"}.get(name, name)
            self.connect(getattr(self, name), getattr(self.bus, bus_name))
        for i, leg in ((1, self.ema1), (2, self.ema2)):
            ports = leg.ema.ports()
            for name, unit, desc in (("i_q", "A", "Quadrature current"), ("tau_em", "N.m", "Motor torque")):
                if name in ports:
                    setattr(self, f"{name}{i}", RealOutput(unit=unit, description=f"{desc} of EMA {i}"))
                    out = getattr(self, f"{name}{i}")
                    self.connect(getattr(leg.ema, name), out)
                    self.connect(out, getattr(self.bus, f"{name}{i}"))
        self.engineMass = RealOutput(unit="kg", description="Engine mass")
        self.engineCentreOfMass = RealOutput(shape=(3,), unit="m",
                                             description="Engine CoM from the gimbal point, mount frame")
        self.engineInertia = RealOutput(shape=(6,), unit="kg.m2", description="Engine inertia about its CoM, mount frame")
        self.connect(self.engine.mass, self.engineMass)
        self.connect(self.engine.centreOfMass, self.engineCentreOfMass)
        self.connect(self.engine.inertia, self.engineInertia)

    def engine_mass_properties(self):
        """``(m, r_CM, I)`` of the engine at neutral (kg; m from the gimbal point, mount frame;
        3x3 kg.m2 about the engine CoM, mount frame), from the engine's parameter values. The vehicle
        uses it to take the engine out of its dry body (the engine moves on the gimbal here)."""
        e = self.engine
        m = float(e.parameter_value("m"))
        r = np.asarray(e.parameter_value("r_CM"), float)
        I = np.diag([float(e.parameter_value(k)) for k in ("I_11", "I_22", "I_33")])
        return m, r, I

    def geometry(self) -> TvcGeometry:
        """The attachment geometry as a :class:`~vlvl.tvc.geometry.TvcGeometry` (twist "tilt" for a
        spherical engine gimbal, "cardan" for a universal one: ``engine.roll``)."""
        roll = True
        if "roll" in getattr(self.engine, "_param_values", {}):
            roll = bool(self.engine.parameter_value("roll"))
        return TvcGeometry(anchor1=tuple(self.anchor1), anchor2=tuple(self.anchor2),
                           attach1=tuple(self.attach1), attach2=tuple(self.attach2),
                           twist="tilt" if roll else "cardan")

    def equations(self):
        self.eq(self.beta1_cmd, self.beta1)
        self.eq(self.beta2_cmd, self.beta2)
        self.eq(self.beta1_act, self.engine.beta1)
        self.eq(self.beta2_act, self.engine.beta2)
        self.eq(self.x_ref1, self.strokeCommand.x_ref1)
        self.eq(self.x_ref2, self.strokeCommand.x_ref2)
        self.eq(self.x1, self.ema1.x)
        self.eq(self.x2, self.ema2.x)
        self.eq(self.F1, self.ema1.f)
        self.eq(self.F2, self.ema2.f)
        for i, leg in ((1, self.ema1), (2, self.ema2)):
            if leg.joints == "rod":
                rod = leg.rod
                d = rod.frame_b.r_0 - rod.frame_a.r_0
                d = rod.residual * d / (rod.L0 + rod.s)        # along the rod
            else:
                cut = getattr(self, f"nozzleAttachment{i}")
                d = cut.frame_b.r_0 - cut.frame_a.r_0
            self.eq(getattr(self, f"loopResidual{i}"), d)


class TvcSystemIdeal(TvcArchitecture):
    """TVC architecture with ideal position-servo EMAs (:class:`~vlvl.tvc.engine.EmaIdealServo`) and
    :class:`~vlvl.tvc.engine.EngineV1`: the reference for the gimbal/structure dynamics without the
    EMA's electric and transmission levels."""

    def __init__(self, **kw):
        kw.setdefault("ema1", lambda: EngineMultibody(ema=EmaIdealServo))
        kw.setdefault("ema2", lambda: EngineMultibody(ema=EmaIdealServo))
        super().__init__(**kw)


class EmaStrokeActuator(StrokeActuatorContract):
    """A complete electro-mechanical actuator as the 1-D EMA of a TVC leg: an
    :class:`~vlvl.tvc.assemblies.EmaDrive` (controller of Fig. 18, PDE, motor, MPT, structural
    compliance, load sensor) between the leg's housing (``support``) and rod end (``flange_b``).

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command (from the architecture's inverse kinematics).
    flange_b, support : translational Flange
        Rod end (engine attachment) and housing (anchorage).
    tau_em : RealOutput (N.m); i_q : RealOutput (A)
        The motor's electromagnetic torque and quadrature current (the architecture puts them on its
        bus as ``tau_em<i>``, ``i_q<i>``).
    bus : Bus
        The drive's signals (:data:`~vlvl.tvc.interfaces.EMA_SIGNALS`).
    Parameters (constructor keywords)
    ---------------------------------
    motor, mpt, pde : variant classes or instances
        Default ``MotorL1``, ``MptFunctional``, ``PdeL2`` (the levels of ``TvcSystemV1``). A class is
        built with the values of ``data`` for the parameters it declares; a motor and a PDE of
        different interface families are refused (``SlotError`` naming both).
    data : EmaBenchParameters
        EMA data (default: the bench's).
    M_s, K_s, D_s : float
        Load driven by the actuator, reflected at its axis (kg, N/m, N.s/m), for the gain design
        (:func:`~vlvl.tvc.control.ema_gains`). Default: the bench's engine (``data``).
    forceFeedback : bool
        Use the force feedback path of the controller.
    """

    partial = False

    def __init__(self, motor=None, mpt=None, pde=None, data: EmaBenchParameters | None = None,
                 M_s: float | None = None, K_s: float | None = None, D_s: float | None = None,
                 forceFeedback: bool = False, **kw):
        super().__init__(**kw)
        from .motor import MotorL1
        from .mpt import MptFunctional
        from .pde import PdeL2
        d = data if data is not None else EmaBenchParameters()
        L2 = d.L_arm ** 2
        M_s = d.M_s if M_s is None else float(M_s)
        K_s = d.K_flexseal / L2 if K_s is None else float(K_s)
        D_s = d.D_flexseal / L2 if D_s is None else float(D_s)
        for name, val in (("M_s", M_s), ("K_s", K_s), ("D_s", D_s)):
            if not (np.isfinite(val) and val >= 0.0) or (name == "M_s" and val <= 0.0):
                raise ParameterError(f"{self._path_or_class(name)}: the reflected load must be finite and "
                                     f"{'> 0' if name == 'M_s' else '>= 0'}, got {val!r}")
        values = variant_values(d)
        motor, mpt, pde = (build_variant(v, values) for v in (motor or MotorL1, mpt or MptFunctional,
                                                              pde or PdeL2))
        from .control import ema_gains
        gains = ema_gains(d.zeta, d.omega_n, d.p, rotating_inertia(d, mpt), M_s, d.omega_i, K_s=K_s, D_s=D_s)
        self.gains = gains
        ff = {}
        if forceFeedback:
            M_m = rotating_inertia(d, mpt) * (2 * np.pi / d.p) ** 2
            w_mode = float(np.sqrt(d.c_struct * (1.0 / M_m + 1.0 / M_s)))
            ff = {"K_F": d.K_F, "w_f": d.w_f_ratio * w_mode, "zeta_f": d.zeta_f}
        controller = EmaController(forceFeedback=bool(forceFeedback), **gains.as_params(), **ff)
        compliance = StructuralCompliance(c=d.c_struct, d=d.d_struct)
        self.drive = EmaDrive(motor=motor, mpt=mpt, pde=pde, controller=controller, compliance=compliance)
        self.tau_em = RealOutput(unit="N.m", description="Electromagnetic torque of the motor")
        self.i_q = RealOutput(unit="A", description="Quadrature current of the motor")
        self.connect(self.x_ref, self.drive.x_ref)
        self.connect(self.drive.flange_b, self.flange_b)
        self.connect(self.drive.support, self.support)
        self.connect(self.drive.bus, self.bus)
        body = self.drive.ema.emaBody
        self.connect(body.tau_em, self.tau_em)
        self.connect(body.i_q, self.i_q)


def leg_loads(geometry: TvcGeometry, m: float, r_CM, I_diag, K_bend: float, D_bend: float):
    """Load of each TVC leg reflected at its actuator axis, for the EMA gain design.

    Leg ``i`` drives the gimbal angle ``beta_i`` (about ``x`` for leg 1, ``y`` for leg 2) through the
    lever arm ``L_i = |dx_i/dbeta_i|`` at neutral (:meth:`TvcGeometry.lever_arms`). The engine's
    inertia about that gimbal axis is ``J_i = I_ii + m |r_CM x e_i|^2`` (parallel axes), the flex seal
    gives ``K_bend`` and ``D_bend``; reflected: ``M_s = J_i / L_i^2``, ``K_s = K_bend / L_i^2``,
    ``D_s = D_bend / L_i^2``.

    Parameters
    ----------
    geometry : TvcGeometry
    m : kg
        Engine mass. r_CM : m (3), its CoM from the gimbal point (engine frame).
    I_diag : kg.m2 (3)
        ``I_11, I_22, I_33`` about the engine CoM.
    K_bend, D_bend : N.m/rad, N.m.s/rad
        Flex-seal bending stiffness and damping.

    Returns
    -------
    list of dict
        ``[{"M_s", "K_s", "D_s", "L", "J"}, ...]`` for legs 1 and 2.
    """
    r = np.asarray(r_CM, float)
    arms = geometry.lever_arms()
    out = []
    for i, e in ((0, np.array([1.0, 0.0, 0.0])), (1, np.array([0.0, 1.0, 0.0]))):
        L = float(arms[i])
        if not L > 1e-9:
            raise ParameterError(f"leg_loads: leg {i + 1} has no lever arm on beta{i + 1} (|dx/dbeta| = {L} m): "
                                 f"check the attachment geometry")
        J = float(I_diag[i]) + m * float(np.dot(np.cross(r, e), np.cross(r, e)))
        out.append({"M_s": J / L ** 2, "K_s": K_bend / L ** 2, "D_s": D_bend / L ** 2, "L": L, "J": J})
    return out


def _engine_values(engine):
    """``m, r_CM, (I_11, I_22, I_33), K_bend, D_bend`` of an engine instance, or of EngineV1's defaults."""
    if engine is None or isinstance(engine, type) or not isinstance(engine, Component):
        cls = engine if isinstance(engine, type) else EngineV1
        get = lambda k: getattr(cls, k).default  # noqa: E731
    else:
        get = engine.parameter_value
    try:
        return (float(get("m")), [float(v) for v in get("r_CM")],
                [float(get(k)) for k in ("I_11", "I_22", "I_33")], float(get("K_bend")), float(get("D_bend")))
    except (AttributeError, KeyError) as exc:
        raise ParameterError(f"TvcSystemEma: the engine {type(engine).__name__} does not declare the mass, inertia "
                             f"and flex-seal parameters of EngineV1 needed by the EMA gain design ({exc})") from exc


class TvcSystemEma(TvcArchitecture):
    """TVC architecture whose legs carry complete EMAs (:class:`EmaStrokeActuator`) of the chosen levels.

    Parameters (constructor keywords)
    ---------------------------------
    motor, mpt, pde : variant classes
        Levels of both EMAs (defaults: those of :class:`TvcSystemV1`).
    data : EmaBenchParameters
        EMA data (default: the ``ema-step`` bench's, see the module docstring).
    forceFeedback : bool
        Force feedback in both EMA controllers.
    The other keywords are :class:`TvcArchitecture`'s (``engine``, anchor and attachment points).
    The controller gains of each leg are designed for its load (:func:`leg_loads`).
    """

    MOTOR = "MotorL1"
    MPT = "MptFunctional"
    PDE = "PdeL2"

    def __init__(self, motor=None, mpt=None, pde=None, data: EmaBenchParameters | None = None,
                 forceFeedback: bool = False, **kw):
        import vlvl.tvc as tvc
        motor = motor or getattr(tvc, self.MOTOR)
        mpt = mpt or getattr(tvc, self.MPT)
        pde = pde or getattr(tvc, self.PDE)
        geo = TvcGeometry(anchor1=tuple(kw.get("anchor1", CALLISTO_ANCHOR1)),
                          anchor2=tuple(kw.get("anchor2", CALLISTO_ANCHOR2)),
                          attach1=tuple(kw.get("attach1", CALLISTO_ATTACH1)),
                          attach2=tuple(kw.get("attach2", CALLISTO_ATTACH2)))
        m, r, I, K, D = _engine_values(kw.get("engine"))
        loads = leg_loads(geo, m, r, I, K, D)
        for i, load in ((1, loads[0]), (2, loads[1])):
            lk = {k: load[k] for k in ("M_s", "K_s", "D_s")}
            kw.setdefault(f"ema{i}", lambda lk=lk: EngineMultibody(
                ema=EmaStrokeActuator(motor=motor, mpt=mpt, pde=pde, data=data, forceFeedback=forceFeedback, **lk)))
        super().__init__(**kw)
        self.leg_loads = loads


class TvcSystemV1(TvcSystemEma):
    """``TvcSystemV1`` of the paper (Fig. 21): EM L1 (:class:`~vlvl.tvc.motor.MotorL1`), MPT functional
    (:class:`~vlvl.tvc.mpt.MptFunctional`, Eq. 5), PDE L2 (:class:`~vlvl.tvc.pde.PdeL2`, Eq. 24) on
    both legs, :class:`~vlvl.tvc.engine.EngineV1`. See :class:`TvcSystemEma` for the keywords."""

    MOTOR, MPT, PDE = "MotorL1", "MptFunctional", "PdeL2"


class TvcSystemV2(TvcSystemEma):
    """``TvcSystemV2``, the most detailed TVC: EM L3 (:class:`~vlvl.tvc.motor_pmsm.MotorL3`), MPT advanced
    (:class:`~vlvl.tvc.mpt.MptAdvanced`: Stribeck friction, backlash with preload), PDE L4
    (:class:`~vlvl.tvc.pde_foc.PdeL4`: FOC, PWM, 3-phase two-level inverter; switching events at the
    PWM frequency, so a flight with it is slow). See :class:`TvcSystemEma` for the keywords."""

    MOTOR, MPT, PDE = "MotorL3", "MptAdvanced", "PdeL4"
