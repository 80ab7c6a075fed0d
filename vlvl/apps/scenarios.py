"""Named scenarios (a model plus an experiment setup) and named models.

A :class:`Scenario` bundles what ``vlvl run`` needs: how to build the
component tree, the inputs, the time span, the output grid, parameter
overrides and the plots to draw. Scenarios and models are looked up by name.

The only module-level state is two dicts of *built-in factories*
(``BUILTIN_SCENARIOS``, ``BUILTIN_MODELS``), filled at import and never
mutated afterwards. Further libraries contribute theirs without touching them:
a provider module listed in ``PROVIDERS`` (e.g. ``vlvl.vehicles.scenarios``)
may define ``SCENARIOS`` and/or ``MODELS`` dicts of the same shape; they are
merged in when a :class:`Registry` is created. A missing provider module is
skipped; an error inside an existing one is raised. Callers can also pass
their own factories: ``Registry(scenarios={...}, models={...})``.
"""
from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Any, Callable

from ..core import VlvlError
from .demos import BouncingMass, Oscillator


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


class UnknownNameError(VlvlError):
    """A scenario or model name that is not registered. ``known`` lists the valid names."""

    def __init__(self, kind: str, name: str, known):
        self.kind, self.name, self.known = kind, name, list(known)
        super().__init__(f"unknown {kind} '{name}'; known {kind}s: {', '.join(self.known) or '(none)'}")


# ------------------------------------------------------------------ built-ins
def _bouncing_mass() -> Scenario:
    return Scenario(
        name="bouncing-mass",
        description="Point mass bouncing on the ground with restitution e = 0.8 (state events, reinit)",
        build=BouncingMass,
        t_end=3.0,
        dt_out=0.005,
        plots=[("Height", ["h"]), ("Velocity", ["v"])],
    )


def _oscillator() -> Scenario:
    return Scenario(
        name="oscillator",
        description="Mass-spring-damper released from 0.1 m (translational library, acausal connects)",
        build=Oscillator,
        t_end=5.0,
        dt_out=0.005,
        plots=[("Position", ["mass.s"]), ("Velocity", ["mass.v"]),
               ("Forces", ["spring.f", "damper.f"])],
    )


BUILTIN_SCENARIOS: dict[str, Callable[[], Scenario]] = {
    "bouncing-mass": _bouncing_mass,
    "oscillator": _oscillator,
}

BUILTIN_MODELS: dict[str, Callable[[], Any]] = {
    "bouncing-mass": BouncingMass,
    "oscillator": Oscillator,
}

PROVIDERS: tuple[str, ...] = ("vlvl.vehicles.scenarios", "vlvl.vehicles.scenarios_tvc_bench")


def _load_provider(module_name: str):
    try:
        return importlib.import_module(module_name)
    except ModuleNotFoundError as exc:
        # only "this provider (or its package) is not installed" is silent
        if exc.name and (module_name == exc.name or module_name.startswith(exc.name + ".")):
            return None
        raise


class Registry:
    """Scenario and model factories by name (built-ins, providers, then ``scenarios``/``models``)."""

    def __init__(self, scenarios: dict | None = None, models: dict | None = None,
                 providers: tuple[str, ...] | None = None):
        self._scenarios = dict(BUILTIN_SCENARIOS)
        self._models = dict(BUILTIN_MODELS)
        for mod_name in PROVIDERS if providers is None else providers:
            mod = _load_provider(mod_name)
            if mod is None:
                continue
            self._scenarios.update(getattr(mod, "SCENARIOS", {}) or {})
            self._models.update(getattr(mod, "MODELS", {}) or {})
        self._scenarios.update(scenarios or {})
        self._models.update(models or {})

    def scenario_names(self) -> list[str]:
        return list(self._scenarios)

    def model_names(self) -> list[str]:
        return list(self._models)

    def scenario(self, name: str) -> Scenario:
        """The scenario ``name`` (a fresh object); :class:`UnknownNameError` if unknown."""
        if name not in self._scenarios:
            raise UnknownNameError("scenario", name, self._scenarios)
        sc = self._scenarios[name]()
        if sc.name != name:
            raise VlvlError(f"scenario factory registered as '{name}' returned a scenario named '{sc.name}'")
        return sc

    def scenarios(self) -> list[Scenario]:
        return [self.scenario(n) for n in self._scenarios]

    def model(self, name: str):
        """A fresh root component for the named model; :class:`UnknownNameError` if unknown."""
        if name not in self._models:
            raise UnknownNameError("model", name, self._models)
        return self._models[name]()


def get_scenario(name: str) -> Scenario:
    """Shortcut for ``Registry().scenario(name)``."""
    return Registry().scenario(name)


def list_scenarios() -> list[Scenario]:
    """Every registered scenario."""
    return Registry().scenarios()


def build_model(name: str):
    """Shortcut for ``Registry().model(name)``: a fresh root component."""
    return Registry().model(name)
