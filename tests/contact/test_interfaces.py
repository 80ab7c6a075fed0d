"""Contract location, the Ground environment lookup and its parameter checks."""
import math

import numpy as np
import pytest

import vlvl as vl
from vlvl.contact import ContactContract, Ground, GroundForce, NoContact
from vlvl.multibody import Body, World


def test_contract_moved_and_old_import_still_works():
    from vlvl.vehicles import interfaces as old
    from vlvl.vehicles import ContactContract as ContactFromVehicles
    assert old.ContactContract is ContactContract and old.NoContact is NoContact
    assert ContactFromVehicles is ContactContract


class _Alone(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World(n=[0.0, 0.0, -1.0])
        self.body = Body(free=True, m=1.0, r_CM=[0.0, 0.0, 0.0])
        self.groundForce = GroundForce()
        self.connect(self.body.frame_a, self.groundForce.frame_a)


def test_ground_force_without_ground_is_a_clear_error():
    with pytest.raises(vl.VlvlError, match="needs an environment Ground"):
        vl.compile(_Alone())


@pytest.mark.parametrize("kw, what", [(dict(offGroundAxis=4), "offGroundAxis"), (dict(sequence=(1, 2)), "sequence"),
                                      (dict(angles=[0.0, 0.1]), "angles")])
def test_ground_parameters_are_checked(kw, what):
    with pytest.raises(vl.VlvlError, match=what):
        Ground(**kw)


def test_ground_frame_follows_the_prescribed_deck_motion():
    """frame_b of a rolling and heaving deck: position, orientation and their exact derivatives."""
    A, f, roll = 0.3, 0.25, math.radians(5.0)

    class Deck(vl.Component):
        def __init__(self, **kw):
            super().__init__(**kw)
            self.world = World(n=[0.0, 0.0, -1.0])
            self.ground = Ground(moving=True, heave_amplitude=A, heave_frequency=f, roll_amplitude=roll,
                                 roll_frequency=f, r_0=[1.0, 2.0, 0.5])

    res = vl.compile(Deck()).simulate(t_end=2.0, dt_out=0.1)
    w = 2 * math.pi * f
    t = res.t
    assert res["ground.frame_b.r_0[3]"] == pytest.approx(0.5 + A * np.sin(w * t), abs=1e-12)
    assert res["ground.frame_b.v_0[3]"] == pytest.approx(A * w * np.cos(w * t), abs=1e-12)
    assert res["ground.frame_b.a_0[3]"] == pytest.approx(-A * w ** 2 * np.sin(w * t), abs=1e-12)
    phi = roll * np.sin(w * t)                              # roll about x_G: R[2,3] = sin(phi)
    assert res["ground.frame_b.R[2,3]"] == pytest.approx(np.sin(phi), abs=1e-12)
    assert res["ground.frame_b.w[1]"] == pytest.approx(roll * w * np.cos(w * t), abs=1e-12)
    assert res["ground.frame_b.z[1]"] == pytest.approx(-roll * w ** 2 * np.sin(w * t), abs=1e-12)


def test_ground_declares_its_slab_for_the_3d_scene():
    import vlvl as vl
    from .models import PointOnGround
    model = vl.compile(PointOnGround(r_0=(0.0, 0.0, 1.0)))
    frames = {vf.frame: (path, vf) for path, vf in model.flat.visuals}
    path, vf = frames["ground"]
    assert path == "ground" and vf.parent == "world"
    assert vf.translation == ("frame_b.r_0[1]", "frame_b.r_0[2]", "frame_b.r_0[3]")
    res = model.simulate(t_end=0.01, dt_out=0.01)
    assert res["ground.frame_b.r_0[3]"][-1] == 0.0
