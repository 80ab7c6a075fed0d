"""Continuous blocks with internal states (MSL Modelica.Blocks.Continuous) and limiters.

Initialization follows MSL's ``initType`` (a structural parameter):

* ``"NoInit"``: no initial equation (start values are guesses);
* ``"SteadyState"``: ``der(state) = 0``;
* ``"InitialState"``: ``state = x_start`` (or ``y_start`` where the state is the output);
* ``"InitialOutput"``: ``y = y_start`` (plus steady state of the remaining states).

The limiting blocks (``Limiter``, ``DeadZone``, ``SlewRateLimiter``, ``LimIntegrator``, the limiter
in ``LimPID``) switch at exact events.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..core import Binding, BooleanInput, Parameter, RealInput, RealOutput, Variable
from ..core.errors import ModelDefinitionError
from .interfaces import (INIT_PID_TYPES, INIT_TYPES, MIMO, SISO, Block, check_choice,
                         sized_parameter, sized_variable)
from .math import Add, Add3, Gain
from .sources import Constant

_EPS = 2.220446049250313e-16     # Modelica.Constants.eps


def _init(comp, name="initType", choices=INIT_TYPES):
    return check_choice(comp, name, choices)


class Integrator(SISO):
    """Integral of the input: ``der(y) = k * u``, with an optional reset.

    Ports
    -----
    u : RealInput
    y : RealOutput
    reset : BooleanInput, only with ``use_reset=True``
        At each rising edge ``y`` is reinitialized to ``set`` (``use_set=True``) or ``y_start``.
    set : RealInput, only with ``use_reset=True`` and ``use_set=True``
    Parameters
    ----------
    k : 1
        Integrator gain.
    initType : structural, default ``"InitialState"``
        ``SteadyState`` gives ``der(y) = 0``; ``InitialState``/``InitialOutput`` give ``y = y_start``.
    y_start
        Initial or guess value of the output (= state).
    use_reset, use_set : structural bool
    """

    k = Parameter(1.0, unit="1", description="Integrator gain")
    initType = Parameter("InitialState", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")
    use_reset = Parameter(False, structural=True, description="= true, if reset port enabled")
    use_set = Parameter(False, structural=True, description="= true, if set port enabled and used as "
                        "reinitialization value when reset")

    def __init__(self, **kw):
        super().__init__(**kw)
        if self.parameter_value("use_reset"):
            self.reset = BooleanInput(description="Reinitialize y at the rising edges of reset")
            if self.parameter_value("use_set"):
                self.set = RealInput(description="Value of y after a reset")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.y), self.k * self.u)
        if init == "SteadyState":
            self.initial_eq(self.der(self.y), 0.0)
        elif init in ("InitialState", "InitialOutput"):
            self.initial_eq(self.y, self.y_start)
        if self.parameter_value("use_reset"):
            target = self.set if self.parameter_value("use_set") else self.y_start
            self.when(self.reset, self.reinit(self.y, target))


class LimIntegrator(SISO):
    """Integrator whose output is held within ``[outMin, outMax]``.

    ``der(y) = 0`` while ``y`` is at a limit and ``k*u`` drives it further out, else ``k*u``
    (anti-windup: the integration restarts as soon as the input turns back). The switch is an event.

    Parameters
    ----------
    k : 1
        Integrator gain.
    outMax, outMin
        Limits of the output (``outMin = -outMax`` by default).
    initType : structural, default ``"InitialState"``
    y_start
        Initial or guess value of the output (must lie within the limits).
    """

    k = Parameter(1.0, unit="1", description="Integrator gain")
    outMax = Parameter(1.0, description="Upper limit of output")
    outMin = Parameter(None, description="Lower limit of output (default -outMax)")
    initType = Parameter("InitialState", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (must be in the limits)")

    def __init__(self, **kw):
        kw.setdefault("outMin", Binding(lambda: -self.outMax))
        super().__init__(**kw)

    def equations(self):
        init = _init(self)
        self.assert_(self.outMax >= self.outMin, "outMax must be >= outMin")
        ku = self.k * self.u
        hold = ca.logic_or(ca.logic_and(self.y < self.outMin, ku < 0),
                           ca.logic_and(self.y > self.outMax, ku > 0))
        self.eq(self.der(self.y), ca.if_else(hold, 0.0, ku))
        if init == "SteadyState":
            self.initial_eq(self.der(self.y), 0.0)
        elif init in ("InitialState", "InitialOutput"):
            self.initial_eq(self.y, self.y_start)


class Derivative(SISO):
    """Approximated derivative ``y = k s / (T s + 1) u``: ``der(x) = (u - x)/T``, ``y = k/T (u - x)``.

    Parameters
    ----------
    k : 1
        Gain. T : s time constant (> 0).
    initType : structural, default ``"NoInit"``
    x_start, y_start
        Initial values of the state and of the output.
    Variables
    ---------
    x
        State of the block.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    T = Parameter(0.01, unit="s", min=0.0, min_exclusive=True, description="Time constant (T > 0 required)")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    x_start = Parameter(0.0, description="Initial or guess value of state")
    y_start = Parameter(0.0, description="Initial value of output")
    x = Variable(0.0, description="State of block")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.x), (self.u - self.x) / self.T)
        self.eq(self.y, self.k / self.T * (self.u - self.x))
        if init == "SteadyState":
            self.initial_eq(self.der(self.x), 0.0)
        elif init == "InitialState":
            self.initial_eq(self.x, self.x_start)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)


