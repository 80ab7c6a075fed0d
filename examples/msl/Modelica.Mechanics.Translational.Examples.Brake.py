"""Modelica.Mechanics.Translational.Examples.Brake: a sliding mass stopped by a brake, with and without support.

mass1 (m=1, s0=0, v0=1 m/s) -> brake (fn_max=1 N, no support, flange_b open); mass2 (same) -> brake1
(fn_max=1 N, use_support=True, support on a Fixed at 0). One Step(height=2, startTime=0.1) drives
f_normalized of both (not clipped: fn = 2 N). Defaults mu_pos=[0, 0.5], peak=1, cgeo=1, v_small=1e-3.
Expected: free until 0.1 s, then forward sliding with a deceleration of 1 m/s2, stuck from 1.1 s at s = 0.6 m.
"""
import vlvl as vl
from vlvl.blocks.sources import Step
from vlvl.mechanics.translational import Brake, Fixed, Mass


class BrakeExample(vl.Component):
    def __init__(self, **kw):
        super().__init__(**kw)
        self.mass1 = Mass(m=1.0, s=vl.Start(0.0, fixed=True), v=vl.Start(1.0, fixed=True))
        self.brake = Brake(fn_max=1.0)
        self.mass2 = Mass(m=1.0, s=vl.Start(0.0, fixed=True), v=vl.Start(1.0, fixed=True))
        self.brake1 = Brake(fn_max=1.0, use_support=True)
        self.fixed = Fixed(s0=0.0)
        self.step = Step(height=2.0, startTime=0.1, offset=0.0)
        self.connect(self.mass1.flange_b, self.brake.flange_a)
        self.connect(self.mass2.flange_b, self.brake1.flange_a)
        self.connect(self.brake1.support, self.fixed.flange)
        self.connect(self.step.y, self.brake.f_normalized, self.brake1.f_normalized)


def build():
    return BrakeExample()


if __name__ == "__main__":
    from _runner import main
    raise SystemExit(main(__file__))
