"""Space phasor transforms (MSL Electrical.Machines.SpacePhasors), amplitude-invariant.

For an m-phase quantity ``x[k]`` (k = 1..m) with phase orientation ``theta_k = (k-1) 2 pi/m``:

* space phasor (Clarke):  ``x_ = 2/m * sum_k x[k] * (cos theta_k, sin theta_k)``
* zero sequence:          ``x0 = 1/m * sum_k x[k]``
* inverse:                ``x[k] = x_[1] cos theta_k + x_[2] sin theta_k + x0``

The factor 2/m makes the transform amplitude-invariant: a symmetric system
``x[k] = X cos(w t - theta_k)`` has the space phasor ``X (cos w t, sin w t)`` of length X (peak).

Rotation (Park): ``rotation_matrix(a) = [[cos a, -sin a], [sin a, cos a]]`` turns a phasor by +a;
MSL's ``Rotator(x, angle)`` turns it by -angle, i.e. expresses it in a frame rotated by ``angle``
(stator frame -> rotor frame with ``angle = gamma``).

The functions work on numbers (NumPy) and on CasADi symbols alike.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ...core import Component, RealInput, RealOutput


def orientation(m: int) -> np.ndarray:
    """Phase orientations ``theta_k = (k-1) 2 pi / m`` (rad)."""
    return np.array([k * 2 * math.pi / m for k in range(m)])


def transformation_matrix(m: int) -> np.ndarray:
    """The 2 x m amplitude-invariant space phasor matrix ``2/m [cos theta_k; sin theta_k]``."""
    th = orientation(m)
    return 2.0 / m * np.vstack([np.cos(th), np.sin(th)])


def inverse_transformation(m: int) -> np.ndarray:
    """The m x 2 inverse: ``x[k] = cos(theta_k) x_[1] + sin(theta_k) x_[2]`` (plus the zero sequence)."""
    th = orientation(m)
    return np.column_stack([np.cos(th), np.sin(th)])


def _is_sym(x):
    return isinstance(x, (ca.SX, ca.MX, ca.DM))


def to_space_phasor(x, m: int | None = None):
    """(space phasor[2], zero sequence) of the m-phase quantity ``x``."""
    if _is_sym(x):
        m = m or x.numel()
        T = ca.DM(transformation_matrix(m))
        return ca.mtimes(T, ca.vec(x)), ca.sum1(ca.vec(x)) / m
    x = np.asarray(x, dtype=float)
    m = m or x.shape[-1]
    return x @ transformation_matrix(m).T, np.sum(x, axis=-1) / m


def from_space_phasor(x_, zero, m: int):
    """The m phase values of a space phasor ``x_[2]`` and zero sequence ``zero``."""
    if _is_sym(x_) or _is_sym(zero):
        return ca.mtimes(ca.DM(inverse_transformation(m)), ca.vec(x_)) + zero
    x_ = np.asarray(x_, dtype=float)
    return x_ @ inverse_transformation(m).T + np.asarray(zero, dtype=float)[..., None]


def rotation_matrix(angle):
    """Matrix of rotation by +angle (rotor frame -> stator frame for ``angle = gamma``)."""
    if _is_sym(angle):
        c, s = ca.cos(angle), ca.sin(angle)
        return ca.vertcat(ca.horzcat(c, -s), ca.horzcat(s, c))
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


def rotate(x_, angle):
    """MSL ``Rotator``: the phasor expressed in a frame rotated by ``angle`` (turned by -angle)."""
    if _is_sym(x_) or _is_sym(angle):
        c, s = ca.cos(angle), ca.sin(angle)
        return ca.vertcat(c * x_[0] + s * x_[1], -s * x_[0] + c * x_[1])
    c, s = np.cos(angle), np.sin(angle)
    x_ = np.asarray(x_, dtype=float)
    return np.stack([c * x_[..., 0] + s * x_[..., 1], -s * x_[..., 0] + c * x_[..., 1]], axis=-1)


def clarke(x):
    """Three-phase Clarke transform (alpha, beta, zero), amplitude-invariant (numbers or symbols)."""
    sp, z = to_space_phasor(x, 3)
    return sp, z


def park(x, angle):
    """Three-phase Park transform: (d, q) of the abc quantity ``x`` in the frame at ``angle``."""
    sp, _ = to_space_phasor(x, 3)
    return rotate(sp, angle)


def inverse_park(dq, angle, zero=0.0):
    """abc values of the rotor-frame phasor ``dq`` at electrical angle ``angle``."""
    return from_space_phasor(rotate(dq, -angle), zero, 3)


# ------------------------------------------------------------------ blocks
class ToSpacePhasor(Component):
    """Block: m-phase signals -> space phasor ``y[2]`` and zero sequence ``zero`` (amplitude-invariant).

    Ports
    -----
    u[m] : RealInput
    y[2] : RealOutput
        Space phasor (alpha, beta).
    zero : RealOutput
        Zero sequence component.
    Parameters
    ----------
    m : int
        Number of phases (structural, set at construction: ``ToSpacePhasor(m=3)``).
    """

    def __init__(self, m: int = 3, **kw):
        super().__init__(**kw)
        self._m = int(m)
        self.u = RealInput(shape=self._m, description="m-phase input")
        self.y = RealOutput(shape=2, description="Space phasor")
        self.zero = RealOutput(description="Zero sequence component")

    def equations(self):
        sp, z = to_space_phasor(self.u, self._m)
        self.eq(self.y, sp)
        self.eq(self.zero, z)


class FromSpacePhasor(Component):
    """Block: space phasor ``u[2]`` and zero sequence ``zero`` -> m-phase signals ``y[m]``.

    Ports
    -----
    u[2] : RealInput
    zero : RealInput
    y[m] : RealOutput
    """

    def __init__(self, m: int = 3, **kw):
        super().__init__(**kw)
        self._m = int(m)
        self.u = RealInput(shape=2, description="Space phasor")
        self.zero = RealInput(description="Zero sequence component")
        self.y = RealOutput(shape=self._m, description="m-phase output")

    def equations(self):
        self.eq(self.y, from_space_phasor(self.u, self.zero, self._m))


class Rotator(Component):
    """Block (MSL ``Rotator``): ``y`` is ``u`` expressed in a frame rotated by ``angle``.

    Ports
    -----
    u[2] : RealInput
    angle : RealInput, rad
    y[2] : RealOutput
    """

    u = RealInput(shape=2, description="Space phasor")
    angle = RealInput(unit="rad", description="Rotation angle")
    y = RealOutput(shape=2, description="Rotated space phasor")

    def equations(self):
        self.eq(self.y, rotate(self.u, self.angle))


def polar_angle(x1, x2):
    """``atan2(x2, x1)`` in (-pi, pi], as MSL's ``ToPolar`` (no event at the jump from +pi to -pi,
    like Modelica's ``atan2``: an output, not something to integrate across).

    Numerical conventions: on the branch cut the principal value +pi is returned also when
    round-off makes ``x2`` slightly negative (``x2`` is shifted by 1e-12*|x|, an angle bias of
    1e-12 rad); the 1e-150 shift keeps the derivative finite at the origin.
    """
    r = ca.sqrt(x1 ** 2 + x2 ** 2 + 1e-300)
    return ca.atan2(x2 + 1e-12 * r, x1 + 1e-150)


class ToPolar(Component):
    """Block: space phasor ``u[2]`` -> polar ``y = (length, angle)``, angle in (-pi, pi].

    The angle jumps from +pi to -pi without an event, as Modelica's ``atan2`` (MSL's block does the
    same); use it as an output, not as the input of a dynamic block.

    Ports
    -----
    u[2] : RealInput
    y[2] : RealOutput
        ``y[1] = |u|``, ``y[2] = atan2(u[2], u[1])``.
    """

    u = RealInput(shape=2, description="Space phasor")
    y = RealOutput(shape=2, description="Length and angle")

    def equations(self):
        # a tiny floor keeps the Jacobian finite at u = 0 (value error below 1e-150)
        self.eq(self.y[0], ca.sqrt(self.u[0] ** 2 + self.u[1] ** 2 + 1e-300))
        self.eq(self.y[1], polar_angle(self.u[0], self.u[1]))


class FromPolar(Component):
    """Block: polar ``u = (length, angle)`` -> space phasor ``y[2]``.

    Ports
    -----
    u[2] : RealInput
    y[2] : RealOutput
    """

    u = RealInput(shape=2, description="Length and angle")
    y = RealOutput(shape=2, description="Space phasor")

    def equations(self):
        self.eq(self.y, ca.vertcat(self.u[0] * ca.cos(self.u[1]), self.u[0] * ca.sin(self.u[1])))
