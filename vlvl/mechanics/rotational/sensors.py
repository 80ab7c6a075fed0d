"""Ideal rotational sensors (MSL Rotational.Sensors): no torque is drawn unless the sensor is in the cut.

Absolute sensors measure ``flange`` (``flange.tau = 0``); relative sensors measure
``flange_b - flange_a``; cut sensors (TorqueSensor, MultiSensor) join flange_a and flange_b rigidly
and output the torque transmitted from flange_a to flange_b (``tau = flange_a.tau``).
"""
from __future__ import annotations

from ...core import Component, Port, RealOutput
from .interfaces import Flange


class AngleSensor(Component):
    """Absolute angle ``phi = flange.phi`` (rad)."""

    flange = Port(Flange)
    phi = RealOutput(unit="rad", description="Absolute angle of flange")

    def equations(self):
        self.eq(self.phi, self.flange.phi)
        self.eq(self.flange.tau, 0.0)


class SpeedSensor(Component):
    """Absolute angular velocity ``w = der(flange.phi)`` (rad/s)."""

    flange = Port(Flange)
    w = RealOutput(unit="rad/s", description="Absolute angular velocity of flange")

    def equations(self):
        self.eq(self.w, self.der(self.flange.phi))
        self.eq(self.flange.tau, 0.0)


class AccSensor(Component):
    """Absolute angular acceleration ``a = der(der(flange.phi))`` (rad/s2)."""

    flange = Port(Flange)
    a = RealOutput(unit="rad/s2", description="Absolute angular acceleration of flange")

    def equations(self):
        self.eq(self.a, self.der(self.der(self.flange.phi)))
        self.eq(self.flange.tau, 0.0)


class RelAngleSensor(Component):
    """Relative angle ``phi_rel = flange_b.phi - flange_a.phi`` (rad)."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    phi_rel = RealOutput(unit="rad", description="Relative angle between two flanges (= flange_b.phi - flange_a.phi)")

    def equations(self):
        self.eq(self.phi_rel, self.flange_b.phi - self.flange_a.phi)
        self.eq(self.flange_a.tau, 0.0)
        self.eq(self.flange_b.tau, 0.0)


class RelSpeedSensor(Component):
    """Relative angular velocity ``w_rel = der(flange_b.phi - flange_a.phi)`` (rad/s)."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    w_rel = RealOutput(unit="rad/s", description="Relative angular velocity (= der(flange_b.phi - flange_a.phi))")

    def equations(self):
        self.eq(self.w_rel, self.der(self.flange_b.phi - self.flange_a.phi))
        self.eq(self.flange_a.tau, 0.0)
        self.eq(self.flange_b.tau, 0.0)


class TorqueSensor(Component):
    """Cut torque ``tau = flange_a.tau`` transmitted from flange_a to flange_b (N.m); flanges rigidly joined."""

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    tau = RealOutput(unit="N.m", description="Torque in flange flange_a and flange_b (= flange_a.tau = -flange_b.tau)")

    def equations(self):
        self.eq(self.flange_a.phi, self.flange_b.phi)
        self.eq(self.flange_a.tau, self.tau)
        self.eq(self.flange_b.tau, -self.tau)


class MultiSensor(Component):
    """Cut sensor for torque ``tau``, speed ``w`` and transmitted power ``power = w*tau``.

    Ports
    -----
    flange_a, flange_b : Flange
        Rigidly joined.
    tau : RealOutput, N.m
        Torque (= flange_a.tau). w : RealOutput, rad/s speed of the flanges.
    power : RealOutput, W
        Power flowing from flange_a to flange_b (= tau*w).
    """

    flange_a = Port(Flange)
    flange_b = Port(Flange)
    tau = RealOutput(unit="N.m", description="Torque in flange flange_a and flange_b")
    w = RealOutput(unit="rad/s", description="Absolute angular velocity of flange_a and flange_b")
    power = RealOutput(unit="W", description="Power in flange flange_a (= tau*w)")

    def equations(self):
        self.eq(self.flange_a.phi, self.flange_b.phi)
        self.eq(self.w, self.der(self.flange_a.phi))
        self.eq(self.flange_a.tau, self.tau)
        self.eq(self.flange_b.tau, -self.tau)
        self.eq(self.power, self.tau * self.w)
