"""Scenario ``ema-step``: the single-EMA test bench of paper §8.2 (provider of ``vlvl.apps.scenarios``).

One electro-mechanical actuator (:class:`~vlvl.tvc.assemblies.EmaTestBench`: EMA controller, PDE,
motor, roller screw, structural compliance, load sensor) between a fixed anchorage and the engine
load (Vega P80 nozzle inertia about the pivot on the flex seal, through the lever arm); no rocket.
The stroke command is a 10 mm step at t = 0. Parameters: :mod:`vlvl.tvc.parameters` (public Vega P80
figures and documented assumptions, table in ``docs/tvc.md``).

Variants of ``ema-step``: MotorL1 (EM L1), MptBasic (inertia, viscous friction, nut-screw
stiffness), PdeL2 (second-order torque loop, Eq. 24). ``ema-step-advanced`` uses MptAdvanced
(Stribeck friction with stick/slip, backlash with preload). Other combinations:
``EmaTestBench(mpt=..., motor=..., pde=...)`` in a user script (``vlvl run file.py:Name``).

Plots: commanded vs actual stroke (at the nut and at the engine attachment), motor speed, motor
torque (C* and C_em) and current, actuator force.
"""
from __future__ import annotations

from ..core.scenario import Scenario
from ..tvc.assemblies import EmaTestBench
from ..tvc.mpt import MptAdvanced, MptBasic
from ..tvc.parameters import EmaBenchParameters
from ..tvc.pde import PdeL2

PLOTS = [
    ("Stroke: command x_ref, nut x, engine attachment x_load", ["bus.x_ref", "bus.x", "bus.x_load"]),
    ("Motor speed", ["bus.w_m"]),
    ("Motor torque: demanded C* and electromagnetic C_em", ["bus.tau_cmd", "bus.tau_em"]),
    ("Motor quadrature current", ["bus.i_q"]),
    ("Actuator force on the engine (load sensor)", ["bus.F"]),
]


class EmaStepBench(EmaTestBench):
    """``ema-step`` root model: MotorL1, MptBasic, PdeL2 on the engine load."""

    def __init__(self, **kw):
        super().__init__(mpt=MptBasic, pde=PdeL2, **kw)


class EmaStepBenchAdvanced(EmaTestBench):
    """``ema-step-advanced`` root model: MotorL1, MptAdvanced, PdeL2 on the engine load."""

    def __init__(self, **kw):
        super().__init__(mpt=MptAdvanced, pde=PdeL2, **kw)


def _ema_step() -> Scenario:
    return Scenario(
        name="ema-step",
        description="Single EMA on the Vega P80 engine load (paper §8.2): 10 mm stroke step, "
                    "MotorL1 + MptBasic + PdeL2",
        build=EmaStepBench,
        inputs={"x_ref": EmaBenchParameters().step},
        t_end=0.4,
        dt_out=2e-4,
        plots=PLOTS,
    )


def _ema_step_advanced() -> Scenario:
    return Scenario(
        name="ema-step-advanced",
        description="Single EMA, 10 mm step, advanced roller screw (Stribeck stick/slip, backlash 0.1 mm)",
        build=EmaStepBenchAdvanced,
        inputs={"x_ref": EmaBenchParameters().step},
        t_end=0.3,
        dt_out=2e-4,
        plots=PLOTS + [("Nut-screw deflection x_r (backlash zone +-0.1 mm)", ["drive.ema.emaBody.mpt.x_r"]),
                       ("Screw friction force", ["drive.ema.emaBody.mpt.F_f"])],
    )


MODELS = {"ema-bench": EmaStepBench}

SCENARIOS = {"ema-step": _ema_step, "ema-step-advanced": _ema_step_advanced}
