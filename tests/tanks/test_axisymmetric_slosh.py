"""Slosh analog of axisymmetric tanks (spheres, domed cylinders) from the potential-flow Ritz solution,
against the exact cylinder, Budiansky's half-full sphere (refdata/slosh), the sphere's classical hinge
at its centre and the shallow / deep limits; Tank.sphere in a simulation."""
import csv
import re
from pathlib import Path

import numpy as np
import pytest

import vlvl as vl
from vlvl import multibody as mb
from vlvl.tanks import (Tank, axisymmetric_slosh, cylinder_slosh, domed_cylinder_contour, sphere_contour)
from vlvl.tanks.axisymmetric_slosh import slosh_modes

REF = Path(__file__).resolve().parents[1] / "data" / "refdata" / "slosh"
XI1 = 1.8411837813
G = 9.80665


def test_flat_cylinder_limit_is_the_exact_cylinder():
    with open(REF / "cylinder_first_mode_table.csv") as fh:
        rows = {float(r["h_over_R"]): r for r in csv.DictReader(fh)}
    c = domed_cylinder_contour(1.0, 3.0, dome=0.0)
    for hr in (0.25, 1.0, 2.0):
        s = axisymmetric_slosh(c, hr, rho=1000.0, g=G)
        ref = cylinder_slosh(1.0, hr, 1000.0, g=G).modes[0]
        md = s.modes[0]
        assert md.omega == pytest.approx(ref.omega, rel=1e-7)
        assert md.m / s.m_liq == pytest.approx(ref.m / (1000.0 * np.pi * hr), rel=1e-6)
        assert md.hinge_height == pytest.approx(ref.hinge_height, rel=1e-6)
        row = rows[hr]   # the independent table (6 digits)
        assert md.omega == pytest.approx(float(row["omega1_rad_s"]), rel=1e-5)
        assert md.m / s.m_liq == pytest.approx(float(row["m1_over_mliq"]), rel=1e-5)
        assert md.hinge_height == pytest.approx(float(row["hinge_above_bottom_over_R"]), rel=1e-5)


def test_half_full_sphere_against_budiansky():
    text = (REF / "SLOSH_REFERENCE.md").read_text()
    m = re.search(r"f1 = ([\d.]+) Hz for R = ([\d.]+) ft and g = ([\d.]+) ft/s", text)
    f1, R_ft, g_ft = (float(x) for x in m.groups())
    lam_ref = (2 * np.pi * f1) ** 2 * R_ft / g_ft          # omega^2 R / g = 1.565
    s = axisymmetric_slosh(sphere_contour(1.0), 1.0, rho=1000.0, g=1.0)
    lam = s.modes[0].omega ** 2
    assert lam == pytest.approx(lam_ref, rel=5e-3)          # measured 1.5602 (McIver 1989: 1.5601)
    # similarity: frequency scales with sqrt(g / R)
    s2 = axisymmetric_slosh(sphere_contour(3.048), 3.048, rho=1000.0, g=3.048)   # 10 ft, 10 ft/s2
    assert s2.modes[0].f == pytest.approx(np.sqrt(lam) / (2 * np.pi), rel=1e-6)
    assert abs(s2.modes[0].f - f1) / f1 < 3e-3


@pytest.mark.parametrize("hr", [0.1, 0.5, 1.0, 1.5, 1.8])
def test_sphere_hinge_is_at_the_centre_and_the_masses_add_up(hr):
    R = 0.8
    s = axisymmetric_slosh(sphere_contour(R), hr * R, rho=1141.0, g=G, n_modes=3)
    V = np.pi * (hr * R) ** 2 * (3 * R - hr * R) / 3
    assert s.m_liq == pytest.approx(1141.0 * V, rel=1e-10)
    h = hr * R
    assert s.h_liq == pytest.approx(R - 3 * (2 * R - h) ** 2 / (4 * (3 * R - h)), rel=1e-10)   # cap centroid
    # pressure on a spherical wall passes through the centre: hinge at the centre (wall term computed)
    for k, md in enumerate(s.modes):
        assert md.hinge_height == pytest.approx(R, abs=(1e-6 if k == 0 else 2e-3) * R)   # modes 2-3: Ritz error
    assert s.modes[0].omega < s.modes[1].omega < s.modes[2].omega
    assert 0 < sum(md.m for md in s.modes) < s.m_liq and s.m0 > 0


def test_sphere_limits_shallow_and_full():
    sph = sphere_contour(1.0)
    lam = [slosh_modes(sph, h, 1)[0][0] for h in (0.02, 0.5, 1.0, 1.5, 1.9)]
    assert lam[0] == pytest.approx(1.0, rel=0.02)           # a puddle: pendulum of length R
    assert all(np.diff(lam) > 0)                            # stiffer as the surface shrinks
    mass = [axisymmetric_slosh(sph, h, 1.0, g=1.0).modes[0].m / axisymmetric_slosh(sph, h, 1.0, g=1.0).m_liq
            for h in (0.02, 1.0, 1.9)]
    assert mass[0] == pytest.approx(1.0, abs=0.02) and mass[1] == pytest.approx(0.58, abs=0.01) and mass[2] < 0.05


