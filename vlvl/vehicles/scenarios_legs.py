"""Legs deployment scenario for ``vlvl run`` (provider of ``vlvl.apps.scenarios``: ``SCENARIOS``, ``MODELS``).

``callisto-legs`` (after paper §8.3, Fig. 34): CALLISTO falls freely from 13 m (origin of F_S, the
base), at rest, upright (null Euler angles 3-2-1 and rates), engine off, no aerodynamics, attitude
uncontrolled (no RCS, no TVC). The deployment command rises at 0.1 s; leg ``k`` receives it with a
sequential delay of ``0.1 (k - 1)`` s (legs 1..4 at azimuths 0, 90, 180, 270 deg about ``z_S``), so
the legs are released at 0.1, 0.2, 0.3 and 0.4 s. The run stops at 1.5 s, before the feet reach the
ground (about 1.6 s; there is no ground contact model here, ``NoContact``).

Legs: :func:`~vlvl.vehicles.callisto.callisto_legs` geometry (assumed, ``docs/legs.md``), tanks of the
reference configuration (full, no flow without thrust). What to look at: ``lambda`` per leg, the body
rates (each unfolding leg kicks the vehicle; the angular momentum of the whole system stays zero,
so the rates return to zero once the four identical legs are latched), the Euler angles left behind,
strut strokes and pneumatic forces, latch states and the foot heights.

Model ``callisto-legs``: ``Callisto(enable_legs=True)`` (no delays).
"""
from __future__ import annotations

from ..core.scenario import Scenario
from .callisto import Callisto

#: Start height of the base (m), command time (s) and per-leg delay (s), paper §8.3.
DROP_HEIGHT = 13.0
T_COMMAND = 0.1
LEG_DELAY = 0.1
N_LEGS = 4


def callisto_legs_drop():
    """Callisto with legs (delays ``0, 0.1, 0.2, 0.3`` s), at rest 13 m above the ground."""
    from ..legs import LegsAssembly
    return Callisto(enable_legs=True, legsAssembly=LegsAssembly(delays=[LEG_DELAY * k for k in range(N_LEGS)]),
                    r_0_start=[0.0, 0.0, DROP_HEIGHT])


def _deploy_command(t):
    return t >= T_COMMAND


def _plots():
    lb = "legsAssembly.bus"
    return [
        ("Deployment angle lambda per leg (command 0.1 s, +0.1 s per leg)", [f"{lb}.lambda"]),
        ("Angular rate of the vehicle in F_S (attitude uncontrolled)", ["bus.kinematics.w"]),
        ("Attitude: Euler angles 3-2-1 (psi, theta, phi)", ["bus.kinematics.euler"]),
        ("Primary strut stroke per leg", [f"{lb}.stroke"]),
        ("Pneumatic strut force F_p per leg", [f"{lb}.F_strut"]),
        ("Released (command arrived) and latched per leg", [f"{lb}.released", f"{lb}.latched"]),
        ("Foot height above the ground (world z) per leg",
         [f"{lb}.r_foot_0[{k},3]" for k in range(1, N_LEGS + 1)]),
        ("Height of the F_S origin and centre of mass in F_S", ["bus.kinematics.r_0", "bus.mass.r_CM"]),
    ]


def _callisto_legs() -> Scenario:
    return Scenario(
        name="callisto-legs",
        description="Callisto legs deployment in free fall from 13 m (paper Fig. 34): command at 0.1 s, "
                    "+0.1 s per leg, no aerodynamics, attitude uncontrolled; lambda per leg, body rates",
        build=callisto_legs_drop,
        inputs={"deployCmd": _deploy_command, "Thrust": [0.0, 0.0, 0.0], "beta1": 0.0, "beta2": 0.0,
                "F_rcs": [0.0, 0.0, 0.0], "T_rcs": [0.0, 0.0, 0.0]},
        t_end=1.5,
        dt_out=0.005,
        plots=_plots(),
    )


MODELS = {
    "callisto-legs": lambda: Callisto(enable_legs=True),
}

SCENARIOS = {
    "callisto-legs": _callisto_legs,
}
