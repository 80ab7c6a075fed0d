"""EMA assemblies (paper §5.5): ``EmaBody`` (EM + MPT), ``Ema`` (EmaBody + controller), ``EngineBay``
(the two PDEs), ``EmaDrive`` (one complete actuator: Ema + its PDE), and the 1-D bench parts
``EngineLoad`` and ``EmaTestBench`` (one EMA on an engine load, no rocket, paper §8.2).

Signal flow of one actuator (Fig. 18)::

    x_ref -> controller --C*--> PDE --tau / 3-phase--> motor -> MPT -> compliance -> load sensor -> flange_b
                ^   ^   ^                                |       |                      |
                |   |   +---------- F (load sensor) -----|-------|----------------------+
                |   +-------------- w_m (rotor speed) ---+       |
                +------------------ x (stroke at the nut) -------+

Frames and signs: :mod:`vlvl.tvc.interfaces`. Assemblies do not redeclare variants: the motor, MPT
and PDE are chosen by the caller (``EmaDrive(motor=MotorL1(), mpt=MptBasic(), pde=PdeL2())``); a
PDE and a motor of different interface families are refused at construction
(:func:`~vlvl.tvc.interfaces.check_family`).
"""
from __future__ import annotations

from ..core import Binding, Bus, Component, Parameter, Port, RealInput, RealOutput, Slot
from ..core.component import _collect
from ..core.errors import ModelDefinitionError, SlotError
from ..electrical.multiphase.interfaces import Plug
from ..mechanics import rotational as rot
from ..mechanics.translational import Fixed, ForceSensor, RelPositionSensor, RelSpeedSensor
from ..mechanics.translational.interfaces import Flange as TransFlange
from ..mechanics.translational.transmissions import IdealGearR2T
from .compliance import StructuralCompliance
from .control import EmaController, ema_gains
from .interfaces import (PHASE, TORQUE, MotorContract, MptContract, PdeContract, check_family,
                         connect_pde_motor)
from .motor import MotorL1
from .mpt import MptFunctional, check_init
from .parameters import EmaBenchParameters
from .pde import PdeL1, PdeL2


def _require_kind(owner: Component, slot: str, contract: type):
    """A slot's variant must derive from its contract, not only match its ports (a motor has the
    ports of a PDE contract: ``tau_ref``)."""
    value = getattr(owner, slot)
    if not isinstance(value, contract):
        raise SlotError(f"{owner._path_or_class(slot)}: {type(value).__name__} is not a {contract.__name__} "
                        f"variant (derive it from vlvl.tvc.interfaces.{contract.__name__})")


def _family_ports(comp: Component, interface: str):
    """Declare on ``comp`` the motor-side family ports (the names of the motor contract)."""
    if interface == TORQUE:
        comp.tau_ref = RealInput(unit="N.m", description="Torque delivered by the PDE to the motor")
    elif interface == PHASE:
        comp.plug_sp = Port(Plug, "Positive stator plug of the motor")
        comp.plug_sn = Port(Plug, "Negative stator plug of the motor")
        comp.phi_m = RealOutput(unit="rad", description="Mechanical rotor angle (measured)")
    else:
        raise ModelDefinitionError(f"{comp._path_or_class()}: motor declares no interface family "
                                   f"(interface = {interface!r})")


def _connect_family_ports(comp: Component, inner, interface: str):
    if interface == TORQUE:
        comp.connect(comp.tau_ref, inner.tau_ref)
    else:
        comp.connect(comp.plug_sp, inner.plug_sp)
        comp.connect(comp.plug_sn, inner.plug_sn)
        comp.connect(inner.phi_m, comp.phi_m)


