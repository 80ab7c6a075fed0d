"""EMA controller gains (Eq. 3 synthesis model): the imposed poles, checked on an independent
state-space model and on the simulated bench; force feedback filter; bad input."""
import math

import numpy as np
import pytest
from scipy import signal

from vlvl.core.errors import ParameterError
from vlvl.tvc.control import ema_gains, reflected_mass

from .bench import run, STEP


def closed_loop_matrix(g, p, J_m, M_s, K_s=0.0, D_s=0.0):
    """Closed loop of the rigid EMA written from the physics (not from the gain formulas).

    States: stroke x, stroke speed v, integral I of the speed error. Motor speed w = (2 pi/p) v;
    C = K_w (K_x (r - x) - w) + K_i I + K_ff r; (M_m + M_s) v' = (2 pi/p) C - K_s x - D_s v.
    """
    n = 2 * math.pi / p
    M = reflected_mass(J_m, p) + M_s
    # C = -K_w K_x x - K_w n v + K_i I  (+ terms in r)
    A = np.array([[0.0, 1.0, 0.0],
                  [(-n * g.K_w * g.K_x - K_s) / M, (-n * n * g.K_w - D_s) / M, n * g.K_i / M],
                  [-g.K_x, -n, 0.0]])
    B = np.array([[0.0], [n * (g.K_w * g.K_x + g.K_ff) / M], [g.K_x]])
    return A, B


CASES = [  # zeta, omega_n, omega_i, K_s, D_s
    (0.7, 40.3, 0.0, 0.0, 0.0),                       # the paper's P-P loops on Eq. 3
    (0.5, 25.0, 0.0, 0.0, 0.0),
    (0.7, 40.3, 2.0, 8.709e5 / 1.35 ** 2, 9.969e3 / 1.35 ** 2),   # bench: flex seal and integral pole
    (0.9, 60.0, 5.0, 2.0e5, 1.0e3),
]


@pytest.mark.parametrize("zeta,wn,wi,Ks,Ds", CASES)
def test_gains_place_the_imposed_poles(zeta, wn, wi, Ks, Ds):
    p, J_m, M_s = 0.01, 4.25e-3, 1400 / 1.35 ** 2
    g = ema_gains(zeta, wn, p, J_m, M_s, omega_i=wi, K_s=Ks, D_s=Ds)
    A, B = closed_loop_matrix(g, p, J_m, M_s, Ks, Ds)
    want = np.concatenate([np.roots([1, 2 * zeta * wn, wn * wn]), [-wi]])
    got = np.linalg.eigvals(A)
    assert np.sort_complex(got) == pytest.approx(np.sort_complex(want), abs=1e-7 * wn)
    # static gain 1 from x_ref to x (with the load compensation when there is a spring)
    if wi > 0 or Ks == 0:
        dc = (-np.array([[1.0, 0.0, 0.0]]) @ np.linalg.solve(A, B))[0, 0] if wi > 0 else None
        if dc is not None:
            assert dc == pytest.approx(1.0, rel=1e-9)
    if wi == 0 and Ks == 0:
        # paper form: second-order loop, K_w = 2 zeta w_n / a, K_x = w_n / (2 zeta b)
        a = (2 * math.pi / p) ** 2 / (reflected_mass(J_m, p) + M_s)
        assert g.K_w == pytest.approx(2 * zeta * wn / a, rel=1e-12)
        assert g.K_x == pytest.approx(wn / (2 * zeta * p / (2 * math.pi)), rel=1e-12)
        assert g.K_i == 0.0 and g.K_ff == 0.0


