"""Signal sources (MSL Modelica.Blocks.Sources).

Switching instants (``startTime``, ramp ends, table breakpoints, pulse edges) are relations on
time, so the simulator stops exactly at them.
"""
from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..core import Integer, Parameter
from ..core.declarations import numeric_array
from ..core.errors import ModelDefinitionError
from .interfaces import BooleanSO, MO, SO, SignalSource, check_choice, sized_parameter


class Constant(SO):
    """Constant output: ``y = k``.

    Parameters
    ----------
    k
        Constant output value.
    """

    k = Parameter(1.0, description="Constant output value")

    def equations(self):
        self.eq(self.y, self.k)


class Step(SignalSource):
    """Step: ``y = offset + (height if time >= startTime else 0)``.

    Parameters
    ----------
    height
        Height of step. offset; startTime : s.
    """

    height = Parameter(1.0, description="Height of step")

    def equations(self):
        self.eq(self.y, self.offset + ca.if_else(self.time < self.startTime, 0.0, self.height))


class Ramp(SignalSource):
    """Ramp from ``offset`` to ``offset + height`` over ``duration`` starting at ``startTime``.

    Parameters
    ----------
    height
        Height of ramp. duration : s (>= 0). offset; startTime : s.
    """

    height = Parameter(1.0, description="Height of ramp")
    duration = Parameter(2.0, unit="s", min=0.0, description="Duration of ramp (= 0.0 gives a Step)")

    def equations(self):
        t = self.time
        rising = (t - self.startTime) * self.height / ca.fmax(self.duration, 1e-300)
        self.eq(self.y, self.offset + ca.if_else(
            t < self.startTime, 0.0,
            ca.if_else(t < self.startTime + self.duration, rising, self.height)))


class Sine(SignalSource):
    """Sine: ``y = offset + amplitude sin(2 pi f (time - startTime) + phase)`` for time >= startTime.

    Parameters
    ----------
    amplitude
        Amplitude of sine wave. f : Hz frequency. phase : rad. offset; startTime : s.
    """

    amplitude = Parameter(1.0, description="Amplitude of sine wave")
    f = Parameter(1.0, unit="Hz", description="Frequency of sine wave")
    phase = Parameter(0.0, unit="rad", description="Phase of sine wave")

    def equations(self):
        t = self.time
        s = self.amplitude * ca.sin(2 * math.pi * self.f * (t - self.startTime) + self.phase)
        self.eq(self.y, self.offset + ca.if_else(t < self.startTime, 0.0, s))


class Cosine(Sine):
    """Cosine: ``y = offset + amplitude cos(2 pi f (time - startTime) + phase)`` for time >= startTime."""

    def equations(self):
        t = self.time
        s = self.amplitude * ca.cos(2 * math.pi * self.f * (t - self.startTime) + self.phase)
        self.eq(self.y, self.offset + ca.if_else(t < self.startTime, 0.0, s))


class TimeTable(SignalSource):
    """Linear interpolation in a table of (time, value) rows: ``y = offset + table(time - startTime)``.

    Each breakpoint is a relation on time (an exact event). Two rows with the same time give a
    jump. Outside the table the first/last segment is extrapolated (``"LastTwoPoints"``, MSL's
    default) or the end value is held (``"HoldLastPoint"``).

    Parameters
    ----------
    table : array of shape (n, 2), sizes fixed at construction
        Rows ``[time, value]`` with non-decreasing times (values tunable).
    extrapolation : structural, ``"LastTwoPoints"`` or ``"HoldLastPoint"``
    timeScale : s
        Time scale of the first table column.
    """

    extrapolation = Parameter("LastTwoPoints", structural=True, description="Extrapolation of data outside the definition range")
    timeScale = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Time scale of first table column")

    def __init__(self, table=((0.0, 0.0), (1.0, 1.0)), **kw):
        super().__init__(**kw)
        table = np.atleast_2d(numeric_array(table, f"{self._path_or_class('table')}", ModelDefinitionError))
        if table.ndim != 2 or table.shape[1] != 2 or table.shape[0] < 1:
            raise ModelDefinitionError(f"{self._path_or_class('table')}: expected rows [time, value]")
        if np.any(np.diff(table[:, 0]) < 0):
            raise ModelDefinitionError(f"{self._path_or_class('table')}: times must not decrease")
        self._times = table[:, 0].copy()
        sized_parameter(self, "table", table, description="Table matrix (time = first column)")

    def equations(self):
        mode = check_choice(self, "extrapolation", ("LastTwoPoints", "HoldLastPoint"))
        tab = self.table
        n = len(self._times)
        t = (self.time - self.startTime) / self.timeScale
        tt = [tab[i, 0] for i in range(n)]
        vv = [tab[i, 1] for i in range(n)]
        segs = [i for i in range(n - 1) if self._times[i + 1] > self._times[i]]

        def line(i):
            return vv[i] + (vv[i + 1] - vv[i]) * (t - tt[i]) / (tt[i + 1] - tt[i])

        if not segs:
            value = ca.SX(vv[-1])
        else:
            last = segs[-1]
            value = line(last) if mode == "LastTwoPoints" else ca.if_else(t < tt[last + 1], line(last), vv[-1])
            for i in reversed(segs[:-1]):
                value = ca.if_else(t < tt[i + 1], line(i), value)
            first = segs[0]
            if mode == "HoldLastPoint":
                value = ca.if_else(t < tt[first], vv[first], value)
        self.eq(self.y, self.offset + value)


