"""Contracts of the landing-legs subsystem (paper §6): ``LegContract`` (one leg), ``LegsContract``
(the assembly a vehicle holds in its ``legsAssembly`` slot) and ``NoLegs``.

A vehicle (``vlvl.vehicles.GenericVehicle``) declares ``legsAssembly = vl.Slot(LegsContract,
default=NoLegs)`` and plugs in :class:`~vlvl.legs.assembly.LegsAssembly` or :class:`NoLegs`.

Frames and signs
----------------
``frame_struct`` is the vehicle structure frame F_S (origin on the axis in the base plane, ``z_S``
towards the nose). Each leg lies in its own plane at azimuth ``psi`` about ``z_S`` (leg frame
``x_L = cos(psi) x_S + sin(psi) y_S`` radially outward, ``z_L = z_S``). The deployment angle
``lambda`` of a leg is the rotation of its primary strut about ``-y_L`` at the hinge A: zero when
stowed (strut along ``-z_S``), positive when the foot swings outward. Every vector on the bus is
resolved in F_S unless its name ends in ``_0`` (world).

Contract of a legs assembly
---------------------------
Ports: ``frame_struct`` (Frame, F_S), ``deployCmd`` (BooleanInput, latched by every leg), ``bus``.
Structural parameter ``nLegs`` (0 for ``NoLegs``).

Bus signals written by every variant (``NoLegs`` writes zeros):

==============  ========  =====================================================================
``m_legs``      kg        total mass of the legs
``r_CM_legs``   m (3)     centre of mass of the legs (F_S, zero vector without legs)
``I_legs``      kg.m2 (6) inertia of the legs about ``r_CM_legs``, F_S, ``{I_11, I_22, I_33, I_21,
                          I_31, I_32}``
==============  ========  =====================================================================

Per-leg bus signals (only when ``nLegs >= 1``), element ``k`` is ``leg[k]``:

================  ==============  ==============================================================
``lambda``        rad (nLegs)     deployment angle
``lambda_d``      rad/s (nLegs)   its rate
``stroke``        m (nLegs)       extension of the primary strut from its stowed length
``F_strut``       N (nLegs)       pneumatic force of the primary strut (positive extends it)
``released``      1 (nLegs)       1 once the deployment command reached the leg (after its delay)
``latched``       1 (nLegs)       1 once the final latch is engaged
``r_foot``        m (nLegs, 3)    foot position relative to the F_S origin, F_S
``r_foot_0``      m (nLegs, 3)    foot position, world
``f_foot``        N (nLegs, 3)    load on the leg at the foot (what is connected to ``frame_ground``
                                  pushes the leg with it), F_S
================  ==============  ==============================================================

Contract of one leg
-------------------
``LegContract``: ports ``frame_struct``, ``deployCmd``, ``frame_ground`` (Frame at the foot, where a
ground contact connects; unconnected it transmits nothing) and ``bus`` with the single-leg versions
of the signals above (scalars ``lambda``, ``lambda_d``, ``stroke``, ``F_strut``, Booleans
``released``, ``latched``, vectors ``r_foot``, ``r_foot_0``, ``f_foot``, and ``m_leg``,
``r_CM_leg``, ``I_leg``).
"""
from __future__ import annotations

import casadi as ca

from ..core import BooleanInput, Bus, Component, Parameter, Port, RealOutput
from ..core.errors import ModelDefinitionError
from ..multibody.frames import Frame_a, Frame_b

#: Totals every legs assembly writes: name -> (unit, shape).
ASSEMBLY_TOTAL_SIGNALS = {"m_legs": ("kg", ()), "r_CM_legs": ("m", (3,)), "I_legs": ("kg.m2", (6,))}
#: Per-leg signals of an assembly with nLegs >= 1: name -> (unit, per-leg shape).
ASSEMBLY_LEG_SIGNALS = {"lambda": ("rad", ()), "lambda_d": ("rad/s", ()), "stroke": ("m", ()),
                        "F_strut": ("N", ()), "released": ("1", ()), "latched": ("1", ()),
                        "r_foot": ("m", (3,)), "r_foot_0": ("m", (3,)), "f_foot": ("N", (3,))}