class EmaBody(Component):
    """Actuator core: electric motor and roller screw, the structural compliance and the sensors.

    ``motor.flange -- mpt.flange_a``; ``mpt.flange_b -- compliance -- loadSensor -- flange_b``;
    ``mpt.support -- support``. The rotor speed is measured on the motor shaft (torque family) or
    taken from the motor's sensor (phase family).

    Ports
    -----
    flange_b : translational Flange
        Rod end (engine attachment), after the structural compliance.
    support : translational Flange
        Housing (anchorage).
    tau_ref : RealInput (N.m), torque family only
        Torque from the PDE to the motor.
    plug_sp, plug_sn : Plug; phi_m : RealOutput (rad), phase family only
        The motor's stator plugs and rotor angle.
    x : RealOutput (m)
        Stroke at the nut, ``mpt.flange_b.s - support.s``.
    x_load : RealOutput (m)
        Stroke at the engine attachment, ``flange_b.s - support.s``.
    v : RealOutput (m/s)
        Stroke speed at the nut.
    w_m : RealOutput (rad/s)
        Rotor speed relative to the housing.
    F : RealOutput (N)
        Load-sensor force on the engine attachment (> 0 pushes along +x).
    tau_em : RealOutput (N.m); i_q : RealOutput (A)
        The motor's electromagnetic torque and quadrature current.
    bus : Bus
        ``x``, ``x_load``, ``v``, ``w_m``, ``F``, ``tau_em``, ``i_q``.
    Slots
    -----
    motor : MotorContract (default MotorL1); mpt : MptContract (default MptFunctional).
    Sub-components
    --------------
    compliance : StructuralCompliance (always present; pass ``compliance=StructuralCompliance(...)``).
    """

    motor = Slot(MotorContract, default=MotorL1, description="Electric motor")
    mpt = Slot(MptContract, default=MptFunctional, description="Mechanical power transmission")
    flange_b = Port(TransFlange, "Rod end (engine attachment)")
    support = Port(TransFlange, "Housing (anchorage)")
    x = RealOutput(unit="m", description="Stroke at the nut")
    x_load = RealOutput(unit="m", description="Stroke at the engine attachment")
    v = RealOutput(unit="m/s", description="Stroke speed at the nut")
    w_m = RealOutput(unit="rad/s", description="Rotor speed")
    F = RealOutput(unit="N", description="Actuator force on the engine attachment (> 0 along +x)")
    tau_em = RealOutput(unit="N.m", description="Electromagnetic torque of the motor")
    i_q = RealOutput(unit="A", description="Quadrature current of the motor")
    bus = Port(Bus, "EMA signals")

    def __init__(self, compliance=None, **kw):
        super().__init__(**kw)
        _require_kind(self, "motor", MotorContract)
        _require_kind(self, "mpt", MptContract)
        self.interface = self.motor.interface
        _family_ports(self, self.interface)
        self.compliance = compliance if compliance is not None else StructuralCompliance()
        if not isinstance(self.compliance, StructuralCompliance):
            raise ModelDefinitionError(f"{self._path_or_class('compliance')}: needs a StructuralCompliance, "
                                       f"got {type(self.compliance).__name__}")
        self.loadSensor = ForceSensor()
        self.strokeSensor = RelPositionSensor()
        self.loadStrokeSensor = RelPositionSensor()
        self.strokeSpeedSensor = RelSpeedSensor()
        m, t = self.motor, self.mpt
        self.connect(m.flange, t.flange_a)
        self.connect(t.support, self.support, self.strokeSensor.flange_a, self.loadStrokeSensor.flange_a,
                     self.strokeSpeedSensor.flange_a)
        self.connect(t.flange_b, self.compliance.flange_a, self.strokeSensor.flange_b, self.strokeSpeedSensor.flange_b)
        self.connect(self.compliance.flange_b, self.loadSensor.flange_a)
        self.connect(self.loadSensor.flange_b, self.flange_b, self.loadStrokeSensor.flange_b)
        _connect_family_ports(self, m, self.interface)
        if self.interface == TORQUE:
            self.speedSensor = rot.SpeedSensor()
            self.connect(m.flange, self.speedSensor.flange)
            self.connect(self.speedSensor.w, self.w_m)
        else:
            self.connect(m.w_m, self.w_m)
        self.connect(self.strokeSensor.s_rel, self.x)
        self.connect(self.loadStrokeSensor.s_rel, self.x_load)
        self.connect(self.strokeSpeedSensor.v_rel, self.v)
        self.connect(self.loadSensor.f, self.F)
        self.connect(m.tau_em, self.tau_em)
        self.connect(m.i_q, self.i_q)
        for name in ("x", "x_load", "v", "w_m", "F", "tau_em", "i_q"):
            self.connect(getattr(self, name), getattr(self.bus, name))


