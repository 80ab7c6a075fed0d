"""MSL fidelity of sampled and filter blocks, and finite Jacobians where a magnitude starts at zero.

* ``ZeroOrderHold``/``Sampler`` sample at the initial time (MSL ``when {sampleTrigger, initial()}``):
  the first output row is ``u(t_start)``.
* ``CriticalDamping`` is MSL's block (``alpha = sqrt(2^(1/n) - 1)``); ``Filter`` is MSL's
  ``Blocks.Continuous.Filter(analogFilter=CriticalDamping)`` (``alpha = sqrt(10^(3/(10 n)) - 1)``,
  exactly -3 dB at ``f_cut``). Both step responses are checked against the closed form.
* ``sqrt(a^2 + b^2)`` with ``a = b = 0`` at the start (a space-phasor magnitude) initializes and
  integrates: the derivative of ``sqrt``/``atan2`` at their singular point is taken as 0, not NaN.
"""
import math

import casadi as ca
import numpy as np
import pytest

import vlvl as vl
from vlvl.blocks import CriticalDamping, Filter, Integrator, Sampler, Step, ZeroOrderHold, Cosine


class Hold(vl.Component):
    def __init__(self, block):
        super().__init__()
        self.src = Cosine(f=1.3, amplitude=2.0, offset=0.5)
        self.hold = block
        self.connect(self.src.y, self.hold.u)


