"""Legs in the vehicle (no simulation): the contracts' new home and the old import path, Callisto's legs
slot, and the stowed legs taken out of the dry body so that the total mass properties do not change."""
import math

import numpy as np
import pytest

import vlvl
from vlvl.legs import LegGeometry, LegsAssembly, LegSimple, NoLegs, assembly_mass_properties
from vlvl.legs.interfaces import LegsContract
from vlvl.vehicles import Callisto
from vlvl.vehicles.callisto import CALLISTO_DRY_BODY


def test_contracts_moved_and_old_import_works():
    from vlvl.vehicles.interfaces import LegsContract as Old, NoLegs as OldNo
    assert Old is LegsContract and OldNo is NoLegs
    assert not NoLegs().partial and LegsContract.partial


def test_callisto_legs_slot():
    v = Callisto(enable_legs=True)
    legs = v.legsAssembly
    assert isinstance(legs, LegsAssembly) and legs.nLegs == 4
    assert [round(math.degrees(float(leg.azimuth))) for leg in legs.leg] == [0, 90, 180, 270]
    assert all(isinstance(leg, LegSimple) for leg in legs.leg)
    assert isinstance(Callisto(enable_legs=False).legsAssembly, NoLegs)
    assert isinstance(Callisto().legsAssembly, NoLegs)
    # an explicit assembly wins over the flag and is accounted for in the dry body too
    v2 = Callisto(legsAssembly=LegsAssembly(delays=[0.0, 0.1, 0.2, 0.3]))
    assert [float(leg.parameter_value("delay")) for leg in v2.legsAssembly.leg] == [0.0, 0.1, 0.2, 0.3]


def _inertia(d):
    return np.array([[d["I_11"], d.get("I_21", 0.0), d.get("I_31", 0.0)],
                     [d.get("I_21", 0.0), d["I_22"], d.get("I_32", 0.0)],
                     [d.get("I_31", 0.0), d.get("I_32", 0.0), d["I_33"]]])


def test_stowed_legs_come_out_of_the_dry_body():
    v = Callisto(enable_legs=True)
    dry = {k: v.dryBody.parameter_value(k) for k in ("m", "r_CM", "I_11", "I_22", "I_33", "I_21", "I_31", "I_32")}
    mL, rL, IL = assembly_mass_properties(LegGeometry(), [k * math.pi / 2 for k in range(4)], 0.0)
    assert mL == pytest.approx(160.0)
    assert dry["m"] == pytest.approx(CALLISTO_DRY_BODY["m"] - mL)
    # recombine: dry (without legs) + stowed legs = the documented dry vehicle
    m0, r0, I0 = CALLISTO_DRY_BODY["m"], np.asarray(CALLISTO_DRY_BODY["r_CM"]), _inertia(CALLISTO_DRY_BODY)
    m1, r1, I1 = dry["m"], np.asarray(dry["r_CM"], float), _inertia(dry)
    m = m1 + mL
    r = (m1 * r1 + mL * rL) / m
    I = I1 + IL
    for mk, rk in ((m1, r1), (mL, rL)):
        d = rk - r
        I = I + mk * (d @ d * np.eye(3) - np.outer(d, d))
    assert m == pytest.approx(m0) and np.allclose(r, r0, atol=1e-12) and np.allclose(I, I0, rtol=1e-12)


def test_bad_leg_geometry_is_rejected_with_a_clear_error():
    with pytest.raises(vlvl.VlvlError, match=r"l_secondary"):
        LegSimple(geometry=LegGeometry(l_secondary=0.5, _check=False))
    with pytest.raises(vlvl.VlvlError, match=r"lambda_latch"):
        LegGeometry(lambda_latch=2.0)
    with pytest.raises(vlvl.VlvlError, match=r"delays"):
        LegsAssembly(delays=[0.0, 0.1])
