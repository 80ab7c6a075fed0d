"""Contracts of the thrust vector control subsystem (paper §5) and the interface-family check.

A TVC system is made of two electro-mechanical actuators (EMA). Each EMA is the composition of

* a **mechanical power transmission** (MPT, a roller screw of lead ``p``), contract :class:`MptContract`;
* an **electric motor** (EM, a PMSM), contract :class:`MotorContract` and its two families
  :class:`MotorTorqueContract` (EM L1) and :class:`MotorPhaseContract` (EM L2, L3);
* a **power drive electronics** unit (PDE), contract :class:`PdeContract` and its two families
  :class:`PdeTorqueContract` (PDE L1, L2) and :class:`PdePhaseContract` (PDE L3, L4);
* the EMA controller (``vlvl.tvc.control``) and the structural compliance (``vlvl.tvc.compliance``).

Frames and signs of one EMA (1-D, along the actuator axis)
----------------------------------------------------------
* The actuator axis points from the anchorage (housing, ``support``) towards the engine attachment
  (rod end, ``flange_b``). The **stroke** is ``x = flange_b.s - support.s`` (m); ``x > 0`` is an
  extension from the neutral (mid-stroke) position, ``x = 0`` at ``phi = 0`` of the screw shaft.
* The rotor turns relative to the EMA housing, which is rotationally grounded inside the 1-D EMA
  (the stator reaction torque and the screw's reaction torque go to the housing; a positive motor
  torque extends the actuator). Rotor angle ``phi`` (rad) and speed ``w`` (rad/s) are measured
  relative to the housing.
* Translational forces follow MSL: ``f`` is the cut force acting on the component at the flange,
  positive along ``s``. The **actuator force** ``F`` reported by the load sensor is the force the
  actuator exerts on the engine attachment, positive when it pushes the engine along ``+x``
  (extension); the same force acts on the anchorage in the opposite direction.

Interface families (paper note 16)
----------------------------------
=========  ==================================  ===================================================
family     PDE levels                          motor levels and the link between them
=========  ==================================  ===================================================
torque     ``PdeL1``, ``PdeL2``                ``MotorL1``; PDE ``tau`` (RealOutput, N.m) ->
                                               motor ``tau_ref`` (RealInput)
phase      ``PdeL3``, ``PdeL4``                ``MotorL2``, ``MotorL3``; PDE ``plug_p``/``plug_n``
                                               -> motor ``plug_sp``/``plug_sn`` (3-phase Plugs),
                                               motor ``phi_m``/``w_m`` -> PDE ``phi_m``/``w_m``
=========  ==================================  ===================================================

Every variant declares the class attributes ``interface`` (``"torque"`` or ``"phase"``) and
``level`` (int). An assembly that joins a PDE and a motor calls :func:`check_family` (a mismatch is a
:class:`~vlvl.core.errors.SlotError` naming both variants and the levels that fit) and then
:func:`connect_pde_motor`.

Vehicle-level contract
----------------------
:class:`TvcContract` / :class:`NoTvc` (moved here from ``vlvl.vehicles.interfaces``, which
re-exports them): the TVC slot of :class:`~vlvl.vehicles.GenericVehicle`.
"""
from __future__ import annotations

import casadi as ca

from ..core import Bus, Component, Parameter, Port, RealInput, RealOutput
from ..core.errors import SlotError
from ..electrical.multiphase.interfaces import Plug
from ..mechanics.rotational.interfaces import Flange as RotFlange
from ..mechanics.translational.interfaces import Flange as TransFlange
from ..multibody.frames import Frame_a, Frame_b, propagate, set_kinematics, transmit_forces

TORQUE, PHASE = "torque", "phase"
INTERFACES = (TORQUE, PHASE)

#: Which variants belong to which interface family (used in the messages of :func:`check_family`).
FAMILIES = {
    TORQUE: {"pde": ("PdeL1", "PdeL2"), "motor": ("MotorL1",)},
    PHASE: {"pde": ("PdeL3", "PdeL4"), "motor": ("MotorL2", "MotorL3")},
}

#: Signals on the bus of one EMA (name -> (unit, description)); written by ``vlvl.tvc.assemblies``.
EMA_SIGNALS = {
    "x": ("m", "stroke, flange_b.s - support.s (nut/screw side, before the structural compliance)"),
    "x_load": ("m", "stroke at the engine attachment (after the structural compliance)"),
    "v": ("m/s", "stroke speed der(x)"),
    "x_ref": ("m", "stroke command"),
    "w_m": ("rad/s", "motor speed relative to the housing"),
    "tau_cmd": ("N.m", "torque demanded by the EMA controller (C*)"),
    "tau_em": ("N.m", "electromagnetic torque of the motor"),
    "i_q": ("A", "quadrature current of the motor (EM L1: tau_em/K_t)"),
    "F": ("N", "actuator force on the engine attachment (load sensor), > 0 pushes along +x"),
}