class KinematicPTP(MO):
    """Acceleration of a point-to-point move with limited speed and acceleration (MSL ``KinematicPTP``).

    All axes move synchronously on a common path ``s(t)`` in [0, 1]: constant acceleration
    ``sdd_max`` for ``Ta``, constant speed ``sd_max`` (if reached) until ``Tv``, constant
    deceleration until ``Te``. The output is the acceleration ``y = deltaq * sdd`` (integrate
    twice for position). Phase changes are time events.

    Parameters
    ----------
    deltaq : vector
        Distance to move. qd_max : vector maximum speeds (> 0). qdd_max : vector maximum
        accelerations (> 0). startTime : s.
    """

    startTime = Parameter(0.0, unit="s", description="Time instant at which movement starts")

    def __init__(self, deltaq=(1.0,), qd_max=(1.0,), qdd_max=(1.0,), **kw):
        dq, qd, qdd = (np.atleast_1d(numeric_array(v, f"KinematicPTP.{n}", ModelDefinitionError))
                       for n, v in (("deltaq", deltaq), ("qd_max", qd_max), ("qdd_max", qdd_max)))
        nout = max(dq.size, qd.size, qdd.size)
        super().__init__(nout=nout, **kw)
        for name, v in (("deltaq", dq), ("qd_max", qd), ("qdd_max", qdd)):
            if v.size not in (1, nout):
                raise ModelDefinitionError(f"{self._path_or_class(name)}: size {v.size}, expected 1 or {nout}")
            if name != "deltaq" and np.any(v <= 0):
                raise ModelDefinitionError(f"{self._path_or_class(name)} must be > 0")
            sized_parameter(self, name, v)

    def equations(self):
        nout = self.nout

        def get(vec, i):
            return vec[i] if vec.numel() > 1 else vec[0]

        dq = [get(ca.vertcat(self.deltaq), i) for i in range(nout)]
        qd = [get(ca.vertcat(self.qd_max), i) for i in range(nout)]
        qdd = [get(ca.vertcat(self.qdd_max), i) for i in range(nout)]
        aux1 = [ca.fabs(dq[i] / qd[i]) for i in range(nout)]
        aux2 = [ca.fabs(dq[i] / qdd[i]) for i in range(nout)]
        m1, m2 = aux1[0], aux2[0]
        for i in range(1, nout):
            m1, m2 = ca.fmax(m1, aux1[i]), ca.fmax(m2, aux2[i])
        sd_max = 1.0 / m1
        sdd_max = 1.0 / m2
        Ta1 = ca.sqrt(1.0 / sdd_max)
        Ta2 = sd_max / sdd_max
        no_w = Ta2 >= Ta1
        Tv = ca.if_else(no_w, Ta1, 1.0 / sd_max)
        Te = ca.if_else(no_w, Ta1 + Ta1, Tv + Ta2)
        Ta = ca.if_else(no_w, Ta1, Ta2)
        t = self.time - self.startTime
        sdd = ca.if_else(t < 0, 0.0,
                         ca.if_else(t < Ta, sdd_max,
                                    ca.if_else(t < Tv, 0.0,
                                               ca.if_else(t < Te, -sdd_max, 0.0))))
        for i in range(nout):
            self.eq(self.y[i], dq[i] * sdd)


