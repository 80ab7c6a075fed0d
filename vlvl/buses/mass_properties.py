"""Mass properties of a vehicle: the N-part aggregator behind ``bus.mass`` and the protocol by which
every subsystem contributes its parts.

How a subsystem contributes
---------------------------
A component that carries mass reports it with a method ``mass_parts()`` returning a list of
:class:`MassPart` ``(label, m, r_CM, I)``, where ``m``, ``r_CM`` and ``I`` are **output ports** of
that component (or of one of its sub-components):

``m`` : RealOutput (kg)
    Mass of the part (may vary: liquid draining).
``r_CM`` : RealOutput (m, 3)
    Centre of mass of the part relative to the origin of the structure frame F_S, resolved in F_S
    (the frame the subsystem is mounted on; for a moving part, its current position).
``I`` : RealOutput (kg.m2, 6)
    Inertia of the part about **its own** centre of mass, resolved in F_S, ordered
    ``{I_11, I_22, I_33, I_21, I_31, I_32}``.

The vehicle (:class:`~vlvl.vehicles.GenericVehicle`) calls :func:`collect_mass_parts` on its direct
sub-components (dry body and every slot), builds one :class:`MassPropertiesAggregator` with as
many inputs as parts and connects them; nothing is hard-wired to a number of parts. Today:
``dryBody`` (one part), each ``tanksAssembly.tank[k]`` (its liquid: rigid part with its tabulated
inertia plus the pendulum point masses where they are, about the tank's own liquid CoM). A legs,
TVC or contact variant that carries mass overrides ``mass_parts()`` of its contract the same way
(one part per leg, the gimballed engine ...); the contracts of :mod:`vlvl.vehicles.interfaces`
raise a clear error when an implementation does not say what it contributes, the ``No...``
variants contribute nothing.

Aggregation (all in F_S)::

    m    = sum_k m_k
    r_CM = sum_k m_k r_k / m
    I    = sum_k [ I_k + m_k (|d_k|^2 E - d_k d_k') ],   d_k = r_k - r_CM   (parallel axes)
"""
from __future__ import annotations

from typing import NamedTuple

import casadi as ca

from ..core import Component, Parameter, RealInput, RealOutput
from ..core.connectors import Connector
from ..core.errors import ModelDefinitionError

#: signals of the mass group: name -> (shape, unit, description)
MASS_SIGNALS = {
    "m": ((), "kg", "Total mass"),
    "r_CM": ((3,), "m", "Total centre of mass, resolved in F_S"),
    "I": ((6,), "kg.m2", "Inertia about the total CoM, resolved in F_S: I_11, I_22, I_33, I_21, I_31, I_32"),
}


class MassPart(NamedTuple):
    """One mass contribution: ``label`` (a name for documentation and errors) and the output ports
    ``m`` (kg), ``r_CM`` (m, 3, F_S) and ``I`` (kg.m2, 6, about the part's own CoM, F_S)."""

    label: str
    m: Connector
    r_CM: Connector
    I: Connector  # noqa: E741


def inertia_matrix(i):
    """3x3 matrix from ``{I_11, I_22, I_33, I_21, I_31, I_32}``."""
    return ca.vertcat(ca.horzcat(i[0], i[3], i[4]), ca.horzcat(i[3], i[1], i[5]), ca.horzcat(i[4], i[5], i[2]))


def inertia_vector(M):
    """``{I_11, I_22, I_33, I_21, I_31, I_32}`` of a symmetric 3x3 matrix."""
    return ca.vertcat(M[0, 0], M[1, 1], M[2, 2], M[1, 0], M[2, 0], M[2, 1])


def point_inertia(m, d):
    """Inertia ``m (|d|^2 E - d d')`` of a point mass ``m`` at offset ``d`` (parallel-axis term, 3x3)."""
    return m * (ca.dot(d, d) * ca.SX.eye(3) - d @ d.T)


def collect_mass_parts(components) -> list[MassPart]:
    """Every :class:`MassPart` reported by ``components`` (those with a ``mass_parts()`` method), in order.

    Checks that each entry has the right shapes and units, so that a wrong contribution fails here
    with the component's path rather than as a singular system later.
    """
    parts: list[MassPart] = []
    expected = {"m": ((), "kg"), "r_CM": ((3,), "m"), "I": ((6,), "kg.m2")}
    for comp in components:
        fn = getattr(type(comp), "mass_parts", None)
        if fn is None:
            continue
        for part in comp.mass_parts():
            part = MassPart(*part)
            for name, (shape, unit) in expected.items():
                port = getattr(part, name)
                if getattr(port, "causality", None) != "output" or getattr(port, "shape", None) != shape:
                    raise ModelDefinitionError(
                        f"{comp._path_or_class()}.mass_parts(): part '{part.label}': {name} must be a RealOutput "
                        f"of shape {shape or 'scalar'} ({unit}), got {port!r}")
            parts.append(part)
    return parts


