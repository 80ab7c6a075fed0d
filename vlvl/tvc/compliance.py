"""Structural compliance of an EMA installation (paper §5.1, §8.2): anchorage and screw-engine link.

The anchorage of the housing on the thrust frame, the rod-end bearings and the screw-engine
connection are not infinitely stiff. Their compliances are lumped into one equivalent linear
spring-damper in series with the actuator rod (:class:`StructuralCompliance`), always present in an
:class:`~vlvl.tvc.assemblies.EmaBody`: springs in series add their compliances,
``1/c = sum 1/c_k`` (:func:`series_stiffness`).
"""
from __future__ import annotations

from ..core import Parameter
from ..core.errors import ParameterError
from ..mechanics.translational import SpringDamper


def series_stiffness(*stiffnesses: float) -> float:
    """Equivalent stiffness of springs in series (N/m): ``1 / sum(1/c_k)``; every ``c_k > 0``."""
    if not stiffnesses or any(not (c > 0.0) for c in stiffnesses):
        raise ParameterError(f"series_stiffness: every stiffness must be > 0 N/m, got {stiffnesses}")
    return 1.0 / sum(1.0 / c for c in stiffnesses)


class StructuralCompliance(SpringDamper):
    """Equivalent spring-damper of the anchorage and screw-engine connection compliances.

    ``f = c (s_rel - s_rel0) + d v_rel`` between the nut (``flange_a``) and the engine attachment
    (``flange_b``); ``f < 0`` when the actuator pushes the engine (compression).

    Ports
    -----
    flange_a : translational Flange
        Nut / rod side (the MPT's ``flange_b``).
    flange_b : translational Flange
        Engine attachment side.
    Parameters
    ----------
    c : N/m
        Equivalent stiffness (use :func:`series_stiffness` to combine anchorage and connection).
    d : N.s/m
        Equivalent structural damping (0 reproduces the undamped case of paper Fig. 28).
    Variables
    ---------
    s_rel : m
        Deflection (extension positive). v_rel : m/s its rate. f : N force (tension positive).
    """

    partial = False
    c = Parameter(2.0e7, unit="N/m", min=0.0, description="Equivalent structural stiffness")
    d = Parameter(2.0e3, unit="N.s/m", min=0.0, description="Equivalent structural damping")