#: Signals of one leg: name -> (unit, shape); ``released``/``latched`` are Booleans.
LEG_SIGNALS = {"lambda": ("rad", ()), "lambda_d": ("rad/s", ()), "stroke": ("m", ()), "F_strut": ("N", ()),
               "r_foot": ("m", (3,)), "r_foot_0": ("m", (3,)), "f_foot": ("N", (3,)),
               "m_leg": ("kg", ()), "r_CM_leg": ("m", (3,)), "I_leg": ("kg.m2", (6,))}
LEG_BOOLEAN_SIGNALS = ("released", "latched")


class LegContract(Component):
    """Contract of one landing leg (paper Fig. 22-23).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S (the leg's hinges are positioned by its parameters).
    deployCmd : BooleanInput
        Deployment command, latched by the leg (a later false does not stow it).
    frame_ground : Frame
        Frame at the foot (tip of the primary strut) for a ground contact element.
    bus : Bus
        Single-leg signals (module docstring).
    """

    partial = True
    frame_struct = Port(Frame_a, "Structure frame F_S")
    deployCmd = BooleanInput(description="Deployment command (latched)")  # noqa: N815
    frame_ground = Port(Frame_b, "Frame at the foot, for the ground contact")
    bus = Port(Bus, "Leg signals")


class LegsContract(Component):
    """Contract of the landing legs assembly (paper §6, Fig. 24).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S (legs hinge points are positioned by the variant's parameters).
    deployCmd : BooleanInput
        Deployment command (latched by the variant).
    bus : Bus
        Legs signals (joined to ``bus.legs``): ``m_legs``, ``r_CM_legs``, ``I_legs`` always, the
        per-leg signals when ``nLegs >= 1`` (module docstring).
    Parameters
    ----------
    nLegs : int (structural)
        Number of legs.
    """

    partial = True
    frame_struct = Port(Frame_a, "Structure frame F_S")
    deployCmd = BooleanInput(description="Legs deployment command")  # noqa: N815
    bus = Port(Bus, "Legs signals")
    nLegs = Parameter(0, structural=True, description="Number of legs")  # noqa: N815

    def mass_parts(self) -> list:
        """The mass parts of this assembly for the vehicle's ``bus.mass`` (:mod:`vlvl.buses.mass_properties`);
        every variant must say (``NoLegs``: none)."""
        raise ModelDefinitionError(f"{self._path_or_class()} ({type(self).__name__}) must implement mass_parts(): "
                                   f"the list of its mass parts for the vehicle's bus.mass "
                                   f"(see vlvl.buses.mass_properties)")


class NoLegs(LegsContract):
    """The none variant: no legs, nothing transmitted to the structure; ``deployCmd`` is ignored; the
    bus totals are zero (``m_legs = 0``, ``r_CM_legs = 0``, ``I_legs = 0``)."""

    partial = False
    m_legs = RealOutput(unit="kg", description="Total mass of the legs (zero)")
    r_CM_legs = RealOutput(shape=(3,), unit="m", description="Centre of mass of the legs (zero)")
    I_legs = RealOutput(shape=(6,), unit="kg.m2", description="Inertia of the legs (zero)")

    def __init__(self, **kw):
        if kw.get("nLegs", 0) != 0:
            raise ModelDefinitionError("NoLegs: nLegs is always 0")
        super().__init__(**kw)
        for name in ASSEMBLY_TOTAL_SIGNALS:
            self.connect(getattr(self, name), getattr(self.bus, name))

    def mass_parts(self) -> list:
        """No legs, no mass."""
        return []

    def equations(self):
        self.eq(self.frame_struct.f, ca.SX.zeros(3))
        self.eq(self.frame_struct.t, ca.SX.zeros(3))
        self.eq(self.m_legs, 0.0)
        self.eq(self.r_CM_legs, ca.SX.zeros(3))
        self.eq(self.I_legs, ca.SX.zeros(6))