class Ema(Component):
    """One electro-mechanical actuator without its PDE: ``emaBody`` and the EMA ``controller``.

    The controller's ``C*`` leaves on ``tau_cmd`` towards the PDE (in an :class:`EngineBay` or an
    :class:`EmaDrive`); the motor-side family ports of the body are re-exported.

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command.
    tau_cmd : RealOutput (N.m)
        ``C*`` for the PDE.
    flange_b, support : translational Flange
        Rod end and housing.
    tau_ref (torque family) / plug_sp, plug_sn, phi_m, w_m (phase family)
        The motor side, to connect to the PDE (:func:`~vlvl.tvc.interfaces.connect_pde_motor`).
    bus : Bus
        The body's signals and ``x_ref``, ``tau_cmd``.
    Parameters
    ----------
    motor, mpt : variants for the body's slots. controller : EmaController (default: default gains).
    compliance : StructuralCompliance.
    """

    x_ref = RealInput(unit="m", description="Stroke command")
    tau_cmd = RealOutput(unit="N.m", description="Torque demanded from the PDE (C*)")
    flange_b = Port(TransFlange, "Rod end (engine attachment)")
    support = Port(TransFlange, "Housing (anchorage)")
    bus = Port(Bus, "EMA signals")

    def __init__(self, motor=None, mpt=None, controller=None, compliance=None, **kw):
        super().__init__(**kw)
        self.emaBody = EmaBody(motor=motor, mpt=mpt, compliance=compliance)
        self.controller = controller if controller is not None else EmaController()
        self.interface = self.emaBody.interface
        _family_ports(self, self.interface)
        b, c = self.emaBody, self.controller
        if self.interface == PHASE:
            self.w_m = RealOutput(unit="rad/s", description="Rotor speed (measured)")
            self.connect(b.w_m, self.w_m)
        _connect_family_ports(self, b, self.interface)
        self.connect(self.x_ref, c.x_ref, self.bus.x_ref)
        self.connect(b.x, c.x)
        self.connect(b.w_m, c.w_m)
        self.connect(b.F, c.F)
        self.connect(c.tau_ref, self.tau_cmd, self.bus.tau_cmd)
        self.connect(b.flange_b, self.flange_b)
        self.connect(b.support, self.support)
        self.connect(b.bus, self.bus)

    @property
    def motor(self):
        return self.emaBody.motor


class EngineBay(Component):
    """The two power drive electronics units of the TVC (paper §5.5), slots ``pde1`` and ``pde2``.

    ``tau_ref1 -> pde1.tau_ref``, ``tau_ref2 -> pde2.tau_ref``; the motor-side ports of each PDE
    (``tau`` or ``plug_p``/``plug_n``/``phi_m``/``w_m``) are connected by the architecture to its EMA
    with :func:`~vlvl.tvc.interfaces.connect_pde_motor`.

    Ports
    -----
    tau_ref1, tau_ref2 : RealInput (N.m)
        ``C*`` of EMA 1 and 2.
    Slots
    -----
    pde1, pde2 : PdeContract (default PdeL2).
    """

    pde1 = Slot(PdeContract, default=PdeL2, description="PDE of EMA 1")
    pde2 = Slot(PdeContract, default=PdeL2, description="PDE of EMA 2")
    tau_ref1 = RealInput(unit="N.m", description="C* of EMA 1")
    tau_ref2 = RealInput(unit="N.m", description="C* of EMA 2")

    def __init__(self, **kw):
        super().__init__(**kw)
        _require_kind(self, "pde1", PdeContract)
        _require_kind(self, "pde2", PdeContract)
        self.connect(self.tau_ref1, self.pde1.tau_ref)
        self.connect(self.tau_ref2, self.pde2.tau_ref)


