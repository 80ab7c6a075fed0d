"""Mathematical blocks (MSL Modelica.Blocks.Math): gains, sums, products, kinks.

``Abs``, ``Sign``, ``Max``, ``Min`` use CasADi's ``fabs``/``sign``/``fmax``/``fmin``, which the
compiler turns into exact events (the integrator never steps across a kink).
"""
from __future__ import annotations

import casadi as ca
import numpy as np

from ..core import Parameter, RealInput, RealOutput
from .interfaces import MIMO, MISO, SI2SO, SISO, Block, sized_parameter


class Gain(SISO):
    """Output the product of a gain and the input: ``y = k * u``.

    Ports
    -----
    u : RealInput
    y : RealOutput
    Parameters
    ----------
    k : 1
        Gain value multiplied with the input signal.
    """

    k = Parameter(1.0, unit="1", description="Gain value multiplied with input signal")

    def equations(self):
        self.eq(self.y, self.k * self.u)


class Add(SI2SO):
    """Weighted sum of two inputs: ``y = k1*u1 + k2*u2``.

    Parameters
    ----------
    k1, k2 : 1
        Gains of the inputs.
    """

    k1 = Parameter(1.0, description="Gain of input signal 1")
    k2 = Parameter(1.0, description="Gain of input signal 2")

    def equations(self):
        self.eq(self.y, self.k1 * self.u1 + self.k2 * self.u2)


class Add3(Block):
    """Weighted sum of three inputs: ``y = k1*u1 + k2*u2 + k3*u3``.

    Ports
    -----
    u1, u2, u3 : RealInput
    y : RealOutput
    """

    k1 = Parameter(1.0, description="Gain of input signal 1")
    k2 = Parameter(1.0, description="Gain of input signal 2")
    k3 = Parameter(1.0, description="Gain of input signal 3")
    u1 = RealInput(description="Connector 1 of Real input signals")
    u2 = RealInput(description="Connector 2 of Real input signals")
    u3 = RealInput(description="Connector 3 of Real input signals")
    y = RealOutput(description="Connector of Real output signals")

    def equations(self):
        self.eq(self.y, self.k1 * self.u1 + self.k2 * self.u2 + self.k3 * self.u3)


class Sum(MISO):
    """Weighted sum of the input vector: ``y = k' * u``.

    Parameters
    ----------
    k : 1, vector of size nin
        Gains of the inputs (default all ones).
    """

    def __init__(self, nin: int = 1, k=None, **kw):
        super().__init__(nin=nin, **kw)
        sized_parameter(self, "k", np.ones(self.nin) if k is None else np.reshape(k, -1),
                        description="Optional: sum coefficients")

    def equations(self):
        self.eq(self.y, ca.dot(self.k, self.u))


class Feedback(Block):
    """Difference of the command and the feedback: ``y = u1 - u2``.

    Ports
    -----
    u1 : RealInput (command), u2 : RealInput (feedback), y : RealOutput
    """

    u1 = RealInput(description="Commanded input")
    u2 = RealInput(description="Feedback input")
    y = RealOutput(description="Difference u1 - u2")

    def equations(self):
        self.eq(self.y, self.u1 - self.u2)


class Product(SI2SO):
    """Product of the two inputs: ``y = u1 * u2``."""

    def equations(self):
        self.eq(self.y, self.u1 * self.u2)


class Division(SI2SO):
    """Quotient of the two inputs: ``y = u1 / u2``."""

    def equations(self):
        self.eq(self.y, self.u1 / self.u2)


class Abs(SISO):
    """Absolute value of the input: ``y = |u|`` (the kink at 0 is an event)."""

    def equations(self):
        self.eq(self.y, ca.fabs(self.u))


class Sign(SISO):
    """Sign of the input: ``y = 1`` for u > 0, ``-1`` for u < 0, ``0`` at u = 0 (switch is an event)."""

    def equations(self):
        self.eq(self.y, ca.if_else(self.u > 0, 1.0, ca.if_else(self.u < 0, -1.0, 0.0)))


class Sqrt(SISO):
    """Square root of the input: ``y = sqrt(u)`` (u >= 0 required)."""

    def equations(self):
        self.eq(self.y, ca.sqrt(self.u))


class Max(SI2SO):
    """Larger of the two inputs: ``y = max(u1, u2)`` (switch is an event)."""

    def equations(self):
        self.eq(self.y, ca.fmax(self.u1, self.u2))


class Min(SI2SO):
    """Smaller of the two inputs: ``y = min(u1, u2)`` (switch is an event)."""

    def equations(self):
        self.eq(self.y, ca.fmin(self.u1, self.u2))


class Replicator(Block):
    """Replicate a scalar input to a vector output: ``y[i] = u`` (MSL ``Routing.Replicator``).

    Ports
    -----
    u : RealInput
    y : RealOutput, vector of size nout
    """

    u = RealInput(description="Connector of Real input signal")

    def __init__(self, nout: int = 1, **kw):
        super().__init__(**kw)
        self.nout = int(nout)
        self.y = RealOutput(shape=(self.nout,), description="Connector of Real output signals")

    def equations(self):
        for i in range(self.nout):
            self.eq(self.y[i], self.u)


class MatrixGain(MIMO):
    """Output the product of a gain matrix with the input vector: ``y = K * u``.

    Parameters
    ----------
    K : matrix of shape (nout, nin)
    """

    def __init__(self, K=((1.0, 0.0), (0.0, 1.0)), **kw):
        K = np.atleast_2d(np.asarray(K, float))
        super().__init__(nin=K.shape[1], nout=K.shape[0], **kw)
        sized_parameter(self, "K", K, description="Gain matrix which is multiplied with the input")

    def equations(self):
        self.eq(self.y, ca.mtimes(self.K, self.u))


class Element(Block):
    """Pick one element of a vector signal: ``y = u[index]`` (1-based, fixed at construction).

    vlvl connects whole ports; this block stands in for MSL's element connections such as
    ``connect(kinematicPTP.y[1], integrator.u)``.

    Ports
    -----
    u : RealInput, vector of size nin
    y : RealOutput
    """

    y = RealOutput(description="Selected element of u")

    def __init__(self, nin: int = 1, index: int = 1, **kw):
        super().__init__(**kw)
        self.nin, self.index = int(nin), int(index)
        if not 1 <= self.index <= self.nin:
            raise ValueError(f"Element: index {index} outside 1..{nin}")
        self.u = RealInput(shape=(self.nin,), description="Connector of Real input signals")

    def equations(self):
        self.eq(self.y, self.u[self.index - 1])