class FirstOrder(SISO):
    """First order transfer function ``y = k / (T s + 1) u``: ``der(y) = (k u - y) / T``.

    Parameters
    ----------
    k : 1
        Gain. T : s time constant.
    initType : structural, default ``"NoInit"``
    y_start
        Initial or guess value of the output (= state).
    """

    k = Parameter(1.0, unit="1", description="Gain")
    T = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Time constant")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.y), (self.k * self.u - self.y) / self.T)
        if init == "SteadyState":
            self.initial_eq(self.der(self.y), 0.0)
        elif init in ("InitialState", "InitialOutput"):
            self.initial_eq(self.y, self.y_start)


class SecondOrder(SISO):
    """Second order transfer function ``y = k w^2 / (s^2 + 2 D w s + w^2) u``.

    ``der(y) = yd``, ``der(yd) = w (w (k u - y) - 2 D yd)``.

    Parameters
    ----------
    k : 1
        Gain. w : rad/s angular frequency. D : 1 damping.
    initType : structural, default ``"NoInit"``
    y_start, yd_start
        Initial values of the output and of its derivative.
    Variables
    ---------
    yd
        Derivative of the output.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    w = Parameter(1.0, unit="rad/s", description="Angular frequency")
    D = Parameter(1.0, unit="1", description="Damping")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output (= state)")
    yd_start = Parameter(0.0, description="Initial or guess value of derivative of output (= state)")
    yd = Variable(0.0, description="Derivative of y")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.y), self.yd)
        self.eq(self.der(self.yd), self.w * (self.w * (self.k * self.u - self.y) - 2 * self.D * self.yd))
        if init == "SteadyState":
            self.initial_eq(self.der(self.y), 0.0)
            self.initial_eq(self.der(self.yd), 0.0)
        elif init in ("InitialState", "InitialOutput"):
            self.initial_eq(self.y, self.y_start)
            self.initial_eq(self.yd, self.yd_start)


class PI(SISO):
    """Proportional-integral controller ``y = k (1 + 1/(T s)) u``: ``der(x) = u/T``, ``y = k (x + u)``.

    Parameters
    ----------
    k : 1
        Gain. T : s time constant of the integrator.
    initType : structural, default ``"NoInit"``
    x_start, y_start
    Variables
    ---------
    x
        State of the block.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    T = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Time constant (T > 0 required)")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    x_start = Parameter(0.0, description="Initial or guess value of state")
    y_start = Parameter(0.0, description="Initial value of output")
    x = Variable(0.0, description="State of block")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.x), self.u / self.T)
        self.eq(self.y, self.k * (self.x + self.u))
        if init == "SteadyState":
            self.initial_eq(self.der(self.x), 0.0)
        elif init == "InitialState":
            self.initial_eq(self.x, self.x_start)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)


def _integrator_init(init: str) -> str:
    if init == "SteadyState":
        return "SteadyState"
    if init in ("InitialState", "DoNotUse_InitialIntegratorState"):
        return "InitialState"
    return "NoInit"


def _derivative_init(init: str) -> str:
    if init in ("SteadyState", "InitialOutput"):
        return "SteadyState"
    if init == "InitialState":
        return "InitialState"
    return "NoInit"


class PID(SISO):
    """PID controller in the MSL structure ``y = k (u + I + D)``, built from sub-blocks.

    ``P`` (Gain 1), ``I`` (Integrator, gain 1/Ti), ``D`` (Derivative, gain Td, time constant
    Td/Nd), ``Add`` (Add3) and ``Gain`` (k), so ``pID.I.y`` and ``pID.D.x`` exist.

    Parameters
    ----------
    k : 1
        Gain. Ti : s integral time. Td : s derivative time. Nd : 1 derivative filter ratio.
    initType : structural, default ``"DoNotUse_InitialIntegratorState"`` (MSL)
    xi_start, xd_start, y_start
        Initial values of the integrator and derivative states and of the output.
    """

    k = Parameter(1.0, unit="1", description="Gain")
    Ti = Parameter(0.5, unit="s", min=0.0, min_exclusive=True, description="Time constant of Integrator")
    Td = Parameter(0.1, unit="s", min=0.0, description="Time constant of Derivative block")
    Nd = Parameter(10.0, min=100 * _EPS, description="The higher Nd, the more ideal the derivative block")
    initType = Parameter("DoNotUse_InitialIntegratorState", structural=True,
                         description="Type of initialization")
    xi_start = Parameter(0.0, description="Initial or guess value for integrator output (= integrator state)")
    xd_start = Parameter(0.0, description="Initial or guess value for state of derivative block")
    y_start = Parameter(0.0, description="Initial value of output")

    def __init__(self, **kw):
        super().__init__(**kw)
        init = _init(self, choices=INIT_PID_TYPES)
        self.P = Gain(k=1.0)
        self.I = Integrator(k=Binding(lambda: 1.0 / self.Ti), y_start=self.xi_start,
                            initType=_integrator_init(init))
        self.D = Derivative(k=self.Td, T=Binding(lambda: ca.fmax(self.Td / self.Nd, 100 * _EPS)),
                            x_start=self.xd_start, initType=_derivative_init(init))
        self.Gain = Gain(k=self.k)
        self.Add = Add3()
        for blk in (self.P, self.I, self.D):
            self.connect(self.u, blk.u)
        self.connect(self.P.y, self.Add.u1)
        self.connect(self.I.y, self.Add.u2)
        self.connect(self.D.y, self.Add.u3)
        self.connect(self.Add.y, self.Gain.u)
        self.connect(self.Gain.y, self.y)

    def equations(self):
        if self.parameter_value("initType") == "InitialOutput":
            self.initial_eq(self.y, self.y_start)


