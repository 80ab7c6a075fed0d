"""CompressionDamper (shock absorber of the primary strut): viscous in compression, free in extension."""
import math

import numpy as np
import pytest

import vlvl
from vlvl.core.errors import ParameterError
from vlvl.legs.strut_damper import CompressionDamper
from vlvl.mechanics.translational import Fixed, Mass


class Rig(vlvl.Component):
    def __init__(self, v0, d=1.0e4, m=10.0, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.damper = CompressionDamper(d=d)
        self.mass = Mass(m=m, s=vlvl.Start(1.0, fixed=True), v=vlvl.Start(v0, fixed=True))
        self.connect(self.fixed.flange, self.damper.flange_a)
        self.connect(self.damper.flange_b, self.mass.flange_a)


def test_compression_is_damped_exponentially_and_extension_is_free():
    d, m = 1.0e4, 10.0
    model = vlvl.compile(Rig(-1.0, d=d, m=m))
    res = model.simulate(t_end=2e-3, dt_out=1e-4, rtol=1e-10, atol=1e-12)
    # the law integrated independently: m dv/dt = -d v (1 - v / sqrt(v^2 + v_eps^2)) / 2
    from scipy.integrate import solve_ivp
    eps = 1e-3
    ref = solve_ivp(lambda t, v: -d / m * v * 0.5 * (1.0 - v / np.sqrt(v * v + eps ** 2)), (0.0, res.t[-1]), [-1.0],
                    t_eval=res.t, rtol=1e-12, atol=1e-14, method="DOP853")
    np.testing.assert_allclose(res["mass.v"], ref.y[0], rtol=1e-7)
    # |v| >> v_eps over the span: nearly the linear damper, v = v0 exp(-d t / m)
    np.testing.assert_allclose(res["mass.v"], -np.exp(-d * res.t / m), rtol=1e-4)
    assert np.all(res["damper.f"] < 0.0)                   # it resists the compression
    res = vlvl.compile(Rig(1.0, d=d, m=m)).simulate(t_end=1.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    # extension: f = d v (1 - v / sqrt(v^2 + v_eps^2)) / 2 ~ d v_eps^2 / (4 v) = 2.5 mN
    assert res["mass.v"][-1] == pytest.approx(1.0 - d * 1e-6 / 4 / m, rel=1e-6)


def test_zero_transition_width_is_refused():
    with pytest.raises(ParameterError, match="v_eps"):
        vlvl.compile(Rig(-1.0)).simulate(t_end=0.1, params={"damper.v_eps": 0.0})
