"""Kinematic sensors (MSL ``MultiBody.Sensors``): absolute and relative position, velocity,
angular velocity and orientation (quaternion) of frames. Sensors transmit no force or torque.

``resolveInFrame`` (structural): ``"world"``, ``"frame_a"`` (absolute sensors: the measured frame)
or, for relative sensors, ``"frame_a"`` / ``"frame_b"`` / ``"world"``.
"""
from __future__ import annotations

import casadi as ca

from ..core import Component, Parameter, Port, RealOutput
from .frames import Frame_a, Frame_b, to_Q_smooth

_RES_ABS = ("world", "frame_a")
_RES_REL = ("world", "frame_a", "frame_b")


def _no_load(comp, *frames):
    for f in frames:
        comp.eq(f.f, ca.SX.zeros(3))
        comp.eq(f.t, ca.SX.zeros(3))


def _resolve(choice, vec_0, frames, allowed):
    if choice not in allowed:
        raise ValueError(f"resolveInFrame must be one of {allowed}, got {choice!r}")
    if choice == "world":
        return vec_0
    return frames[choice].R @ vec_0


class _Absolute(Component):
    partial = True
    frame_a = Port(Frame_a, "Coordinate system from which the kinematic quantity is measured")
    resolveInFrame = Parameter("world", structural=True,  # noqa: N815
                               description="Frame in which the output is resolved")

    def _out(self, vec_0):
        return _resolve(self.resolveInFrame, vec_0, {"frame_a": self.frame_a}, _RES_ABS)


class AbsolutePosition(_Absolute):
    """Absolute position ``r`` of frame_a's origin (resolved in world or frame_a).

    Ports
    -----
    frame_a : Frame
    r : RealOutput (m, 3)
    """

    partial = False
    r = RealOutput(shape=(3,), unit="m", description="Absolute position vector of frame_a")

    def equations(self):
        self.eq(self.r, self._out(self.frame_a.r_0))
        _no_load(self, self.frame_a)


class AbsoluteVelocity(_Absolute):
    """Absolute velocity ``v`` of frame_a's origin.

    Ports
    -----
    frame_a : Frame
    v : RealOutput (m/s, 3)
    """

    partial = False
    v = RealOutput(shape=(3,), unit="m/s", description="Absolute velocity vector")

    def equations(self):
        self.eq(self.v, self._out(self.frame_a.v_0))
        _no_load(self, self.frame_a)


class AbsoluteAngularVelocity(_Absolute):
    """Absolute angular velocity ``w`` of frame_a.

    Ports
    -----
    frame_a : Frame
    w : RealOutput (rad/s, 3)
    """

    partial = False
    w = RealOutput(shape=(3,), unit="rad/s", description="Absolute angular velocity vector")

    def equations(self):
        self.eq(self.w, self._out(self.frame_a.R.T @ self.frame_a.w))
        _no_load(self, self.frame_a)


class AbsoluteQuaternion(Component):
    """Orientation quaternion ``Q`` (Q[4] real part) of frame_a relative to world (trace formula,
    valid while the rotation angle stays below 180 deg).

    Ports
    -----
    frame_a : Frame
    Q : RealOutput (4)
    """

    frame_a = Port(Frame_a)
    Q = RealOutput(shape=(4,), description="Quaternion of frame_a")

    def equations(self):
        self.eq(self.Q, to_Q_smooth(self.frame_a.R))
        _no_load(self, self.frame_a)


class _Relative(Component):
    partial = True
    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    resolveInFrame = Parameter("frame_a", structural=True,  # noqa: N815
                               description="Frame in which the output is resolved")

    def _out(self, vec_0):
        return _resolve(self.resolveInFrame, vec_0, {"frame_a": self.frame_a, "frame_b": self.frame_b}, _RES_REL)


class BasicRelativePosition(_Relative):
    """Relative position ``r_rel`` of frame_b's origin with respect to frame_a's origin."""

    partial = False
    r_rel = RealOutput(shape=(3,), unit="m", description="Relative position vector")

    def equations(self):
        self.eq(self.r_rel, self._out(self.frame_b.r_0 - self.frame_a.r_0))
        _no_load(self, self.frame_a, self.frame_b)


class RelativePosition(Component):
    """Relative position ``r_rel`` of frame_b with respect to frame_a, resolved in ``resolveInFrame``.

    Ports
    -----
    frame_a, frame_b : Frame
    r_rel : RealOutput (m, 3)
    """

    frame_a = Port(Frame_a)
    frame_b = Port(Frame_b)
    r_rel = RealOutput(shape=(3,), unit="m", description="Relative position vector")
    resolveInFrame = Parameter("frame_a", structural=True,  # noqa: N815
                               description="Frame in which the output is resolved")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.relativePosition = BasicRelativePosition(resolveInFrame=self.resolveInFrame)
        self.connect(self.frame_a, self.relativePosition.frame_a)
        self.connect(self.frame_b, self.relativePosition.frame_b)
        self.connect(self.relativePosition.r_rel, self.r_rel)


class RelativeVelocity(_Relative):
    """Relative velocity of frame_b's origin with respect to frame_a's origin (MSL semantics): the
    derivative of ``r_rel`` is taken in frame_a, ``v_rel_a = der(R_a (r_b - r_a))``, and the result is
    resolved in ``resolveInFrame``.

    Ports
    -----
    frame_a, frame_b : Frame
    v_rel : RealOutput (m/s, 3)
    """

    partial = False
    v_rel = RealOutput(shape=(3,), unit="m/s", description="Relative velocity vector")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        dr_a = fa.R @ (fb.r_0 - fa.r_0)
        v_rel_a = fa.R @ (fb.v_0 - fa.v_0) - ca.cross(fa.w, dr_a)   # d/dt (R_a r) = R_a v - w_a x (R_a r)
        self.eq(self.v_rel, self._out(fa.R.T @ v_rel_a))
        _no_load(self, fa, fb)


class RelativeAngularVelocity(_Relative):
    """Relative angular velocity ``w_rel`` of frame_b with respect to frame_a.

    Ports
    -----
    frame_a, frame_b : Frame
    w_rel : RealOutput (rad/s, 3)
    """

    partial = False
    w_rel = RealOutput(shape=(3,), unit="rad/s", description="Relative angular velocity vector")

    def equations(self):
        fa, fb = self.frame_a, self.frame_b
        w_0 = fb.R.T @ fb.w - fa.R.T @ fa.w
        self.eq(self.w_rel, self._out(w_0))
        _no_load(self, fa, fb)
