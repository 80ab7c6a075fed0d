"""GenericVehicle: the architecture every vehicle extends (paper §3, §3.1, Fig. 9).

Frames (see ``vlvl/buses/vehicle_bus.py``): world ``F_W`` with ``z`` up and gravity along ``-z``;
body-fixed structure frame ``F_S`` at the base of the vehicle on its axis, ``z_S`` towards the
nose. The 6-DOF motion is carried by the free root ``body`` (massless; its frame *is* F_S, states
``body.r_0``, ``body.v_0``, ``body.Q``, ``body.w_a``); every mass (dry structure, liquid, legs)
and every load (thrust, RCS, contact) attaches to F_S.
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..blocks.sources import BooleanConstant
from ..buses import MassPropertiesAggregator, VehicleBus, VehicleStateSensor, collect_mass_parts
from ..core import BooleanInput, Component, Parameter, Port, RealInput, RealOutput, Slot
from ..core.component import _collect
from ..core.errors import ModelDefinitionError, ParameterError
from ..multibody import Body, FixedTranslation, World
from ..multibody.frames import Frame_b
from ..tanks.interfaces import NoTanks, TanksAssemblyContract
from .dry_body import DryBody
from .interfaces import ContactContract, LegsContract, NoContact, NoLegs, NoTvc, TvcContract

ZERO3 = [0.0, 0.0, 0.0]
#: Surface gravity presets (m/s2) of ``GenericVehicle(gravity=...)``: standard gravity, and the
#: NASA planetary fact sheet values of the Moon and Mars.
GRAVITY_PRESETS = {"earth": 9.80665, "moon": 1.62, "mars": 3.71}


def gravity_value(gravity) -> float:
    """m/s2 of a preset name (``"earth"``, ``"moon"``, ``"mars"``, any case) or a positive number."""
    if isinstance(gravity, str):
        key = gravity.strip().lower()
        if key not in GRAVITY_PRESETS:
            raise ParameterError(f"gravity = {gravity!r}: unknown preset; choose one of {', '.join(GRAVITY_PRESETS)} "
                                 f"or give m/s2")
        return GRAVITY_PRESETS[key]
    try:
        g = float(gravity)
    except (TypeError, ValueError):
        raise ParameterError(f"gravity = {gravity!r}: give a preset name or m/s2") from None
    if not (g >= 0.0 and g < float("inf")):
        raise ParameterError(f"gravity = {gravity!r} m/s2 must be finite and >= 0")
    return g


class FrameForce(Component):
    """Force (and optionally torque) acting on the frame it is attached to, resolved in that frame.

    Ports
    -----
    frame_b : Frame
    force : RealInput (N, 3)
        Force acting at the origin of frame_b, resolved in frame_b.
    torque : RealInput (N.m, 3), only with ``withTorque=True``
        Torque acting on frame_b, resolved in frame_b.
    """

    frame_b = Port(Frame_b, "Frame the load acts on")
    force = RealInput(shape=(3,), unit="N", description="Force resolved in frame_b")
    withTorque = Parameter(False, structural=True, description="Also apply a torque input")  # noqa: N815

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.withTorque:
            self.torque = RealInput(shape=(3,), unit="N.m", description="Torque resolved in frame_b")

    def equations(self):
        self.eq(self.frame_b.f, -self.force)
        self.eq(self.frame_b.t, -self.torque if self.withTorque else ca.SX.zeros(3))


class VectorNorm(Component):
    """Smooth Euclidean norm ``y = sqrt(u'u + eps^2)`` (no kink at ``u = 0``; ``eps`` = 1 mN by default,
    i.e. the thrust magnitude is 1e-3 N when the engine is off).

    Ports
    -----
    u : RealInput (n)
    y : RealOutput
    """

    n = Parameter(3, structural=True, description="Size of u")
    eps = Parameter(1.0e-3, min=0.0, description="Smoothing of the norm at zero")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.u = RealInput(shape=(int(self.n),), description="Vector")
        self.y = RealOutput(description="Smooth norm of u")

    def equations(self):
        self.eq(self.y, ca.sqrt(ca.dot(self.u, self.u) + self.eps ** 2))


class _OffsetVector(Component):
    """``y = u + r`` (3-vectors): a point given from the gimbal point, moved to the F_S origin."""

    r = Parameter(None, unit="m", shape=(3,), description="Offset")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.u = RealInput(shape=(3,), unit="m", description="Point from the offset origin")
        self.y = RealOutput(shape=(3,), unit="m", description="Point from the F_S origin")

    def equations(self):
        self.eq(self.y, self.u + self.r)


def _default_tanks():
    """Default variant of the tanks slot (the tanks library's default, NoTanks for GenericVehicle)."""
    return NoTanks()


class GenericVehicle(Component):
    """Architecture of a vertical-landing vehicle; complete and simulatable with its defaults.

    Contents: ``world`` (the explicit environment: uniform gravity along ``-z_W``), ``body`` (free
    6-DOF root, massless, frame F_S), ``dryBody`` (:class:`~vlvl.vehicles.DryBody`), the slots
    ``tanksAssembly`` (``TanksAssemblyContract``, default ``NoTanks``), ``tvc`` (``NoTvc``),
    ``legsAssembly`` (``NoLegs``), ``contact`` (``NoContact``), the engine thrust applied at the
    gimbal point through the TVC's engine frame, the RCS force/torque at the RCS point, and the
    output bus ``bus`` (:class:`~vlvl.buses.VehicleBus`, every quantity in F_S).

    Inputs
    ------
    Thrust : RealInput (N, 3)
        Engine thrust resolved in the engine frame (with ``NoTvc`` the engine frame is parallel to
        F_S: ``Thrust[3] > 0`` pushes towards the nose), acting at the gimbal point ``r_gimbal``.
    beta1, beta2 : RealInput (rad)
        Gimbal angle commands, passed to the TVC slot (ignored by ``NoTvc``).
    deployCmd : BooleanInput
        Legs deployment command, passed to the legs slot (ignored by ``NoLegs``).
    F_rcs : RealInput (N, 3)
        RCS force resolved in F_S, acting at ``r_rcs``.
    T_rcs : RealInput (N.m, 3)
        RCS torque resolved in F_S (pure couple).
    suppressSloshing : BooleanInput, only with ``suppressSloshingInput=True``
        Passed to the tanks assembly; otherwise the tanks get a constant ``false``.
    mdot : RealInput (kg/s, nTanks), only for a tanks assembly with ``massFlow="input"``
        Propellant mass flow leaving each tank. With ``massFlow="thrust"`` the assembly gets the
        thrust magnitude ``|Thrust|`` instead (component ``thrustMagnitude``).

    Parameters
    ----------
    r_gimbal : m
        Engine gimbal point in F_S.
    r_rcs : m
        Point of application of the RCS force in F_S.
    r_0_start, v_0_start : m, m/s (structural)
        Initial position and velocity of the F_S origin, world.
    angles_start : rad (structural)
        Initial Euler angles 3-2-1 ``{psi, theta, phi}`` (same convention as ``bus.kinematics.euler``).
    w_0_start : rad/s (structural)
        Initial angular velocity, resolved in world.
    gravity : str or float (constructor keyword)
        The one gravity setting: a preset of :data:`GRAVITY_PRESETS` (``"earth"``, default, ``"moon"``,
        ``"mars"``) or m/s2, the value of the environment's ``world.g`` (tunable at simulate time:
        ``params={"world.g": 1.62}``). The world applies it to every mass, and the slosh analogs take
        their restoring acceleration (pendulum frequency and damping) from the axial acceleration
        they actually feel, so nothing else needs it (the ``g0`` of ``Isp`` is the standard gravity
        by definition).
    suppressSloshingInput : bool (structural)
        Expose ``suppressSloshing`` as a top-level input.
    dryBody : dict (constructor keyword)
        Parameter values of :class:`DryBody` (``m``, ``r_CM``, ``I_11`` ...); class default
        ``DRY_BODY``.
    ground : Ground (constructor keyword)
        The ground environment used by a contact variant (default: flat, through the world origin);
        see :meth:`connect_contact`.

    Output bus
    ----------
    ``bus.kinematics.*``, ``bus.mass.*`` (the sum of every mass part: the dry body, each tank's liquid
    with its own inertia about its own CoM, the legs (their current totals), the engine when the TVC moves it, and what
    other variants report;
    component ``massProperties``, :mod:`vlvl.buses.mass_properties`), ``bus.tanks.*`` (the tanks
    assembly's bus), ``bus.tvc.*``, ``bus.legs.*``, ``bus.contact.*``. Signals written by a subsystem
    into its own bus are recorded under the subsystem's name (``tanksAssembly.bus.theta1_norm[2,1]``);
    scalar ones also as ``bus.tanks.<name>`` (the core records no vehicle-bus alias for vector
    signals of a joined bus).
    """

    DRY_BODY: dict = {}
    #: 3-D playback shapes (m, visual only): body cylinder along z_S from the base, engine nozzle cone
    VISUAL = {"length": 5.0, "diameter": 1.0, "nozzle_diameter": 0.4, "nozzle_length": 0.5}
    R_GIMBAL = [0.0, 0.0, 0.5]
    R_RCS = [0.0, 0.0, 4.0]

    tanksAssembly = Slot(TanksAssemblyContract, default=_default_tanks,  # noqa: N815
                         description="Propellant tanks with slosh analogs")
    tvc = Slot(TvcContract, default=NoTvc, description="Thrust vector control")
    legsAssembly = Slot(LegsContract, default=NoLegs, description="Landing legs")  # noqa: N815
    contact = Slot(ContactContract, default=NoContact, description="Ground contact")

    Thrust = RealInput(shape=(3,), unit="N", description="Engine thrust resolved in the engine frame")
    beta1 = RealInput(unit="rad", description="Gimbal angle command 1")
    beta2 = RealInput(unit="rad", description="Gimbal angle command 2")
    deployCmd = BooleanInput(description="Legs deployment command")  # noqa: N815
    F_rcs = RealInput(shape=(3,), unit="N", description="RCS force resolved in F_S, at r_rcs")
    T_rcs = RealInput(shape=(3,), unit="N.m", description="RCS torque resolved in F_S")
    bus = Port(VehicleBus, "Vehicle output bus (all quantities in the structure frame F_S)")

    r_gimbal = Parameter(None, unit="m", shape=(3,), description="Engine gimbal point in F_S")
    r_rcs = Parameter(None, unit="m", shape=(3,), description="RCS force application point in F_S")
    r_0_start = Parameter(ZERO3, structural=True, description="Initial position of F_S (world)")
    v_0_start = Parameter(ZERO3, structural=True, description="Initial velocity of F_S (world)")
    angles_start = Parameter(ZERO3, structural=True, description="Initial Euler angles 3-2-1 {psi, theta, phi}")
    w_0_start = Parameter(ZERO3, structural=True, description="Initial angular velocity (world)")
    suppressSloshingInput = Parameter(False, structural=True,  # noqa: N815
                                      description="Expose suppressSloshing as an input")

    def __init__(self, dryBody=None, ground=None, gravity=None, **kw):  # noqa: N803
        g = GRAVITY_PRESETS["earth"] if gravity is None else gravity_value(gravity)
        kw.setdefault("r_gimbal", list(self.R_GIMBAL))
        kw.setdefault("r_rcs", list(self.R_RCS))
        super().__init__(**kw)
        self.world = World(n=[0.0, 0.0, -1.0], g=g)
        self.body = Body(free=True, m=0.0, r_CM=ZERO3, I_11=0.0, I_22=0.0, I_33=0.0,
                         r_0_start=list(self.r_0_start), v_0_start=list(self.v_0_start),
                         angles_start=list(self.angles_start), sequence_start=(3, 2, 1),
                         w_0_start=list(self.w_0_start))
        dry = dict(self.DRY_BODY)
        dry.update(dryBody or {})
        self.dryBody = DryBody(**self.dry_body_without_engine(dry))
        self.gimbal = FixedTranslation(r=self.r_gimbal)
        self.engine = FrameForce()
        self.rcsMount = FixedTranslation(r=self.r_rcs)
        self.rcs = FrameForce(withTorque=True)
        self.states = VehicleStateSensor(quaternionFromFrame=False)

        F_S = self.body.frame_a
        self.connect(F_S, self.dryBody.frame_a, self.tanksAssembly.frame_a, self.legsAssembly.frame_struct,
                     self.contact.frame_struct, self.states.frame_struct, self.gimbal.frame_a,
                     self.rcsMount.frame_a)
        self.connect(self.world.frame_b, self.contact.frame_ground)
        self.connect_contact(ground)
        # engine and TVC
        self.connect(self.gimbal.frame_b, self.tvc.frame_mount)
        self.connect(self.tvc.frame_engine, self.engine.frame_b)
        self.connect(self.Thrust, self.engine.force)
        self.connect(self.beta1, self.tvc.beta1)
        self.connect(self.beta2, self.tvc.beta2)
        # RCS
        self.connect(self.rcsMount.frame_b, self.rcs.frame_b)
        self.connect(self.F_rcs, self.rcs.force)
        self.connect(self.T_rcs, self.rcs.torque)
        # legs
        self.connect(self.deployCmd, self.legsAssembly.deployCmd)
        # tanks
        if self.suppressSloshingInput:
            self.suppressSloshing = BooleanInput(description="Drive the slosh pendula to neutral and hold them")
            self.connect(self.suppressSloshing, self.tanksAssembly.suppressSloshing)
        else:
            self.noSuppression = BooleanConstant(k=False)
            self.connect(self.noSuppression.y, self.tanksAssembly.suppressSloshing)
        self.connect_tank_flows()
        # output bus
        self.states.connect_to(self, self.bus)
        self.connect(self.tanksAssembly.bus, self.bus.tanks)
        self.connect(self.tvc.bus, self.bus.tvc)
        self.connect(self.legsAssembly.bus, self.bus.legs)
        self.connect(self.contact.bus, self.bus.contact)
        self.connect_mass_properties()

    # ------------------------------------------------------------------ TVC engine mass
    def tvc_carries_engine(self) -> bool:
        """True when the TVC variant moves the engine as a body of its own (``TvcArchitecture``:
        ports ``engineMass``/``engineCentreOfMass``/``engineInertia``)."""
        return "engineMass" in self.tvc.ports() and hasattr(self.tvc, "engine_mass_properties")

    def dry_body_without_engine(self, dry: dict) -> dict:
        """The dry-body parameters (``DRY_BODY``: the whole dry vehicle, engine included) without the
        engine when the TVC carries it: mass, centre of mass and inertia (parallel axes, F_S) of
        the rest, so that dry body + engine at neutral equal the given dry body exactly."""
        if not self.tvc_carries_engine():
            return dry
        full = {k: p.default for k, p in _collect(DryBody, Parameter).items()}
        full.update(dry)
        m_e, r_e, I_e = self.tvc.engine_mass_properties()
        r_e = np.asarray(self.parameter_value("r_gimbal"), float) + r_e
        m, r = float(full["m"]), np.asarray(full["r_CM"], float)
        I = np.array([[full["I_11"], full["I_21"], full["I_31"]], [full["I_21"], full["I_22"], full["I_32"]],
                      [full["I_31"], full["I_32"], full["I_33"]]], float)
        m_r = m - m_e
        if m_r <= 0.0:
            raise ParameterError(f"{self._path_or_class('dryBody')}: dry mass {m} kg does not exceed the engine "
                                 f"mass {m_e} kg carried by the TVC ({type(self.tvc).__name__})")
        r_r = (m * r - m_e * r_e) / m_r

        def shift(d):
            return float(d @ d) * np.eye(3) - np.outer(d, d)
        I_r = I - (I_e + m_e * shift(r_e - r)) - m_r * shift(r_r - r)
        if np.min(np.linalg.eigvalsh(I_r)) <= 0.0:
            raise ParameterError(f"{self._path_or_class('dryBody')}: the dry inertia without the TVC engine is not "
                                 f"positive definite ({I_r.tolist()}); the engine is too heavy for the dry body")
        out = dict(full)
        out.update(m=m_r, r_CM=[float(v) for v in r_r], I_11=float(I_r[0, 0]), I_22=float(I_r[1, 1]),
                   I_33=float(I_r[2, 2]), I_21=float(I_r[1, 0]), I_31=float(I_r[2, 0]), I_32=float(I_r[2, 1]))
        return out


    def mass_parts(self) -> list:
        """Every mass part of the vehicle: those reported by its direct sub-components (``dryBody`` and
        every slot, through their ``mass_parts()``; :mod:`vlvl.buses.mass_properties`; the legs report
        their current totals ``m_legs``, ``r_CM_legs``, ``I_legs``) and the engine when
        the TVC moves it (:meth:`tvc_carries_engine`). A vehicle that adds a massive sub-component of its
        own gives it a ``mass_parts()`` method (or extends this one)."""
        from ..buses.mass_properties import MassPart
        parts = collect_mass_parts(c for name, c in self._children.items() if name not in ("massProperties", "tvc"))
        if self.tvc_carries_engine():
            self.engineCentreOfMass = _OffsetVector(r=self.r_gimbal)
            self.connect(self.tvc.engineCentreOfMass, self.engineCentreOfMass.u)
            parts.append(MassPart("tvc.engine", self.tvc.engineMass, self.engineCentreOfMass.y,
                                  self.tvc.engineInertia))
        return parts

    def connect_mass_properties(self):
        """``massProperties``: one :class:`~vlvl.buses.MassPropertiesAggregator` input per part of
        :meth:`mass_parts`, its outputs on ``bus.mass``."""
        parts = self.mass_parts()
        self.massProperties = MassPropertiesAggregator(nParts=len(parts), partNames=tuple(p.label for p in parts))
        for k, part in enumerate(parts, 1):
            self.massProperties.connect_part(self, k, part)
        self.massProperties.connect_to(self, self.bus)

    def visuals(self) -> list:
        """3-D playback (:mod:`vlvl.buses.visuals`): the frame ``body`` (F_S, posed by ``body.r_0`` and
        ``body.Q``) with the body cylinder of :attr:`VISUAL`, and ``engine`` at ``r_gimbal`` (nozzle
        cone hanging along ``-z_S``). Subsystems add their own frames under ``body``."""
        from ..buses.visuals import Shape, VisualFrame
        v = dict(self.VISUAL)
        return [VisualFrame("body", "world", tuple(f"body.r_0[{i}]" for i in (1, 2, 3)),
                            tuple(f"body.Q[{i}]" for i in (1, 2, 3, 4)),
                            (Shape("cylinder", (v["diameter"], v["length"]), color=(0.75, 0.75, 0.78, 0.25)),),
                            {"length_m": v["length"], "diameter_m": v["diameter"], "vehicle": type(self).__name__}),
                VisualFrame("engine", "body", tuple(f"r_gimbal[{i}]" for i in (1, 2, 3)),
                            shapes=(Shape("cone", (v["nozzle_diameter"], v["nozzle_length"]), direction=-1.0,
                                          color=(0.35, 0.35, 0.38, 0.9)),))]

    def trim_presets(self) -> dict:
        """Named trim problems for :meth:`vlvl.Model.trim` (``model.trim("hover")``).

        ``hover``: at rest at the start position and attitude; the axial thrust ``Thrust[3]`` and
        every slosh pendulum angle are solved so that the vertical acceleration is zero and the
        pendula are at rest (``der(w) = 0``) in the resulting acceleration field.
        """
        return {"hover": {"free": ["Thrust[3]", "tanksAssembly.*.phi_*"],
                          "targets": {"der(body.v_0[3])": 0.0},
                          "description": "at rest, thrust = weight, slosh pendula at rest"}}

    def connect_contact(self, ground=None):
        """Ground contact: a contact variant other than ``NoContact`` gets the ground environment
        ``self.ground`` (the ``ground`` constructor keyword, a :class:`~vlvl.contact.Ground`; default a
        flat ground through the world origin, ``z`` up) and its foot ports (``foot_ports()``) are
        connected to the legs' foot frames (``legsAssembly.foot_frames()``, leg ``i`` to foot ``i``)."""
        from ..contact import Ground
        if isinstance(self.contact, NoContact):
            if ground is not None:
                raise ModelDefinitionError(f"{self._path_or_class('ground')}: a ground was given but the contact "
                                           f"slot holds NoContact; fill contact= with a contact variant")
            return
        if ground is not None and not isinstance(ground, Ground):
            raise ModelDefinitionError(f"{self._path_or_class('ground')}: needs a vlvl.contact.Ground, "
                                       f"got {type(ground).__name__}")
        self.ground = ground if ground is not None else Ground()
        feet = self.contact.foot_ports() if hasattr(self.contact, "foot_ports") else []
        if not feet:
            return
        legs = self.legsAssembly.foot_frames() if hasattr(self.legsAssembly, "foot_frames") else []
        if len(legs) != len(feet):
            raise ModelDefinitionError(
                f"{self._path_or_class('contact')}: {type(self.contact).__name__} has {len(feet)} foot ports but "
                f"the legs slot ({type(self.legsAssembly).__name__}) has {len(legs)} feet; match nFeet to the "
                f"legs (nFeet=0 without legs)")
        for leg_foot, port in zip(legs, feet):
            self.connect(leg_foot, port)

    def connect_tank_flows(self):
        """Feed the tanks assembly's mass-flow port: ``thrust`` (``massFlow="thrust"``) gets the thrust
        magnitude ``|Thrust|``; ``mdot`` (``massFlow="input"``) becomes the top-level input ``mdot``
        (kg/s, one per tank); ``NoTanks`` has neither."""
        ports = self.tanksAssembly.ports()
        if "thrust" in ports:
            self.thrustMagnitude = VectorNorm(n=3)
            self.connect(self.Thrust, self.thrustMagnitude.u)
            self.connect(self.thrustMagnitude.y, self.tanksAssembly.thrust)
        if "mdot" in ports:
            shape = ports["mdot"].shape
            self.mdot = RealInput(shape=shape, unit="kg/s", description="Propellant mass flow leaving each tank")
            self.connect(self.mdot, self.tanksAssembly.mdot)

    def equations(self):
        Q = self.body.Q
        self.eq(self.states.Q, Q / ca.sqrt(ca.dot(Q, Q)), "bus quaternion from the free body's state")