class MassPropertiesAggregator(Component):
    """Total mass, centre of mass and inertia of ``nParts`` rigid contributions (all in F_S).

    ``I = sum_k [I_k + m_k (|d_k|^2 E - d_k d_k')]`` with ``d_k = r_CM_k - r_CM`` (parallel axes).
    The total mass must not be zero (the CoM would be undefined); a part may be massless.

    Ports
    -----
    m_<k>, r_CM_<k>, I_<k> : RealInput, k = 1..nParts
        Mass [kg], centre of mass [m, F_S] and inertia about its own CoM [kg.m2, F_S, 6] of part k.
    m, r_CM, I : RealOutput
        :meth:`connect_to` connects them to ``bus.mass.m``, ``bus.mass.r_CM``, ``bus.mass.I``.
    Parameters
    ----------
    nParts : int (structural)
        Number of contributions.
    partNames : tuple of str (structural)
        Optional labels of the parts (descriptions of the inputs), e.g. ``("dryBody", "tanksAssembly.tank[1]")``.
    """

    nParts = Parameter(1, structural=True, description="Number of mass contributions")  # noqa: N815
    partNames = Parameter(None, structural=True, description="Labels of the parts")  # noqa: N815
    m = RealOutput(unit="kg", description=MASS_SIGNALS["m"][2])
    r_CM = RealOutput(shape=(3,), unit="m", description=MASS_SIGNALS["r_CM"][2])
    I = RealOutput(shape=(6,), unit="kg.m2", description=MASS_SIGNALS["I"][2])  # noqa: E741

    def __init__(self, **kw):
        super().__init__(**kw)
        n = int(self.nParts)
        if n < 1:
            raise ModelDefinitionError(f"{self._path_or_class('nParts')} = {n}: at least one part is needed")
        names = self.partNames
        if names is not None and len(names) != n:
            raise ModelDefinitionError(f"{self._path_or_class('partNames')}: {len(names)} names for {n} parts")
        for k in range(1, n + 1):
            what = f"part {k}" + (f" ({names[k - 1]})" if names else "")
            setattr(self, f"m_{k}", RealInput(unit="kg", description=f"Mass of {what}"))
            setattr(self, f"r_CM_{k}", RealInput(shape=(3,), unit="m", description=f"CoM of {what} in F_S"))
            setattr(self, f"I_{k}", RealInput(shape=(6,), unit="kg.m2",
                                              description=f"Inertia of {what} about its CoM, F_S"))

    def connect_part(self, owner: Component, k: int, part: MassPart):
        """Connect the ports of ``part`` to input ``k`` (1-based); ``owner`` holds both."""
        owner.connect(part.m, getattr(self, f"m_{k}"))
        owner.connect(part.r_CM, getattr(self, f"r_CM_{k}"))
        owner.connect(part.I, getattr(self, f"I_{k}"))

    def connect_to(self, owner: Component, bus):
        """Connect ``m``, ``r_CM``, ``I`` to ``bus.mass.<name>`` (``owner`` holds both)."""
        for name in MASS_SIGNALS:
            owner.connect(getattr(self, name), getattr(bus.mass, name))

    def equations(self):
        n = int(self.nParts)
        ms = [getattr(self, f"m_{k}") for k in range(1, n + 1)]
        rs = [getattr(self, f"r_CM_{k}") for k in range(1, n + 1)]
        Is = [getattr(self, f"I_{k}") for k in range(1, n + 1)]
        mt = sum(ms[1:], ms[0])
        first = sum((mk * rk for mk, rk in zip(ms[1:], rs[1:])), ms[0] * rs[0])
        r = self.r_CM
        It = ca.SX.zeros(3, 3)
        for mk, rk, ik in zip(ms, rs, Is):
            It = It + inertia_matrix(ik) + point_inertia(mk, rk - r)
        self.eq(self.m, mt)
        # multiplied form: no division by an unknown (a zero guess of m would give NaN)
        self.eq(mt * r, first, "centre of mass")
        self.eq(self.I, inertia_vector(It))
