"""Rotational.Sources.Position (exact and MSL's filtered form) and MultiBody.Parts.Mounting1D."""
import math

import numpy as np
import pytest
from scipy import signal

import vlvl as vl
from vlvl.blocks import Constant, Ramp, Sine
from vlvl.mechanics.rotational import Fixed, Inertia, Position, Torque


class Driven(vl.Component):
    def __init__(self, src, **kw):
        super().__init__()
        self.src = src
        self.pos = Position(**kw)
        self.j = Inertia(J=0.2)
        self.connect(self.src.y, self.pos.phi_ref)
        self.connect(self.pos.flange, self.j.flange_a)


def test_filtered_position_is_msl_bessel_filter():
    f_crit = 5.0
    model = vl.compile(Driven(Ramp(height=2.0, duration=0.5, startTime=0.1), f_crit=f_crit))
    res = model.simulate(t_end=1.0, dt_out=0.001, rtol=1e-10, atol=1e-12)
    wc = 2 * math.pi * f_crit
    # phi / phi_ref = 1 / (1 + (af/wc) s + (bf/wc^2) s^2), af = 1.3617, bf = 0.6180 (MSL constants);
    # scipy's lsim is exact for the piecewise-linear ramp
    tg = np.linspace(0.0, 1.0, 1001)
    _, ref, _ = signal.lsim(signal.lti([1.0], [0.6180 / wc ** 2, 1.3617 / wc, 1.0]),
                            np.clip((tg - 0.1) / 0.5, 0.0, 1.0) * 2.0, tg)
    assert np.max(np.abs(np.interp(tg, res.t, res["pos.phi"]) - ref)) < 1e-8
    assert res["pos.phi"][0] == 0.0 and res["pos.w"][0] == 0.0          # phi = phi_ref initially, w from start
    # the source supplies the torque that accelerates the inertia: J a = -flange.tau
    assert np.max(np.abs(-res["pos.flange.tau"] - 0.2 * res["pos.a"])) < 1e-9
    assert np.max(np.abs(res["pos.a"])) > 10.0


def test_exact_position_with_support_reaction():
    class OnSupport(vl.Component):
        def __init__(self):
            super().__init__()
            self.src = Sine(amplitude=0.3, f=2.0)
            self.pos = Position(exact=True, use_support=True)
            self.j = Inertia(J=0.2)
            self.housing = Fixed(phi0=0.0)
            self.connect(self.src.y, self.pos.phi_ref)
            self.connect(self.pos.flange, self.j.flange_a)
            self.connect(self.pos.support, self.housing.flange)

    res = vl.compile(OnSupport()).simulate(t_end=1.0, dt_out=0.001, rtol=1e-10, atol=1e-12)
    w = 2 * math.pi * 2.0
    t = res.t
    assert np.max(np.abs(res["j.phi"] - 0.3 * np.sin(w * t))) < 1e-9
    assert np.max(np.abs(res["pos.flange.tau"] - 0.2 * 0.3 * w * w * np.sin(w * t))) < 1e-8
    assert np.max(np.abs(res["pos.support.tau"] + res["pos.flange.tau"])) < 1e-12
    assert np.all(res["pos.w"] == 0.0) and np.all(res["pos.a"] == 0.0)     # MSL dummies in exact mode
    with pytest.raises(vl.ParameterError, match="f_crit = 0.0 must be greater than 0.0 Hz"):
        Position(f_crit=0.0)


class MotorOnFreeBody(vl.Component):
    """A 1-D rotor driven by a constant torque whose housing is mounted on a free body (no gravity)."""

    def __init__(self, n):
        super().__init__()
        from vlvl.multibody import Body, Mounting1D, World
        self.world = World(g=0.0)
        self.body = Body(free=True, m=3.0, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=1.5, I_33=2.0)
        self.mount = Mounting1D(n=n)
        self.tq = Torque(use_support=True)
        self.k = Constant(k=1.0)
        self.rotor = Inertia(J=0.5)
        self.connect(self.k.y, self.tq.tau)
        self.connect(self.tq.flange, self.rotor.flange_a)
        self.connect(self.tq.support, self.mount.flange_b)
        self.connect(self.mount.frame_a, self.body.frame_a)


@pytest.mark.parametrize("axis, k, inertia", [([0.0, 0.0, 1.0], 3, 2.0), ([0.0, 2.0, 0.0], 2, 1.5)])
def test_mounting1d_puts_the_reaction_torque_on_the_body(axis, k, inertia):
    res = vl.compile(MotorOnFreeBody(axis)).simulate(t_end=1.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    t = res.t
    # rotor: J w' = tau; body about the (principal) axis: I w' = -tau: angular momentum stays zero
    assert np.max(np.abs(res["rotor.w"] - t / 0.5)) < 1e-10
    assert np.max(np.abs(res[f"body.w_a[{k}]"] + t / inertia)) < 1e-10
    others = [i for i in (1, 2, 3) if i != k]
    assert max(np.max(np.abs(res[f"body.w_a[{i}]"])) for i in others) < 1e-12
    assert np.max(np.abs(res["body.v_0[1]"])) < 1e-12                   # no force from the mounting
    assert np.max(np.abs(res["mount.flange_b.phi"])) == 0.0