class MptContract(Component):
    """Contract of the mechanical power transmission (roller screw, paper §5.2).

    Ports
    -----
    flange_a : rotational Flange
        Screw shaft, driven by the motor rotor. ``phi`` (rad) relative to the housing.
    flange_b : translational Flange
        Nut / rod end, towards the engine attachment.
    support : translational Flange
        EMA housing, anchorage side; the reaction force of the transmission acts here.
    Parameters
    ----------
    p : m
        Lead of the roller screw (advance of the nut per screw revolution, > 0).
    Variables (every variant)
    -------------------------
    x : m
        Stroke ``flange_b.s - support.s`` (zero at ``flange_a.phi = 0`` for an unloaded screw).
    Signs
    -----
    A positive torque on ``flange_a`` (``flange_a.tau > 0`` into the component) extends the stroke.
    """

    partial = True
    flange_a = Port(RotFlange, "Screw shaft (driven by the motor rotor)")
    flange_b = Port(TransFlange, "Nut / rod end (towards the engine attachment)")
    support = Port(TransFlange, "EMA housing (anchorage side)")
    p = Parameter(0.01, unit="m", min=1e-12, description="Roller screw lead (advance per revolution)")
    interface = None
    level = None


class MotorContract(Component):
    """Contract of the electric motor (PMSM, paper §5.3).

    Ports
    -----
    flange : rotational Flange
        Rotor shaft. The rotor turns relative to the EMA housing; the stator reaction torque is
        taken by the housing (rotationally grounded inside the 1-D EMA).
    tau_em : RealOutput (N.m)
        Electromagnetic torque on the rotor (paper ``C_em``), positive along the rotor axis.
    i_q : RealOutput (A)
        Quadrature current of the stator (EM L2/L3: ``i_sq`` of Eq. 19; EM L1: ``tau_em/K_t``).
    Class attributes
    ----------------
    interface : {"torque", "phase"}
        Family of the PDE that can feed it. level : int, the EM level.
    """

    partial = True
    flange = Port(RotFlange, "Rotor shaft")
    tau_em = RealOutput(unit="N.m", description="Electromagnetic torque on the rotor")
    i_q = RealOutput(unit="A", description="Quadrature stator current")
    interface = None
    level = None


class MotorTorqueContract(MotorContract):
    """Motor of the torque family (EM L1): the PDE hands over a torque signal.

    Ports
    -----
    tau_ref : RealInput (N.m)
        Torque delivered by the PDE (its ``tau`` output).
    """

    partial = True
    interface = TORQUE
    tau_ref = RealInput(unit="N.m", description="Torque delivered by the PDE")


class MotorPhaseContract(MotorContract):
    """Motor of the phase family (EM L2, L3): a 3-phase stator fed by the PDE's inverter.

    Ports
    -----
    plug_sp, plug_sn : multiphase Plug (3 phases)
        Positive and negative stator plugs (currents into the machine at ``plug_sp``).
    phi_m : RealOutput (rad)
        Mechanical rotor angle relative to the housing (measured, for the Park transform).
    w_m : RealOutput (rad/s)
        Rotor speed relative to the housing (measured).
    """

    partial = True
    interface = PHASE
    plug_sp = Port(Plug, "Positive stator plug")
    plug_sn = Port(Plug, "Negative stator plug")
    phi_m = RealOutput(unit="rad", description="Mechanical rotor angle (measured)")
    w_m = RealOutput(unit="rad/s", description="Rotor speed (measured)")


class PdeContract(Component):
    """Contract of the power drive electronics (paper §5.4).

    Ports
    -----
    tau_ref : RealInput (N.m)
        ``C*``: torque demanded by the EMA controller.
    Class attributes
    ----------------
    interface : {"torque", "phase"}
        Family of the motor it can drive. level : int, the PDE level.
    """

    partial = True
    tau_ref = RealInput(unit="N.m", description="Torque demanded by the EMA controller (C*)")
    interface = None
    level = None


class PdeTorqueContract(PdeContract):
    """PDE of the torque family (PDE L1, L2).

    Ports
    -----
    tau : RealOutput (N.m)
        Torque handed to the motor's ``tau_ref``.
    """

    partial = True
    interface = TORQUE
    tau = RealOutput(unit="N.m", description="Torque delivered to the motor")


class PdePhaseContract(PdeContract):
    """PDE of the phase family (PDE L3, L4): field-oriented control of a 3-phase PMSM.

    The PMSM data (resistance, inductances, pole pairs, flux, hence ``K_t``) come from the same
    record-like data set as the motor it drives (``vlvl.electrical.machines.SM_PermanentMagnetData``
    or a TVC default derived from it), so that the FOC gains and ``K_t`` match the motor.

    Ports
    -----
    plug_p, plug_n : multiphase Plug (3 phases)
        Inverter outputs, connected to the motor's ``plug_sp`` / ``plug_sn``.
    phi_m : RealInput (rad)
        Mechanical rotor angle from the motor's sensor.
    w_m : RealInput (rad/s)
        Rotor speed from the motor's sensor.
    """

    partial = True
    interface = PHASE
    plug_p = Port(Plug, "Inverter output, positive plug")
    plug_n = Port(Plug, "Inverter output, negative plug")
    phi_m = RealInput(unit="rad", description="Mechanical rotor angle (from the motor)")
    w_m = RealInput(unit="rad/s", description="Rotor speed (from the motor)")