class Pulse(SignalSource):
    """Periodic pulse: ``y = offset + amplitude`` during the first ``width`` % of each period.

    The period count ``count`` is a discrete variable advanced by a when clause on
    ``time >= startTime + (count + 1) period``; the period start is ``T_start = startTime +
    count period``, and both edges are exact events. The simulation must start at or before
    ``startTime + period``.

    Parameters
    ----------
    amplitude; width : % of period (0..100); period : s; nperiod : structural (< 0: infinite).
    Variables
    ---------
    count
        Number of completed periods (discrete).
    """

    amplitude = Parameter(1.0, description="Amplitude of pulse")
    width = Parameter(50.0, min=0.0, max=100.0, description="Width of pulse in % of period")
    period = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Time for one period")
    nperiod = Parameter(-1, structural=True, description="Number of periods (< 0 means infinite)")
    count = Integer(0, description="Period count")

    def equations(self):
        t_start = self.startTime + self.count * self.period
        self.when(self.time >= t_start + self.period, self.assign(self.count, self.pre(self.count) + 1))
        on = ca.logic_and(self.time >= self.startTime,
                          self.time < t_start + self.width / 100.0 * self.period)
        npd = self.parameter_value("nperiod")
        if npd >= 0:
            on = ca.logic_and(on, self.count < npd)
        self.eq(self.y, self.offset + ca.if_else(on, self.amplitude, 0.0))


class BooleanConstant(BooleanSO):
    """Constant Boolean output ``y = k``."""

    k = Parameter(True, structural=True, description="Constant output value")

    def equations(self):
        self.eq(self.y, 1.0 if self.parameter_value("k") else 0.0)


class BooleanStep(BooleanSO):
    """Boolean step: ``y = startValue`` before ``startTime``, ``not startValue`` after (exact event).

    Parameters
    ----------
    startTime : s; startValue : structural bool.
    """

    startTime = Parameter(0.0, unit="s", description="Time instant of step start")
    startValue = Parameter(False, structural=True, description="Output before startTime")

    def equations(self):
        after = self.time >= self.startTime
        self.eq(self.y, ca.logic_not(after) if self.parameter_value("startValue") else after)


class BooleanPulse(BooleanSO):
    """Periodic Boolean pulse: true during the first ``width`` % of each period after ``startTime``.

    Parameters
    ----------
    width : % (0..100); period : s; startTime : s.
    Variables
    ---------
    count
        Number of completed periods (discrete); the period start is ``startTime + count period``.
    """

    width = Parameter(50.0, min=0.0, max=100.0, description="Width of pulse in % of period")
    period = Parameter(1.0, unit="s", min=0.0, min_exclusive=True, description="Time for one period")
    startTime = Parameter(0.0, unit="s", description="Time instant of first pulse")
    count = Integer(0, description="Period count")

    def equations(self):
        t_start = self.startTime + self.count * self.period
        self.when(self.time >= t_start + self.period, self.assign(self.count, self.pre(self.count) + 1))
        self.eq(self.y, ca.logic_and(self.time >= self.startTime,
                                     self.time < t_start + self.width / 100.0 * self.period))


class SampleTrigger(BooleanSO):
    """Sample instants ``startTime + k period``: ``y`` is true at each sample instant only.

    A discrete sample counter ``count`` gives the next sample time
    ``t_next = startTime + count period``; ``y = time > t_next`` becomes true at the sample and the
    when clause advances ``count`` in the same event iteration, so ``y`` is false again right
    after it. The relation is strict so that a sample at the initial time is taken (just after it).

    Parameters
    ----------
    period : s; startTime : s.
    Variables
    ---------
    count
        Number of samples so far (discrete).
    """

    period = Parameter(0.01, unit="s", min=0.0, min_exclusive=True, description="Sample period")
    startTime = Parameter(0.0, unit="s", description="Time instant of first sample trigger")
    count = Integer(0, description="Number of samples taken")

    def equations(self):
        trig = self.time > self.startTime + self.count * self.period
        self.when(trig, self.assign(self.count, self.pre(self.count) + 1))
        self.eq(self.y, trig)
