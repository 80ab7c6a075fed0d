"""MSL machine loss laws (Eqs. 20-23): closed forms, the C1 regularization at 0, and IDAS runs through a
speed reversal and zero current at the default tolerances (issue 8 / issue 11)."""
import math

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.electrical.analog import Ground
from vlvl.electrical.machines import SM_PermanentMagnet, SM_PermanentMagnetData, TerminalBox
from vlvl.electrical.machines.losses import (LINEAR_FRACTION, current_law, friction_torque,
                                             permanent_magnet_torque, speed_law, stray_load_torque)
from vlvl.electrical.multiphase import SineVoltage, Star
from vlvl.mechanics.rotational import Inertia

W = ca.SX.sym("w")
I2 = ca.SX.sym("i2")


def _fn(expr, *args):
    f = ca.Function("f", list(args), [expr, ca.jacobian(expr, args[0])])
    return lambda *v: tuple(float(x) for x in f(*v))


@pytest.mark.parametrize("power", [0.0, 0.5, 1.0, 1.5, 2.0, 3.0])
def test_speed_law_is_msl_outside_and_c1_at_the_border(power):
    wref = 157.08
    f = _fn(speed_law(W, wref, power), W)
    for w in (0.01 * wref, 0.3 * wref, wref, 2.5 * wref):
        assert f(w)[0] == pytest.approx((w / wref) ** power, rel=1e-14)
        assert f(-w)[0] == pytest.approx(-(w / wref) ** power, rel=1e-14)
    wl = LINEAR_FRACTION * wref
    # value and slope continuous at the border (C1), finite slope and value 0 at w = 0
    v_in, s_in = f(wl * (1 - 1e-12))
    v_out, s_out = f(wl * (1 + 1e-12))
    assert v_in == pytest.approx(v_out, rel=1e-9)
    assert s_in == pytest.approx(s_out, rel=1e-6, abs=1e-9 * v_out / wl)
    v0, s0 = f(0.0)
    assert v0 == 0.0 and math.isfinite(s0)
    # dissipative inside: sign(f) = sign(w)
    for x in np.linspace(-1, 1, 41)[1:-1]:
        assert f(x * wl)[0] * x >= 0.0


@pytest.mark.parametrize("power", [0.5, 1.0, 1.5, 2.0])
def test_current_law_is_msl_outside_and_smooth_at_zero_current(power):
    iref = 100.0
    f = _fn(current_law(I2, iref, power), I2)
    for i in (1.0, 30.0, 100.0, 250.0):
        assert f(i * i)[0] == pytest.approx((i / iref) ** power, rel=1e-12)
    il = LINEAR_FRACTION * iref
    assert f(il ** 2 * (1 - 1e-12))[0] == pytest.approx(f(il ** 2 * (1 + 1e-12))[0], rel=1e-9)
    assert f(il ** 2 * (1 - 1e-12))[1] == pytest.approx(f(il ** 2 * (1 + 1e-12))[1], rel=1e-6)
    v0, s0 = f(0.0)
    assert v0 == 0.0 and math.isfinite(s0)


def test_loss_torques_eqs_20_to_23_closed_forms():
    # Eq. 20/21: friction, Eq. 23: permanent magnet losses, MSL stray load law; numbers at w = 100 rad/s
    pref, wref, a = 120.0, 157.08, 1.5
    tau = _fn(friction_torque(W, pref, wref, a), W)
    assert tau(100.0)[0] == pytest.approx(-pref / wref * (100.0 / wref) ** a, rel=1e-14)
    assert tau(-100.0)[0] == pytest.approx(+pref / wref * (100.0 / wref) ** a, rel=1e-14)
    wl = 1e-3 * wref       # MSL's linear region of the friction
    assert tau(0.5 * wl)[0] == pytest.approx(-pref / wref * (wl / wref) ** a * 0.5, rel=1e-12)
    irms2 = 60.0 ** 2
    sl = _fn(stray_load_torque(W, I2, 80.0, 100.0, wref, 0.5), W, I2)
    assert sl(100.0, irms2)[0] == pytest.approx(-80.0 / wref * 0.36 * (100.0 / wref) ** 0.5, rel=1e-13)
    pm = _fn(permanent_magnet_torque(W, I2, 50.0, 0.3, 100.0, 1.5, wref, 0.5), W, I2)
    expect = -50.0 / wref * (0.3 + 0.7 * 0.6 ** 1.5) * (100.0 / wref) ** 0.5
    assert pm(100.0, irms2)[0] == pytest.approx(expect, rel=1e-13)
    # PM losses at zero current: the current independent part c only
    assert pm(100.0, 0.0)[0] == pytest.approx(-50.0 / wref * 0.3 * (100.0 / wref) ** 0.5, rel=1e-13)