@pytest.mark.parametrize("cls", [ZeroOrderHold, Sampler])
@pytest.mark.parametrize("start", [0.0, 0.25])
def test_hold_samples_at_the_initial_time(cls, start):
    T = 0.1
    res = vl.compile(Hold(cls(samplePeriod=T, startTime=start))).simulate(
        t_end=1.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    t, y = res.t, res["hold.y"]
    u = lambda tt: 0.5 + 2.0 * np.cos(2 * math.pi * 1.3 * tt)     # noqa: E731
    assert t[0] == 0.0 and y[0] == pytest.approx(u(0.0), abs=1e-12)     # the first row: u(t_start) = 2.5
    k = np.floor(np.maximum(t - start, 0.0) / T + 1e-6)
    t_sample = np.where(t < start, 0.0, start + k * T)                  # held from t_start until startTime
    away = np.abs((t - start) / T - np.round((t - start) / T)) > 1e-6
    assert np.max(np.abs(y - u(t_sample))[away]) < 1e-9
    assert res.final("hold.count") == np.floor((1.0 - start) / T - 1e-9) + 1     # samples before t_end


class StepFilter(vl.Component):
    def __init__(self, filt):
        super().__init__()
        self.step = Step(height=1.0, startTime=0.0)
        self.f = filt
        self.connect(self.step.y, self.f.u)


def _two_pole_step(t, w):
    return 1.0 - np.exp(-w * t) * (1.0 + w * t)


@pytest.mark.parametrize("which, alpha", [("CriticalDamping", math.sqrt(2 ** 0.5 - 1)),
                                          ("Filter", math.sqrt(10 ** 0.15 - 1))])
def test_critical_damping_constants_and_step_response(which, alpha):
    f = 2.0
    blk = CriticalDamping(n=2, f=f, initType="InitialState") if which == "CriticalDamping" else \
        Filter(order=2, f_cut=f, init="InitialState")
    res = vl.compile(StepFilter(blk)).simulate(t_end=1.0, dt_out=0.002, rtol=1e-10, atol=1e-12)
    w = 2 * math.pi * f / alpha
    t = res.t
    assert np.max(np.abs(res["f.y"] - _two_pole_step(t, w))) < 1e-8
    # gain at the cut-off frequency: |H|^2 = (1 + alpha^2)^-n
    gain_db = -10 * 2 * math.log10(1 + alpha ** 2)
    assert gain_db == pytest.approx(-3.0103 if which == "CriticalDamping" else -3.0, abs=1e-4)


def test_filter_constant_is_msl_filter_constant_and_gain_and_initial_output():
    assert Filter(order=2).alpha == pytest.approx(0.64229086, abs=1e-8)      # refdata MODELS.md figure
    assert Filter(order=3, normalized=False).alpha == 1.0
    blk = Filter(order=2, f_cut=1.0, gain=3.0, init="InitialOutput", y_start=math.sqrt(2.0))
    res = vl.compile(StepFilter(blk)).simulate(t_end=2.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    assert res["f.y"][0] == pytest.approx(math.sqrt(2.0), abs=1e-10)
    assert res["f.x[1]"][0] == pytest.approx(1.0, abs=1e-10)       # der(x1) = 0 at the start: x1 = u
    assert res.final("f.y") == pytest.approx(3.0, abs=2e-3)        # DC gain 3 after ~12 time constants
    with pytest.raises(vl.ModelDefinitionError, match="analogFilter = 'Bessel'"):
        Filter(analogFilter="Bessel")
    with pytest.raises(vl.ParameterError, match="f_cut = 0.0 must be greater than 0.0 Hz"):
        Filter(f_cut=0.0)


class Magnitude(vl.Component):
    """``y = sqrt(a^2 + b^2)`` and ``phi = atan2(b, a)`` of two states that start at 0."""

    def __init__(self):
        super().__init__()
        self.c1 = Cosine(f=1.0)
        self.c2 = Cosine(f=1.0, amplitude=2.0)
        self.a = Integrator(k=2 * math.pi, initType="InitialState", y_start=0.0)
        self.b = Integrator(k=2 * math.pi, initType="InitialState", y_start=0.0)
        self.connect(self.c1.y, self.a.u)
        self.connect(self.c2.y, self.b.u)
        self.r = vl.Variable(0.0)
        self.phi = vl.Variable(0.0)
        self.lag = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.r, ca.sqrt(self.a.y ** 2 + self.b.y ** 2))
        self.eq(self.phi, ca.atan2(self.b.y, self.a.y))
        self.eq(0.1 * self.der(self.lag), self.r - self.lag)


def test_magnitude_starting_at_zero_initializes_and_integrates():
    model = vl.compile(Magnitude())
    res = model.simulate(t_end=1.0, dt_out=0.01, rtol=1e-10, atol=1e-12)
    t = res.t
    s = np.sin(2 * math.pi * t)
    assert np.max(np.abs(res["r"] - math.sqrt(5.0) * np.abs(s))) < 1e-6
    # first-order lag of sqrt(5)|sin(2 pi t)| (T = 0.1 s), by quadrature of the convolution
    tq = np.linspace(0.0, 1.0, 20001)
    lag = np.exp(-tq / 0.1) * np.cumsum(np.exp(tq / 0.1) * math.sqrt(5.0) * np.abs(np.sin(2 * math.pi * tq))) \
        * (tq[1] - tq[0]) / 0.1
    assert res.final("lag") == pytest.approx(lag[-1], rel=2e-4)
    # the Jacobian at the start point is finite (0/0 of d sqrt would be NaN)
    w0 = np.zeros(len(model.reduced.unknowns))
    J = np.asarray(ca.DM(model.f_jac(w0, model.layout.p_values, np.zeros(model.layout.nd),
                                     np.zeros(len(model.layout.uin)), 0.0)).full())
    assert np.all(np.isfinite(J))


def test_guard_keeps_values_and_nan_of_negative_sqrt():
    from vlvl.core.singular import guard_singular
    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    e = [ca.sqrt(x), ca.atan2(y, x) + ca.sqrt(x ** 2 + y ** 2), x - y]
    g = guard_singular(e)
    assert g[2] is e[2]                                   # untouched expressions stay the same objects
    f0 = ca.Function("f0", [x, y], [ca.vertcat(*e)])
    f1 = ca.Function("f1", [x, y], [ca.vertcat(*g)])
    for p in [(0.3, -0.7), (2.0, 5.0), (0.0, 0.0)]:
        assert np.allclose(np.asarray(f0(*p)).ravel(), np.asarray(f1(*p)).ravel(), atol=0, rtol=0)
    assert np.isnan(float(f1(-1.0, 0.0)[0]))             # sqrt of a negative number stays NaN
    jac = ca.Function("j", [x, y], [ca.jacobian(ca.vertcat(*g), ca.vertcat(x, y))])
    assert np.all(np.isfinite(np.asarray(jac(0.0, 0.0))))
