"""Contracts of vlvl.tvc: the move of TvcContract/NoTvc, the interface-family check."""
import pytest

import vlvl
from vlvl.core.errors import SlotError
from vlvl.tvc import interfaces as ti


def test_tvc_contract_moved_and_reexported():
    from vlvl.vehicles import NoTvc as NoTvcV, TvcContract as TvcV
    from vlvl.vehicles.interfaces import NoTvc as NoTvcI, TvcContract as TvcI
    assert TvcV is TvcI is ti.TvcContract
    assert NoTvcV is NoTvcI is ti.NoTvc
    assert ti.TvcContract.partial and not ti.NoTvc.partial


def test_tvc_package_does_not_import_vehicles():
    import subprocess
    import sys
    code = "import sys, vlvl.tvc; print(any(m.startswith('vlvl.vehicles') for m in sys.modules))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def _fake(name, family):
    return type(name, (), {"interface": family})


@pytest.mark.parametrize("pde,motor,fam", [("PdeL1", "MotorL1", "torque"), ("PdeL2", "MotorL1", "torque"),
                                           ("PdeL3", "MotorL2", "phase"), ("PdeL4", "MotorL3", "phase")])
def test_family_check_accepts_matching_pairs(pde, motor, fam):
    fp = "torque" if pde in ("PdeL1", "PdeL2") else "phase"
    fm = "torque" if motor == "MotorL1" else "phase"
    assert ti.check_family(_fake(pde, fp), _fake(motor, fm)) == fam


def test_family_check_refuses_with_both_names_and_fitting_levels():
    with pytest.raises(SlotError) as err:
        ti.check_family(_fake("PdeL4", "phase"), _fake("MotorL1", "torque"), "bench.ema")
    msg = str(err.value)
    for word in ("bench.ema", "PdeL4", "MotorL1", "PdeL1 or PdeL2", "MotorL2 or MotorL3"):
        assert word in msg
    assert isinstance(err.value, vlvl.VlvlError)


def test_family_check_refuses_a_variant_without_family():
    with pytest.raises(SlotError, match="declares no interface family"):
        ti.check_family(_fake("MyPde", None), _fake("MotorL1", "torque"))


def test_contract_families():
    assert ti.MotorTorqueContract.interface == ti.PdeTorqueContract.interface == "torque"
    assert ti.MotorPhaseContract.interface == ti.PdePhaseContract.interface == "phase"
    for c in (ti.MptContract, ti.MotorContract, ti.PdeContract, ti.MotorPhaseContract, ti.PdePhaseContract):
        assert c.partial