class ReversingRig(vl.Component):
    """PMSM (MSL data) fed by a 5 Hz symmetric voltage, star point of the machine left open (MSL
    topology: TerminalBox starpoint unconnected), small load inertia: the rotor swings back and forth."""

    def __init__(self, losses=True, open_star=True, power_w=0.5, power_i=1.5, **kw):
        super().__init__(**kw)
        data = SM_PermanentMagnetData()
        extra = {}
        if losses:
            extra = dict(friction_PRef=50.0, friction_power_w=power_w, strayLoad_PRef=50.0,
                         strayLoad_power_w=power_w, pm_PRef=50.0, pm_c=0.2, pm_power_I=power_i,
                         pm_power_w=power_w)
        self.smpm = SM_PermanentMagnet(**{**data.parameters(), **extra}, useFriction=losses, useStrayLoad=losses,
                                       usePermanentMagnetLosses=losses)
        self.source = SineVoltage(m=3, V=20.0, f=5.0)
        self.star = Star(m=3)
        self.ground = Ground()
        self.terminalBox = TerminalBox()
        self.load = Inertia(J=0.01)
        self.connect(self.source.plug_n, self.star.plug_p)
        self.connect(self.star.pin_n, self.ground.p)
        self.connect(self.source.plug_p, self.terminalBox.plugSupply)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        if not open_star:
            self.groundM = Ground()
            self.connect(self.terminalBox.starpoint, self.groundM.p)
        self.connect(self.smpm.flange, self.load.flange_a)


@pytest.mark.parametrize("power_w,power_i", [(0.5, 1.5), (1.5, 0.5)])
def test_machine_with_losses_integrates_through_speed_reversal_at_default_tolerances(power_w, power_i):
    res = vl.compile(ReversingRig(power_w=power_w, power_i=power_i)).simulate(t_end=0.5, dt_out=1e-3)
    w = res["smpm.wMechanical"]
    assert np.count_nonzero(np.diff(np.sign(w[np.abs(w) > 1e-3]))) >= 3      # several speed reversals
    assert w.min() < -10.0 and w.max() > 10.0
    for name in ("lossPowerFriction", "lossPowerStrayLoad", "lossPowerPermanentMagnet"):
        assert res[f"smpm.{name}"].min() >= -1e-9, name     # losses are dissipative, also through w = 0
    # open star point: the phase currents have no zero sequence
    i_s = np.column_stack([res[f"smpm.is[{k}]"] for k in (1, 2, 3)])
    assert np.max(np.abs(i_s.sum(axis=1))) <= 1e-9 * max(1.0, np.max(np.abs(i_s)))
    assert np.max(np.abs(res["smpm.i_0_s"])) <= 1e-9


def test_open_and_grounded_star_point_give_the_same_motion():
    # with a symmetric supply the zero sequence carries no current: star point open (MSL) == grounded
    a = vl.compile(ReversingRig(losses=False, open_star=True)).simulate(t_end=0.3, dt_out=1e-3)
    b = vl.compile(ReversingRig(losses=False, open_star=False)).simulate(t_end=0.3, dt_out=1e-3)
    wa, wb = a["smpm.wMechanical"], b["smpm.wMechanical"]
    assert np.max(np.abs(wa - wb)) <= 1e-4 * np.max(np.abs(wa))


class CoreLossRig(ReversingRig):
    """ReversingRig with the stator core losses as well (star point open)."""

    def __init__(self, **kw):
        vl.Component.__init__(self, **kw)
        data = SM_PermanentMagnetData()
        extra = dict(friction_PRef=50.0, friction_power_w=0.5, statorCore_PRef=20.0, pm_PRef=50.0, pm_c=0.2,
                     pm_power_I=1.5, pm_power_w=0.5)
        self.smpm = SM_PermanentMagnet(**{**data.parameters(), **extra}, useFriction=True, useStatorCore=True,
                                       usePermanentMagnetLosses=True)
        self.source = SineVoltage(m=3, V=20.0, f=5.0)
        self.star = Star(m=3)
        self.ground = Ground()
        self.terminalBox = TerminalBox()
        self.load = Inertia(J=0.01)
        self.connect(self.source.plug_n, self.star.plug_p)
        self.connect(self.star.pin_n, self.ground.p)
        self.connect(self.source.plug_p, self.terminalBox.plugSupply)
        self.connect(self.terminalBox.plug_sp, self.smpm.plug_sp)
        self.connect(self.terminalBox.plug_sn, self.smpm.plug_sn)
        self.connect(self.smpm.flange, self.load.flange_a)


def test_open_star_point_zero_sequence_is_not_a_state():
    # i0 = sum(is)/3 and the open star's sum(is) = 0 together say i0 = 0: the alias stage exposes
    # that linear constraint (vlvl.core.alias.expose_linear_constraints), so i_0_s is no state
    model = vl.compile(CoreLossRig())
    states = model.states()
    assert "smpm.i_0_s" not in states
    assert sorted(states) == ["load.phi", "load.w", "smpm.idq_sr[1]", "smpm.idq_sr[2]"]
    grounded = vl.compile(ReversingRig(losses=False, open_star=False)).states()
    assert "smpm.i_0_s" in grounded          # star point grounded: the zero sequence current is a state


def test_machine_with_core_losses_through_reversals_at_default_tolerances():
    # before the zero-sequence fix the event re-solve was singular here ("the new mode is singular")
    res = vl.compile(CoreLossRig()).simulate(t_end=0.3, dt_out=1e-3)
    w = res["smpm.wMechanical"]
    assert np.count_nonzero(np.diff(np.sign(w[np.abs(w) > 1e-3]))) >= 2
    assert res["smpm.lossPowerStatorCore"].min() >= 0.0
    assert np.max(np.abs(res["smpm.i_0_s"])) <= 1e-9
