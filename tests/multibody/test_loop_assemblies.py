"""JointRRP and JointRRR with bodies on frame_ia / frame_im / frame_ib and a spring on the axis/bearing
flanges, against an independent Lagrangian solution of the same one-degree-of-freedom mechanism.

There is no MSL reference with loads on the assemblies' inner frames (ModelicaTest.MultiBody.Joints.JointRRP
is massless and static, see examples/msl), so the reference here is analytic: the closed-form kinematics of
the slider-crank and of the four-bar (circle intersections, written independently of vlvl's analytic loop
solution), the Lagrange equation ``M(q) q'' + 1/2 M'(q) q'^2 + V'(q) = 0`` of the crank angle, integrated by
scipy at rtol 1e-11. A wrong distribution of the frame_ia torque, of the frame_im/frame_ib forces or of the
axis force changes the crank motion; the comparison uses the 2e-3 tube of the MSL validation and a much
tighter absolute bound.
"""
import math

import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import vlvl
import vlvl as vl
from vlvl.apps.validation import compare_signal
from vlvl.mechanics import rotational as rot
from vlvl.mechanics import translational as tra
from vlvl.multibody import Body, Fixed, FixedTranslation, JointRRP, JointRRR, Revolute, World

G = 9.80665
TOL = dict(rtol=1e-9, atol=1e-11)

# slider-crank data (planar, x-y plane, gravity along -y)
RC = 0.2                  # crank length
CRANK = dict(m=2.0, r_CM=[0.1, 0.0, 0.0], I_11=1e-3, I_22=0.01, I_33=0.01)
ROD1 = [0.6, 0.1, 0.0]    # crank tip -> pin, in frame_ia (its length is the rod length)
L1 = math.hypot(0.6, 0.1)
ROD = dict(m=1.5, r_CM=[0.3, 0.05, 0.0], I_11=1e-3, I_22=0.045, I_33=0.045)   # at frame_ia, CoM mid-rod
PIN = dict(m=0.3, r_CM=[0.0, 0.0, 0.0])
SLIDER = dict(m=2.0, r_CM=[0.05, -0.02, 0.0])
RAIL = [1.2, 0.1, 0.0]    # frame_b of the assembly
ROD2 = [0.0, 0.1, 0.0]    # frame_ib -> pin
C_SPRING, S_REL0 = 300.0, 0.3