class Limiter(SISO):
    """Limit the range of a signal: ``y = min(max(u, uMin), uMax)`` (switches are events).

    Parameters
    ----------
    uMax, uMin
        Upper and lower limits of the input (``uMin = -uMax`` by default).
    """

    uMax = Parameter(1.0, description="Upper limits of input signals")
    uMin = Parameter(None, description="Lower limits of input signals (default -uMax)")
    strict = Parameter(False, structural=True, description="Accepted for MSL compatibility and ignored: "
                       "the switches are always exact events")
    limitsAtInit = Parameter(True, structural=True, description="Accepted for MSL compatibility and ignored: "
                             "the limits also hold during initialization")

    def __init__(self, **kw):
        kw.setdefault("uMin", Binding(lambda: -self.uMax))
        super().__init__(**kw)

    def equations(self):
        self.assert_(self.uMax >= self.uMin, "uMax must be >= uMin")
        self.eq(self.y, ca.if_else(self.u > self.uMax, self.uMax,
                                   ca.if_else(self.u < self.uMin, self.uMin, self.u)))


class DeadZone(SISO):
    """Dead zone: ``y = 0`` for ``uMin <= u <= uMax``, else ``u - uMax`` or ``u - uMin``.

    Parameters
    ----------
    uMax, uMin
        Upper and lower limits of the dead zone (``uMin = -uMax`` by default).
    """

    uMax = Parameter(1.0, description="Upper limit of dead zone")
    uMin = Parameter(None, description="Lower limit of dead zone (default -uMax)")

    def __init__(self, **kw):
        kw.setdefault("uMin", Binding(lambda: -self.uMax))
        super().__init__(**kw)

    def equations(self):
        self.assert_(self.uMax >= self.uMin, "uMax must be >= uMin")
        self.eq(self.y, ca.if_else(self.u > self.uMax, self.u - self.uMax,
                                   ca.if_else(self.u < self.uMin, self.u - self.uMin, 0.0)))


class SlewRateLimiter(SISO):
    """Limit the slew rate of a signal: ``der(y) = clamp((u - y)/Td, Falling, Rising)``.

    Parameters
    ----------
    Rising : 1/s
        Maximum rising slew rate (> 0). Falling : 1/s maximum falling rate (default -Rising).
    Td : s
        Derivative time constant (how closely y tracks u within the limits).
    initType : structural, default ``"SteadyState"`` (``y = u``); ``"InitialOutput"``: ``y = y_start``.
    """

    Rising = Parameter(1.0, min=0.0, min_exclusive=True, description="Maximum rising slew rate [+small..+inf)")
    Falling = Parameter(None, description="Maximum falling slew rate (default -Rising)")
    Td = Parameter(0.001, unit="s", min=0.0, min_exclusive=True, description="Derivative time constant")
    initType = Parameter("SteadyState", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial or guess value of output")

    def __init__(self, **kw):
        kw.setdefault("Falling", Binding(lambda: -self.Rising))
        super().__init__(**kw)

    def equations(self):
        init = _init(self)
        val = (self.u - self.y) / self.Td
        self.eq(self.der(self.y), ca.if_else(val < self.Falling, self.Falling,
                                             ca.if_else(val > self.Rising, self.Rising, val)))
        if init == "SteadyState":
            self.initial_eq(self.y, self.u)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)


RateLimiter = SlewRateLimiter