def _variant_name(obj) -> str:
    return obj.__name__ if isinstance(obj, type) else type(obj).__name__


def _level_text(family: str) -> str:
    f = FAMILIES[family]
    return f"{'/'.join(f['pde'])} with {'/'.join(f['motor'])}"


def check_family(pde, motor, where: str = "") -> str:
    """Check that a PDE and a motor belong to the same interface family; return the family.

    Parameters
    ----------
    pde, motor : Component or class
        A PDE variant (``interface`` class attribute) and a motor variant.
    where : str
        Path of the assembly joining them (for the message).

    Raises
    ------
    SlotError
        When the families differ or a variant declares no family; the message names both
        variants and says which levels fit together.
    """
    fp, fm = getattr(pde, "interface", None), getattr(motor, "interface", None)
    prefix = f"{where}: " if where else ""
    fits = "; ".join(f"{fam} interface: {_level_text(fam)}" for fam in INTERFACES)
    np_, nm = _variant_name(pde), _variant_name(motor)
    for name, fam, kind in ((np_, fp, "PDE"), (nm, fm, "motor")):
        if fam not in INTERFACES:
            raise SlotError(f"{prefix}{kind} {name} declares no interface family (interface = {fam!r}); "
                            f"expected one of {INTERFACES}")
    if fp != fm:
        raise SlotError(f"{prefix}PDE {np_} ({fp} interface) cannot drive motor {nm} ({fm} interface). "
                        f"Levels that fit: {fits}. With {nm} use "
                        f"{' or '.join(FAMILIES[fm]['pde'])}; with {np_} use {' or '.join(FAMILIES[fp]['motor'])}")
    return fp


def connect_pde_motor(owner: Component, pde, motor, motor_ports=None):
    """Check the family of a PDE and a motor, then connect them inside ``owner``; return the family.

    ``motor_ports`` is the component whose ports are connected on the motor side (default: the
    motor itself; e.g. an :class:`~vlvl.tvc.assemblies.EmaBody` or ``Ema`` that re-exports its
    motor's family ports under the same names). Torque family: ``pde.tau -> tau_ref``. Phase family:
    ``pde.plug_p -- plug_sp``, ``pde.plug_n -- plug_sn``, ``phi_m -> pde.phi_m``, ``w_m -> pde.w_m``.
    """
    fam = check_family(pde, motor, owner._path_or_class())
    m = motor if motor_ports is None else motor_ports
    if fam == TORQUE:
        owner.connect(pde.tau, m.tau_ref)
    else:
        owner.connect(pde.plug_p, m.plug_sp)
        owner.connect(pde.plug_n, m.plug_sn)
        owner.connect(m.phi_m, pde.phi_m)
        owner.connect(m.w_m, pde.w_m)
    return fam


class TvcContract(Component):
    """Contract of the thrust vector control system (paper §5).

    Ports
    -----
    frame_mount : Frame
        Structure frame at the engine gimbal point (parallel to F_S).
    frame_engine : Frame
        Engine frame: origin at the gimbal point, ``z`` along the engine axis towards the vehicle
        nose (thrust direction for an undeflected engine). The vehicle applies ``Thrust`` here,
        resolved in this frame.
    beta1, beta2 : RealInput (rad)
        Gimbal angle commands of the two actuators (about the engine frame's ``x`` and ``y`` axes).
    bus : Bus
        TVC signals (joined to ``bus.tvc`` of the vehicle).
    """

    partial = True
    frame_mount = Port(Frame_a, "Structure frame at the gimbal point")
    frame_engine = Port(Frame_b, "Engine frame (thrust acts here)")
    beta1 = RealInput(unit="rad", description="Gimbal angle command 1 (about x)")
    beta2 = RealInput(unit="rad", description="Gimbal angle command 2 (about y)")
    bus = Port(Bus, "TVC signals")


class NoTvc(TvcContract):
    """The none variant: the engine is rigidly fixed, ``frame_engine`` coincides with ``frame_mount``;
    ``beta1``/``beta2`` are ignored; no bus signals."""

    partial = False

    def equations(self):
        Z = ca.SX.zeros(3)
        I3 = ca.SX.eye(3)
        set_kinematics(self, self.frame_engine, propagate(self.frame_mount, Z, Z, Z, I3, Z, Z))
        transmit_forces(self, self.frame_mount, self.frame_engine, Z, I3)
