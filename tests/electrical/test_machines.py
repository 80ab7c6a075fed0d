"""Space phasor transforms and the permanent magnet synchronous machine (vlvl.electrical.machines)."""
import math

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical.analog import Ground
from vlvl.electrical.machines import (DQToThreePhase, SM_PermanentMagnet, SM_PermanentMagnetData, TerminalBox,
                                      ToPolar, ToSpacePhasor, clarke, from_space_phasor, inverse_park, park,
                                      rotate, to_space_phasor)
from vlvl.electrical.multiphase import PotentialSensor, SignalCurrent, Star
from vlvl.mechanics.rotational import Flange

DATA = SM_PermanentMagnetData()
W_NOMINAL = 2 * math.pi * DATA.fsNominal / DATA.p


# ------------------------------------------------------------------ transforms
def test_clarke_park_round_trip():
    rng = np.random.default_rng(1)
    abc = rng.normal(size=(50, 3))
    sp, zero = clarke(abc)
    assert np.allclose(from_space_phasor(sp, zero, 3), abc, atol=1e-13)
    for m in (3, 5, 6):
        x = rng.normal(size=(20, m))
        s, z = to_space_phasor(x)
        # only the fundamental and the zero sequence survive for m > 3: round trip of a symmetric system
        th = 2 * np.pi * np.arange(m) / m
        sym = 2.0 * np.cos(0.3 - th) + 0.5
        s, z = to_space_phasor(sym)
        assert np.allclose(from_space_phasor(s, z, m), sym, atol=1e-13)
    angle = rng.uniform(-10, 10, size=50)
    dq = park(abc, angle)
    assert np.allclose(inverse_park(dq, angle, zero), abc, atol=1e-12)
    # symbolic and numeric transforms agree
    x = ca.SX.sym("x", 3)
    a = ca.SX.sym("a")
    f = ca.Function("f", [x, a], [rotate(to_space_phasor(x, 3)[0], a)])
    assert np.allclose(np.asarray(f(abc[0], angle[0])).ravel(), dq[0], atol=1e-13)


def test_amplitude_invariance():
    t = np.linspace(0, 0.02, 101)
    X, w = 7.5, 2 * np.pi * 50
    th = 2 * np.pi * np.arange(3) / 3
    abc = X * np.cos(w * t[:, None] - th[None, :])
    sp, zero = clarke(abc)
    assert np.allclose(np.hypot(sp[:, 0], sp[:, 1]), X, rtol=1e-13)       # peak value, factor 2/3
    assert np.allclose(np.unwrap(np.arctan2(sp[:, 1], sp[:, 0])), w * t, atol=1e-12)
    assert np.allclose(zero, 0.0, atol=1e-13)
    # in the frame rotating with the phasor it is constant (X, 0)
    assert np.allclose(rotate(sp, w * t), np.column_stack([np.full_like(t, X), np.zeros_like(t)]), atol=1e-12)


def test_psi_pm_from_open_circuit_voltage():
    assert DATA.psi_pm == pytest.approx(math.sqrt(2) * 112.3 / (2 * math.pi * 50), rel=1e-15)
    assert DATA.psi_pm == pytest.approx(0.50553, abs=1e-5)


# ------------------------------------------------------------------ test rigs
class ConstantSpeed(vl.Component):
    """Flange driven at the constant speed w (phi = phi0 + w*time)."""
    flange = vl.Port(Flange)
    w = vl.Parameter(1.0, unit="rad/s")
    phi0 = vl.Parameter(0.0, unit="rad")

    def equations(self):
        self.eq(self.flange.phi, self.phi0 + self.w * self.time)


class Constant(vl.Component):
    k = vl.Parameter(1.0)
    y = vl.RealOutput()

    def equations(self):
        self.eq(self.y, self.k)


class AngleSensor(vl.Component):
    flange = vl.Port(Flange)
    phi = vl.RealOutput(unit="rad")

    def equations(self):
        self.eq(self.flange.tau, 0.0)
        self.eq(self.phi, self.flange.phi)