def test_domed_cylinder_deep_fill_tends_to_the_deep_cylinder():
    R = 1.0
    c = domed_cylinder_contour(R, 4.0)                      # hemispherical ends, 6 m overall
    s = axisymmetric_slosh(c, 4.5, rho=1.0, g=1.0)
    md = s.modes[0]
    assert md.omega ** 2 * R == pytest.approx(XI1, rel=1e-4)
    assert md.m == pytest.approx(np.pi * R ** 3 * 2 / (XI1 * (XI1 ** 2 - 1)), rel=1e-3)
    assert 4.5 - md.hinge_height == pytest.approx(R / XI1, rel=1e-2)
    # hemispherical bottom, fill within it: the sphere of the same radius
    sph = axisymmetric_slosh(sphere_contour(R), 0.6, rho=1.0, g=1.0).modes[0]
    dom = axisymmetric_slosh(c, 0.6, rho=1.0, g=1.0).modes[0]
    assert dom.omega == pytest.approx(sph.omega, rel=1e-6) and dom.m == pytest.approx(sph.m, rel=1e-5)


def test_sphere_damping_correlation():
    R, nu, g = 1.0, 1e-6, G
    B = 1e4 / (2 * np.sqrt(2)) * nu * R ** -1.5 * g ** -0.5
    lo = axisymmetric_slosh(sphere_contour(R), 0.5, 1000.0, g=g, nu=nu).modes[0].zeta
    hi = axisymmetric_slosh(sphere_contour(R), 1.5, 1000.0, g=g, nu=nu).modes[0].zeta
    assert lo == pytest.approx(0.131 * B ** 0.359 * 2.0 / (2 * np.pi), rel=1e-12)
    assert hi == pytest.approx(0.131 * B ** 0.359 * (1 + 0.46 * 0.5) / (1.46 * 0.5) / (2 * np.pi), rel=1e-12)


class SphereRig(vl.Component):
    def __init__(self, tank, g, **kw):
        super().__init__(**kw)
        self.world = mb.World(g=g, n=[0.0, 0.0, -1.0])
        self.fixed = mb.Fixed()
        self.tank = tank
        from vlvl.blocks import BooleanConstant
        from vlvl.blocks.sources import Constant
        self.flow = Constant(k=0.0)
        self.off = BooleanConstant(k=False)
        self.connect(self.fixed.frame_b, self.tank.frame_a)
        self.connect(self.flow.y, self.tank.mdot)
        self.connect(self.off.y, self.tank.suppressSloshing)


def test_spherical_tank_simulates_its_table_under_another_gravity():
    R, rho, fill, a = 0.6, 1141.0, 0.75, 3.0
    tank = Tank.sphere(R, rho, fill0=fill, n_modes=1, theta_start=[[0.01, 0.0]], r_tank=[0.0, 0.0, 2.0])
    ref = axisymmetric_slosh(sphere_contour(R), fill, rho, g=a).modes[0]
    model = vl.compile(SphereRig(tank, g=a))
    res = model.simulate(t_end=6 * 2 * np.pi / ref.omega, dt_out=0.002)
    th = res["tank.theta1[1]"]
    i = np.flatnonzero((th[:-1] < 0) & (th[1:] >= 0))
    tc = res.t[i] - th[i] * (res.t[i + 1] - res.t[i]) / (th[i + 1] - th[i])
    omega = 2 * np.pi / np.mean(np.diff(tc))
    assert omega == pytest.approx(ref.omega, rel=5e-3)       # table at 9.81 m/s2, flown at 3 m/s2
    V = np.pi * fill ** 2 * (3 * R - fill) / 3
    assert res["tank.m_liq"][0] == pytest.approx(rho * V, rel=1e-9)
    assert res["tank.fill"][0] == pytest.approx(fill, rel=1e-3)
    # the hinge is at the sphere centre, 2 m + R above frame_a
    assert res["tank.pendulum1.h"][0] == pytest.approx(R, rel=1e-6)
    # at rest the liquid weighs on the structure at its centre of mass
    zc = R - 3 * (2 * R - fill) ** 2 / (4 * (3 * R - fill))
    assert res["tank.r_CM_liq[3]"][0] == pytest.approx(2.0 + zc, abs=2e-3 * R)


def test_bad_sphere_fills_are_rejected():
    with pytest.raises(vl.VlvlError, match=r"Tank.sphere: fill0 = 1.5 m must be within"):
        Tank.sphere(0.5, 1000.0, fill0=1.5)
    with pytest.raises(vl.VlvlError, match=r"fill_max .* < tank height"):
        Tank.sphere(0.5, 1000.0, fill_max=1.2)
