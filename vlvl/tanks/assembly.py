"""TanksAssembly: ``nTanks = K`` tanks on one structure frame (paper §4.2, Fig. 16)."""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Component, Parameter, RealInput, RealOutput
from ..core.errors import ModelDefinitionError, ParameterError
from .interfaces import ASSEMBLY_TANK_SIGNALS, ASSEMBLY_TOTAL_SIGNALS, SIGNAL_DESCRIPTIONS, TanksAssemblyContract
from .tank import Tank

G0 = 9.80665
MASS_FLOW_SOURCES = ("input", "thrust")
PROPELLANTS = ("oxidizer", "fuel", "mono")


class MassFlowDistribution(Component):
    """Mass flow per tank from a vector input or from the engine thrust (internal block).

    ``massFlow="input"``: ``y{k} = mdot[k]``. ``massFlow="thrust"``: total flow ``|thrust| / (Isp g0)``;
    oxidizer tanks share ``MR / (1 + MR)`` of it and fuel tanks ``1 / (1 + MR)`` (equally among tanks
    of the same kind); when only one kind is present (or ``mono`` tanks) it takes the whole flow.

    Ports
    -----
    mdot : RealInput (kg/s, nTanks)  (``massFlow="input"``)
    thrust : RealInput (N)  (``massFlow="thrust"``)
    y1 .. yK : RealOutput (kg/s)
    Parameters
    ----------
    nTanks : int (structural)
    massFlow : {"input", "thrust"} (structural)
    propellant : tuple of {"oxidizer", "fuel", "mono"} (structural)
    Isp : s
        Specific impulse. mixtureRatio : 1, oxidizer over fuel mass flow. g0 : m/s2.
    """

    nTanks = Parameter(1, structural=True, description="Number of tanks")  # noqa: N815
    massFlow = Parameter("input", structural=True, description="'input' or 'thrust'")  # noqa: N815
    propellant = Parameter(None, structural=True, description="Kind of each tank")
    Isp = Parameter(300.0, unit="s", min=0.0, min_exclusive=True, description="Specific impulse")
    mixtureRatio = Parameter(3.5, unit="1", min=0.0, description="Oxidizer to fuel mass flow ratio")  # noqa: N815
    g0 = Parameter(G0, unit="m/s2", description="Standard gravity for Isp")

    def __init__(self, **kw):
        super().__init__(**kw)
        K = int(self.nTanks)
        if self.massFlow == "input":
            self.mdot = RealInput(shape=(K,), unit="kg/s", description="Mass flow leaving each tank")
        elif self.massFlow == "thrust":
            self.thrust = RealInput(unit="N", description="Engine thrust")
        else:
            raise ParameterError(f"{self._path_or_class('massFlow')} = {self.massFlow!r}; choose 'input' or 'thrust'")
        for k in range(1, K + 1):
            setattr(self, f"y{k}", RealOutput(unit="kg/s", description=f"Mass flow leaving tank {k}"))

    def equations(self):
        K = int(self.nTanks)
        if self.massFlow == "input":
            for k in range(K):
                self.eq(getattr(self, f"y{k + 1}"), self.mdot[k])
            return
        kinds = list(self.propellant)
        total = ca.fabs(self.thrust) / (self.Isp * self.g0)
        n_ox, n_fu = kinds.count("oxidizer"), kinds.count("fuel")
        mr = self.mixtureRatio
        for k, kind in enumerate(kinds):
            if n_ox and n_fu:
                share = {"oxidizer": mr / (1 + mr) / n_ox, "fuel": 1 / (1 + mr) / n_fu}.get(kind, 0.0)
            else:
                share = 1.0 / K
            self.eq(getattr(self, f"y{k + 1}"), share * total)


