"""Torques at the hinge A of a leg's primary strut (paper §6.2): the push-off torsion spring of the
release mechanism and the deployment lock (stowage hold before release, final latch at full
deployment). Both act between the hinge's ``support`` (flange_a) and ``axis`` (flange_b) flanges, so
``phi_rel`` is the deployment angle ``lambda``."""
from __future__ import annotations

import casadi as ca

from ..core import Boolean, BooleanInput, BooleanOutput, Parameter, RealOutput
from ..mechanics.rotational.interfaces import PartialCompliant, PartialCompliantWithRelativeStates

#: Smoothing angle of the event-free end stop of :class:`DeploymentLock` (rad).
STOP_SMOOTHING = 1.0e-6


class PushOffSpring(PartialCompliant):
    """Preloaded torsion spring of the release mechanism: ``T = tau0 - c phi_rel`` drives ``phi_rel``
    positive while ``enable`` is true and ``phi_rel < phi_max`` (paper: active only once the
    deployment command is latched and while lambda is small, "e.g. less than 1 deg"); zero otherwise.
    Leaving the window is an exact event (a relation on ``phi_rel``).

    Ports
    -----
    flange_a, flange_b : Rotational.Flange
        Support and axis of the hinge; ``T`` turns flange_b positive (``flange_b.tau = tau = -T``).
    enable : BooleanInput
        The latched deployment command.
    Parameters
    ----------
    tau0 : N.m
        Torque at ``phi_rel = 0`` (preload).
    c : N.m/rad
        Torsional stiffness (the torque decreases as the leg opens).
    phi_max : rad
        End of the push-off window (the spring is at its stop beyond it).
    Variables
    ---------
    T : N.m
        Push-off torque on the leg (output).
    active : Boolean
        ``enable and phi_rel < phi_max``.
    """

    partial = False
    enable = BooleanInput(description="Latched deployment command")
    T = RealOutput(unit="N.m", description="Push-off torque on the leg (drives phi_rel positive)")
    tau0 = Parameter(200.0, unit="N.m", min=0.0, description="Push-off torque at phi_rel = 0")
    c = Parameter(3000.0, unit="N.m/rad", min=0.0, description="Torsional stiffness of the push-off spring")
    phi_max = Parameter(0.017453292519943295, unit="rad", min=0.0, description="End of the push-off window (1 deg)")

    def equations(self):
        super().equations()
        active = ca.logic_and(self.enable, self.phi_rel < self.phi_max)
        self.eq(self.T, ca.if_else(active, self.tau0 - self.c * self.phi_rel, 0.0))
        self.eq(self.tau, -self.T)


class DeploymentLock(PartialCompliantWithRelativeStates):
    """Stowage hold and final latch of a leg hinge (stiff torsional spring-damper laws).

    * Before ``released``: the leg is held in its stowed position, ``T = -c phi_rel - d w_rel``
      (hold-down / release mechanism).
    * After release: free until ``phi_rel`` reaches ``phi_latch``; then ``latched`` becomes true for
      good and the leg is locked there, ``T = -c (phi_rel - phi_latch) - d w_rel``: it cannot fold
      back (or open further) except for the elastic deflection of the lock.
    * The end stop at ``phi_latch`` is also written without an event, as the smooth spring
      ``T = -c (x + sqrt(x^2 + w^2)) / 2``, ``x = phi_rel - phi_latch``, ``w = 1e-6 rad`` (at most
      ``c w / 2`` = 2.5 N.m for the default ``c`` at ``x = 0``, below 1e-5 N.m one degree before the
      stop): the integrator, which advances with the relations of the last event until it finds the
      next crossing, then never carries the leg past its stop into a configuration where the loop
      cannot close.

    The latch instant is an exact event. Its indicator is ``phi_rel - phi_latch + latched`` (rad), so
    the oscillation of the locked leg about ``phi_latch`` does not trigger further events.

    Ports
    -----
    flange_a, flange_b : Rotational.Flange
        Support and axis of the hinge (``flange_b.tau = tau = -T``).
    released : BooleanInput
        True once the deployment command has reached the leg (the hold opens).
    latched : BooleanOutput
        True from the first instant ``phi_rel >= phi_latch`` after release.
    Parameters
    ----------
    phi_latch : rad
        Deployment angle of the final latch.
    c : N.m/rad
        Stiffness of the hold and of the latch.
    d : N.m.s/rad
        Damping of the hold and of the latch.
    Variables
    ---------
    T : N.m
        Torque of the hold or latch on the leg (output, positive opens the leg).
    locked : Boolean
        Internal latch state (= ``latched``).
    """

    partial = False
    released = BooleanInput(description="Deployment command has reached the leg (hold opens)")
    latched = BooleanOutput(description="Final latch engaged")
    T = RealOutput(unit="N.m", description="Hold / latch torque on the leg (positive opens it)")
    phi_latch = Parameter(0.5235987755982988, unit="rad", description="Deployment angle of the final latch")
    c = Parameter(5.0e6, unit="N.m/rad", min=0.0, description="Stiffness of the hold and of the latch")
    d = Parameter(3.0e4, unit="N.m.s/rad", min=0.0, description="Damping of the hold and of the latch")
    locked = Boolean(False, description="Final latch engaged (internal state)")

    def equations(self):
        super().equations()
        lk = self.locked
        self.when(self.phi_rel - self.phi_latch + ca.if_else(lk, 1.0, 0.0) >= 0.0,
                  self.assign(self.locked, ca.logic_or(self.pre(lk), self.released)),
                  description="final latch")
        hold = -self.c * self.phi_rel - self.d * self.w_rel
        latch = -self.c * (self.phi_rel - self.phi_latch) - self.d * self.w_rel
        x = self.phi_rel - self.phi_latch
        stop = -self.c * 0.5 * (x + ca.sqrt(x * x + STOP_SMOOTHING ** 2))
        self.eq(self.T, ca.if_else(lk, latch, ca.if_else(self.released, stop, hold)))
        self.eq(self.tau, -self.T)
        self.eq(self.latched, lk)
