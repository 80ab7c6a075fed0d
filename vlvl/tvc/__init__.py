"""Thrust vector control (paper §5): electro-mechanical actuators at every fidelity level.

Layout (one concept per module, the shape of ``vlvl.tanks``):

==========================  =====================================================================
module                      contents
==========================  =====================================================================
``interfaces``              contracts ``MptContract``, ``MotorContract`` (torque / phase families),
                            ``PdeContract`` (torque / phase families), ``check_family``,
                            ``connect_pde_motor``; vehicle level ``TvcContract``, ``NoTvc``
``mpt``                     ``MptFunctional`` (Eq. 5), ``MptBasic``, ``MptAdvanced`` (Eqs. 6-8)
``backlash``                ``BacklashPreload`` (Eqs. 7-8 as printed)
``motor``                   ``MotorL1``
``motor_pmsm``              ``MotorL2``, ``MotorL3`` (Eqs. 9-23)
``pde``                     ``PdeL1``, ``PdeL2`` (Eq. 24)
``pde_foc``                 ``PdeL3``, ``PdeL4`` (field-oriented control, PWM inverter)
``control``                 ``EmaController`` (Fig. 18), ``ema_gains`` (Eq. 3)
``compliance``              ``StructuralCompliance``
``assemblies``              ``EmaBody``, ``Ema``, ``EngineBay``, ``EmaDrive`` (one actuator with its
                            PDE), ``EngineLoad``, ``EmaTestBench`` (the ``ema-step`` bench)
``parameters``              ``EmaBenchParameters`` (public Vega P80 values, documented assumptions)
``engine``                  ``EngineV1``, ``EngineMultibody``
``architecture``            ``TvcArchitecture``, ``TvcSystemV1``, ``TvcSystemV2``
``geometry``                gimbal angles <-> strokes
==========================  =====================================================================

Names are imported lazily from their module on first access (``from vlvl.tvc import MptBasic``),
so that importing the package does not compile every level and a module that is not installed
only fails when one of its names is asked for.
"""
from __future__ import annotations

import importlib
import os

from .interfaces import (FAMILIES, EMA_SIGNALS, INTERFACES, MotorContract, MotorPhaseContract,
                         MotorTorqueContract, MptContract, NoTvc, PdeContract, PdePhaseContract,
                         PdeTorqueContract, TvcContract, check_family, connect_pde_motor)

_LAZY = {
    "mpt": ("MptFunctional", "MptBasic", "MptAdvanced", "StribeckFriction"),
    "motor": ("MotorL1",),
    "motor_pmsm": ("MotorL2", "MotorL3"),
    "pde": ("PdeL1", "PdeL2"),
    "pde_foc": ("PdeL3", "PdeL4"),
    "control": ("EmaController", "ema_gains", "EmaGains", "reflected_mass"),
    "compliance": ("StructuralCompliance",),
    "assemblies": ("EmaBody", "EngineBay", "Ema", "EmaDrive", "EngineLoad", "EmaTestBench"),
    "backlash": ("BacklashPreload",),
    "parameters": ("EmaBenchParameters",),
    "engine": ("EngineV1", "EngineMultibody"),
    "architecture": ("TvcArchitecture", "TvcSystemIdeal", "TvcSystemEma", "TvcSystemV1", "TvcSystemV2",
                     "EmaStrokeActuator", "leg_loads"),
}
_HERE = os.path.dirname(__file__)
_WHERE = {name: mod for mod, names in _LAZY.items() for name in names}
_PRESENT = [name for name, mod in _WHERE.items() if os.path.exists(os.path.join(_HERE, f"{mod}.py"))]

__all__ = ["FAMILIES", "EMA_SIGNALS", "INTERFACES", "MotorContract", "MotorPhaseContract",
           "MotorTorqueContract", "MptContract", "NoTvc", "PdeContract", "PdePhaseContract",
           "PdeTorqueContract", "TvcContract", "check_family", "connect_pde_motor", *_PRESENT]


def __getattr__(name):
    mod = _WHERE.get(name)
    if mod is None:
        raise AttributeError(f"module 'vlvl.tvc' has no attribute '{name}'")
    value = getattr(importlib.import_module(f"{__name__}.{mod}"), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