class EmaDrive(Component):
    """One complete actuator: an :class:`Ema` (controller, motor, MPT, compliance) and its PDE.

    Construction checks that the PDE and the motor belong to the same interface family
    (``SlotError`` otherwise, naming both and the levels that fit).

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command.
    flange_b, support : translational Flange
        Rod end (engine attachment) and housing (anchorage).
    bus : Bus
        ``x_ref``, ``x``, ``x_load``, ``v``, ``w_m``, ``tau_cmd``, ``tau_em``, ``i_q``, ``F``
        (:data:`~vlvl.tvc.interfaces.EMA_SIGNALS`).
    Slots
    -----
    pde : PdeContract (default PdeL1). ``motor``, ``mpt``, ``controller``, ``compliance`` go to the Ema.
    """

    pde = Slot(PdeContract, default=PdeL1, description="Power drive electronics")
    x_ref = RealInput(unit="m", description="Stroke command")
    flange_b = Port(TransFlange, "Rod end (engine attachment)")
    support = Port(TransFlange, "Housing (anchorage)")
    bus = Port(Bus, "EMA signals")

    def __init__(self, motor=None, mpt=None, controller=None, compliance=None, **kw):
        super().__init__(**kw)
        _require_kind(self, "pde", PdeContract)
        self.ema = Ema(motor=motor, mpt=mpt, controller=controller, compliance=compliance)
        check_family(self.pde, self.ema.motor, self._path_or_class())
        self.connect(self.x_ref, self.ema.x_ref)
        self.connect(self.ema.tau_cmd, self.pde.tau_ref)
        connect_pde_motor(self, self.pde, self.ema.motor, motor_ports=self.ema)
        self.connect(self.ema.flange_b, self.flange_b)
        self.connect(self.ema.support, self.support)
        self.connect(self.ema.bus, self.bus)


class EngineLoad(Component):
    """1-D engine load of the bench: nozzle inertia about the pivot on the flex seal, driven through the lever arm.

    ``J der(w) = K_lever + flexSeal``: the actuator force ``F`` at ``flange`` gives the torque
    ``L F`` about the pivot; the flex seal is a rotational spring-damper ``K theta + D der(theta)``
    to the (fixed) structure. Kinematics ``s = L theta`` (linear lever, the small-angle form of the
    attachment geometry).

    Ports
    -----
    flange : translational Flange
        Engine attachment point of the actuator (``s = L theta``).
    Parameters
    ----------
    J : kg.m2
        Engine inertia about the pivot. K : N.m/rad flex-seal stiffness. D : N.m.s/rad damping.
    L : m
        Lever arm of the actuator about the pivot.
    initType : {"rest", "none"} (structural)
        ``rest`` (default): undeflected and at rest at start.
    Variables
    ---------
    engine.phi, engine.w : rad, rad/s
        Engine deflection and rate (``theta``).
    """

    flange = Port(TransFlange, "Engine attachment point")
    J = Parameter(1400.0, unit="kg.m2", min=0.0, description="Engine inertia about the pivot")
    K = Parameter(8.709e5, unit="N.m/rad", min=0.0, description="Flex-seal stiffness")
    D = Parameter(9.969e3, unit="N.m.s/rad", min=0.0, description="Flex-seal damping")
    L = Parameter(1.35, unit="m", min=1e-9, description="Lever arm of the actuator")
    initType = Parameter("rest", structural=True, description="'rest': theta = 0, w = 0 at start; 'none'")

    def equations(self):
        if check_init(self) == "rest":
            self.initial_eq(self.engine.phi, 0.0)
            self.initial_eq(self.engine.w, 0.0)

    def __init__(self, **kw):
        super().__init__(**kw)
        self.lever = IdealGearR2T(ratio=Binding(lambda: 1.0 / self.L))
        self.engine = rot.Inertia(J=self.J)
        self.flexSeal = rot.SpringDamper(c=self.K, d=self.D)
        self.structure = rot.Fixed()
        self.connect(self.flange, self.lever.flangeT)
        self.connect(self.lever.flangeR, self.engine.flange_a)
        self.connect(self.engine.flange_b, self.flexSeal.flange_b)
        self.connect(self.flexSeal.flange_a, self.structure.flange)


def bench_gains(data: EmaBenchParameters, J_m: float | None = None, omega_i: float | None = None):
    """Controller gains of the bench from its data (:func:`~vlvl.tvc.control.ema_gains`, Eq. 3)."""
    J_m = data.J_rotor + data.J_screw if J_m is None else J_m
    L2 = data.L_arm ** 2
    return ema_gains(data.zeta, data.omega_n, data.p, J_m, data.M_s,
                     data.omega_i if omega_i is None else omega_i, K_s=data.K_flexseal / L2, D_s=data.D_flexseal / L2)


