"""Callisto: the CALLISTO reusable demonstrator (DLR/CNES/JAXA) on the GenericVehicle architecture
(paper §3.1, Fig. 11-12, §8).

Public figures (``../shared/refdata/callisto/CALLISTO_public_data.md``): height 13 m, diameter
1.1 m, lift-off mass "around four tonnes", one JAXA LOX/LH2 engine of 40 kN, TVC by gimballing the
engine with 2 EMAs, RCS on the Vehicle Equipment Bay, sections from the bottom: aft bay (engine and
legs), LH2 tank, LOX tank, VEB, fairing. Everything else is **assumed** (no public source):
plausible engineering values, listed with their reasoning in ``docs/callisto.md``.

Assumed values (F_S at the base on the axis, ``z`` towards the nose):

=================================  =====================  ==========================================
quantity                           value                  status
=================================  =====================  ==========================================
height, diameter                   13 m, 1.1 m            public
lift-off mass                      about 4000 kg          public (approximate)
engine thrust (max)                40 kN                  public
dry mass ``m_dry``                 2600 kg                assumed (4000 kg minus 1400 kg propellant)
dry centre of mass                 z = 4.0 m              assumed (engine, legs, aft bay heavy)
dry inertia about dry CoM          I_11 = I_22 = 30 000,  assumed (slender 13 m body, mass low)
                                   I_33 = 500 kg.m2
gimbal point ``r_gimbal``          z = 1.2 m              assumed
RCS point ``r_rcs`` (VEB)          z = 8.5 m              assumed
propellant at lift-off             LOX 1185 kg,           assumed (1400 kg, mixture ratio 5.5)
                                   LH2 215 kg
tank inner radius                  0.52 m (both)          assumed (1.1 m minus wall/insulation)
LH2 tank bottom, length            z = 2.6 m, 3.8 m       assumed (aft bay 0-2.5 m)
LOX tank bottom, length            z = 6.6 m, 1.4 m       assumed (above LH2, below the VEB)
specific impulse, mixture ratio    420 s, 5.5             assumed (propellant drain by the thrust)
slosh modes                        one per tank           paper §8.1
=================================  =====================  ==========================================

Tanks (default ``tanksAssembly``, :func:`callisto_tanks`): ``tank[1]`` LOX, ``tank[2]`` LH2, tank axis
``z_S``; their pendulum angles ``theta1`` are about ``x_S`` and ``y_S``; the bus signals are
``tanksAssembly.bus.theta1_norm[k,1..2]`` etc. (``Callisto(tanksAssembly=NoTanks())`` gives the dry
vehicle).

Flags (structural, paper Fig. 11): ``enableLegs`` / ``enable_legs`` and ``enableTvc`` /
``enable_tvc`` choose the legs and TVC variants (a ``legsAssembly=`` or ``tvc=`` argument fills the
slot explicitly). ``enableLegs=True`` fills ``legsAssembly`` with :func:`callisto_legs`
(:class:`~vlvl.legs.LegsAssembly`, four ``LegSimple`` at 90 deg, assumed geometry and masses of
``docs/legs.md``); ``False`` gives ``NoLegs``. ``enableLegs`` defaults to ``False``: the four closed
leg loops multiply the compile time of the vehicle (measured in ``docs/legs.md``), and the
phases that do not deploy the legs (ascent, slosh studies, FMU export) do not need them; the
deployment and touchdown scenarios ask for them (``Callisto(enable_legs=True)``). Likewise
``enableTvc=True`` fills ``tvc`` with :class:`~vlvl.tvc.architecture.TvcSystemV1` (two EMAs, EM L1,
MPT functional, PDE L2, paper Fig. 21) and ``False`` (the default, so that the flights that study
other effects keep their cost; ``benchmarks/bench_tvc.py`` measures it) gives ``NoTvc``, the
ideal gimbal of the thrust input.

Legs and dry mass: the assumed dry body (2600 kg) is the whole dry vehicle *with its legs stowed*.
When a ``LegsAssembly`` fills the slot, its legs are separate bodies, so the ``dryBody`` keeps the
rest: mass, centre of mass and inertia of the stowed legs (closed form,
``LegsAssembly.stowed_mass_properties``) are subtracted from ``DRY_BODY``. The stowed vehicle has the
same total mass properties with and without legs.
"""
from __future__ import annotations

import math

from ..core import Parameter
from ..core.errors import ModelDefinitionError, ParameterError
from .generic_vehicle import GenericVehicle
from ..legs.interfaces import LegsContract, NoLegs
from .interfaces import NoTvc