class LimPID(Block):
    """PID controller with limited output, anti-windup and setpoint weighting (MSL ``LimPID``).

    ``y = limit(k (P + I + D) + kFF u_ff)`` with ``P = wp u_s - u_m``, ``D`` the filtered derivative
    of ``wd u_s - u_m`` and ``I`` integrating ``u_s - u_m + (y - y_unlimited)/(k Ni)`` with gain 1/Ti
    (anti-windup by tracking the limiter). Sub-blocks carry MSL names: ``addP``, ``P``, ``addD``,
    ``D``, ``addI``, ``I``, ``addPID``, ``gainPID``, ``addFF``, ``addSat``, ``gainTrack``, ``limiter``
    (``Izero``/``Dzero`` replace I/D when absent).

    Ports
    -----
    u_s : RealInput (setpoint), u_m : RealInput (measurement), y : RealOutput;
    u_ff : RealInput only with ``withFeedForward=True``.
    Parameters
    ----------
    controllerType : structural, ``"P"``, ``"PI"``, ``"PD"`` or ``"PID"`` (default)
    k : 1
        Gain (>= 0). Ti, Td : s integral and derivative times.
    yMax, yMin
        Output limits (``yMin = -yMax`` by default).
    wp, wd : 1
        Setpoint weights of the proportional and derivative parts.
    Ni : 1
        Anti-windup tracking gain factor ``Ni * Ti`` is the tracking time constant.
    Nd : 1
        Derivative filter: time constant ``Td / Nd``.
    initType : structural (MSL InitPID, default ``"DoNotUse_InitialIntegratorState"``)
    xi_start, xd_start, y_start
    """

    controllerType = Parameter("PID", structural=True, description="Type of controller")
    k = Parameter(1.0, unit="1", min=0.0, description="Gain of controller")
    Ti = Parameter(0.5, unit="s", min=0.0, min_exclusive=True, description="Time constant of Integrator block")
    Td = Parameter(0.1, unit="s", min=0.0, description="Time constant of Derivative block")
    yMax = Parameter(1.0, description="Upper limit of output")
    yMin = Parameter(None, description="Lower limit of output (default -yMax)")
    wp = Parameter(1.0, min=0.0, description="Set-point weight for Proportional block (0..1)")
    wd = Parameter(0.0, min=0.0, description="Set-point weight for Derivative block (0..1)")
    Ni = Parameter(0.9, min=100 * _EPS, description="Ni*Ti is time constant of anti-windup compensation")
    Nd = Parameter(10.0, min=100 * _EPS, description="The higher Nd, the more ideal the derivative block")
    withFeedForward = Parameter(False, structural=True, description="Use feed-forward input?")
    kFF = Parameter(1.0, description="Gain of feed-forward input")
    initType = Parameter("DoNotUse_InitialIntegratorState", structural=True,
                         description="Type of initialization")
    xi_start = Parameter(0.0, description="Initial or guess value for integrator output (= integrator state)")
    xd_start = Parameter(0.0, description="Initial or guess value for state of derivative block")
    y_start = Parameter(0.0, description="Initial value of output")
    strict = Parameter(False, structural=True, description="Accepted for MSL compatibility and ignored "
                       "(exact events)")
    limitsAtInit = Parameter(True, structural=True, description="Accepted for MSL compatibility and ignored "
                             "(the limiter also acts during initialization)")

    u_s = RealInput(description="Connector of setpoint input signal")
    u_m = RealInput(description="Connector of measurement input signal")
    y = RealOutput(description="Connector of actuator output signal")

    def __init__(self, **kw):
        kw.setdefault("yMin", Binding(lambda: -self.yMax))
        super().__init__(**kw)
        ctype = check_choice(self, "controllerType", ("P", "PI", "PD", "PID"))
        init = check_choice(self, "initType", INIT_PID_TYPES)
        with_i = ctype in ("PI", "PID")
        with_d = ctype in ("PD", "PID")
        self.addP = Add(k1=self.wp, k2=-1.0)
        self.P = Gain(k=1.0)
        self.gainPID = Gain(k=self.k)
        self.addPID = Add3()
        self.addFF = Add(k1=1.0, k2=self.kFF)
        self.limiter = Limiter(uMax=self.yMax, uMin=self.yMin)
        self.connect(self.u_s, self.addP.u1)
        self.connect(self.u_m, self.addP.u2)
        self.connect(self.addP.y, self.P.u)
        self.connect(self.P.y, self.addPID.u1)
        if with_d:
            self.addD = Add(k1=self.wd, k2=-1.0)
            self.D = Derivative(k=self.Td, T=Binding(lambda: ca.fmax(self.Td / self.Nd, 1e-14)),
                                x_start=self.xd_start, initType=_derivative_init(init))
            self.connect(self.u_s, self.addD.u1)
            self.connect(self.u_m, self.addD.u2)
            self.connect(self.addD.y, self.D.u)
            self.connect(self.D.y, self.addPID.u2)
        else:
            self.Dzero = Constant(k=0.0)
            self.connect(self.Dzero.y, self.addPID.u2)
        if with_i:
            self.addI = Add3(k2=-1.0)
            self.I = Integrator(k=Binding(lambda: 1.0 / self.Ti), y_start=self.xi_start,
                                initType=_integrator_init(init))
            self.addSat = Add(k1=1.0, k2=-1.0)
            self.gainTrack = Gain(k=Binding(lambda: 1.0 / (self.k * self.Ni)))
            self.connect(self.u_s, self.addI.u1)
            self.connect(self.u_m, self.addI.u2)
            self.connect(self.gainTrack.y, self.addI.u3)
            self.connect(self.addI.y, self.I.u)
            self.connect(self.I.y, self.addPID.u3)
            self.connect(self.limiter.y, self.addSat.u1)
            self.connect(self.addFF.y, self.addSat.u2)
            self.connect(self.addSat.y, self.gainTrack.u)
        else:
            self.Izero = Constant(k=0.0)
            self.connect(self.Izero.y, self.addPID.u3)
        if self.parameter_value("withFeedForward"):
            self.u_ff = RealInput(description="Optional connector of feed-forward input signal")
            self.connect(self.u_ff, self.addFF.u2)
        else:
            self.FFzero = Constant(k=0.0)
            self.connect(self.FFzero.y, self.addFF.u2)
        self.connect(self.addPID.y, self.gainPID.u)
        self.connect(self.gainPID.y, self.addFF.u1)
        self.connect(self.addFF.y, self.limiter.u)
        self.connect(self.limiter.y, self.y)

    def equations(self):
        if self.parameter_value("initType") == "InitialOutput":
            self.initial_eq(self.gainPID.y, self.y_start)


