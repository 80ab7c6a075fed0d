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

Installed packages register theirs with entry points (``importlib.metadata``), in
``pyproject.toml``::

    [project.entry-points."vlvl.models"]
    my-lander = "mylander.vehicle:MyLander"          # a component class or factory
    [project.entry-points."vlvl.scenarios"]
    my-landing = "mylander.scenarios:landing"        # a function returning a Scenario
    more = "mylander.scenarios:SCENARIOS"            # or a dict name -> factory

An entry point that loads a dict contributes every entry of it; any other object is registered
under the entry point's name. A failing entry point is an error naming it.

Users' own files: every name may also be ``path/to/file.py:Name`` (:func:`load_user_object`):
``Name`` is a component class or a function returning a component (a model), or a
:class:`Scenario`, a function returning one, or a component (a scenario for ``vlvl run``: a model
becomes a scenario with its defaults and no inputs).
"""
from __future__ import annotations

import importlib
import importlib.metadata
import importlib.util
import sys
from typing import Any, Callable

from ..core import VlvlError
from ..core.scenario import Scenario  # the public name stays here too (vlvl.apps.scenarios.Scenario)
from .demos import BouncingMass, Oscillator


class UnknownNameError(VlvlError):
    """A scenario or model name that is not registered. ``known`` lists the valid names."""

    def __init__(self, kind: str, name: str, known, message: str | None = None):
        self.kind, self.name, self.known = kind, name, list(known)
        super().__init__(message or f"unknown {kind} '{name}'; known {kind}s: {', '.join(self.known) or '(none)'}")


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

PROVIDERS: tuple[str, ...] = ("vlvl.vehicles.scenarios", "vlvl.vehicles.scenarios_tvc_bench",
                              "vlvl.vehicles.scenarios_tvc", "vlvl.vehicles.scenarios_legs",
                              "vlvl.vehicles.scenarios_touchdown")
#: entry-point groups of installed packages (see the module docstring)
ENTRY_POINT_GROUPS = {"scenarios": "vlvl.scenarios", "models": "vlvl.models"}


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
                 providers: tuple[str, ...] | None = None, entry_points: bool = True):
        self._scenarios = dict(BUILTIN_SCENARIOS)
        self._models = dict(BUILTIN_MODELS)
        for mod_name in PROVIDERS if providers is None else providers:
            mod = _load_provider(mod_name)
            if mod is None:
                continue
            self._scenarios.update(getattr(mod, "SCENARIOS", {}) or {})
            self._models.update(getattr(mod, "MODELS", {}) or {})
        if entry_points:
            self._scenarios.update(_entry_point_factories(ENTRY_POINT_GROUPS["scenarios"]))
            self._models.update(_entry_point_factories(ENTRY_POINT_GROUPS["models"]))
        self._scenarios.update(scenarios or {})
        self._models.update(models or {})

    def scenario_names(self) -> list[str]:
        return list(self._scenarios)

    def model_names(self) -> list[str]:
        return list(self._models)

    def scenario(self, name: str) -> Scenario:
        """The scenario ``name`` (a fresh object) or ``file.py:Name``; :class:`UnknownNameError` if unknown."""
        if is_file_reference(name):
            return scenario_from_object(load_user_object(name), name.rsplit(":", 1)[1])
        if name not in self._scenarios:
            raise UnknownNameError("scenario", name, self._scenarios)
        sc = self._scenarios[name]()
        if sc.name != name:
            raise VlvlError(f"scenario factory registered as '{name}' returned a scenario named '{sc.name}'")
        return sc

    def scenarios(self) -> list[Scenario]:
        return [self.scenario(n) for n in self._scenarios]

    def model(self, name: str):
        """A fresh root component for the named model (or ``file.py:Name``); :class:`UnknownNameError`
        if unknown."""
        if is_file_reference(name):
            return model_from_object(load_user_object(name), name)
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


# ------------------------------------------------------------------ entry points
def _entry_point_factories(group: str) -> dict:
    """name -> factory of every entry point of ``group`` (a dict value contributes all its entries)."""
    out = {}
    for ep in importlib.metadata.entry_points(group=group):
        try:
            obj = ep.load()
        except Exception as exc:  # noqa: BLE001 - reported with the entry point's name
            raise VlvlError(f"entry point '{ep.name} = {ep.value}' of group '{group}' failed to load: "
                            f"{type(exc).__name__}: {exc}") from exc
        if isinstance(obj, dict):
            out.update(obj)
        elif callable(obj) or isinstance(obj, Scenario):
            out[ep.name] = obj if callable(obj) else (lambda sc=obj: sc)
        else:
            raise VlvlError(f"entry point '{ep.name} = {ep.value}' of group '{group}' is a "
                            f"{type(obj).__name__}; expected a factory, a class or a dict of them")
    return out


# ------------------------------------------------------------------ user files
def is_file_reference(name: str) -> bool:
    """True for ``path/to/file.py:Name``."""
    path, sep, attr = str(name).rpartition(":")
    return bool(sep and attr and path.endswith(".py"))


def load_user_object(ref: str):
    """The object ``Name`` of ``path/to/file.py:Name`` (the file is imported as a module whose
    directory is importable, so it may import its neighbours)."""
    from pathlib import Path
    path, _, attr = str(ref).rpartition(":")
    file = Path(path).expanduser().resolve()
    if not file.is_file():
        raise UnknownNameError("file", path, [], f"{ref}: no such file '{file}'")
    mod_name = "vlvl_user_" + "".join(c if c.isalnum() else "_" for c in str(file))
    mod = sys.modules.get(mod_name)
    if mod is None or getattr(mod, "__file__", None) != str(file):
        spec = importlib.util.spec_from_file_location(mod_name, file)
        mod = importlib.util.module_from_spec(spec)
        sys.modules[mod_name] = mod
        added = str(file.parent) not in sys.path
        if added:
            sys.path.insert(0, str(file.parent))
        try:
            spec.loader.exec_module(mod)
        except VlvlError:
            sys.modules.pop(mod_name, None)
            raise
        except Exception as exc:
            sys.modules.pop(mod_name, None)
            raise VlvlError(f"{path}: importing the file failed: {type(exc).__name__}: {exc}") from exc
        finally:
            if added:
                sys.path.remove(str(file.parent))
    if not hasattr(mod, attr):
        known = [k for k, v in vars(mod).items() if not k.startswith("_") and _is_candidate(v)
                 and getattr(v, "__module__", mod_name) == mod_name]
        raise UnknownNameError("name", attr, known, f"{ref}: {path} defines no '{attr}'; it defines: "
                               f"{', '.join(known) or '(no components, scenarios or functions)'}")
    return getattr(mod, attr)


def _is_candidate(obj) -> bool:
    from ..core import Component
    return isinstance(obj, (Scenario, Component)) or (isinstance(obj, type) and issubclass(obj, Component)) \
        or callable(obj)


def model_from_object(obj, ref: str = "model"):
    """A fresh root component from a user object: a component class, a function returning a
    component, a component instance or a Scenario (its model)."""
    from ..core import Component
    if isinstance(obj, Scenario):
        obj = obj.build
    if isinstance(obj, Component):
        return obj
    if callable(obj):
        try:
            out = obj()
        except VlvlError:
            raise
        except TypeError as exc:
            raise VlvlError(f"{ref}: calling it without arguments failed: {exc}") from exc
        if isinstance(out, Scenario):
            out = out.build()
        if isinstance(out, Component):
            return out
        raise VlvlError(f"{ref}: returned a {type(out).__name__}, not a vlvl Component")
    raise VlvlError(f"{ref}: is a {type(obj).__name__}; expected a Component class, a function returning a "
                    f"Component, or a Scenario")


def scenario_from_object(obj, name: str) -> Scenario:
    """A Scenario from a user object: a Scenario, a function returning one, or a model (component
    class, factory or instance: a scenario with its defaults, no inputs, t_end 1 s, no plots)."""
    from ..core import Component
    if isinstance(obj, Scenario):
        return obj
    if callable(obj) and not (isinstance(obj, type) and issubclass(obj, Component)):
        try:
            out = obj()
        except VlvlError:
            raise
        except TypeError as exc:
            raise VlvlError(f"{name}: calling it without arguments failed: {exc}") from exc
        if isinstance(out, Scenario):
            return out
        if isinstance(out, Component):
            return Scenario(name=name, description=f"model {name} with its defaults", build=obj)
        raise VlvlError(f"{name}: returned a {type(out).__name__}, not a Scenario or a Component")
    if isinstance(obj, type) and issubclass(obj, Component):
        return Scenario(name=name, description=f"model {name} with its defaults", build=obj)
    if isinstance(obj, Component):
        raise VlvlError(f"{name}: is a component instance; give its class or a function that builds it "
                        f"(a scenario builds a fresh model)")
    raise VlvlError(f"{name}: is a {type(obj).__name__}; expected a Scenario, a function returning one, "
                    f"or a Component class")
