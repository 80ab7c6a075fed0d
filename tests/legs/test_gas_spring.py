"""GasSpring pushing a mass: force against the polytropic closed form, conserved energy with the
polytropic potential, and the stroke at rest where the gas force balances the ambient pressure."""
import numpy as np
import pytest

import vlvl
import vlvl as vl
from vlvl.legs import GasSpring
from vlvl.mechanics import translational as tra

A, P0, V0, N, PA, M = 1.0e-3, 6.0e5, 4.0e-4, 1.3, 1.0e5, 5.0


class GasPiston(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.fixed = tra.Fixed(s0=0.0)
        self.gas = GasSpring(A=A, p0=P0, V0=V0, n=N, p_amb=PA)
        self.mass = tra.Mass(m=M, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.connect(self.fixed.flange, self.gas.flange_a)
        self.connect(self.gas.flange_b, self.mass.flange_a)


def _potential(x):
    """-(work of the gas) from the stowed state."""
    return -(P0 * V0 / (N - 1.0) * (1.0 - (V0 / (V0 + A * x)) ** (N - 1.0)) - PA * A * x)


@pytest.fixture(scope="module")
def res():
    return vlvl.compile(GasPiston()).simulate(t_end=2.0, dt_out=5e-4, rtol=1e-10, atol=1e-12)


def test_force_is_the_polytropic_law(res):
    x = res["gas.x"]
    F = GasSpring.force(x, A, P0, V0, N, PA)
    assert np.max(np.abs(res["gas.F_p"] - F)) < 1e-9 * np.max(np.abs(F))
    assert np.max(np.abs(res["gas.p"] * res["gas.V"] ** N - P0 * V0 ** N)) < 1e-9 * P0 * V0 ** N
    assert res["gas.F_p"][0] == pytest.approx(A * (P0 - PA), rel=1e-12)
    assert np.min(res["gas.F_p"]) < 0.0           # the mass overshoots the equilibrium: the gas pulls back


def test_energy_is_conserved_and_equilibrium(res):
    x, v = res["gas.x"], res["mass.v"]
    E = 0.5 * M * v ** 2 + _potential(x)
    assert np.ptp(E) < 1e-7 * np.max(0.5 * M * v ** 2)
    # oscillation about the stroke where p = p_amb: V = V0 (p0/p_amb)^(1/n)
    x_eq = V0 * ((P0 / PA) ** (1.0 / N) - 1.0) / A
    assert np.min(x) < x_eq < np.max(x)
    # turning points: zero kinetic energy, so the potential is back to its start value (zero)
    k = int(np.argmax(x))
    assert 0.0 < res.t[k] < res.t[-1] and abs(_potential(x[k])) < 1e-6 * np.max(0.5 * M * v ** 2)