#: Assumed tank layout (see the module docstring and docs/callisto.md): name -> parameters.
CALLISTO_TANKS = {
    "LH2": dict(r_tank=[0.0, 0.0, 2.6], radius=0.52, length=3.8, density=70.85, m_liq=215.0),
    "LOX": dict(r_tank=[0.0, 0.0, 6.6], radius=0.52, length=1.4, density=1141.0, m_liq=1185.0),
}
#: Assumed specific impulse (s) and oxidizer-to-fuel mixture ratio of the engine.
CALLISTO_ISP = 420.0
CALLISTO_MIXTURE_RATIO = 5.5
#: Assumed dry structure.
CALLISTO_DRY_BODY = dict(m=2600.0, r_CM=[0.0, 0.0, 4.0], I_11=30000.0, I_22=30000.0, I_33=500.0)
#: Public figures.
CALLISTO_HEIGHT = 13.0          # m
CALLISTO_DIAMETER = 1.1         # m
CALLISTO_LIFTOFF_MASS = 4000.0  # kg, "around four tonnes"
CALLISTO_MAX_THRUST = 40.0e3    # N


def callisto_legs(deployed: bool = False):
    """The default legs variant of Callisto: :class:`~vlvl.legs.LegsAssembly` of four
    :class:`~vlvl.legs.LegSimple` at azimuths 0, 90, 180, 270 deg (``leg[1]`` on ``+x_S``), the
    assumed CALLISTO-class geometry (:class:`~vlvl.legs.LegGeometry` defaults, ``docs/legs.md``),
    no command delays; ``deployed=True`` starts them deployed and latched."""
    from ..legs import LegsAssembly
    return LegsAssembly(leg_kw={"deployed": True}) if deployed else LegsAssembly()


def dry_body_without_legs(dry: dict, legs) -> dict:
    """``dry`` (DryBody parameters of the vehicle with stowed legs) minus the stowed ``legs``
    (a LegsAssembly): same total mass, centre of mass and inertia."""
    import numpy as np
    mL, rL, IL = legs.stowed_mass_properties()
    m0 = float(dry["m"])
    r0 = np.asarray(dry["r_CM"], float)
    I0 = np.array([[dry["I_11"], dry.get("I_21", 0.0), dry.get("I_31", 0.0)],
                   [dry.get("I_21", 0.0), dry["I_22"], dry.get("I_32", 0.0)],
                   [dry.get("I_31", 0.0), dry.get("I_32", 0.0), dry["I_33"]]], float)
    m1 = m0 - mL
    if m1 <= 0.0:
        raise ModelDefinitionError(f"Callisto: the legs ({mL:.1f} kg) are heavier than the dry body ({m0:.1f} kg)")
    r1 = (m0 * r0 - mL * rL) / m1

    def steiner(m, d):
        return m * (d @ d * np.eye(3) - np.outer(d, d))

    I1 = I0 - IL - steiner(mL, rL - r0) - steiner(m1, r1 - r0)
    if np.min(np.linalg.eigvalsh(I1)) <= 0.0:
        raise ModelDefinitionError("Callisto: the dry body without the legs has no positive inertia")
    out = dict(dry)
    out.update(m=m1, r_CM=[float(v) for v in r1], I_11=float(I1[0, 0]), I_22=float(I1[1, 1]), I_33=float(I1[2, 2]),
               I_21=float(I1[1, 0]), I_31=float(I1[2, 0]), I_32=float(I1[2, 1]))
    return out


def propellant_load(load=None) -> dict:
    """Initial propellant mass per tank (kg) for a ``load``: ``None`` (the assumed lift-off load of
    :data:`CALLISTO_TANKS`), a fraction of it (``0.5``) or a dict ``{"LOX": kg, "LH2": kg}`` (missing
    tanks keep their lift-off load). Each must fit its tank (up to the tank length)."""
    out = {k: d["m_liq"] for k, d in CALLISTO_TANKS.items()}
    if load is None:
        return out
    if isinstance(load, dict):
        unknown = set(load) - set(out)
        if unknown:
            raise ParameterError(f"Callisto: load names unknown tanks {sorted(unknown)}; tanks are {sorted(out)}")
        out.update({k: float(v) for k, v in load.items()})
    else:
        frac = float(load)
        if not 0.0 < frac:
            raise ParameterError(f"Callisto: load fraction {load!r} must be positive")
        out = {k: frac * v for k, v in out.items()}
    for k, m in out.items():
        d = CALLISTO_TANKS[k]
        cap = d["density"] * math.pi * d["radius"] ** 2 * d["length"]
        if not 0.0 < m <= cap * (1 + 1e-12):
            raise ParameterError(f"Callisto: {k} load {m:g} kg must be within (0, {cap:.1f}] kg (the full tank)")
    return out