class EmaTestBench(Component):
    """Single-EMA test bench (paper §8.2): one :class:`EmaDrive` between a fixed anchorage and an
    :class:`EngineLoad`, no rocket. Root model of the ``ema-step`` scenario.

    Every parameter comes from an :class:`~vlvl.tvc.parameters.EmaBenchParameters` (public Vega P80
    values and documented assumptions): the motor, MPT and PDE variants get the bench values of
    the parameters they declare, the controller gets :func:`bench_gains` for the rotating inertia
    of the chosen variants (rotor, plus the screw when the MPT models it).

    Ports
    -----
    x_ref : RealInput (m)
        Stroke command (``inputs={"x_ref": 0.01}`` is the 10 mm step at t = 0).
    bus : Bus
        The actuator's bus (:data:`~vlvl.tvc.interfaces.EMA_SIGNALS`).
    Parameters
    ----------
    motor, mpt, pde : variant classes or instances (defaults MotorL1, MptFunctional, PdeL1). A class
        is instantiated with the bench values of the parameters it declares.
    forceFeedback : bool
        Switch the force feedback on (band-pass centred ``w_f_ratio`` times above the structural mode).
    data : EmaBenchParameters
    """

    x_ref = RealInput(unit="m", description="Stroke command")
    bus = Port(Bus, "EMA signals")

    def __init__(self, motor=MotorL1, mpt=MptFunctional, pde=PdeL1, forceFeedback=False,
                 data: EmaBenchParameters | None = None, **kw):
        super().__init__(**kw)
        d = data if data is not None else EmaBenchParameters()
        self.data = d
        values = variant_values(d)
        motor, mpt, pde = (_build(v, values) for v in (motor, mpt, pde))
        J_m = rotating_inertia(d, mpt)
        gains = bench_gains(d, J_m=J_m)
        ff = {}
        if forceFeedback:
            ff = {"K_F": d.K_F, "w_f": d.w_f_ratio * structural_mode_frequency(d), "zeta_f": d.zeta_f}
        controller = EmaController(forceFeedback=bool(forceFeedback), **gains.as_params(), **ff)
        compliance = StructuralCompliance(c=d.c_struct, d=d.d_struct)
        self.drive = EmaDrive(motor=motor, mpt=mpt, pde=pde, controller=controller, compliance=compliance)
        self.engine = EngineLoad(J=d.J_engine, K=d.K_flexseal, D=d.D_flexseal, L=d.L_arm)
        self.anchorage = Fixed()
        self.connect(self.x_ref, self.drive.x_ref)
        self.connect(self.anchorage.flange, self.drive.support)
        self.connect(self.drive.flange_b, self.engine.flange)
        self.connect(self.drive.bus, self.bus)


def structural_mode_frequency(d: EmaBenchParameters) -> float:
    """Natural frequency (rad/s) of the structural mode: the reflected rotating mass and the engine
    mass against each other on the structural spring, ``sqrt(c (1/M_m + 1/M_s))``."""
    M_m = (d.J_rotor + d.J_screw) * (2 * 3.141592653589793 / d.p) ** 2
    return (d.c_struct * (1.0 / M_m + 1.0 / d.M_s)) ** 0.5


def variant_values(d: EmaBenchParameters) -> dict:
    """Values of the variant parameters (motor, MPT, PDE) from a parameter set, by parameter name:
    a variant class built with :func:`build_variant` gets those it declares."""
    return {"J": d.J_rotor, "K_t": d.K_t, "p": d.p, "J_screw": d.J_screw, "m_nut": d.m_nut,
            "F_p": d.F_p, "c_ns": d.c_ns, "d_ns": d.d_ns, "F_cl": d.F_cl, "F_st": d.F_st,
            "d_st": d.d_st, "v_ref": d.v_ref, "k_e": d.c_ns / 2, "d_e": d.d_ns, "x0": d.x0,
            "w_i": d.w_i, "xi_i": d.xi_i}


def rotating_inertia(d: EmaBenchParameters, mpt) -> float:
    """Rotating inertia on the motor shaft seen by the gain design (kg.m2): the rotor, plus the screw
    when the MPT variant models it (declares ``J_screw``)."""
    return d.J_rotor + (d.J_screw if "J_screw" in _collect(type(mpt), Parameter) else 0.0)


def build_variant(variant, values: dict):
    """Instantiate a variant class with the values of the parameters it declares (an instance is
    returned unchanged)."""
    return _build(variant, values)


def _build(variant, values: dict):
    """Instantiate a variant class with the bench values of the parameters it declares."""
    if isinstance(variant, Component):
        return variant
    declared = set(_collect(variant, Parameter))
    return variant(**{k: v for k, v in values.items() if k in declared})
