"""Contracts of the tank subsystem (paper §4): ``TankContract``, ``TanksAssemblyContract``, ``NoTanks``.

A vehicle (``vlvl.vehicles.GenericVehicle``) declares ``tanks = vl.Slot(TanksAssemblyContract,
default=NoTanks)`` and plugs in :class:`~vlvl.tanks.assembly.TanksAssembly` (K tanks with up to
three pendulum slosh modes each) or :class:`NoTanks`.

Contract of a tanks assembly
----------------------------
Ports (declared on the contract, checked by the slot):

``frame_a`` : multibody ``Frame``
    Frame of the vehicle structure the assembly is mounted on. Every tank is positioned by its own
    parameter ``r_tank`` (m, vector from ``frame_a`` to the tank bottom frame, resolved in
    ``frame_a``); the tank frames are parallel to ``frame_a``. The liquid (rigid part and pendula)
    loads the structure only through ``frame_a`` (weight, inertia and slosh forces).
``suppressSloshing`` : BooleanInput
    While true every pendulum is driven back to its neutral position and held there (paper §4.2,
    §8.1); released when it clears. Must be connected (a constant ``false`` is fine).
``bus`` : ``vl.Bus``
    Outputs, see below.

Mass-flow input (instance level, because its size depends on the structural ``nTanks``; the slot
check does not see it, the vehicle connects it when ``nTanks >= 1``):

``mdot`` : RealInput, kg/s, shape ``(nTanks,)``
    Propellant mass flow leaving each tank (positive when draining), for ``massFlow="input"``
    (the default of ``TanksAssembly``).
``thrust`` : RealInput, N (scalar)
    Engine thrust, for ``massFlow="thrust"``: the total flow ``|thrust| / (Isp g0)`` is split between
    oxidizer and fuel tanks by the mixture ratio. Only one of ``mdot``/``thrust`` exists.

Structural parameter: ``nTanks`` (``0`` for :class:`NoTanks`).

Bus signals written by every variant (``NoTanks`` writes zeros):

=================  ========  ===========================================================
``m_liq_total``    kg        total liquid mass of all tanks
``r_CM_liq``       m (3)     centre of mass of all liquid (rigid parts and pendulum masses at their
                             current positions) relative to ``frame_a``, resolved in ``frame_a``
                             (zero vector when there is no liquid)
``f_liq``          N (3)     total force of the liquid on the structure at ``frame_a``, resolved in
                             ``frame_a`` (weight + inertia + slosh)
``t_liq``          N.m (3)   total torque of the liquid on the structure about ``frame_a``'s origin
``f_slosh``        N (3)     part of ``f_liq`` transmitted through the pendulum hinges
``t_slosh``        N.m (3)   part of ``t_liq`` transmitted through the pendulum hinges (about
                             ``frame_a``'s origin, resolved in ``frame_a``)
=================  ========  ===========================================================

Per-tank bus signals (only when ``nTanks >= 1``), row ``k`` is ``tank[k+1]``:

=====================  ==================  =================================================
``m_liq``              kg (nTanks)         liquid mass
``fill``               m (nTanks)          fill height above the tank bottom
``fillFraction``       1 (nTanks)          ``m_liq`` over the largest tabulated liquid mass
``I_liq``              kg.m2 (nTanks, 6)   inertia of the tank's liquid (rigid part and pendulum masses)
                                           about its own centre of mass, resolved in ``frame_a``,
                                           ``{I_11, I_22, I_33, I_21, I_31, I_32}``
``theta1..theta3``     rad (nTanks, 2)     pendulum angles of mode i about the tank's two lateral
                                           axes (universal joint angles ``phi_a``, ``phi_b``; for
                                           the default tank axis ``n_axis = z``: about x and y of
                                           ``frame_a``); zero for a mode a tank does not have
``theta1_norm..3``     1 (nTanks, 2)       the same angles divided by the validity limit
                                           ``theta_max`` of the tank
=====================  ==================  =================================================

Contract of one tank
--------------------
``TankContract``: ports ``frame_a`` (structure frame), ``mdot`` (RealInput, kg/s, scalar),
``suppressSloshing`` (BooleanInput), ``bus``; parameters ``r_tank`` (m, 3) and ``nSloshModes``
(structural, 0..3). Its bus carries the single-tank versions of the signals above: ``m_liq``,
``fill``, ``fillFraction``, ``theta1..3`` and ``theta1_norm..3`` (shape 2 each), ``r_CM_liq``
(relative to the tank's ``frame_a``), ``I_liq`` (6), ``f_liq``, ``t_liq``, ``f_slosh``, ``t_slosh``.

Mass properties
---------------
Every tanks variant reports its liquid to the vehicle's ``bus.mass`` with ``mass_parts()`` (the
protocol of :mod:`vlvl.buses.mass_properties`): :class:`~vlvl.tanks.TanksAssembly` one part per tank
(``m_liq``, ``r_CM_liq``, ``I_liq`` of ``tank[k]``), :class:`NoTanks` none.
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanInput, Bus, Component, Parameter, Port, RealInput, RealOutput
from ..multibody.frames import Frame_a

#: Bus signals every tanks assembly writes (name -> (unit, shape)).
ASSEMBLY_TOTAL_SIGNALS = {"m_liq_total": ("kg", ()), "r_CM_liq": ("m", (3,)), "f_liq": ("N", (3,)),
                          "t_liq": ("N.m", (3,)), "f_slosh": ("N", (3,)), "t_slosh": ("N.m", (3,))}
#: Per-tank bus signals of an assembly with nTanks >= 1 (name -> unit; shape (nTanks,) or (nTanks, 2)).
ASSEMBLY_TANK_SIGNALS = {"m_liq": "kg", "fill": "m", "fillFraction": "1", "I_liq": "kg.m2",
                         **{f"theta{i}": "rad" for i in (1, 2, 3)},
                         **{f"theta{i}_norm": "1" for i in (1, 2, 3)}}
#: Descriptions of the assembly's bus signals (frames: the assembly's frame_a, F_S on a vehicle).
SIGNAL_DESCRIPTIONS = {
    "m_liq_total": "Total liquid mass of all tanks",
    "r_CM_liq": "Centre of mass of all liquid relative to frame_a, in frame_a",
    "f_liq": "Total force of the liquid on the structure at frame_a, in frame_a",
    "t_liq": "Total torque of the liquid on the structure about frame_a's origin, in frame_a",
    "f_slosh": "Part of f_liq transmitted through the pendulum hinges",
    "t_slosh": "Part of t_liq transmitted through the pendulum hinges",
    "m_liq": "Liquid mass per tank",
    "fill": "Fill height above the tank bottom, per tank",
    "fillFraction": "Liquid mass over the largest tabulated mass, per tank",
    "I_liq": "Liquid inertia about its own CoM per tank, in frame_a (I_11, I_22, I_33, I_21, I_31, I_32)",
    **{f"theta{i}": f"Mode-{i} pendulum angles about the tank's lateral axes e1, e2 (x, y for n = z), per tank"
       for i in (1, 2, 3)},
    **{f"theta{i}_norm": f"Mode-{i} pendulum angles over theta_max, per tank" for i in (1, 2, 3)},
}
#: Bus signals of one tank (name -> unit).
TANK_SIGNALS = {"m_liq": "kg", "fill": "m", "fillFraction": "1", "r_CM_liq": "m", "I_liq": "kg.m2", "f_liq": "N",
                "t_liq": "N.m", "f_slosh": "N", "t_slosh": "N.m",
                **{f"theta{i}": "rad" for i in (1, 2, 3)}, **{f"theta{i}_norm": "1" for i in (1, 2, 3)}}


class TankContract(Component):
    """Contract of one propellant tank (paper Fig. 13-14).

    Ports
    -----
    frame_a : Frame
        Structure frame the tank is mounted on; the tank bottom is at ``r_tank``.
    mdot : RealInput (kg/s)
        Propellant mass flow leaving the tank (positive when draining).
    suppressSloshing : BooleanInput
        Drive the pendula back to neutral and hold them there while true.
    bus : Bus
        ``m_liq``, ``fill``, ``fillFraction``, ``theta1..3``, ``theta1_norm..3``, ``r_CM_liq``,
        ``f_liq``, ``t_liq``, ``f_slosh``, ``t_slosh`` (see the module docstring).
    Parameters
    ----------
    r_tank : m
        Vector from frame_a to the tank bottom frame, resolved in frame_a.
    nSloshModes : int (structural)
        Number of pendulum slosh modes (0..3).
    """

    partial = True
    frame_a = Port(Frame_a, "Structure frame where the tank is mounted")
    mdot = RealInput(unit="kg/s", description="Propellant mass flow leaving the tank")
    suppressSloshing = BooleanInput(description="Drive the pendula to neutral and hold them")  # noqa: N815
    bus = Port(Bus, "Tank outputs")
    r_tank = Parameter([0.0, 0.0, 0.0], unit="m", description="Vector from frame_a to the tank bottom, in frame_a")
    nSloshModes = Parameter(1, structural=True, description="Number of pendulum slosh modes (0..3)")  # noqa: N815


class TanksAssemblyContract(Component):
    """Contract of the tanks assembly of a vehicle (paper §4.2, Fig. 16).

    Ports
    -----
    frame_a : Frame
        Structure frame where the assembly is mounted (tanks at their own ``r_tank``).
    suppressSloshing : BooleanInput
        Drive every pendulum back to neutral and hold it while true.
    bus : Bus
        ``m_liq_total``, ``r_CM_liq``, ``f_liq``, ``t_liq``, ``f_slosh``, ``t_slosh`` always;
        ``m_liq``, ``fill``, ``fillFraction``, ``theta1..3``, ``theta1_norm..3`` per tank when
        ``nTanks >= 1`` (module docstring).
    mdot : RealInput (kg/s, nTanks), instance level
        Mass flow per tank (``massFlow="input"``); or ``thrust`` (N) with ``massFlow="thrust"``.
    Parameters
    ----------
    nTanks : int (structural)
        Number of tanks K.
    """

    partial = True
    frame_a = Port(Frame_a, "Structure frame where the tanks assembly is mounted")
    suppressSloshing = BooleanInput(description="Drive the pendula to neutral and hold them")  # noqa: N815
    bus = Port(Bus, "Tanks assembly outputs")
    nTanks = Parameter(0, structural=True, description="Number of tanks")  # noqa: N815

    def mass_parts(self) -> list:
        """The liquid parts of this assembly (:mod:`vlvl.buses.mass_properties`); every variant must say."""
        from ..core.errors import ModelDefinitionError
        raise ModelDefinitionError(f"{self._path_or_class()} ({type(self).__name__}) must implement mass_parts(): "
                                   f"the list of its liquid mass parts for the vehicle's bus.mass "
                                   f"(see vlvl.buses.mass_properties)")


class NoTanks(TanksAssemblyContract):
    """The none variant: no liquid, no loads on the structure; bus totals are zero.

    Ports
    -----
    frame_a : Frame
        Transmits nothing (zero cut force and torque).
    suppressSloshing : BooleanInput
        Unused.
    bus : Bus
        ``m_liq_total = 0``, ``r_CM_liq = f_liq = t_liq = f_slosh = t_slosh = 0``.
    Parameters
    ----------
    nTanks : int (structural)
        Always 0.
    """

    partial = False
    m_liq_total = RealOutput(unit="kg", description="Total liquid mass (zero)")
    r_CM_liq = RealOutput(shape=(3,), unit="m", description="Liquid centre of mass (zero)")
    f_liq = RealOutput(shape=(3,), unit="N", description="Liquid force on the structure (zero)")
    t_liq = RealOutput(shape=(3,), unit="N.m", description="Liquid torque on the structure (zero)")
    f_slosh = RealOutput(shape=(3,), unit="N", description="Slosh force on the structure (zero)")
    t_slosh = RealOutput(shape=(3,), unit="N.m", description="Slosh torque on the structure (zero)")

    def __init__(self, **kw):
        if kw.get("nTanks", 0) != 0:
            from ..core.errors import ModelDefinitionError
            raise ModelDefinitionError("NoTanks: nTanks is always 0")
        super().__init__(**kw)
        for name in ASSEMBLY_TOTAL_SIGNALS:
            self.connect(getattr(self, name), getattr(self.bus, name))

    def mass_parts(self) -> list:
        """No liquid: no mass parts."""
        return []

    def equations(self):
        Z = ca.SX.zeros(3)
        self.eq(self.frame_a.f, Z)
        self.eq(self.frame_a.t, Z)
        self.eq(self.m_liq_total, 0.0)
        for name in ("r_CM_liq", "f_liq", "t_liq", "f_slosh", "t_slosh"):
            self.eq(getattr(self, name), Z)