class LoadedSliderCrank(vl.Component):
    """Crank -> JointRRP (rod body on frame_ia, pin mass on frame_im, slider on frame_ib, spring on
    axis/bearing) -> rail fixed in the world."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.crank = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.4, fixed=True), w=vl.Start(6.0, fixed=True))
        self.crankBody = Body(**CRANK)
        self.tip = FixedTranslation(r=[RC, 0.0, 0.0])
        self.rail = Fixed(r=RAIL)
        self.jointRRP = JointRRP(rRod1_ia=ROD1, rRod2_ib=ROD2)
        self.rod = Body(**ROD)
        self.pin = Body(**PIN)
        self.slider = Body(**SLIDER)
        self.spring = tra.Spring(c=C_SPRING, s_rel0=S_REL0)
        self.connect(self.world.frame_b, self.crank.frame_a)
        self.connect(self.crank.frame_b, self.crankBody.frame_a, self.tip.frame_a)
        self.connect(self.tip.frame_b, self.jointRRP.frame_a)
        self.connect(self.rail.frame_b, self.jointRRP.frame_b)
        self.connect(self.jointRRP.frame_ia, self.rod.frame_a)
        self.connect(self.jointRRP.frame_im, self.pin.frame_a)
        self.connect(self.jointRRP.frame_ib, self.slider.frame_a)
        self.connect(self.jointRRP.bearing, self.spring.flange_a)
        self.connect(self.jointRRP.axis, self.spring.flange_b)


def _slider_crank_lagrangian():
    """Positions of every mass point / body angle as functions of the crank angle (independent geometry)."""
    q = ca.SX.sym("q")
    pa = ca.vertcat(RC * ca.cos(q), RC * ca.sin(q))
    y_pin = RAIL[1] + ROD2[1]
    x_pin = pa[0] + ca.sqrt(L1 ** 2 - (y_pin - pa[1]) ** 2)       # pin to the right of the crank tip
    alpha = ca.atan2(y_pin - pa[1], x_pin - pa[0])                   # direction of the rod
    a0 = math.atan2(ROD1[1], ROD1[0])                                # rRod1_ia's angle inside frame_ia
    psi = alpha - a0                                                 # orientation angle of frame_ia
    rc = ca.vertcat(ROD["r_CM"][0] * ca.cos(psi) - ROD["r_CM"][1] * ca.sin(psi),
                    ROD["r_CM"][0] * ca.sin(psi) + ROD["r_CM"][1] * ca.cos(psi))
    x_ib = x_pin - ROD2[0]
    s = RAIL[0] - x_ib                                               # prismatic coordinate (n_b = -x)
    points = [  # (mass, position, inertia about CoM, angle)
        (CRANK["m"], ca.vertcat(0.1 * ca.cos(q), 0.1 * ca.sin(q)), CRANK["I_33"], q),
        (ROD["m"], pa + rc, ROD["I_33"], psi),
        (PIN["m"], ca.vertcat(x_pin, y_pin), 0.0, 0.0),
        (SLIDER["m"], ca.vertcat(x_ib + SLIDER["r_CM"][0], RAIL[1] + SLIDER["r_CM"][1]), 0.0, 0.0),
    ]
    V = 0.5 * C_SPRING * (s - S_REL0) ** 2
    return q, points, V, s


def _pendulum_like_reference(q, points, V, q0, qd0, t_eval):
    """Integrate the Lagrange equation of a 1-DOF system given positions/angles as SX functions of q."""
    M = 0
    Vt = V
    for m, p, inertia, ang in points:
        dp = ca.jacobian(p, q)
        da = ca.jacobian(ang, q) if not isinstance(ang, float) else 0.0
        M = M + m * ca.dot(dp, dp) + inertia * da ** 2
        Vt = Vt + m * G * p[1]
    f = ca.Function("f", [q], [M, ca.jacobian(M, q), ca.jacobian(Vt, q)])
    E = ca.Function("E", [q], [M, Vt])

    def rhs(_, y):
        m, dm, dv = (float(v) for v in f(y[0]))
        return [y[1], -(0.5 * dm * y[1] ** 2 + dv) / m]

    sol = solve_ivp(rhs, (t_eval[0], t_eval[-1]), [q0, qd0], method="DOP853", rtol=1e-11, atol=1e-12,
                    t_eval=t_eval)
    return sol.y[0], sol.y[1], E


@pytest.fixture(scope="module")
def slider_crank():
    root = LoadedSliderCrank()
    res = vlvl.compile(root).simulate(t_end=2.0, dt_out=0.002, **TOL)
    return root, res


def test_loaded_jointrrp_matches_lagrangian(slider_crank):
    _, res = slider_crank
    q, points, V, s = _slider_crank_lagrangian()
    th, thd, E = _pendulum_like_reference(q, points, V, 0.4, 6.0, res.t)
    assert np.ptp(res["crank.phi"]) > 1.0                                  # a real motion, not a rest state
    for name, ref in (("crank.phi", th), ("crank.w", thd)):
        c = compare_signal(res.t, res[name], res.t, ref, name)
        assert c.passed, f"{name}: {c.max_deviation:.2e} of its scale"
        assert c.max_deviation < 1e-5
    assert np.max(np.abs(res["crank.phi"] - th)) < 1e-6
    s_ref = np.array([float(ca.Function("s", [q], [s])(v)) for v in th])
    assert np.max(np.abs(res["jointRRP.jointUSP.prismatic.s"] - s_ref)) < 1e-6
    # the spring on axis/bearing: its force is the prismatic drive force
    f_spring = C_SPRING * (res["jointRRP.jointUSP.prismatic.s"] - S_REL0)
    assert np.max(np.abs(res["spring.f"] - f_spring)) < 1e-9
    assert np.ptp(f_spring) > 20.0
    # the loaded rod frame carries the rod body's inertia forces (nonzero torque at frame_ia)
    assert np.max(np.abs(res["jointRRP.frame_ia.t"][:, 2])) > 0.1


def test_loaded_jointrrp_energy_and_loop(slider_crank):
    root, res = slider_crank
    th = res["crank.phi"]
    q, points, V, _ = _slider_crank_lagrangian()
    _, _, E = _pendulum_like_reference(q, points, V, 0.4, 6.0, res.t[:2])
    Et = np.array([0.5 * float(E(a)[0]) * w ** 2 + float(E(a)[1]) for a, w in zip(th, res["crank.w"])])
    assert np.ptp(Et) / np.max(np.abs(Et)) < 1e-7
    rod = res["jointRRP.frame_im.r_0"] - res["jointRRP.frame_a.r_0"]
    assert np.max(np.abs(np.linalg.norm(rod, axis=1) - L1)) < 1e-12
    # frame_ia points along the rod: rRod1_ia resolved in world is the rod vector
    R_ia = res["jointRRP.frame_ia.R"]
    rod_from_ia = np.einsum("kji,j->ki", R_ia, np.asarray(ROD1))
    assert np.max(np.abs(rod_from_ia - rod)) < 1e-12


# four-bar data (crank-rocker: s + l = 0.2 + 0.8 < p + q = 0.6 + 0.7)
PIVOT = [0.7, 0.0, 0.0]
COUPLER = [0.8, 0.0, 0.0]
ROCKER = [0.0, 0.6, 0.0]
COUPLER_BODY = dict(m=1.2, r_CM=[0.4, 0.0, 0.0], I_11=1e-3, I_22=0.064, I_33=0.064)
ROCKER_BODY = dict(m=0.9, r_CM=[0.0, 0.3, 0.0], I_11=0.027, I_22=1e-3, I_33=0.027)
TIP_MASS = dict(m=0.4, r_CM=[0.0, 0.0, 0.0], I_11=0.0, I_22=0.0, I_33=0.0)   # a point mass (frame_im rotates)
C_TORSION, PHI_REL0 = 4.0, 0.0


class LoadedFourbar(vl.Component):
    """Crank -> JointRRR (coupler on frame_ia, tip mass on frame_im, rocker on frame_ib, torsion spring
    on axis/bearing) -> rocker pivot fixed in the world."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.crank = Revolute(n=[0.0, 0.0, 1.0], phi=vl.Start(0.5, fixed=True), w=vl.Start(3.0, fixed=True))
        self.crankBody = Body(**CRANK)
        self.tip = FixedTranslation(r=[RC, 0.0, 0.0])
        self.pivot = Fixed(r=PIVOT)
        self.jointRRR = JointRRR(rRod1_ia=COUPLER, rRod2_ib=ROCKER, positiveBranch=True)
        self.coupler = Body(**COUPLER_BODY)
        self.tipMass = Body(**TIP_MASS)
        self.rocker = Body(**ROCKER_BODY)
        self.spring = rot.Spring(c=C_TORSION, phi_rel0=PHI_REL0)
        self.connect(self.world.frame_b, self.crank.frame_a)
        self.connect(self.crank.frame_b, self.crankBody.frame_a, self.tip.frame_a)
        self.connect(self.tip.frame_b, self.jointRRR.frame_a)
        self.connect(self.pivot.frame_b, self.jointRRR.frame_b)
        self.connect(self.jointRRR.frame_ia, self.coupler.frame_a)
        self.connect(self.jointRRR.frame_im, self.tipMass.frame_a)
        self.connect(self.jointRRR.frame_ib, self.rocker.frame_a)
        self.connect(self.jointRRR.bearing, self.spring.flange_a)
        self.connect(self.jointRRR.axis, self.spring.flange_b)


