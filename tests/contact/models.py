"""Small models for the contact tests: a free point mass (Body at its centre of mass) on one GroundForce."""
import numpy as np

import vlvl as vl
from vlvl.contact import Ground, GroundForce
from vlvl.multibody import Body, World

G = 9.80665


def slope_axes(alpha):
    """World components of the ground axes x_G (down the slope for alpha > 0) and z_G (normal) of
    ``Ground(angles=[0, alpha, 0])``."""
    c, s = np.cos(alpha), np.sin(alpha)
    return np.array([c, 0.0, -s]), np.array([s, 0.0, c])


class PointOnGround(vl.Component):
    """A mass ``m`` (a Body with its centre of mass at frame_a) in contact through one GroundForce."""

    def __init__(self, m=10.0, g=G, r_0=(0.0, 0.0, 0.0), v_0=(0.0, 0.0, 0.0), ground=None, contact=None, **kw):
        super().__init__(**kw)
        self.world = World(g=g, n=[0.0, 0.0, -1.0])
        self.ground = ground if ground is not None else Ground()
        self.body = Body(free=True, m=m, r_CM=[0.0, 0.0, 0.0], I_11=1.0, I_22=1.0, I_33=1.0,
                         r_0_start=list(r_0), v_0_start=list(v_0))
        self.groundForce = GroundForce(**(contact or {}))
        self.connect(self.body.frame_a, self.groundForce.frame_a)


def contact_intervals(res, name="groundForce.contact"):
    """(t_start, t_end) of each contact interval, from the event rows of the result."""
    t, c = res.t, res[name] > 0.5
    out, t_on = [], (t[0] if c[0] else None)
    for k in range(1, len(t)):
        if c[k] and not c[k - 1]:
            t_on = t[k]
        elif c[k - 1] and not c[k]:
            out.append((t_on, t[k]))
            t_on = None
    return out