class CurrentFedAtSpeed(vl.Component):
    """PMSM fed with rotor-frame currents (peak) at a constant speed."""

    def __init__(self, id_=-40.0, iq=100.0, w=W_NOMINAL, machine=None, **kw):
        super().__init__(**kw)
        self.smpm = machine or SM_PermanentMagnet(**DATA.parameters())
        self.source = SignalCurrent(m=3)
        self.star = Star(m=3)
        self.ground = Ground()
        self.groundM = Ground()
        self.terminalBox = TerminalBox()
        self.dq = DQToThreePhase(p=DATA.p, useRMS=False)
        self.id = Constant(k=id_)
        self.iq = Constant(k=iq)
        self.angle = AngleSensor()
        self.drive = ConstantSpeed(w=w)
        self.connect(self.source.plug_p, self.star.plug_p)
        self.connect(self.star.pin_n, self.ground.p)
        self.connect(self.source.plug_n, self.terminalBox.plugSupply)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.terminalBox.starpoint, self.groundM.p)
        self.connect(self.id.y, self.dq.d)
        self.connect(self.iq.y, self.dq.q)
        self.connect(self.angle.phi, self.dq.phi)
        self.connect(self.dq.y, self.source.i)
        self.connect(self.drive.flange, self.smpm.flange, self.angle.flange)


def test_steady_state_torque_equals_three_halves_p_psi_iq():
    iq = 100.0
    model = vl.compile(CurrentFedAtSpeed(id_=-40.0, iq=iq))
    res = model.simulate(t_end=0.02, dt_out=1e-4)
    expected = 1.5 * DATA.p * DATA.psi_pm * iq          # Lmd = Lmq: no reluctance torque
    assert np.allclose(res["smpm.tauElectrical"], expected, rtol=1e-6)
    assert np.allclose(res["smpm.tauShaft"], expected, rtol=1e-6)   # constant speed: no inertia torque
    assert np.allclose(res["smpm.idq_sr[1]"], -40.0, rtol=1e-8)
    assert np.allclose(res["smpm.idq_sr[2]"], iq, rtol=1e-8)
    # idq_ss is the same phasor in the stator frame: rotates with the electrical angle
    gamma = DATA.p * W_NOMINAL * res.t
    ss = np.column_stack([res["smpm.idq_ss[1]"], res["smpm.idq_ss[2]"]])
    assert np.allclose(rotate(ss, gamma), np.column_stack([np.full_like(gamma, -40.0), np.full_like(gamma, iq)]),
                       atol=1e-6)


def test_reluctance_torque_with_saliency():
    machine = SM_PermanentMagnet(**{**DATA.parameters(), "Lmq": 2 * DATA.Lmd})
    id_, iq = -40.0, 100.0
    res = vl.compile(CurrentFedAtSpeed(id_=id_, iq=iq, machine=machine)).simulate(t_end=0.01, dt_out=1e-4)
    expected = 1.5 * DATA.p * (DATA.psi_pm * iq + (DATA.Lmd - 2 * DATA.Lmd) * id_ * iq)
    assert np.allclose(res["smpm.tauElectrical"], expected, rtol=1e-6)


def test_power_balance_electrical_equals_mechanical_plus_copper():
    res = vl.compile(CurrentFedAtSpeed()).simulate(t_end=0.02, dt_out=1e-4)
    p_el = res["smpm.powerStator"]
    p_out = res["smpm.powerMechanical"] + res["smpm.lossPowerStatorWinding"]
    # steady state in the rotor frame: stored magnetic energy is constant
    assert np.max(np.abs(p_el - p_out)) <= 1e-6 * np.max(np.abs(p_el))
    cu = DATA.Rs * 1.5 * (40.0 ** 2 + 100.0 ** 2)          # Rs * sum(i_k^2) = 3/2 Rs |i|^2
    assert np.allclose(res["smpm.lossPowerStatorWinding"], cu, rtol=1e-8)


def test_power_balance_with_all_losses():
    params = {**DATA.parameters(), "friction_PRef": 200.0, "statorCore_PRef": 300.0, "strayLoad_PRef": 150.0,
              "pm_PRef": 100.0, "pm_c": 0.3}
    machine = SM_PermanentMagnet(**params, useFriction=True, useStatorCore=True, useStrayLoad=True,
                                 usePermanentMagnetLosses=True)
    # rtol 1e-6: with the core loss conductance the air gap current is a fast state (Gc*L = 4 us)
    # that IDAS does not get through at rtol 1e-8 (see the report); only the steady state is checked
    res = vl.compile(CurrentFedAtSpeed(machine=machine)).simulate(t_end=0.02, dt_out=1e-4, rtol=1e-6, atol=1e-6)
    keep = res.t >= 0.005
    losses = sum(res[f"smpm.{n}"][keep] for n in ("lossPowerStatorWinding", "lossPowerFriction", "lossPowerStatorCore",
                                            "lossPowerStrayLoad", "lossPowerPermanentMagnet"))
    p_el = res["smpm.powerStator"][keep]
    assert np.max(np.abs(p_el - res["smpm.powerMechanical"][keep] - losses)) <= 1e-6 * np.max(np.abs(p_el))
    k = -1
    # friction at the reference speed (wRef = nominal speed): PRef
    assert res["smpm.lossPowerFriction"][k] == pytest.approx(200.0, rel=1e-9)
    # stray load and PM losses: PRef*(iRMS/IRef)^2 and PRef*(c + (1-c)(iRMS/IRef)^2) at wRef
    irms2 = (40.0 ** 2 + 100.0 ** 2) / 2
    assert res["smpm.lossPowerStrayLoad"][k] == pytest.approx(150.0 * irms2 / 100.0 ** 2, rel=1e-9)
    assert res["smpm.lossPowerPermanentMagnet"][k] == pytest.approx(100.0 * (0.3 + 0.7 * irms2 / 100.0 ** 2),
                                                                    rel=1e-9)
    assert res["smpm.lossPowerStatorCore"][k] > 0


