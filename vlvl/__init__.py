"""vlvl: acausal, architecture-driven plant models of vertical-landing vehicles.

Build components with typed ports, fill architecture slots with fidelity
variants, compile one index-reduced DAE and integrate it with SUNDIALS IDAS.
"""
from .core import *  # noqa: F401,F403
from .core import __all__ as _core_all

import casadi as ca  # noqa: E402 - re-exported for equations (vl.ca.fabs, vl.ca.if_else)

__version__ = "0.1.0"
__all__ = list(_core_all) + ["__version__"]