class TransferFunction(SISO):
    """Linear transfer function ``y = (b[1] s^nb-1 + ... + b[nb]) / (a[1] s^na-1 + ... + a[na]) u``.

    Controller canonical form with the scaled state ``x_scaled`` (MSL):
    ``der(x_scaled[1]) = (-a[2:na] x_scaled + a_end u) / a[1]``,
    ``der(x_scaled[2:nx]) = x_scaled[1:nx-1]``, ``y = (bb[2:na] - d a[2:na]) x_scaled / a_end + d u``,
    ``x = x_scaled / a_end``, with ``bb`` the numerator padded to the length of ``a`` and ``d = bb[1]/a[1]``.

    Parameters
    ----------
    b, a : vectors (sizes fixed at construction; values tunable)
        Numerator and denominator coefficients, highest power first.
    initType : structural, default ``"NoInit"``
    x_start : vector of size na-1, y_start
    Variables
    ---------
    x, x_scaled
        State of the transfer function (controller canonical form) and its scaled version.
    """

    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial value of output (derivatives of y are zero up to nx-1-th derivative)")

    def __init__(self, b=(1.0,), a=(1.0,), x_start=None, **kw):
        super().__init__(**kw)
        b = np.atleast_1d(np.asarray(b, float))
        a = np.atleast_1d(np.asarray(a, float))
        if b.size > a.size:
            raise ModelDefinitionError(f"{self._path_or_class()}: the numerator b must not be longer than "
                                       f"the denominator a")
        self.na, self.nb, self.nx = a.size, b.size, a.size - 1
        sized_parameter(self, "b", b, description="Numerator coefficients of transfer function")
        sized_parameter(self, "a", a, description="Denominator coefficients of transfer function")
        # a_end is a[end] unless it vanishes (then 1); the choice is made on the construction value
        self._a_end_is_one = not (abs(a[-1]) > 100 * _EPS * math.sqrt(float(a @ a)))
        if self.nx:
            sized_parameter(self, "x_start", np.zeros(self.nx) if x_start is None else x_start,
                            description="Initial or guess values of states")
            sized_variable(self, "x", self.nx, description="State of transfer function from controller "
                           "canonical form")
            sized_variable(self, "x_scaled", self.nx, description="Scaled vector x")

    def equations(self):
        init = _init(self)
        na, nb, nx = self.na, self.nb, self.nx
        a = self.a
        if na == 1:
            a = ca.vertcat(a)
        b = ca.vertcat(self.b)
        bb = ca.vertcat(ca.SX.zeros(na - nb, 1), b) if na > nb else b
        d = bb[0] / a[0]
        if nx == 0:
            self.eq(self.y, d * self.u)
            if init == "InitialOutput":
                pass
            return
        a_end = 1.0 if self._a_end_is_one else a[na - 1]
        xs = self.x_scaled
        a2 = a[1:na]
        self.eq(self.der(xs[0]), (-ca.dot(a2, xs) + a_end * self.u) / a[0])
        for i in range(1, nx):
            self.eq(self.der(xs[i]), xs[i - 1])
        self.eq(self.y, ca.dot(bb[1:na] - d * a2, xs) / a_end + d * self.u)
        self.eq(self.x, xs / a_end)
        if init == "SteadyState":
            self.initial_eq(self.der(xs), 0.0)
        elif init == "InitialState":
            self.initial_eq(xs, self.x_start * a_end)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)
            for i in range(1, nx):
                self.initial_eq(self.der(xs[i]), 0.0)