def callisto_tanks(load=None):
    """The default tanks variant of Callisto: ``TanksAssembly`` of ``tank[1]`` = LOX and ``tank[2]`` =
    LH2, upright flat-bottomed cylinders (``Tank.cylinder``, analytic slosh tables) with one slosh mode
    each, loaded with :func:`propellant_load` ``(load)`` (default: the assumed lift-off load), drained
    by the thrust (``massFlow="thrust"``: ``|Thrust| / (Isp g0)`` split by the mixture ratio); every
    value from :data:`CALLISTO_TANKS`, :data:`CALLISTO_ISP`, :data:`CALLISTO_MIXTURE_RATIO` (assumed)."""
    from ..tanks import Tank, TanksAssembly
    loads = propellant_load(load)
    tanks = []
    for name in ("LOX", "LH2"):
        d = CALLISTO_TANKS[name]
        R = d["radius"]
        fill0 = loads[name] / (d["density"] * math.pi * R ** 2)
        fill_min = min(0.05 * R, d["length"] / 20.0)
        if fill0 < fill_min:
            raise ParameterError(f"Callisto: {name} load {loads[name]:g} kg is below the tank's empty residual "
                                 f"({d['density'] * math.pi * R ** 2 * fill_min:.2f} kg)")
        tanks.append(Tank.cylinder(R, d["length"], d["density"], fill0=fill0, n_modes=1, r_tank=list(d["r_tank"]),
                                   n_axis=[0.0, 0.0, 1.0]))
    return TanksAssembly(tanks=tanks, massFlow="thrust", propellant=("oxidizer", "fuel"), Isp=CALLISTO_ISP,
                         mixtureRatio=CALLISTO_MIXTURE_RATIO)


class Callisto(GenericVehicle):
    """CALLISTO on :class:`GenericVehicle` (inputs ``Thrust[3]`` N, ``deployCmd``, ``beta1``/``beta2`` rad,
    RCS ``F_rcs``/``T_rcs``); see the module docstring for the public and assumed values.

    Parameters
    ----------
    enableLegs, enableTvc : bool (structural)
        Paper flags; snake_case aliases ``enable_legs``, ``enable_tvc``.
    load : float or dict (constructor keyword)
        Propellant load of the default tanks (:func:`propellant_load`): a fraction of the assumed
        lift-off load or ``{"LOX": kg, "LH2": kg}``. At simulate time the initial liquid mass is an
        ordinary start override: ``start={"tanksAssembly.tank[1].tables.m_liq": 900.0}`` (LOX).
    gravity : str or float (constructor keyword)
        ``"earth"`` (default), ``"moon"``, ``"mars"`` or m/s2 (see :class:`GenericVehicle`).
    """

    DRY_BODY = CALLISTO_DRY_BODY
    #: 3-D playback: public height and diameter; nozzle size assumed (visual only)
    VISUAL = {"length": CALLISTO_HEIGHT, "diameter": CALLISTO_DIAMETER, "nozzle_diameter": 0.5, "nozzle_length": 0.9}
    R_GIMBAL = [0.0, 0.0, 1.2]
    R_RCS = [0.0, 0.0, 8.5]

    enableLegs = Parameter(False, structural=True, description="Include the landing legs")  # noqa: N815
    enableTvc = Parameter(False, structural=True, description="Include the TVC system (TvcSystemV1)")  # noqa: N815

    def __init__(self, enable_legs=None, enable_tvc=None, dryBody=None, load=None, **kw):  # noqa: N803
        for alias, name, value in (("enable_legs", "enableLegs", enable_legs),
                                   ("enable_tvc", "enableTvc", enable_tvc)):
            if value is not None:
                if name in kw and bool(kw[name]) != bool(value):
                    raise ModelDefinitionError(f"Callisto: {alias}={value!r} contradicts {name}={kw[name]!r}")
                kw[name] = bool(value)
        if load is not None and "tanksAssembly" in kw:
            raise ModelDefinitionError("Callisto: load= sets the default tanks; it cannot be combined with "
                                       "tanksAssembly= (give that assembly its own load)")
        kw.setdefault("tanksAssembly", callisto_tanks if load is None else (lambda: callisto_tanks(load)))
        enable_legs = bool(kw.get("enableLegs", type(self).enableLegs.default))
        legs = kw.get("legsAssembly")
        if legs is None:
            legs = callisto_legs() if enable_legs else NoLegs()
        elif isinstance(legs, type) or (callable(legs) and not isinstance(legs, LegsContract)):
            legs = legs()
        kw["legsAssembly"] = legs
        if hasattr(legs, "stowed_mass_properties"):
            dry = dict(self.DRY_BODY)
            dry.update(dryBody or {})
            dryBody = dry_body_without_legs(dry, legs)  # noqa: N806
        if "tvc" not in kw:
            if bool(kw.get("enableTvc", type(self).enableTvc.default)):
                from ..tvc.architecture import TvcSystemV1
                kw["tvc"] = TvcSystemV1
            else:
                kw["tvc"] = NoTvc
        super().__init__(dryBody=dryBody, **kw)
