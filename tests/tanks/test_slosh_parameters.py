"""Slosh analog parameters against the analytic cylinder table (refdata/slosh) and the paper's Eqs. 1-2."""
import csv
from pathlib import Path

import numpy as np
import pytest

import vlvl as vl
from vlvl.tanks import check_static_properties, cylinder_slosh, cylinder_tank_table, derive_rigid_part

TABLE = Path(__file__).resolve().parents[1] / "data" / "refdata" / "slosh" / "cylinder_first_mode_table.csv"


def _table():
    with open(TABLE) as fh:
        rows = list(csv.DictReader(fh))
    return {float(r["h_over_R"]): {k: float(v) for k, v in r.items()} for r in rows}


@pytest.mark.parametrize("h_over_r", [0.25, 1.0, 2.0])
def test_first_mode_against_cylinder_table(h_over_r):
    ref = _table()[h_over_r]
    R = 1.0
    s = cylinder_slosh(R, h_over_r * R, rho=1000.0, g=9.80665, nu=1e-6)
    mode = s.modes[0]
    assert mode.omega == pytest.approx(ref["omega1_rad_s"], rel=1e-2)
    assert mode.m / s.m_liq == pytest.approx(ref["m1_over_mliq"], rel=1e-2)
    assert mode.l == pytest.approx(ref["l1_over_R"] * R, rel=1e-2)
    assert mode.hinge_height == pytest.approx(ref["hinge_above_bottom_over_R"] * R, rel=1e-2)
    assert mode.zeta == pytest.approx(ref["zeta_MikishevDorozhkin"], rel=1e-2)


def test_similarity_in_radius():
    ref = _table()[1.0]
    R = 0.55                      # CALLISTO-size tank radius
    s = cylinder_slosh(R, R, rho=1141.0, g=9.80665)
    assert s.modes[0].omega == pytest.approx(ref["omega1_rad_s"] / np.sqrt(R), rel=1e-3)
    assert s.modes[0].l == pytest.approx(ref["l1_over_R"] * R, rel=1e-3)


def test_pendulum_length_is_g_over_omega_squared_and_deep_limit():
    s = cylinder_slosh(1.0, 10.0, rho=1000.0, g=9.80665, n_modes=3)
    for mode in s.modes:
        assert mode.l == pytest.approx(9.80665 / mode.omega ** 2, rel=1e-12)
    assert s.modes[0].omega ** 2 * 1.0 / 9.80665 == pytest.approx(1.8411837813, rel=1e-6)   # tanh -> 1
    assert s.modes[0].omega < s.modes[1].omega < s.modes[2].omega


@pytest.mark.parametrize("n_modes", [0, 1, 2, 3])
def test_static_properties_hold_exactly(n_modes):
    tab = cylinder_tank_table(0.55, np.linspace(0.05, 3.0, 12), rho=1141.0, n_modes=n_modes)
    # Eq. 1 and 2 to 1e-12 at every fill level
    check_static_properties(tab["m_liq"], tab["h_liq"], tab["m0"], tab["h0"], tab["m"], tab["h"], tab["l"],
                            rtol=1e-12)
    assert np.all(tab["m0"] > 0)


def test_violated_data_set_is_rejected_with_the_row():
    tab = cylinder_tank_table(0.55, [0.5, 1.0, 1.5], rho=1141.0)
    m0 = tab["m0"].copy()
    m0[1] *= 1.01
    with pytest.raises(vl.ParameterError, match="Eq. 1 violated at table row 1"):
        check_static_properties(tab["m_liq"], tab["h_liq"], m0, tab["h0"], tab["m"], tab["h"], tab["l"])
    h0 = tab["h0"].copy()
    h0[2] += 0.01
    with pytest.raises(vl.ParameterError, match="Eq. 2 violated at table row 2"):
        check_static_properties(tab["m_liq"], tab["h_liq"], tab["m0"], h0, tab["m"], tab["h"], tab["l"])


def test_rigid_part_derived_from_the_other_entries():
    tab = cylinder_tank_table(0.55, [0.5, 1.0], rho=1141.0, n_modes=2)
    m0, h0 = derive_rigid_part(tab["m_liq"], tab["h_liq"], tab["m"], tab["h"], tab["l"])
    assert np.allclose(m0, tab["m0"], rtol=1e-14) and np.allclose(h0, tab["h0"], rtol=1e-14)


def test_bad_geometry_is_an_error():
    with pytest.raises(vl.ParameterError, match="h = -1"):
        cylinder_slosh(1.0, -1.0, rho=1000.0)
    with pytest.raises(vl.ParameterError, match="n_modes = 4"):
        cylinder_slosh(1.0, 1.0, rho=1000.0, n_modes=4)