class StateSpace(MIMO):
    """Linear state space system ``der(x) = A x + B u``, ``y = C x + D u``.

    Parameters
    ----------
    A, B, C, D : matrices (shapes fixed at construction from the values; values tunable)
        ``D`` defaults to zeros.
    initType : structural, default ``"NoInit"``
        ``"InitialOutput"`` is supported when ``C`` is square (``C x = y_start - D u``).
    x_start, y_start : vectors
    Variables
    ---------
    x : vector of size nx
        State vector.
    """

    initType = Parameter("NoInit", structural=True, description="Type of initialization")

    def __init__(self, A=((1.0, 0.0), (0.0, 1.0)), B=((1.0,), (1.0,)), C=((1.0, 1.0),), D=None,
                 x_start=None, y_start=None, **kw):
        A = np.atleast_2d(np.asarray(A, float))
        B = np.asarray(B, float).reshape(A.shape[0], -1)
        C = np.asarray(C, float).reshape(-1, A.shape[0])
        D = np.zeros((C.shape[0], B.shape[1])) if D is None else np.asarray(D, float).reshape(C.shape[0], B.shape[1])
        super().__init__(nin=B.shape[1], nout=C.shape[0], **kw)
        self.nx = A.shape[0]
        for name, val in (("A", A), ("B", B), ("C", C), ("D", D)):
            sized_parameter(self, name, val, description=f"Matrix {name} of state space model")
        sized_parameter(self, "x_start", np.zeros(self.nx) if x_start is None else x_start,
                        description="Initial or guess values of states")
        sized_parameter(self, "y_start", np.zeros(self.nout) if y_start is None else y_start,
                        description="Initial values of outputs (remaining states are in steady state if possible)")
        sized_variable(self, "x", self.nx, description="State vector")

    def equations(self):
        init = _init(self)
        self.eq(self.der(self.x), ca.mtimes(self.A, self.x) + ca.mtimes(self.B, self.u))
        self.eq(self.y, ca.mtimes(self.C, self.x) + ca.mtimes(self.D, self.u))
        if init == "SteadyState":
            self.initial_eq(self.der(self.x), 0.0)
        elif init == "InitialState":
            self.initial_eq(self.x, self.x_start)
        elif init == "InitialOutput":
            if self.nout != self.nx:
                raise ModelDefinitionError(f"{self._path_or_class()}: initType='InitialOutput' needs as "
                                           f"many outputs as states here (least squares form not supported)")
            self.initial_eq(self.y, self.y_start)


class LowpassButterworth(SISO):
    """Butterworth low-pass filter of order n, as a cascade of second order sections (MSL).

    Section i: ``der(x1[i]) = x2[i]``, ``der(x2[i]) = w0^2 z[i] - 2 D[i] w0 x2[i] - w0^2 x1[i]``,
    ``z[i+1] = x1[i]``, ``z[1] = u``; odd n adds ``der(xr) = (z[m+1] - xr) w``. Poles on the unit
    circle at ``pi/2 + pi/n (i - 1/2)`` scaled by ``w = 2 pi f``; ``y = gain * (x1[m] or xr)``.

    Parameters
    ----------
    n : structural, order of the filter (>= 1).
    f : Hz
        Cut-off frequency (-3 dB).
    gain : 1
    initType : structural, default ``"NoInit"``
    x1_start, x2_start : vectors of size n//2; xr_start; y_start
    Variables
    ---------
    x1, x2 : vectors of size n//2
        States of the second order sections (der(x1) = x2).
    xr
        State of the real pole for odd order (0 otherwise).
    """

    n = Parameter(2, structural=True, description="Order of filter")
    f = Parameter(1.0, unit="Hz", min=0.0, min_exclusive=True, description="Cut-off frequency")
    gain = Parameter(1.0, description="Gain (= amplitude of frequency response at zero frequency)")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    xr_start = Parameter(0.0, description="Initial or guess value of real pole for uneven order otherwise dummy")
    y_start = Parameter(0.0, description="Initial value of output")
    xr = Variable(0.0, description="State of real pole for uneven order otherwise dummy")

    def __init__(self, x1_start=None, x2_start=None, **kw):
        super().__init__(**kw)
        n = int(self.parameter_value("n"))
        if n < 1:
            raise ModelDefinitionError(f"{self._path_or_class('n')} must be >= 1")
        self.m = n // 2
        self.even = 2 * self.m == n
        if self.m:
            sized_parameter(self, "x1_start", np.zeros(self.m) if x1_start is None else x1_start,
                            description="Initial or guess values of states 1 (der(x1) = x2)")
            sized_parameter(self, "x2_start", np.zeros(self.m) if x2_start is None else x2_start,
                            description="Initial or guess values of states 2")
            sized_variable(self, "x1", self.m, description="States 1 of second order filters (der(x1) = x2)")
            sized_variable(self, "x2", self.m, description="States 2 of second order filters")

    def equations(self):
        init = _init(self)
        n, m = int(self.parameter_value("n")), self.m
        w = 2 * math.pi * self.f
        z = self.u
        for i in range(m):
            pr = math.cos(math.pi / 2 + math.pi / n * (i + 0.5))
            pi_ = math.sin(math.pi / 2 + math.pi / n * (i + 0.5))
            w0 = (pr ** 2 + pi_ ** 2) * w
            D = -pr / (pr ** 2 + pi_ ** 2)
            x1, x2 = self.x1[i], self.x2[i]
            self.eq(self.der(x1), x2)
            self.eq(self.der(x2), w0 ** 2 * z - 2 * D * w0 * x2 - w0 ** 2 * x1)
            z = x1
        if self.even:
            self.eq(self.xr, 0.0)
            self.eq(self.y, self.gain * z)
        else:
            self.eq(self.der(self.xr), (z - self.xr) * w)
            self.eq(self.y, self.gain * self.xr)
        if init == "SteadyState":
            if m:
                self.initial_eq(self.der(self.x1), 0.0)
                self.initial_eq(self.der(self.x2), 0.0)
            if not self.even:
                self.initial_eq(self.der(self.xr), 0.0)
        elif init == "InitialState":
            if m:
                self.initial_eq(self.x1, self.x1_start)
                self.initial_eq(self.x2, self.x2_start)
            if not self.even:
                self.initial_eq(self.xr, self.xr_start)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)
            if m:
                self.initial_eq(self.der(self.x1), 0.0)
                nx2 = m - 1 if self.even else m
                for i in range(nx2):
                    self.initial_eq(self.der(self.x2[i]), 0.0)


