"""Small test benches for the legs (shared by the tests of tests/legs)."""
import vlvl as vl
from vlvl.legs import LegSimple, LegsAssembly
from vlvl.multibody import Body, Fixed, World

T_CMD = 0.1       # s, rising edge of deployCmd in every bench


class LegOnFixedStructure(vl.Component):
    """One LegSimple on a structure at rest, without gravity (the free-fall condition of paper §8.3 seen
    from the vehicle) unless ``g`` is given, command ``deployCmd``; ``deployed`` starts it latched."""

    def __init__(self, delay=0.05, g=0.0, deployed=False, **kw):
        super().__init__(**kw)
        self.world = World(g=g, n=[0.0, 0.0, -1.0])
        self.fixed = Fixed(r=[0.0, 0.0, 0.0])
        self.leg = LegSimple(delay=delay, deployed=deployed)
        self.deployCmd = vl.BooleanInput(description="Deployment command")
        self.connect(self.fixed.frame_b, self.leg.frame_struct)
        self.connect(self.deployCmd, self.leg.deployCmd)


VEHICLE = dict(m=3500.0, r_CM=[0.0, 0.0, 5.0], I_11=40000.0, I_22=40000.0, I_33=600.0)


class LegsOnFreeBody(vl.Component):
    """LegsAssembly (``len(delays)`` legs evenly spaced in azimuth, staggered delays) on a free rigid
    body in zero gravity: nothing external acts, so the total linear and angular momentum are
    invariants."""

    def __init__(self, delays=(0.0, 0.1, 0.2, 0.3), **kw):
        super().__init__(**kw)
        self.world = World(g=0.0, n=[0.0, 0.0, -1.0])
        self.body = Body(free=True, **VEHICLE)
        self.legsAssembly = LegsAssembly(nLegs=len(delays), delays=list(delays))
        self.deployCmd = vl.BooleanInput(description="Deployment command")
        self.connect(self.body.frame_a, self.legsAssembly.frame_struct)
        self.connect(self.deployCmd, self.legsAssembly.deployCmd)


def deploy_inputs():
    return {"deployCmd": lambda t: t >= T_CMD}