def _fourbar_lagrangian(sign):
    """Circle intersection of the coupler (|p_m - p_a| = L_c) and rocker (|p_m - P| = L_r) circles."""
    q = ca.SX.sym("q")
    pa = ca.vertcat(RC * ca.cos(q), RC * ca.sin(q))
    P = ca.DM(PIVOT[:2])
    Lc, Lr = COUPLER[0], ROCKER[1]
    d = P - pa
    dist = ca.norm_2(d)
    a = (Lc ** 2 - Lr ** 2 + dist ** 2) / (2 * dist)
    h = ca.sqrt(Lc ** 2 - a ** 2)
    ex = d / dist
    ey = ca.vertcat(-ex[1], ex[0])
    pm = pa + a * ex + sign * h * ey
    phi = ca.atan2(-(pm[0] - P[0]), pm[1] - P[1])          # rocker (0, Lr) rotated by phi about z
    psi = ca.atan2(pm[1] - pa[1], pm[0] - pa[0])           # coupler direction (COUPLER along x of frame_ia)
    points = [
        (CRANK["m"], ca.vertcat(0.1 * ca.cos(q), 0.1 * ca.sin(q)), CRANK["I_33"], q),
        (COUPLER_BODY["m"], pa + 0.4 * ca.vertcat(ca.cos(psi), ca.sin(psi)), COUPLER_BODY["I_33"], psi),
        (TIP_MASS["m"], pm, 0.0, 0.0),
        (ROCKER_BODY["m"], P + 0.5 * (pm - P), ROCKER_BODY["I_33"], phi),
    ]
    V = 0.5 * C_TORSION * (phi - PHI_REL0) ** 2
    return q, points, V, phi