class CriticalDamping(SISO):
    """Critically damped filter of order n: n equal real poles.

    ``der(x[1]) = (u - x[1]) w``, ``der(x[i]) = (x[i-1] - x[i]) w``, ``y = x[n]``, with
    ``w = 2 pi f / alpha``; ``alpha = sqrt(2^(1/n) - 1)`` if ``normalized`` (then ``|H| = 1/sqrt(2)``,
    -3.01 dB, at f), else 1. This is MSL's ``Blocks.Continuous.CriticalDamping`` block. MSL's
    general ``Blocks.Continuous.Filter`` with ``analogFilter = CriticalDamping`` normalizes to exactly
    -3 dB instead (``alpha = sqrt(10^(3/(10 n)) - 1)``, 0.64229 for n = 2 against 0.64359 here): use
    :class:`Filter` to reproduce models built with that block.

    Parameters
    ----------
    n : structural, order of the filter.
    f : Hz
        Cut-off frequency.
    normalized : structural bool
    initType : structural, default ``"NoInit"``
    x_start : vector of size n; y_start
    Variables
    ---------
    x : vector of size n
        Filter states.
    """

    n = Parameter(2, structural=True, description="Order of filter")
    f = Parameter(1.0, unit="Hz", min=0.0, min_exclusive=True, description="Cut-off frequency")
    normalized = Parameter(True, structural=True, description="= true, if amplitude at f_cut is -3db, otherwise unmodified filter")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial value of output")

    def __init__(self, x_start=None, **kw):
        super().__init__(**kw)
        n = int(self.parameter_value("n"))
        if n < 1:
            raise ModelDefinitionError(f"{self._path_or_class('n')} must be >= 1")
        self.nn = n
        sized_parameter(self, "x_start", np.zeros(n) if x_start is None else x_start,
                        description="Initial or guess values of states")
        sized_variable(self, "x", n, description="Filter states")

    def equations(self):
        init = _init(self)
        n = self.nn
        alpha = math.sqrt(2 ** (1 / n) - 1) if self.parameter_value("normalized") else 1.0
        w = 2 * math.pi * self.f / alpha
        x = self.x
        self.eq(self.der(x[0]), (self.u - x[0]) * w)
        for i in range(1, n):
            self.eq(self.der(x[i]), (x[i - 1] - x[i]) * w)
        self.eq(self.y, x[n - 1])
        if init == "SteadyState":
            self.initial_eq(self.der(x), 0.0)
        elif init == "InitialState":
            self.initial_eq(x, self.x_start)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)
            for i in range(n - 1):
                self.initial_eq(self.der(x[i]), 0.0)


