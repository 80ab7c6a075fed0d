"""Force elements (MSL ``MultiBody.Forces``): line forces Spring, Damper, SpringDamper between two
frames; WorldForce, WorldTorque; ForceAndTorque resolved in a chosen frame."""
from __future__ import annotations

import casadi as ca

from ..core import Component, Parameter, Port, RealInput, RealOutput, Variable
from .frames import Frame_a, Frame_b, Frame_resolve


class VectorConstant(Component):
    """Constant vector signal ``y = k`` (a source for the force, torque and CustomBody inputs).

    Ports
    -----
    y : RealOutput (len(k))
    Parameters
    ----------
    k : 1 (structural)
        Constant output value (a list; its length sets the output size).
    """

    k = Parameter([0.0, 0.0, 0.0], structural=True, description="Constant output value")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.y = RealOutput(shape=(len(self.k),), description="Constant output vector")

    def equations(self):
        self.eq(self.y, ca.DM([float(v) for v in self.k]))


class LineForceBase(Component):
    """Massless line force between the origins of frame_a and frame_b (no torques).

    Variables
    ---------
    length : m
        Distance between the origins of frame_a and frame_b.
    s : m
        (Guarded) distance used for the direction, ``sqrt(length^2 + s_small^2)``.
    e_rel_0 : 1
        Unit vector from frame_a to frame_b, resolved in world.
    f : N
        Line force; positive when it attracts, i.e. acts on frame_b towards frame_a (MSL sign).
    """

    partial = True
    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    s_small = Parameter(1.0e-6, unit="m", description="Prevent zero-division if distance is zero")
    length = Variable(1.0, unit="m", description="Distance between the origin of frame_a and the origin of frame_b")
    f = Variable(unit="N", description="Line force acting on frame_a and negative on frame_b")
    r_rel_0 = Variable(unit="m", shape=(3,), description="Position vector from frame_a to frame_b, resolved in world")
    e_rel_0 = Variable([1.0, 0.0, 0.0], unit="1", shape=(3,),
                       description="Unit vector from frame_a to frame_b, resolved in world")

    def line_equations(self):
        self.eq(self.r_rel_0, self.frame_b.r_0 - self.frame_a.r_0)
        self.eq(self.length, ca.sqrt(ca.dot(self.r_rel_0, self.r_rel_0) + self.s_small ** 2))
        self.eq(self.e_rel_0, self.r_rel_0 / self.length)
        f0 = self.f * self.e_rel_0
        self.eq(self.frame_a.f, -(self.frame_a.R @ f0))
        self.eq(self.frame_b.f, self.frame_b.R @ f0)
        self.eq(self.frame_a.t, ca.SX.zeros(3))
        self.eq(self.frame_b.t, ca.SX.zeros(3))

    def length_rate(self):
        """der(length), from the frames' velocities (no differentiation needed)."""
        return ca.dot(self.e_rel_0, self.frame_b.v_0 - self.frame_a.v_0)


class Spring(LineForceBase):
    """Linear translational spring acting along the line between frame_a and frame_b.

    ``f = c * (length - s_unstretched)``; positive f pulls the frames together.

    Parameters
    ----------
    c : N/m
        Spring constant.
    s_unstretched : m
        Unstretched spring length.
    """

    partial = False
    c = Parameter(None, unit="N/m", min=0.0, description="Spring constant")
    s_unstretched = Parameter(0.0, unit="m", min=0.0, description="Unstretched spring length")

    def equations(self):
        self.line_equations()
        self.eq(self.f, self.c * (self.length - self.s_unstretched))


class Damper(LineForceBase):
    """Linear damper acting along the line between frame_a and frame_b: ``f = d * der(length)``.

    Parameters
    ----------
    d : N.s/m
        Damping constant.
    """

    partial = False
    d = Parameter(None, unit="N.s/m", min=0.0, description="Damping constant")

    def equations(self):
        self.line_equations()
        self.eq(self.f, self.d * self.length_rate())


class SpringDamper(LineForceBase):
    """Linear spring and damper in parallel along the line between frame_a and frame_b.

    Parameters
    ----------
    c : N/m
        Spring constant. s_unstretched : m unstretched length. d : N.s/m damping constant.
    """

    partial = False
    c = Parameter(None, unit="N/m", min=0.0, description="Spring constant")
    s_unstretched = Parameter(0.0, unit="m", min=0.0, description="Unstretched spring length")
    d = Parameter(0.0, unit="N.s/m", min=0.0, description="Damping constant")

    def equations(self):
        self.line_equations()
        self.eq(self.f, self.c * (self.length - self.s_unstretched) + self.d * self.length_rate())


class WorldForce(Component):
    """External force acting at frame_b, given by the input ``force`` resolved in the world frame.

    Ports
    -----
    frame_b : Frame
    force : RealInput (N, 3)
        Force acting at frame_b, resolved in world.
    """

    frame_b = Port(Frame_b)
    force = RealInput(shape=(3,), unit="N", description="Force resolved in world frame")

    def equations(self):
        self.eq(self.frame_b.f, -(self.frame_b.R @ self.force))
        self.eq(self.frame_b.t, ca.SX.zeros(3))


class WorldTorque(Component):
    """External torque acting at frame_b, given by the input ``torque`` resolved in the world frame.

    Ports
    -----
    frame_b : Frame
    torque : RealInput (N.m, 3)
        Torque acting at frame_b, resolved in world.
    """

    frame_b = Port(Frame_b)
    torque = RealInput(shape=(3,), unit="N.m", description="Torque resolved in world frame")

    def equations(self):
        self.eq(self.frame_b.f, ca.SX.zeros(3))
        self.eq(self.frame_b.t, -(self.frame_b.R @ self.torque))


class ForceAndTorque(Component):
    """Force and torque acting between two frames, resolved in ``frame_resolve`` (MSL
    ``Forces.ForceAndTorque`` with resolveInFrame = frame_resolve).

    The force acts at frame_b and, opposite, at frame_a (with the moment of the lever
    ``r_0(b) - r_0(a)``); the torque acts at frame_b and, opposite, at frame_a.

    Ports
    -----
    frame_a, frame_b : Frame
    frame_resolve : Frame
        Frame in which ``force`` and ``torque`` are resolved; it transmits nothing.
    force : RealInput (N, 3)
    torque : RealInput (N.m, 3)
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    frame_resolve = Port(Frame_resolve)
    force = RealInput(shape=(3,), unit="N", description="Force acting at frame_b, resolved in frame_resolve")
    torque = RealInput(shape=(3,), unit="N.m", description="Torque acting at frame_b, resolved in frame_resolve")

    def equations(self):
        Rr = self.frame_resolve.R
        f_0 = Rr.T @ self.force
        t_0 = Rr.T @ self.torque
        fb = -(self.frame_b.R @ f_0)
        self.eq(self.frame_b.f, fb)
        self.eq(self.frame_b.t, -(self.frame_b.R @ t_0))
        r_ab_0 = self.frame_b.r_0 - self.frame_a.r_0
        self.eq(self.frame_a.f, self.frame_a.R @ f_0)
        self.eq(self.frame_a.t, self.frame_a.R @ (t_0 + ca.cross(r_ab_0, f_0)))
        self.eq(self.frame_resolve.f, ca.SX.zeros(3))
        self.eq(self.frame_resolve.t, ca.SX.zeros(3))