@pytest.fixture(scope="module")
def fourbar():
    root = LoadedFourbar()
    res = vlvl.compile(root).simulate(t_end=2.0, dt_out=0.002, **TOL)
    return root, res


def test_loaded_jointrrr_matches_lagrangian(fourbar):
    _, res = fourbar
    phi_sim = res["jointRRR.jointUSR.revolute.phi"]
    # the assembly mode of positiveBranch=True is the upper intersection (rocker tip above the line a-P)
    q, points, V, phi = _fourbar_lagrangian(+1.0)
    phi_fun = ca.Function("phi", [q], [phi])
    assert abs(float(phi_fun(res["crank.phi"][0])) - phi_sim[0]) < 1e-12
    th, thd, E = _pendulum_like_reference(q, points, V, 0.5, 3.0, res.t)
    assert np.ptp(res["crank.phi"]) > 1.0
    for name, ref in (("crank.phi", th), ("crank.w", thd)):
        c = compare_signal(res.t, res[name], res.t, ref, name)
        assert c.passed and c.max_deviation < 1e-5, f"{name}: {c.max_deviation:.2e}"
    assert np.max(np.abs(res["crank.phi"] - th)) < 1e-6
    phi_ref = np.array([float(phi_fun(v)) for v in th])
    assert np.max(np.abs(phi_sim - phi_ref)) < 1e-6
    assert np.max(np.abs(res["spring.tau"] - C_TORSION * (phi_sim - PHI_REL0))) < 1e-9
    Et = np.array([0.5 * float(E(a)[0]) * w ** 2 + float(E(a)[1]) for a, w in zip(res["crank.phi"], res["crank.w"])])
    assert np.ptp(Et) / np.max(np.abs(Et)) < 1e-7


def test_jointrrr_loop_closes(fourbar):
    _, res = fourbar
    coupler = res["jointRRR.frame_im.r_0"] - res["jointRRR.frame_a.r_0"]
    rocker = res["jointRRR.frame_im.r_0"] - res["jointRRR.frame_b.r_0"]
    assert np.max(np.abs(np.linalg.norm(coupler, axis=1) - COUPLER[0])) < 1e-12
    assert np.max(np.abs(np.linalg.norm(rocker, axis=1) - ROCKER[1])) < 1e-12
    assert np.max(np.abs(res["jointRRR.frame_im.r_0"][:, 2])) < 1e-14     # planar
