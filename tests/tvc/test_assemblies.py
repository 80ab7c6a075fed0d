"""Assemblies: EngineBay slots, Ema re-exports, EmaBody ports by family, bad compliance argument."""
import numpy as np
import pytest

import vlvl as vl
from vlvl.core.errors import ModelDefinitionError, SlotError
from vlvl.tvc import EmaBody, EngineBay, MotorL1, MptBasic, PdeL1, PdeL2
from vlvl.tvc.assemblies import Ema


def test_engine_bay_holds_two_pdes():
    bay = EngineBay(pde1=PdeL1(), pde2=PdeL2())
    res = vl.compile(bay).simulate(t_end=0.05, dt_out=1e-4, inputs={"tau_ref1": 3.0, "tau_ref2": -2.0})
    assert np.max(np.abs(res["pde1.tau"] - 3.0)) < 1e-12
    assert res.final("pde2.tau") == pytest.approx(-2.0, rel=1e-3)      # second-order lag settled
    assert isinstance(EngineBay().pde1, PdeL2)                          # default level 2


def test_slot_refuses_a_non_pde():
    with pytest.raises(SlotError, match="MotorL1 is not a PdeContract variant"):
        EngineBay(pde1=MotorL1())


def test_ema_body_ports_follow_the_motor_family():
    body = EmaBody(motor=MotorL1(), mpt=MptBasic())
    assert body.interface == "torque"
    assert "tau_ref" in body.ports() and "plug_sp" not in body.ports()
    ema = Ema(motor=MotorL1(), mpt=MptBasic())
    for name in ("x_ref", "tau_cmd", "tau_ref", "flange_b", "support", "bus"):
        assert name in ema.ports()


def test_ema_body_needs_a_structural_compliance():
    from vlvl.mechanics.translational import Spring
    with pytest.raises(ModelDefinitionError, match="needs a StructuralCompliance"):
        EmaBody(compliance=Spring())
