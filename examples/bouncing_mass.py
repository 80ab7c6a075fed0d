"""A point mass falling on the ground and bouncing with a coefficient of restitution.

Released from ``h = 1 m`` at rest; at every impact (``h < 0``) the velocity is
re-initialized to ``-e * pre(v)``. The impact times are known in closed form
(``t1 = sqrt(2 h0 / g)``, then ``t_{k+1} = t_k + 2 v_k / g`` with
``v_{k+1} = e v_k``), which makes this a small event-handling benchmark.

Run ``python examples/bouncing_mass.py`` to compile it, simulate 3 s and print
the events.
"""
from __future__ import annotations

import os
import sys

if __package__ in (None, ""):  # allow `python examples/bouncing_mass.py` from a checkout
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import numpy as np

import vlvl as vl


class BouncingMass(vl.Component):
    """Point mass falling on the ground with coefficient of restitution e."""

    e = vl.Parameter(0.8, min=0.0, max=1.0, description="Coefficient of restitution")
    g = vl.Parameter(9.81, unit="m/s2", description="Gravity")
    h = vl.Variable(1.0, unit="m", fixed=True, description="Height")
    v = vl.Variable(0.0, unit="m/s", fixed=True, description="Vertical velocity")

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -self.g)
        self.when(self.h < 0, self.reinit(self.v, -self.e * self.pre(self.v)), description="impact")


def build() -> BouncingMass:
    """The bouncing mass with default parameters (h0 = 1 m, e = 0.8, g = 9.81 m/s2)."""
    return BouncingMass()


def bounce_times(n, h0=1.0, e=0.8, g=9.81):
    """Exact times of the first ``n`` impacts."""
    t = [np.sqrt(2 * h0 / g)]
    v = g * t[0]
    for _ in range(n - 1):
        v *= e
        t.append(t[-1] + 2 * v / g)
    return np.array(t)


if __name__ == "__main__":
    model = vl.compile(build())
    print(model.summary())
    res = model.simulate(t_end=3.0, dt_out=0.01)
    print(res)
    print("stats:", {k: (round(v, 4) if isinstance(v, float) else v) for k, v in res.stats.items()})
    t_ev = np.array([t for t, _ in res.events])
    exact = bounce_times(len(t_ev))
    for k, (te, tx) in enumerate(zip(t_ev, exact)):
        print(f"  impact {k + 1:2d}: t = {te:.9f} s   exact {tx:.9f} s   error {te - tx:+.1e} s")
