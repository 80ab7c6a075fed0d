"""Power converters: two-level legs with freewheeling diodes, SignalPWM, SVPWM and intersective PWM
(switching instants exact, volt-seconds per period equal to the reference, diode commutation)."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.blocks.sources import Constant
from vlvl.electrical.analog import ConstantVoltage, Ground, Inductor, Resistor
from vlvl.electrical.multiphase import PotentialSensor
from vlvl.electrical.powerconverters import PWM, Polyphase2Level, SignalPWM, SinglePhase2Level

VDC = 50.0
F = 1000.0


class Leg(vl.Component):
    """One leg between +-VDC with an R-L load to ground, constant duty cycle."""

    def __init__(self, duty=0.3, **kw):
        super().__init__(**kw)
        self.vp = ConstantVoltage(V=VDC)
        self.vn = ConstantVoltage(V=VDC)
        self.ground = Ground()
        self.inverter = SinglePhase2Level()
        self.pwm = SignalPWM(useConstantDutyCycle=True, constantDutyCycle=duty, f=F)
        self.resistor = Resistor(R=10.0)
        self.inductor = Inductor(L=0.01, i=vl.Start(0.0, fixed=True))
        self.connect(self.vp.p, self.inverter.dc_p)
        self.connect(self.vp.n, self.vn.p, self.ground.p)
        self.connect(self.vn.n, self.inverter.dc_n)
        self.connect(self.pwm.fire, self.inverter.fire_p)
        self.connect(self.pwm.notFire, self.inverter.fire_n)
        self.connect(self.inverter.ac, self.resistor.p)
        self.connect(self.resistor.n, self.inductor.p)
        self.connect(self.inductor.n, self.ground.p)


@pytest.fixture(scope="module")
def leg_result():
    return vl.compile(Leg(duty=0.3)).simulate(t_end=0.004, dt_out=1e-5, rtol=1e-8, atol=1e-10)


def test_leg_switching_instants_are_exact(leg_result):
    res = leg_result
    v = res["inverter.ac.v"]
    k = np.flatnonzero(np.abs(np.diff(v)) > VDC)
    edges = res.t[k + 1]
    on = edges[np.diff(v)[k] > 0]
    off = edges[np.diff(v)[k] < 0]
    # turn-on at every period start (the first at the initial instant is no jump), off at k/f + d/f
    assert np.allclose(on, np.arange(1, 4) / F, atol=1e-12)
    assert np.allclose(off, (np.arange(0, 4) + 0.3) / F, atol=1e-12)


def test_leg_current_is_the_piecewise_exponential_solution(leg_result):
    # L di/dt = +-VDC - R i (ideal switches up to Ron = 1e-5): exact piecewise solution
    res = leg_result
    R, L = 10.0, 0.01
    tau = L / R
    t_sw = np.sort(np.concatenate([np.arange(0, 4) / F, (np.arange(0, 4) + 0.3) / F, [0.004]]))
    i, t0, out = 0.0, 0.0, {}
    for t1 in t_sw[1:]:
        u = VDC if (t0 * F) % 1.0 < 0.3 - 1e-9 else -VDC
        i = u / R + (i - u / R) * math.exp(-(t1 - t0) / tau)
        out[round(t1, 9)] = i
        t0 = t1
    for tk, ik in out.items():
        j = np.flatnonzero(np.abs(res.t - tk) < 1e-12)[0]
        assert res["inductor.i"][j] == pytest.approx(ik, abs=2e-6 * VDC / R)


def test_freewheeling_diode_takes_the_current(leg_result):
    # after the turn-off the inductor current (still positive, into the load) flows through diode_n;
    # once it has reversed, transistor_n carries it
    # (the blocked transistor_p and diode_p leak Goff * 2 VDC each from dc_p into the AC node)
    res = leg_result
    leak = 2 * 1e-5 * 2 * VDC
    i_load = res["inductor.i"]
    off = ~res["inverter.transistor_p.fire"].astype(bool)
    sel = off & (i_load > 1e-2)
    assert sel.any()
    assert np.allclose(res["inverter.diode_n.i"][sel], i_load[sel] - leak, rtol=0, atol=1e-8)
    assert np.max(np.abs(res["inverter.transistor_n.i"][sel])) < 1e-6
    sel = off & (i_load < -1e-2)
    assert sel.any()
    assert np.allclose(res["inverter.transistor_n.i"][sel], -i_load[sel] + leak, rtol=0, atol=1e-8)
    assert np.max(np.abs(res["inverter.diode_n.i"][sel])) < 1e-6


class Bridge(vl.Component):
    """Open-circuit three-phase bridge on +-VDC/2 driven by a constant reference phasor."""

    def __init__(self, u, pwm_type="SVPWM", f=1000.0, **kw):
        super().__init__(**kw)
        self.u1 = Constant(k=float(u[0]))
        self.u2 = Constant(k=float(u[1]))
        self.pwm = PWM(uMax=VDC, f=f, pwmType=pwm_type)
        self.inverter = Polyphase2Level(m=3)
        self.dcPos = ConstantVoltage(V=VDC / 2)
        self.dcNeg = ConstantVoltage(V=VDC / 2)
        self.ground = Ground()
        self.sensor = PotentialSensor(m=3)
        self.connect(self.u1.y, self.pwm.u[0])
        self.connect(self.u2.y, self.pwm.u[1])
        self.connect(self.pwm.fire_p, self.inverter.fire_p)
        self.connect(self.pwm.fire_n, self.inverter.fire_n)
        self.connect(self.dcPos.p, self.inverter.dc_p)
        self.connect(self.dcPos.n, self.dcNeg.p, self.ground.p)
        self.connect(self.dcNeg.n, self.inverter.dc_n)
        self.connect(self.inverter.ac, self.sensor.plug_p)


def _period_means(res, names, f, n):
    """Mean of piecewise-constant recorded signals over the carrier periods 0..n-1 (exact: trapezoids
    on rows that repeat a time at every jump)."""
    out = []
    for k in range(n):
        a, b = k / f, (k + 1) / f
        row = []
        for name in names:
            t, y = res.t, res[name]
            sel = (t >= a - 1e-15) & (t <= b + 1e-15)
            row.append(np.trapezoid(y[sel], t[sel]) * f)
        out.append(row)
    return np.array(out)


@pytest.mark.parametrize("pwm_type,mag", [("SVPWM", 0.55), ("Intersective", 0.45)])
@pytest.mark.parametrize("angle_deg", [10.0, 75.0, 200.0])
def test_three_phase_pwm_mean_phasor_equals_reference(pwm_type, mag, angle_deg):
    # one sector of each parity (sector 0, 1, 3); mag in units of VDC, inside each linear range
    ang = math.radians(angle_deg)
    u = mag * VDC * np.array([math.cos(ang), math.sin(ang)])
    res = vl.compile(Bridge(u, pwm_type)).simulate(t_end=2e-3, dt_out=1e-4)
    phi = _period_means(res, [f"sensor.phi[{k}]" for k in (1, 2, 3)], 1000.0, 2)
    c = np.cos(2 * np.pi * np.arange(3) / 3)
    s = np.sin(2 * np.pi * np.arange(3) / 3)
    phasor = np.column_stack([2 / 3 * phi @ c, 2 / 3 * phi @ s])
    assert np.allclose(phasor, u[None, :], atol=1e-6 * VDC)
    # leg potentials are two-level: +-VDC/2 (leakage through Goff shifts them by < 1e-6 V)
    for k in (1, 2, 3):
        assert np.allclose(np.abs(res[f"sensor.phi[{k}]"]), VDC / 2, atol=1e-6)


def test_svpwm_switches_each_leg_once_on_and_off_per_period_in_even_sectors():
    res = vl.compile(Bridge([0.5 * VDC, 0.0])).simulate(t_end=3e-3, dt_out=1e-4)
    for k in (1, 2, 3):
        v = res[f"sensor.phi[{k}]"]
        jumps = np.count_nonzero(np.abs(np.diff(v)) > VDC / 2)
        assert jumps == 6, k      # 3 periods x (on + off)


def test_pwm_type_is_checked():
    with pytest.raises(vl.VlvlError, match="pwmType"):
        PWM(pwmType="sawtooth")
