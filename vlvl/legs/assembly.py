"""LegsAssembly: ``nLegs`` legs on one structure frame (paper §6.2, Fig. 24)."""
from __future__ import annotations

import math

import casadi as ca

from ..core import RealOutput
from ..core.errors import ModelDefinitionError, ParameterError
from .geometry import LegGeometry
from .interfaces import ASSEMBLY_LEG_SIGNALS, ASSEMBLY_TOTAL_SIGNALS, LegsContract
from .leg import LegSimple


class LegsAssembly(LegsContract):
    """Landing legs of a vehicle: ``leg[1] .. leg[nLegs]``, all on ``frame_struct``, one deployment
    command with a delay per leg (paper Fig. 24: four legs at 90 deg).

    ``LegsAssembly()`` gives four :class:`LegSimple` at azimuths ``azimuth0 + (k-1) 360/nLegs`` with the
    default (assumed) geometry; ``LegsAssembly(delays=[0, 0.1, 0.2, 0.3])`` staggers the command;
    ``LegsAssembly(legs=[LegSimple(...), ...])`` takes legs built by the caller (their own azimuths and
    delays). ``leg_kw`` is passed to every generated leg (gas spring, push-off and latch parameters).

    Ports
    -----
    frame_struct : Frame
        Structure frame F_S; every ``leg[k].frame_struct`` is connected to it.
    deployCmd : BooleanInput
        Connected to every leg (each latches it and applies its own delay).
    bus : Bus
        Totals ``m_legs``, ``r_CM_legs``, ``I_legs`` and per leg ``lambda``, ``lambda_d``, ``stroke``,
        ``F_strut``, ``released``, ``latched`` (nLegs), ``r_foot``, ``r_foot_0``, ``f_foot`` (nLegs x 3);
        see :mod:`vlvl.legs.interfaces`. The same names are outputs of the assembly.
    leg[k].frame_ground : Frame
        Foot frame of each leg, for a ground contact.
    Parameters
    ----------
    nLegs : int (structural)
        Number of legs (default 4).
    delays : s (constructor argument)
        Command delay of each generated leg (default all zero).
    azimuth0 : rad (constructor argument)
        Azimuth of ``leg[1]`` about ``z_S`` from ``x_S`` (default 0: ``leg[1]`` on ``+x_S``,
        ``leg[2]`` on ``+y_S`` ...).
    geometry : LegGeometry (constructor argument)
        Geometry of every generated leg.
    """

    partial = False

    def __init__(self, legs=None, *, delays=None, azimuth0=0.0, geometry: LegGeometry | None = None,
                 leg_kw: dict | None = None, **kw):
        if legs is not None:
            legs = list(legs)
            if not legs or not all(isinstance(leg, LegSimple) for leg in legs):
                raise ModelDefinitionError("LegsAssembly: legs must be a non-empty list of LegSimple instances "
                                           "(use NoLegs for none)")
            if delays is not None or geometry is not None or leg_kw:
                raise ModelDefinitionError("LegsAssembly: delays/geometry/leg_kw apply to generated legs only; "
                                           "set them on the LegSimple instances passed in legs")
            n = len(legs)
        else:
            n = int(kw.get("nLegs", 4))
            if n < 1:
                raise ParameterError(f"LegsAssembly.nLegs = {n}: at least one leg (use NoLegs for none)")
        if kw.get("nLegs", n) != n:
            raise ModelDefinitionError(f"LegsAssembly: nLegs = {kw['nLegs']} but {n} legs given")
        kw["nLegs"] = n
        super().__init__(**kw)
        if legs is None:
            delays = [0.0] * n if delays is None else [float(d) for d in delays]
            if len(delays) != n:
                raise ParameterError(f"LegsAssembly.delays: {len(delays)} values for {n} legs")
            if any(d < 0.0 for d in delays):
                raise ParameterError(f"LegsAssembly.delays = {delays}: delays must not be negative")
            legs = [LegSimple(geometry=geometry, azimuth=float(azimuth0) + 2.0 * math.pi * k / n, delay=delays[k],
                              **(leg_kw or {})) for k in range(n)]
        self.leg = legs
        for leg in self.leg:
            self.connect(self.frame_struct, leg.frame_struct)
            self.connect(self.deployCmd, leg.deployCmd)
        for name, (unit, shape) in ASSEMBLY_TOTAL_SIGNALS.items():
            setattr(self, name, RealOutput(shape=shape, unit=unit, description=f"{name} (all legs)"))
        for name, (unit, shape) in ASSEMBLY_LEG_SIGNALS.items():
            setattr(self, name, RealOutput(shape=(n,) + shape, unit=unit, description=f"{name} per leg"))
        for name in list(ASSEMBLY_TOTAL_SIGNALS) + list(ASSEMBLY_LEG_SIGNALS):
            self.connect(getattr(self, name), getattr(self.bus, name))

    def stowed_mass_properties(self):
        """Mass (kg), centre of mass (m, F_S) and inertia about it (kg.m2, 3x3, F_S) of all legs stowed
        (``lambda = 0``), in closed form from the legs' geometry (numpy)."""
        import numpy as np
        from .geometry import rotate_z
        parts = []
        for leg in self.leg:
            m, r, I = leg.geometry.mass_properties(0.0)
            az = float(leg.azimuth)
            parts.append((m, rotate_z(r, az), rotate_z(I, az)))
        m = sum(p[0] for p in parts)
        r = sum(p[0] * p[1] for p in parts) / m
        I = np.zeros((3, 3))
        for mk, rk, Ik in parts:
            dk = rk - r
            I += Ik + mk * (dk @ dk * np.eye(3) - np.outer(dk, dk))
        return m, r, I

    def foot_frames(self):
        """The ``frame_ground`` port of every leg, in leg order."""
        return [leg.frame_ground for leg in self.leg]

    def visuals(self) -> list:
        """3-D playback (:mod:`vlvl.buses.visuals`): one frame ``leg[k].foot`` per leg under ``body``, at
        the foot (``leg[k].r_foot``, F_S), drawn as a sphere of 0.3 m (the foot pad)."""
        from ..buses.visuals import Shape, VisualFrame
        return [VisualFrame(f"leg[{k}].foot", "body", tuple(f"leg[{k}].r_foot[{i}]" for i in (1, 2, 3)),
                            shapes=(Shape("sphere", (0.3,), color=(0.2, 0.2, 0.2, 0.9)),),
                            meta={"leg": f"leg[{k}]"})
                for k in range(1, len(self.leg) + 1)]

    def mass_parts(self) -> list:
        """One part for the vehicle's ``bus.mass``: the current totals of the legs (they move as they
        deploy), resolved in F_S."""
        from ..buses.mass_properties import MassPart
        return [MassPart(self.path or "legsAssembly", self.m_legs, self.r_CM_legs, self.I_legs)]

    def equations(self):
        legs = list(self.leg)
        m = sum((leg.m_leg for leg in legs[1:]), legs[0].m_leg)
        r = sum((leg.m_leg * leg.r_CM_leg for leg in legs[1:]), legs[0].m_leg * legs[0].r_CM_leg) / m
        E = ca.SX.eye(3)
        I = ca.SX.zeros(3, 3)
        for leg in legs:
            i = leg.I_leg
            Ik = ca.vertcat(ca.horzcat(i[0], i[3], i[4]), ca.horzcat(i[3], i[1], i[5]), ca.horzcat(i[4], i[5], i[2]))
            d = leg.r_CM_leg - r
            I = I + Ik + leg.m_leg * (ca.dot(d, d) * E - d @ d.T)
        self.eq(self.m_legs, m)
        self.eq(self.r_CM_legs, r)
        self.eq(self.I_legs, ca.vertcat(I[0, 0], I[1, 1], I[2, 2], I[1, 0], I[2, 0], I[2, 1]))
        for name in ("lambda", "lambda_d", "stroke", "F_strut"):
            self.eq(getattr(self, name), ca.vertcat(*[getattr(leg, name) for leg in legs]))
        for name in ("released", "latched"):
            self.eq(getattr(self, name), ca.vertcat(*[ca.if_else(getattr(leg, name), 1.0, 0.0) for leg in legs]))
        for name in ("r_foot", "r_foot_0", "f_foot"):
            self.eq(getattr(self, name), ca.horzcat(*[getattr(leg, name) for leg in legs]).T)
