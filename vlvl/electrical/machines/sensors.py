"""Machine sensors: HallSensor, RotorAngleSensor (MSL Electrical.Machines.Sensors)."""
from __future__ import annotations

import math

from ...core import Component, Integer, Parameter, Port, RealOutput
from ...mechanics.rotational import Flange


class HallSensor(Component):
    """Electrical rotor angle wrapped to [0, 2 pi): ``y = mod(p*(flange.phi - phi0), 2 pi)``.

    The wrap is an exact event: ``y = p*(flange.phi - phi0) - 2 pi n`` with the discrete
    counter ``n`` changed when ``y`` leaves [0, 2 pi) (by one per event iteration, so the start
    may lie any number of turns away). ``phi0`` is the shaft angle at which the flux linkage of
    phase 1 is at its maximum (MSL default ``-pi/p``).

    Ports
    -----
    flange : Flange
        Measured shaft (no torque).
    y : RealOutput, rad
        Electrical angle.
    Parameters
    ----------
    p : 1
        Number of pole pairs. phi0 : rad initial mechanical angle (default -pi/p).
    Variables
    ---------
    n : Integer
        Number of completed electrical turns.
    """

    flange = Port(Flange, "Flange to be measured")
    y = RealOutput(unit="rad", description="Electrical angle")
    p = Parameter(2.0, unit="1", min=1.0, description="Number of pole pairs")
    phi0 = Parameter(None, unit="rad", description="Initial mechanical angle (default -pi/p)")
    n = Integer(0, description="Number of completed electrical turns")

    def __init__(self, **kw):
        if "phi0" not in kw:
            kw["phi0"] = -math.pi / float(kw.get("p", 2.0))
        super().__init__(**kw)

    def equations(self):
        two_pi = 2 * math.pi
        x = self.p * (self.flange.phi - self.phi0)
        n_old = self.pre(self.n)
        y_old = x - two_pi * n_old
        self.eq(self.n, n_old + (y_old >= two_pi) - (y_old < 0))
        self.eq(self.flange.tau, 0.0)
        self.eq(self.y, x - two_pi * self.n)


class RotorAngleSensor(Component):
    """Electrical rotor angle (not wrapped) ``y = p*(flange.phi - phi0)``.

    Ports
    -----
    flange : Flange
    y : RealOutput, rad
    """

    flange = Port(Flange, "Flange to be measured")
    y = RealOutput(unit="rad", description="Electrical angle")
    p = Parameter(2.0, unit="1", min=1.0, description="Number of pole pairs")
    phi0 = Parameter(0.0, unit="rad", description="Mechanical angle offset")

    def equations(self):
        self.eq(self.flange.tau, 0.0)
        self.eq(self.y, self.p * (self.flange.phi - self.phi0))
