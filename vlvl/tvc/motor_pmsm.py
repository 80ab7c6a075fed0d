"""Electric motor of an EMA, levels 2 and 3 (paper §5.3.2-5.3.3): the PMSM with its stator phases.

Both levels wrap :class:`vlvl.electrical.machines.SM_PermanentMagnet` (MSL's dq machine, Eqs. 9-19
with the space-phasor transformation; amplitude-invariant, peak values) and take their data from
one record-like PMSM data set, :class:`TvcPmsmData` (an ``SM_PermanentMagnetData`` with TVC-sized
defaults). Level 3 adds MSL's loss laws (Eqs. 20-23): friction, stator core (eddy currents only),
stray load and permanent magnet losses; level 2 has them all off.

Topology: the stator windings are brought out on ``plug_sp`` / ``plug_sn`` (no terminal box in the
motor); the PDE joins ``plug_sn`` in the star point, which it leaves floating (MSL's topology of
a machine fed by an inverter: the star point is not connected, so ``sum(is) = 0`` and the zero
sequence current is identically zero).

Frames and signs: :mod:`vlvl.tvc.interfaces` (rotor angle and speed relative to the housing, which
takes the stator reaction; a positive electromagnetic torque extends the actuator).

TVC default data (assumed: the motor electrical data of the Vega P80 EMA are not public)
----------------------------------------------------------------------------------------
Sized from the public bench figures (``refdata/ema``): rotor inertia 2.75e-3 kg.m2 (public),
direct drive on a 10 mm roller screw, 48 kN maximum force (76 N.m at the screw), 0.22 m/s (138
rad/s); torque constant ``K_t = 3/2 p psi_pm = 1.5 N.m/A`` (the value of EM L1), so 51 A at the
maximum force. p = 4 pole pairs, psi_pm = 0.25 Wb (peak), Rs = 0.1 Ohm, Ld = Lq = 1 mH
(Lssigma = 0.2 mH, Lmd = Lmq = 0.8 mH), electrical time constant 10 ms; back-EMF at 138 rad/s:
138 V peak, inside the 156 V the 270 V DC bus gives with SVPWM. Level 3 losses at the reference
speed 138 rad/s and 40 A RMS: friction 15 W (exponent 1.5), stator core 20 W at 100 V RMS, stray
load 10 W (speed exponent 1.5), permanent magnet 8 W (c = 0.2, current exponent 2, speed
exponent 1.5). ``docs/tvc.md`` (section "Electrical levels") prints the table.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..core import Parameter
from ..electrical.machines import SM_PermanentMagnet, SM_PermanentMagnetData
from .interfaces import MotorPhaseContract

_W_REF = 138.0          # rad/s, maximum actuator speed 0.22 m/s on a 10 mm lead
_P, _PSI, _FS = 4, 0.25, 100.0


@dataclass
class TvcPmsmData(SM_PermanentMagnetData):
    """PMSM data set of the TVC motor (record-like; every field of ``SM_PermanentMagnetData``).

    The defaults are the TVC-sized assumptions of the module docstring; the open-circuit voltage
    is set so that the PM flux is ``psi_pm`` at ``fsNominal``. Derived values: :attr:`psi_pm`,
    :attr:`K_t`, :attr:`Ld`, :attr:`Lq`. ``with_losses`` / ``without_losses`` give the level 3 /
    level 2 variants of one data set.
    """

    p: float = _P
    fsNominal: float = _FS
    Rs: float = 0.1
    Lssigma: float = 0.2e-3
    Lszero: float = 0.2e-3
    Lmd: float = 0.8e-3
    Lmq: float = 0.8e-3
    VsOpenCircuit: float = _PSI * 2 * math.pi * _FS / math.sqrt(2)
    Jr: float = 2.75e-3
    Js: float = 2.75e-3
    friction_PRef: float = 15.0
    friction_wRef: float = _W_REF
    friction_power_w: float = 1.5
    statorCore_PRef: float = 20.0
    statorCore_VRef: float = 100.0
    statorCore_wRef: float = _P * _W_REF
    strayLoad_PRef: float = 10.0
    strayLoad_IRef: float = 40.0
    strayLoad_wRef: float = _W_REF
    strayLoad_power_w: float = 1.5
    pm_PRef: float = 8.0
    pm_c: float = 0.2
    pm_IRef: float = 40.0
    pm_power_I: float = 2.0
    pm_wRef: float = _W_REF
    pm_power_w: float = 1.5

    @property
    def K_t(self) -> float:
        """Torque constant ``3/2 p psi_pm`` (N.m/A, peak quadrature current), Eq. 19."""
        return 1.5 * self.p * self.psi_pm

    @property
    def Ld(self) -> float:
        """Synchronous inductance in the d axis ``Lssigma + Lmd`` (H)."""
        return self.Lssigma + self.Lmd

    @property
    def Lq(self) -> float:
        """Synchronous inductance in the q axis ``Lssigma + Lmq`` (H)."""
        return self.Lssigma + self.Lmq

    def without_losses(self) -> "TvcPmsmData":
        """The same machine with every loss reference power 0 (level 2)."""
        return replace(self, friction_PRef=0.0, statorCore_PRef=0.0, strayLoad_PRef=0.0, pm_PRef=0.0)


_LOSS_FLAGS = ("useFriction", "useStatorCore", "useStrayLoad", "usePermanentMagnetLosses")


class _MotorPmsm(MotorPhaseContract):
    """Common body of the PMSM levels: the machine, its sensors and the start at rest."""

    partial = True
    losses = False
    initType = Parameter("rest", structural=True,
                         description="'rest': phi = 0, w = 0 and zero stator currents at start; 'none'")

    def __init__(self, data: SM_PermanentMagnetData | None = None, **kw):
        super().__init__(**kw)
        data = TvcPmsmData() if data is None else data
        if not isinstance(data, SM_PermanentMagnetData):
            from ..core.errors import ParameterError
            raise ParameterError(f"{self._path_or_class('data')}: expected an SM_PermanentMagnetData "
                                 f"(e.g. TvcPmsmData()), got {type(data).__name__}")
        self.data = data
        params = data.parameters()
        if not self.losses:
            params.update(friction_PRef=0.0, statorCore_PRef=0.0, strayLoad_PRef=0.0, pm_PRef=0.0)
        flags = {f: bool(self.losses) for f in _LOSS_FLAGS}
        self.smpm = SM_PermanentMagnet(**params, **flags)
        self.connect(self.plug_sp, self.smpm.plug_sp)
        self.connect(self.plug_sn, self.smpm.plug_sn)
        self.connect(self.flange, self.smpm.flange)
        if self.initType not in ("rest", "none"):
            from ..core.errors import ParameterError
            raise ParameterError(f"{self._path_or_class('initType')}: expected 'rest' or 'none', got {self.initType!r}")

    @property
    def K_t(self) -> float:
        """Torque constant ``3/2 p psi_pm`` of the data set (N.m/A)."""
        return 1.5 * self.data.p * self.data.psi_pm

    def equations(self):
        sm = self.smpm
        self.eq(self.phi_m, sm.phiMechanical)
        self.eq(self.w_m, sm.wMechanical)
        self.eq(self.tau_em, sm.tauElectrical)
        self.eq(self.i_q, sm.idq_sr[1])
        if self.initType == "rest":
            self.initial_eq(sm.phiMechanical, 0.0)
            self.initial_eq(sm.wMechanical, 0.0)
            self.initial_eq(sm.idq_sr[0], 0.0)
            self.initial_eq(sm.idq_sr[1], 0.0)


class MotorL2(_MotorPmsm):
    """Level 2 motor: space-phasor PMSM without losses (paper Eqs. 9-19).

    ``v_s = R_s i_s + dPsi_s/dt``, ``Psi_s = L_s i_s + Psi_pm(theta)`` per phase (Eqs. 9-14), written
    in the rotor frame as Eqs. 15-18 (``Ld = Lssigma + Lmd``, ``Lq = Lssigma + Lmq``); torque
    ``C_em = 3/2 p (psi_pm i_sq + (Ld - Lq) i_sd i_sq)``, i.e. Eq. 19 ``3/2 p psi_pm i_sq`` for the
    isotropic machine (the paper's ``n_p Psi_pm i_sq`` with amplitude-invariant phasors carries the
    factor 3/2). Rotor inertia ``Jr`` on the shaft; stator reaction to the housing.

    Ports
    -----
    plug_sp, plug_sn : Plug (3 phases)
        Stator winding ends (currents into the machine at plug_sp).
    flange : rotational Flange
        Rotor shaft.
    phi_m : RealOutput (rad)
        Rotor angle relative to the housing. w_m : RealOutput (rad/s) rotor speed.
    tau_em : RealOutput (N.m)
        Electromagnetic torque. i_q : RealOutput (A) quadrature current (peak, rotor frame).
    Parameters
    ----------
    data : SM_PermanentMagnetData
        PMSM data set (constructor argument; default :class:`TvcPmsmData`). Loss powers are
        ignored at level 2.
    initType : {"rest", "none"} (structural)
        ``rest``: rotor at phi = 0, w = 0, stator currents 0 at start.
    Components: ``smpm`` (SM_PermanentMagnet).
    """

    partial = False
    level = 2
    losses = False


class MotorL3(_MotorPmsm):
    """Level 3 motor: :class:`MotorL2` plus MSL's machine losses (paper Eqs. 20-23).

    * friction (Eqs. 20-21): ``tau = -PRef/wRef sign(w) (|w|/wRef)^power_w``, linear inside
      ``|w| < 1e-3 wRef`` (MSL);
    * stator core (Eq. 22): ``P = PRef (V/VRef)^2``, a conductance on the inner voltage space phasor;
    * stray load: ``tau = -PRef/wRef (iRMS/IRef)^2 sign(w)(|w|/wRef)^power_w``;
    * permanent magnet (Eq. 23): ``tau = -PRef/wRef (c + (1-c)(iRMS/IRef)^power_I) sign(w)(|w|/wRef)^power_w``.

    The speed and current power laws are C1-regularized inside ``|w| < 1e-3 friction_wRef`` and
    ``iRMS < 1e-3 IRef`` (:mod:`vlvl.electrical.machines.losses`), so the motor integrates through
    the speed reversals of every EMA step at the default tolerances; MSL's laws hold outside.
    Ports, parameters: :class:`MotorL2`. The loss powers are ``smpm.lossPower*``.
    """

    partial = False
    level = 3
    losses = True
