"""Visual shapes that components declare for 3-D playback (the MCAP logger draws what the model declares).

A component that wants to be drawn defines ``visuals()`` returning a list of :class:`VisualFrame`:
a frame (its id, its parent frame id, its translation and optionally rotation relative to the
parent) and the :class:`Shape` objects drawn in it. Translations and rotations are numbers or
**names relative to the declaring component** of recorded variables or parameters (resolved by the
logger against the result, then its parameters), so moving parts move.

Frame ids: ``"world"`` (the inertial frame), ``"body"`` (the vehicle's structure frame F_S,
declared by :class:`~vlvl.vehicles.GenericVehicle`); a subsystem mounted on F_S uses
``parent="body"``. Ids are the declaring component's own name (``tank[1]``) or a dotted child of it
(``tank[1].pendulum1``). A frame whose chain does not reach ``"world"`` is not drawn.

Shapes (sizes in m, in the frame's axes): ``cylinder`` (diameter, length) and ``cone`` (base
diameter, length) stand on ``offset`` along ``+z`` (``direction=-1``: hang along ``-z``); ``sphere``
(diameter,) and ``box`` (x, y, z) are centred on ``offset``. ``scale_by`` (a relative name of a
recorded quantity, e.g. a pendulum mass) scales a sphere's diameter by ``(value / max)^(1/3)``, the
maximum taken over every shape of the scene scaled the same way.
"""
from __future__ import annotations

from dataclasses import dataclass, field

SHAPES = ("cylinder", "cone", "sphere", "box")


@dataclass(frozen=True)
class Shape:
    """One solid drawn in a :class:`VisualFrame` (see the module docstring)."""

    kind: str
    size: tuple
    offset: tuple = (0.0, 0.0, 0.0)
    direction: float = 1.0
    color: tuple = (0.75, 0.75, 0.78, 0.3)
    scale_by: str | None = None

    def __post_init__(self):
        if self.kind not in SHAPES:
            from ..core.errors import ModelDefinitionError
            raise ModelDefinitionError(f"Shape: kind {self.kind!r} is not one of {SHAPES}")


@dataclass(frozen=True)
class VisualFrame:
    """A frame of the 3-D scene: ``frame`` id, ``parent`` id, ``translation`` (3 numbers or relative
    names), optional ``rotation`` (4 relative names of an MSL quaternion ``Q``, ``Q[4]`` real, of the
    parent-to-frame transformation ``R``; the frame's orientation in its parent is ``R^T``), the
    ``shapes`` drawn in it and ``meta`` (key/values shown by Foxglove)."""

    frame: str
    parent: str
    translation: tuple = (0.0, 0.0, 0.0)
    rotation: tuple | None = None
    shapes: tuple = ()
    meta: dict = field(default_factory=dict)