def test_bench_step_follows_the_designed_loop():
    # rigid transmission, no screw inertia, stiff structure: the simulated stroke is the step
    # response of the designed closed loop (3 poles + the zeros of the PI and the compensation)
    res = run(mpt="MptFunctional", pde="PdeL1", t_end=0.3, J_screw=0.0, c_struct=1.0e10, d_struct=2.0e5)
    from vlvl.tvc.parameters import EmaBenchParameters
    d = EmaBenchParameters(J_screw=0.0)
    L2 = d.L_arm ** 2
    g = ema_gains(d.zeta, d.omega_n, d.p, d.J_rotor, d.M_s, d.omega_i, K_s=d.K_flexseal / L2, D_s=d.D_flexseal / L2)
    A, B = closed_loop_matrix(g, d.p, d.J_rotor, d.M_s, d.K_flexseal / L2, d.D_flexseal / L2)
    sys_ = signal.StateSpace(A, B * STEP, np.array([[1.0, 0.0, 0.0]]), np.zeros((1, 1)))
    t = np.linspace(0, 0.3, 601)
    _, y, _ = signal.lsim(sys_, np.ones_like(t), t)
    x = np.interp(t, res.t, res["bus.x"])
    assert np.max(np.abs(x - y)) < 2e-3 * STEP          # structure 1e10 N/m: 0.2 % of the step
    # the designed loop overshoots and settles (numbers for the report)
    assert np.max(y) > STEP


def test_gains_refuse_unreachable_poles_and_bad_input():
    with pytest.raises(ParameterError, match="too large"):
        ema_gains(0.7, 40.0, 0.01, 4e-3, 768.0, omega_i=40.0)
    with pytest.raises(ParameterError, match="zeta must be > 0"):
        ema_gains(0.0, 40.0, 0.01, 4e-3, 768.0)
    with pytest.raises(ParameterError, match="stiffer or more damped"):
        ema_gains(0.7, 5.0, 0.01, 4e-3, 768.0, omega_i=0.5, K_s=1e9)


@pytest.mark.parametrize("kind", ["bandpass", "notch"])
def test_force_feedback_filter(kind):
    import vlvl as vl
    from vlvl.tvc.control import EmaController
    wf, zf, KF = 100.0, 0.5, 2.0e-3
    ctrl = EmaController(K_x=0.0, K_w=0.0, forceFeedback=True, K_F=KF, w_f=wf, zeta_f=zf, filter=kind)
    model = vl.compile(ctrl)
    sine = model.simulate(t_end=1.0, dt_out=1e-4,
                          inputs={"x_ref": 0.0, "x": 0.0, "w_m": 0.0, "F": lambda t: 1000.0 * math.sin(wf * t)})
    late = sine.t > 0.6
    amp = np.max(np.abs(sine["tau_ref"][late]))
    dc = model.simulate(t_end=1.0, dt_out=1e-3, inputs={"x_ref": 0.0, "x": 0.0, "w_m": 0.0, "F": 1000.0})
    if kind == "bandpass":
        assert amp == pytest.approx(KF * 1000.0, rel=2e-3)      # unit gain at the centre
        assert abs(dc.final("tau_ref")) < 1e-6                  # no static path: the static response is kept
        # in phase with the force at the centre: tau = -K_F F
        assert np.max(np.abs(sine["tau_ref"][late] + KF * 1000.0 * np.sin(wf * sine.t[late]))) < 5e-3 * KF * 1000
    else:
        assert amp < 2e-3 * KF * 1000.0                         # the notch rejects the centre
        assert dc.final("tau_ref") == pytest.approx(-KF * 1000.0, rel=1e-6)


def test_force_feedback_off_ignores_the_force():
    import vlvl as vl
    from vlvl.tvc.control import EmaController
    ctrl = EmaController(K_x=100.0, K_w=0.5, K_i=2.0, K_ff=30.0)
    res = vl.compile(ctrl).simulate(t_end=0.1, dt_out=1e-3, inputs={"x_ref": 0.01, "x": 0.0, "w_m": 0.2, "F": 5000.0})
    e_w = 100.0 * 0.01 - 0.2
    expected = 0.5 * e_w + 2.0 * e_w * res.t + 30.0 * 0.01
    assert np.max(np.abs(res["tau_ref"] - expected)) < 1e-9
