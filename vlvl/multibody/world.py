"""World: inertial frame and uniform gravity, an environment reached with ``vl.Outer(World)``."""
from __future__ import annotations

import casadi as ca

from ..core import Environment, Parameter, Port
from .frames import Frame, fixed_kinematics


class World(Environment):
    """Inertial system with uniform gravity (MSL ``MultiBody.World``, gravityType = uniform).

    Place one instance in the assembly (``self.world = World()``); multibody components reach it
    with ``world = vl.Outer(World)``. Nothing is global.

    Ports
    -----
    frame_b : Frame
        The world frame (origin at rest, ``R`` = identity).
    Parameters
    ----------
    g : m/s2
        Constant gravity acceleration (default ``g_n = 9.80665``).
    n : 1
        Direction of gravity (default ``{0, -1, 0}``), normalized internally.
    """

    frame_b = Port(Frame, "Coordinate system fixed in the origin of the world frame")
    g = Parameter(9.80665, unit="m/s2", description="Constant gravity acceleration")
    n = Parameter([0.0, -1.0, 0.0], unit="1", description="Direction of gravity resolved in world frame")

    def gravity_acceleration(self):
        """Gravity acceleration vector ``g * n / |n|`` resolved in world (SX, inside equations)."""
        n = self.n
        return self.g * n / ca.norm_2(n)

    def equations(self):
        fixed_kinematics(self, self.frame_b)
