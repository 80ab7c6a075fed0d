"""A chain of ``n`` point masses coupled by nonlinear spring-dampers (benchmark model).

::

    Fixed |--S1--[M1]--S2--[M2]-- ... --Sn--[Mn]

Each coupling is a :class:`NonlinearSpring`: a hardening spring
``f = c*s_rel + c3*s_rel**3`` with a linear damper ``d*v_rel`` in parallel
(``v_rel = der(s_rel)``). Initially the last mass is displaced by 0.05 m
(fixed start); every other mass is at rest at 0 (guess starts), so the last
spring is stretched and a wave runs down the chain.

Because ``der(s_rel)`` is taken of a quantity that is also fixed by the mass
positions, the model needs index reduction (dummy derivatives), like a chain
of MSL ``SpringDamper`` components. The free ``flange_b`` of the last mass is
left unconnected on purpose (zero force); the compiler reports it as a warning.

Run ``python examples/chain.py [n]`` to compile it, simulate 1 s and print
the summary and solver statistics.
"""
from __future__ import annotations

import os
import sys

if __package__ in (None, ""):  # allow `python examples/chain.py` from a checkout
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import vlvl as vl
from vlvl.mechanics.translational import Fixed, Mass, PartialCompliant


class NonlinearSpring(PartialCompliant):
    """Hardening spring with a parallel linear damper: ``f = c*s_rel + c3*s_rel**3 + d*v_rel``.

    Parameters
    ----------
    c : N/m
        Linear stiffness.
    c3 : N/m3
        Cubic stiffness.
    d : N.s/m
        Damping constant.
    Variables
    ---------
    v_rel : m/s
        Relative velocity (= der(s_rel)).
    """

    partial = False
    c = vl.Parameter(1000.0, unit="N/m", min=0.0, description="Linear spring constant")
    c3 = vl.Parameter(1e5, unit="N/m3", min=0.0, description="Cubic spring constant")
    d = vl.Parameter(0.05, unit="N.s/m", min=0.0, description="Damping constant")
    v_rel = vl.Variable(0.0, unit="m/s", description="Relative velocity (= der(s_rel))")

    def equations(self):
        super().equations()
        self.eq(self.v_rel, self.der(self.s_rel))
        self.eq(self.f, self.c * self.s_rel + self.c3 * self.s_rel ** 3 + self.d * self.v_rel)


class Chain(vl.Component):
    """``n`` masses of ``m`` kg in a row, the first one tied to a fixed point."""

    def __init__(self, n: int = 100, m: float = 0.1, s_last: float = 0.05, **kw):
        super().__init__(**kw)
        if n < 1:
            raise ValueError("Chain needs at least one mass")
        self.fixed = Fixed()
        springs, masses = [], []
        for k in range(n):
            last = k == n - 1
            # the last spring carries the whole initial stretch: give it a consistent guess
            springs.append(NonlinearSpring(s_rel=vl.Guess(s_last if last else 0.0)))
            masses.append(Mass(m=m,
                               s=vl.Start(s_last, fixed=True) if last else vl.Guess(0.0),
                               v=vl.Guess(0.0)))
        self.spring = springs
        self.mass = masses
        self.connect(self.fixed.flange, springs[0].flange_a)
        for k in range(n):
            self.connect(springs[k].flange_b, masses[k].flange_a)
            if k + 1 < n:
                self.connect(masses[k].flange_b, springs[k + 1].flange_a)


def build(n: int = 100) -> Chain:
    """The acausal assembly: ``n`` masses (0.1 kg) and ``n`` nonlinear springs."""
    return Chain(n=n)


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100
    model = vl.compile(build(n))
    print(model.summary())
    res = model.simulate(t_end=1.0, dt_out=1e-3)
    print(res)
    print("stats:", {k: (round(v, 4) if isinstance(v, float) else v) for k, v in res.stats.items()})
    print(f"final positions: mass[1].s = {res.final('mass[1].s'):.6g} m, "
          f"mass[{n}].s = {res.final(f'mass[{n}].s'):.6g} m")
