"""Rebuilds of Modelica Standard Library example models with MSL instance names.

Each module has ``build()`` returning the assembly, and may define ``RENAME`` (reference signal
name -> vlvl name), ``SIMULATE`` (extra keyword arguments of ``Model.simulate``) and ``TOLERANCE``.
Run one standalone: ``python examples/msl/Modelica.Mechanics.Translational.Examples.Damper.py``.
"""
