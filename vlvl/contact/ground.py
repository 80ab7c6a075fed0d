"""Ground: where the ground is, how it moves, which of its axes is "off-ground" (paper §7.1).

An environment (Modelica ``inner``): place one instance in an assembly (``self.ground = Ground()``);
contact elements reach it with ``ground = vl.Outer(Ground)``. Nothing is global.

Frames and signs
----------------
The ground frame ``F_G`` has its origin at ``r_0`` (world) and the orientation ``R_G = R_m(t) R_0``
(world to ground, MSL convention ``v_G = R_G v_W``), with ``R_0 = axesRotations(sequence, angles)``
fixed and ``R_m(t)`` the prescribed deck motion. Axis ``offGroundAxis`` of ``F_G`` is the outward
normal of the ground surface (the "vertical", "off-ground" axis); the other two, in cyclic order,
are the "horizontal", "on-ground" axes of the surface. A point is in contact when its coordinate
along the off-ground axis is negative (below the surface).

Prescribed motion (``moving=True``, a ship deck): the origin heaves along the off-ground axis of the
deck at rest, ``h(t) = heave_amplitude*sin(2*pi*heave_frequency*t + heave_phase)``; the deck rolls by
``roll(t)`` about its first on-ground axis and pitches by ``pitch(t)`` about its second (same sine
form), ``R_m = R_pitch R_roll``. A slope is a fixed ground with ``angles`` (e.g. ``angles=[0, alpha,
0]``, ``sequence=(1, 2, 3)``: a rotation by ``alpha`` about the world ``y`` axis). The velocity,
acceleration, angular velocity and angular acceleration of ``F_G`` are the exact time derivatives of
these expressions.
"""
from __future__ import annotations

import math

import casadi as ca

from ..core import Environment, Parameter, Port
from ..core.errors import ParameterError
from ..multibody.frames import Frame_b, axes_rotations, axis_rotation, kinematics_of, set_kinematics, vec

ZERO3 = [0.0, 0.0, 0.0]


class Ground(Environment):
    """The ground (or a moving deck) as an environment; see the module docstring for frames and signs.

    Ports
    -----
    frame_b : Frame
        The ground frame ``F_G`` with its prescribed motion (for sensors, visualisation, or bodies
        fixed to the deck).
    Parameters
    ----------
    r_0 : m
        Origin of ``F_G`` at rest, resolved in world.
    angles : rad (structural)
        Fixed orientation angles of ``F_G`` with respect to the world (``sequence``).
    sequence : structural
        Axis sequence of ``angles`` (default ``(1, 2, 3)``).
    offGroundAxis : structural
        1, 2 or 3: the axis of ``F_G`` normal to the surface, pointing out of the ground (default 3).
    moving : bool (structural)
        Prescribed deck motion on (heave, roll, pitch); off: the ground is fixed.
    heave_amplitude : m, heave_frequency : Hz, heave_phase : rad
        Heave of the origin along the off-ground axis of the deck at rest.
    roll_amplitude : rad, roll_frequency : Hz, roll_phase : rad
        Roll about the first on-ground axis.
    pitch_amplitude : rad, pitch_frequency : Hz, pitch_phase : rad
        Pitch about the second on-ground axis.
    """

    frame_b = Port(Frame_b, "Ground frame F_G")
    r_0 = Parameter(ZERO3, unit="m", shape=(3,), description="Origin of the ground frame at rest, resolved in world")
    angles = Parameter(ZERO3, structural=True, description="Fixed orientation angles of the ground frame")
    sequence = Parameter((1, 2, 3), structural=True, description="Axis sequence of angles")
    offGroundAxis = Parameter(3, structural=True, description="Axis of the ground frame normal to the surface")  # noqa: N815
    moving = Parameter(False, structural=True, description="Prescribed deck motion (heave, roll, pitch)")
    heave_amplitude = Parameter(0.0, unit="m", description="Heave amplitude")
    heave_frequency = Parameter(0.0, unit="Hz", min=0.0, description="Heave frequency")
    heave_phase = Parameter(0.0, unit="rad", description="Heave phase")
    roll_amplitude = Parameter(0.0, unit="rad", description="Roll amplitude")
    roll_frequency = Parameter(0.0, unit="Hz", min=0.0, description="Roll frequency")
    roll_phase = Parameter(0.0, unit="rad", description="Roll phase")
    pitch_amplitude = Parameter(0.0, unit="rad", description="Pitch amplitude")
    pitch_frequency = Parameter(0.0, unit="Hz", min=0.0, description="Pitch frequency")
    pitch_phase = Parameter(0.0, unit="rad", description="Pitch phase")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.offGroundAxis not in (1, 2, 3):
            raise ParameterError(f"{self._path_or_class('offGroundAxis')}: must be 1, 2 or 3, got "
                                 f"{self.offGroundAxis!r}")
        if len(tuple(self.sequence)) != 3 or any(a not in (1, 2, 3) for a in self.sequence):
            raise ParameterError(f"{self._path_or_class('sequence')}: three axis numbers 1..3, got "
                                 f"{self.sequence!r}")
        if len(tuple(self.angles)) != 3:
            raise ParameterError(f"{self._path_or_class('angles')}: three angles (rad), got {self.angles!r}")

    @property
    def axes(self) -> tuple:
        """``(off, on1, on2)``: 0-based indices of the off-ground and the two on-ground axes of ``F_G``."""
        k = int(self.offGroundAxis) - 1
        return k, (k + 1) % 3, (k + 2) % 3

    def visuals(self) -> list:
        """3-D playback (:mod:`vlvl.buses.visuals`): the frame ``ground`` at the origin of ``F_G``
        (``frame_b.r_0``, so a heaving deck moves) with a 40 m x 40 m slab whose top face is the
        surface. Drawn with the world's orientation: a slope or a rolling deck shows its position,
        not its tilt."""
        from ..buses.visuals import Shape, VisualFrame
        return [VisualFrame("ground", "world", tuple(f"frame_b.r_0[{i}]" for i in (1, 2, 3)),
                            shapes=(Shape("box", (40.0, 40.0, 0.1), offset=(0.0, 0.0, -0.05),
                                          color=(0.45, 0.42, 0.38, 0.6)),),
                            meta={"moving": str(bool(self.moving))})]

    def kinematics(self, t) -> dict:
        """Kinematics of ``F_G`` at time ``t`` (SX; inside equations): r_0, R, v_0, w, a_0, z."""
        R0 = axes_rotations(tuple(self.sequence), [float(a) for a in self.angles])
        r = vec(self.r_0)
        if not self.moving:
            Z = ca.SX.zeros(3)
            return {"r_0": r, "R": R0, "v_0": Z, "w": Z, "a_0": Z, "z": Z}
        off, on1, on2 = self.axes
        two_pi = 2.0 * math.pi

        def sine(a, f, ph):
            return a * ca.sin(two_pi * f * t + ph)

        h = sine(self.heave_amplitude, self.heave_frequency, self.heave_phase)
        roll = sine(self.roll_amplitude, self.roll_frequency, self.roll_phase)
        pitch = sine(self.pitch_amplitude, self.pitch_frequency, self.pitch_phase)
        r_t = r + R0.T[:, off] * h
        R_t = axis_rotation(on2 + 1, pitch) @ axis_rotation(on1 + 1, roll) @ R0
        return kinematics_of(r_t, R_t, extra=[(t, 1.0)])

    def equations(self):
        set_kinematics(self, self.frame_b, self.kinematics(self.time))
