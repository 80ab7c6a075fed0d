"""1-D rotational mechanics: connector ``Flange(phi, tau)`` (MSL Mechanics.Rotational).

Sign convention (MSL): ``tau`` is the cut torque acting on the component at the flange, positive
about the axis of rotation; ``phi_rel = flange_b.phi - flange_a.phi``.
"""
from .interfaces import Flange, PartialCompliant, PartialCompliantWithRelativeStates, PartialTwoFlanges
from .components import Damper, Fixed, Inertia, Spring, SpringDamper
from .backlash import ElastoBacklash

__all__ = ["Flange", "PartialCompliant", "PartialCompliantWithRelativeStates", "PartialTwoFlanges",
           "Damper", "Fixed", "Inertia", "Spring", "SpringDamper", "ElastoBacklash"]