def test_core_losses_at_no_load():
    # open circuit at nominal speed: the core conductance is fed by the induced voltage, P = PRef*(V/VRef)^2,
    # and the shaft delivers it (powerMechanical = -P)
    params = {**DATA.parameters(), "statorCore_PRef": 100.0, "statorCore_VRef": 100.0}
    machine = SM_PermanentMagnet(**params, useStatorCore=True)
    res = vl.compile(NoLoadAtSpeed(machine=machine)).simulate(t_end=0.01, dt_out=1e-4, rtol=1e-6, atol=1e-6)
    keep = res.t >= 0.002
    p_core = res["smpm.lossPowerStatorCore"][keep]
    # the inner voltage is the induced voltage up to the small drop of the circulating core current on Lssigma
    assert np.allclose(p_core, 100.0 * (DATA.VsOpenCircuit / 100.0) ** 2, rtol=1e-5)
    assert np.allclose(res["smpm.powerMechanical"][keep], -p_core, rtol=1e-8)
    assert np.max(np.abs(res["smpm.powerStator"])) == 0.0


class NoLoadAtSpeed(vl.Component):
    def __init__(self, w=W_NOMINAL, machine=None, **kw):
        super().__init__(**kw)
        self.smpm = machine or SM_PermanentMagnet(**DATA.parameters())
        self.terminalBox = TerminalBox()
        self.ground = Ground()
        self.sensor = PotentialSensor(m=3)
        self.toSpacePhasor = ToSpacePhasor(m=3)
        self.toPolar = ToPolar()
        self.drive = ConstantSpeed(w=w)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.terminalBox.starpoint, self.ground.p)
        self.connect(self.sensor.plug_p, self.terminalBox.plugSupply)
        self.connect(self.sensor.phi, self.toSpacePhasor.u)
        self.connect(self.toSpacePhasor.y, self.toPolar.u)
        self.connect(self.drive.flange, self.smpm.flange)


def test_no_load_voltage_amplitude_at_nominal_speed():
    res = vl.compile(NoLoadAtSpeed()).simulate(t_end=0.02, dt_out=1e-4)
    assert np.allclose(res["toPolar.y[1]"], math.sqrt(2) * DATA.VsOpenCircuit, rtol=1e-9)
    # phase voltages: sinusoids of that amplitude, phase 1 leads the rotor angle by pi/2
    v1 = res["smpm.vs[1]"]
    gamma = DATA.p * W_NOMINAL * res.t
    assert np.allclose(v1, math.sqrt(2) * DATA.VsOpenCircuit * np.cos(gamma + np.pi / 2), atol=1e-6)
    assert np.max(np.abs(res["smpm.is[1]"])) == 0.0


class HousingOnSupport(CurrentFedAtSpeed):
    """The same rig with the machine housing attached through ``support`` to a fixed flange."""

    def __init__(self, **kw):
        from vlvl.mechanics.rotational import Fixed
        super().__init__(machine=SM_PermanentMagnet(**DATA.parameters(), useSupport=True), **kw)
        self.housing = Fixed()
        self.connect(self.smpm.support, self.housing.flange)


def test_support_carries_the_reaction_torque():
    res = vl.compile(HousingOnSupport()).simulate(t_end=0.01, dt_out=1e-4)
    expected = 1.5 * DATA.p * DATA.psi_pm * 100.0
    assert np.allclose(res["smpm.tauElectrical"], expected, rtol=1e-6)
    assert np.allclose(res["smpm.support.tau"], expected, rtol=1e-6)   # cut torque at the support (MSL: airGap.support.tau = tauElectrical)
    assert np.allclose(res["smpm.tauShaft"], expected, rtol=1e-6)