class Filter(SISO):
    """MSL ``Blocks.Continuous.Filter`` for ``analogFilter = "CriticalDamping"``, ``filterType = "LowPass"``.

    ``order`` equal real poles ``r = -2 pi f_cut / alpha`` with ``alpha = sqrt(10^(3/(10 order)) - 1)``
    if ``normalized`` (exactly -3 dB at ``f_cut``, MSL ``Internal.Filter.base.CriticalDamping``), else 1::

        der(x[1]) = r (x[1] - u),   der(x[i]) = r (x[i] - x[i-1]),   y = gain x[order]

    Other analog filters and filter types of MSL's block are not provided by this block (a
    :class:`~vlvl.core.errors.ModelDefinitionError` says so); :class:`LowpassButterworth` and
    :class:`CriticalDamping` cover the Butterworth low pass and MSL's CriticalDamping block.

    Parameters
    ----------
    analogFilter : structural, ``"CriticalDamping"``
    filterType : structural, ``"LowPass"``
    order : structural int >= 1
    f_cut : Hz
        Cut-off frequency (> 0).
    gain : 1
        Gain (the DC gain of the low pass).
    normalized : structural bool
    init : structural, ``"SteadyState"`` (MSL default), ``"InitialState"``, ``"InitialOutput"`` or ``"NoInit"``
    x_start : vector of size order; y_start
    Variables
    ---------
    x : vector of size order
        Filter states (the output of each first-order section).
    """

    analogFilter = Parameter("CriticalDamping", structural=True, description="Analog filter characteristics")  # noqa: N815
    filterType = Parameter("LowPass", structural=True, description="Type of filter")  # noqa: N815
    order = Parameter(2, structural=True, description="Order of filter")
    f_cut = Parameter(1.0, unit="Hz", min=0.0, min_exclusive=True, description="Cut-off frequency")
    gain = Parameter(1.0, description="Gain (= amplitude of frequency response at zero frequency)")
    normalized = Parameter(True, structural=True, description="= true, if amplitude at f_cut = -3db")
    init = Parameter("SteadyState", structural=True, description="Type of initialization")
    y_start = Parameter(0.0, description="Initial value of output")

    def __init__(self, x_start=None, **kw):
        super().__init__(**kw)
        for name, allowed in (("analogFilter", ("CriticalDamping",)), ("filterType", ("LowPass",))):
            val = self.parameter_value(name)
            if val not in allowed:
                raise ModelDefinitionError(
                    f"{self._path_or_class(name)} = {val!r}: this Filter implements {allowed[0]!r} only "
                    f"(use LowpassButterworth or CriticalDamping for other low-pass filters)")
        n = self.parameter_value("order")
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1:
            raise ModelDefinitionError(f"{self._path_or_class('order')} = {n!r} must be an integer >= 1")
        self.nn = int(n)
        sized_parameter(self, "x_start", np.zeros(self.nn) if x_start is None else x_start,
                        description="Initial or guess values of states")
        sized_variable(self, "x", self.nn, description="Filter states")

    @property
    def alpha(self) -> float:
        """Frequency correction factor of the normalized filter."""
        return math.sqrt(10 ** (3 / (10 * self.nn)) - 1) if self.parameter_value("normalized") else 1.0

    def equations(self):
        init = _init(self, "init")
        n = self.nn
        r = -2 * math.pi * self.f_cut / self.alpha
        x = self.x
        self.eq(self.der(x[0]), r * (x[0] - self.u))
        for i in range(1, n):
            self.eq(self.der(x[i]), r * (x[i] - x[i - 1]))
        self.eq(self.y, self.gain * x[n - 1])
        if init == "SteadyState":
            self.initial_eq(self.der(x), 0.0)
        elif init == "InitialState":
            self.initial_eq(x, self.x_start)
        elif init == "InitialOutput":
            self.initial_eq(self.y, self.y_start)
            for i in range(n - 1):
                self.initial_eq(self.der(x[i]), 0.0)


class Notch(SISO):
    """Second order notch (band-stop) filter ``y = (s^2 + w0^2) / (s^2 + (w0/Q) s + w0^2) u``.

    States: ``der(x1) = x2``, ``der(x2) = w0^2 (u - x1) - (w0/Q) x2``, output
    ``y = u - x2 / (Q w0)``; zero gain at ``f0``, unit gain at DC and high frequency, -3 dB band
    width ``f0/Q``.

    Parameters
    ----------
    f0 : Hz
        Notch (centre) frequency.
    Q : 1
        Quality factor (centre frequency / -3 dB bandwidth).
    initType : structural, default ``"NoInit"`` (``"SteadyState"``: der(x1) = der(x2) = 0)
    Variables
    ---------
    x1, x2
        Low-pass filtered input and its derivative.
    """

    f0 = Parameter(1.0, unit="Hz", min=0.0, min_exclusive=True, description="Notch frequency")
    Q = Parameter(1.0, min=0.0, min_exclusive=True, description="Quality factor")
    initType = Parameter("NoInit", structural=True, description="Type of initialization")
    x1 = Variable(0.0, description="Low-pass filtered input")
    x2 = Variable(0.0, description="Derivative of x1")

    def equations(self):
        init = _init(self)
        w0 = 2 * math.pi * self.f0
        self.eq(self.der(self.x1), self.x2)
        self.eq(self.der(self.x2), w0 ** 2 * (self.u - self.x1) - w0 / self.Q * self.x2)
        self.eq(self.y, self.u - self.x2 / (self.Q * w0))
        if init == "SteadyState":
            self.initial_eq(self.der(self.x1), 0.0)
            self.initial_eq(self.der(self.x2), 0.0)
        elif init == "InitialState":
            self.initial_eq(self.x1, 0.0)
            self.initial_eq(self.x2, 0.0)


class Der(SISO):
    """Ideal derivative of the input: ``y = der(u)``."""

    def equations(self):
        self.eq(self.y, self.der(self.u))
