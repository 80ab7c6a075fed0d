"""An experiment description: a model builder and how to run it (the scenarios of the vehicles and
the user's own, listed and run by :mod:`vlvl.apps.scenarios` and the CLI).

Plain data with no dependency on the layers above core, so the vehicle packages declare their
scenarios without importing the apps.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable


@dataclass(frozen=True)
class Scenario:
    """A named experiment: a model and how to run it.

    Attributes
    ----------
    name : str
        Name used on the command line (``vlvl run NAME``).
    description : str
        One line shown by ``vlvl scenarios``.
    build : callable
        ``build()`` returns a fresh root component.
    inputs : dict
        Passed to ``Model.simulate(inputs=...)``.
    t_end, dt_out : float
        End time and output grid step (s).
    params : dict
        Parameter overrides by dotted path applied by default (``--set`` wins).
    plots : list of (title, [signal names])
        One PNG per entry; signals are recorded names.
    shade : str, optional
        A Boolean signal whose true intervals are shaded in every plot (e.g. suppressSloshing).
    campaign : dict, optional
        Default Monte-Carlo definition for ``vlvl campaign NAME`` (:mod:`vlvl.campaign`): keys
        ``dispersions`` (path -> law text, e.g. ``"normal(2600, 26)"``), ``metrics`` (name ->
        ``"OP:signal"``) and ``criteria`` (metric -> ``(op, value)``); plain data, so the scenario
        module needs no import of the campaign package.
    rtol, atol : float, optional
        Solver tolerances of ``Model.simulate`` for this experiment (``vlvl run``, campaigns,
        benchmarks); ``None`` keeps the simulate defaults. A contact-rich model that is meant to run
        fast states its own (e.g. ``callisto-touchdown``).
    ic_horizon : float, optional
        IDACalcIC horizon of ``Model.simulate`` (output intervals); ``None`` keeps IDAS's default.
    """

    name: str
    description: str
    build: Callable[[], Any]
    inputs: dict = field(default_factory=dict)
    t_end: float = 1.0
    dt_out: float | None = None
    params: dict = field(default_factory=dict)
    plots: list = field(default_factory=list)
    shade: str | None = None
    campaign: dict = field(default_factory=dict)
    rtol: float | None = None
    atol: float | None = None
    ic_horizon: float | None = None

    def solver_options(self) -> dict:
        """``rtol``/``atol``/``ic_horizon`` keywords for ``Model.simulate`` (only those the scenario sets)."""
        return {k: v for k, v in (("rtol", self.rtol), ("atol", self.atol), ("ic_horizon", self.ic_horizon))
                if v is not None}
