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

Variants: ``TvcSystemIdeal`` (ideal position-servo EMAs, :class:`~vlvl.tvc.engine.EmaIdealServo`).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Component, Parameter, RealInput, RealOutput, Slot
from ..multibody import CutJoint, FixedTranslation
from .interfaces import TvcContract
from .engine import EmaIdealServo, EngineContract, EngineMultibody, EngineV1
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
