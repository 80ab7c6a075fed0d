"""Applications on top of vlvl.core: named scenarios, the ``vlvl`` command line, MCAP logging.

This layer imports from :mod:`vlvl.core` and the domain libraries, never the
reverse (``Result.to_mcap`` imports :mod:`vlvl.apps.mcap_log` lazily). The
command line lives in :mod:`vlvl.apps.cli` and is not imported here, so that
``python -m vlvl.apps.cli`` runs cleanly.
"""
from .scenarios import (BUILTIN_MODELS, BUILTIN_SCENARIOS, Registry, Scenario, UnknownNameError,
                        build_model, get_scenario, list_scenarios)
from .mcap_log import write_mcap

__all__ = ["BUILTIN_MODELS", "BUILTIN_SCENARIOS", "Registry", "Scenario", "UnknownNameError", "build_model",
           "get_scenario", "list_scenarios", "write_mcap"]