class TanksAssembly(TanksAssemblyContract):
    """Array of ``nTanks`` tanks mounted on frame_a, connected in loops (paper Fig. 16), with bus outputs.

    ``TanksAssembly(tanks=[Tank.cylinder(...), Tank(...)], massFlow="input")``; each tank keeps its
    own ``r_tank`` and data. The tanks become ``tank[1] .. tank[K]``.

    Ports
    -----
    frame_a : Frame
        Structure frame; every ``tank[k].frame_a`` is connected to it.
    suppressSloshing : BooleanInput
        Connected to every tank.
    mdot : RealInput (kg/s, nTanks)
        With ``massFlow="input"``: mass flow leaving each tank.
    thrust : RealInput (N)
        With ``massFlow="thrust"``: engine thrust, flow ``|thrust| / (Isp g0)`` split by ``mixtureRatio``.
    bus : Bus
        Totals ``m_liq_total``, ``r_CM_liq``, ``f_liq``, ``t_liq``, ``f_slosh``, ``t_slosh`` and per tank
        ``m_liq``, ``fill``, ``fillFraction`` (nTanks), ``I_liq`` (nTanks x 6, each tank's liquid about
        its own CoM), ``theta1..3``, ``theta1_norm..3`` (nTanks x 2); the same names as RealOutputs of
        the assembly.
    Parameters
    ----------
    tanks : list of Tank
        The tanks (their number is ``nTanks``).
    massFlow : {"input", "thrust"} (structural)
    propellant : tuple (structural)
        ``"oxidizer"``, ``"fuel"`` or ``"mono"`` per tank (thrust mode; default oxidizer, fuel for two tanks).
    Isp : s
    mixtureRatio : 1
        Oxidizer over fuel mass flow.
    load : list of kg (constructor keyword)
        Initial liquid mass of each tank (the propellant load), within each tank's table;
        default: each tank's own ``m_liq_start``. At simulate time the same is an ordinary start
        override, ``start={"tanksAssembly.tank[1].tables.m_liq": 900.0}``.
    """

    partial = False
    massFlow = Parameter("input", structural=True, description="'input' or 'thrust'")  # noqa: N815
    propellant = Parameter(None, structural=True, description="Kind of each tank (thrust mode)")
    Isp = Parameter(300.0, unit="s", min=0.0, min_exclusive=True, description="Specific impulse")
    mixtureRatio = Parameter(3.5, unit="1", min=0.0, description="Oxidizer to fuel mass flow ratio")  # noqa: N815

    def __init__(self, tanks=None, load=None, **kw):
        tanks = list(tanks or [])
        if not tanks or not all(isinstance(t, Tank) for t in tanks):
            raise ModelDefinitionError("TanksAssembly: tanks must be a non-empty list of Tank instances "
                                       "(use NoTanks for none)")
        if "nTanks" in kw and kw["nTanks"] != len(tanks):
            raise ModelDefinitionError(f"TanksAssembly: nTanks = {kw['nTanks']} but {len(tanks)} tanks given")
        kw["nTanks"] = len(tanks)
        super().__init__(**kw)
        K = len(tanks)
        if self.massFlow not in MASS_FLOW_SOURCES:
            raise ParameterError(f"TanksAssembly: massFlow = {self.massFlow!r}; choose one of {MASS_FLOW_SOURCES}")
        kinds = self.propellant
        if kinds is None:
            kinds = ("oxidizer", "fuel") if K == 2 else ("mono",) * K
        kinds = tuple(kinds)
        if len(kinds) != K or any(k not in PROPELLANTS for k in kinds):
            raise ParameterError(f"TanksAssembly: propellant must give one of {PROPELLANTS} per tank, got {kinds}")
        if "mono" in kinds and len(set(kinds)) > 1:
            raise ParameterError(f"TanksAssembly: 'mono' tanks cannot be mixed with oxidizer/fuel tanks, got {kinds}")
        self.tank = tanks
        if load is not None:
            loads = list(np.atleast_1d(np.asarray(load, dtype=float)))
            if len(loads) != K:
                raise ParameterError(f"TanksAssembly: load gives {len(loads)} masses for {K} tanks")
            for t, m in zip(self.tank, loads):
                t.set_load(m)
        self.flows = MassFlowDistribution(nTanks=K, massFlow=self.massFlow, propellant=kinds, Isp=self.Isp,
                                          mixtureRatio=self.mixtureRatio)
        if self.massFlow == "input":
            self.mdot = RealInput(shape=(K,), unit="kg/s", description="Mass flow leaving each tank")
            self.connect(self.mdot, self.flows.mdot)
        else:
            self.thrust = RealInput(unit="N", description="Engine thrust")
            self.connect(self.thrust, self.flows.thrust)
        for k, t in enumerate(self.tank):
            self.connect(self.frame_a, t.frame_a)
            self.connect(self.suppressSloshing, t.suppressSloshing)
            self.connect(getattr(self.flows, f"y{k + 1}"), t.mdot)
        for name, (unit, shape) in ASSEMBLY_TOTAL_SIGNALS.items():
            setattr(self, name, RealOutput(shape=shape, unit=unit, description=SIGNAL_DESCRIPTIONS[name]))
        for name, unit in ASSEMBLY_TANK_SIGNALS.items():
            shape = (K, 2) if name.startswith("theta") else (K, 6) if name == "I_liq" else (K,)
            setattr(self, name, RealOutput(shape=shape, unit=unit, description=SIGNAL_DESCRIPTIONS[name]))
        for name in list(ASSEMBLY_TOTAL_SIGNALS) + list(ASSEMBLY_TANK_SIGNALS):
            self.connect(getattr(self, name), getattr(self.bus, name))

    def mass_parts(self) -> list:
        """One mass part per tank: its liquid (``tank[k].m_liq``, ``r_CM_liq``, ``I_liq``)."""
        return [p for t in self.tank for p in t.mass_parts()]

    def equations(self):
        tanks = list(self.tank)
        m_tot = sum((t.m_liq for t in tanks), ca.SX(0))
        self.eq(self.m_liq_total, m_tot)
        self.eq(self.r_CM_liq, sum((t.m_liq * t.r_CM_liq for t in tanks), ca.SX.zeros(3)) / m_tot)
        for name in ("f_liq", "t_liq", "f_slosh", "t_slosh"):
            self.eq(getattr(self, name), sum((getattr(t, name) for t in tanks), ca.SX.zeros(3)))
        for name in ("m_liq", "fill", "fillFraction"):
            self.eq(getattr(self, name), ca.vertcat(*[getattr(t, name) for t in tanks]))
        self.eq(self.I_liq, ca.horzcat(*[t.I_liq for t in tanks]).T)
        for i in (1, 2, 3):
            for suffix in ("", "_norm"):
                name = f"theta{i}{suffix}"
                self.eq(getattr(self, name), ca.horzcat(*[getattr(t, name) for t in tanks]).T)
