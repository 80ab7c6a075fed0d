"""Power drive electronics, levels 3 and 4 (paper §5.4.3-5.4.4): field-oriented control of the PMSM.

Level 3 (:class:`PdeL3`): ``i_sq* = C*/K_t``, ``i_sd* = 0``; the measured phase currents are
Park-transformed with the electrical rotor angle ``n_p*phi_m`` into ``(i_sd, i_sq)``; two PI current
controllers with the decoupling of Eqs. 15-16 give the voltage references

    v_sd* = PI_d(i_sd* - i_sd) - w_el Lq i_sq
    v_sq* = PI_q(i_sq* - i_sq) + w_el (Ld i_sd + psi_pm),       w_el = n_p w_m

which the inverse Park transform turns into three phase voltages of an ideal voltage source.

Level 4 (:class:`PdeL4`): the same controller; the voltage reference space phasor drives a space
vector PWM (:class:`vlvl.electrical.powerconverters.SVPWM`, 10 kHz carrier by default, reference
sampled once per period) and a three-phase two-level inverter of ideal transistors with
anti-parallel freewheeling diodes (:class:`vlvl.electrical.powerconverters.Polyphase2Level`) on a
DC source. Every switching is an event (time events of the modulator, state events of the diodes).

Controller tuning (both levels, from the same PMSM data set as the motor): pole-zero cancellation,
``Kp = L w_c``, ``Ki = Rs w_c`` (``Ti = L/Rs``), so each decoupled current loop is first order with
bandwidth ``w_c`` (default 2 pi 250 Hz, a quarter of a decade below the 10 kHz carrier).

Topology: the voltage source / inverter drives ``plug_p`` (to the motor's ``plug_sp``); ``plug_n``
(to the motor's ``plug_sn``) is joined in the motor's star point, which floats (MSL's topology:
the star point is not grounded). Level 3's source is referenced to ground through its own star;
level 4's DC bus minus rail is grounded.

Ports (:class:`~vlvl.tvc.interfaces.PdePhaseContract`): ``tau_ref`` (C*, N.m), ``plug_p``,
``plug_n``, ``phi_m``, ``w_m``.
"""
from __future__ import annotations

import math

import casadi as ca

from ..core import Parameter, RealOutput, Variable
from ..core.errors import ParameterError
from ..electrical.analog import ConstantVoltage, Ground
from ..electrical.machines import SM_PermanentMagnetData
from ..electrical.machines.spacephasors import inverse_park, park, rotate
from ..electrical.multiphase import CurrentSensor, SignalVoltage, Star
from ..electrical.powerconverters import PWM, Polyphase2Level
from .interfaces import PdePhaseContract
from .motor_pmsm import TvcPmsmData


class _PdeFoc(PdePhaseContract):
    """Common part of PDE L3/L4: current measurement, Park, decoupled d/q PI, voltage reference."""

    partial = True
    K_t = Parameter(1.5, unit="N.m/A", min=1e-12, description="Torque constant 3/2 p psi_pm")
    n_p = Parameter(4.0, unit="1", min=1.0, description="Pole pairs (the paper's n_p)")
    Rs = Parameter(0.1, unit="Ohm", min=0.0, description="Stator resistance (controller model)")
    Ld = Parameter(1e-3, unit="H", min=0.0, description="d-axis inductance (controller model)")
    Lq = Parameter(1e-3, unit="H", min=0.0, description="q-axis inductance (controller model)")
    psi_pm = Parameter(0.25, unit="Wb", min=0.0, description="PM flux linkage, peak (controller model)")
    w_c = Parameter(2 * math.pi * 250.0, unit="rad/s", min=0.0, description="Current loop bandwidth")
    i_sd_ref = Variable(unit="A", description="d-axis current setpoint (0)")
    i_sq_ref = Variable(unit="A", description="q-axis current setpoint C*/K_t")
    i_sd = Variable(unit="A", description="Measured d-axis current (Park of the phase currents)")
    i_sq = Variable(unit="A", description="Measured q-axis current")
    x_d = Variable(0.0, unit="V", description="Integral part of the d-axis PI")
    x_q = Variable(0.0, unit="V", description="Integral part of the q-axis PI")
    v_sd_ref = Variable(unit="V", description="d-axis voltage reference")
    v_sq_ref = Variable(unit="V", description="q-axis voltage reference")
    v_ref = RealOutput(shape=2, unit="V", description="Voltage reference space phasor, stator frame")
    i_q = RealOutput(unit="A", description="Measured quadrature current (for the bus)")

    def __init__(self, data: SM_PermanentMagnetData | None = None, **kw):
        data = TvcPmsmData() if data is None else data
        if not isinstance(data, SM_PermanentMagnetData):
            raise ParameterError(f"{type(self).__name__}: data must be an SM_PermanentMagnetData "
                                 f"(e.g. TvcPmsmData()), got {type(data).__name__}")
        derived = dict(K_t=1.5 * data.p * data.psi_pm, n_p=float(data.p), Rs=data.Rs,
                       Ld=data.Lssigma + data.Lmd, Lq=data.Lssigma + data.Lmq, psi_pm=data.psi_pm)
        super().__init__(**{**derived, **kw})
        self.data = data
        self.currentSensor = CurrentSensor(m=3)
        self.starM = Star(m=3)
        self.connect(self.currentSensor.plug_n, self.plug_p)
        self.connect(self.plug_n, self.starM.plug_p)

    def _controller(self):
        gamma = self.n_p * self.phi_m
        w_el = self.n_p * self.w_m
        i_dq = park(self.currentSensor.i, gamma)
        self.eq(self.i_sd, i_dq[0])
        self.eq(self.i_sq, i_dq[1])
        self.eq(self.i_q, self.i_sq)
        self.eq(self.i_sd_ref, 0.0)
        self.eq(self.i_sq_ref, self.tau_ref / self.K_t)
        e_d = self.i_sd_ref - self.i_sd
        e_q = self.i_sq_ref - self.i_sq
        self.eq(self.der(self.x_d), self.Rs * self.w_c * e_d)
        self.eq(self.der(self.x_q), self.Rs * self.w_c * e_q)
        self.eq(self.v_sd_ref, self.Ld * self.w_c * e_d + self.x_d - w_el * self.Lq * self.i_sq)
        self.eq(self.v_sq_ref, self.Lq * self.w_c * e_q + self.x_q + w_el * (self.Ld * self.i_sd + self.psi_pm))
        self.eq(self.v_ref, rotate(ca.vertcat(self.v_sd_ref, self.v_sq_ref), -gamma))
        self.initial_eq(self.x_d, 0.0)
        self.initial_eq(self.x_q, 0.0)
        return gamma


class PdeL3(_PdeFoc):
    """PDE level 3: field-oriented current control and an ideal three-phase voltage source.

    Ports
    -----
    tau_ref : RealInput (N.m)
        C*, torque demanded by the EMA controller.
    phi_m, w_m : RealInput (rad, rad/s)
        Rotor angle and speed from the motor.
    plug_p, plug_n : Plug (3 phases)
        To the motor's plug_sp / plug_sn (plug_n is the floating star point).
    i_q : RealOutput (A)
        Measured quadrature current.
    Parameters
    ----------
    data : SM_PermanentMagnetData
        Constructor argument: the PMSM data set of the motor (default :class:`TvcPmsmData`); it
        sets ``K_t``, ``n_p`` (pole pairs), ``Rs``, ``Ld``, ``Lq``, ``psi_pm`` (each can be overridden by keyword
        to model a controller mismatch).
    w_c : rad/s
        Current loop bandwidth (default 2 pi 250 Hz).
    Variables
    ---------
    i_sd_ref, i_sq_ref, i_sd, i_sq : A
        Setpoints and measured rotor-frame currents (peak). x_d, x_q : V PI integral parts.
    v_sd_ref, v_sq_ref : V
        Voltage references (rotor frame). v_ref[2] : RealOutput (V) the same in the stator frame.
        v_abc_ref[3] : RealOutput (V) phase voltage references (level 3, inverse Park).
    Components: currentSensor, source (SignalVoltage m=3), starS + ground (source reference), starM
    (motor star point, floating).
    """

    partial = False
    level = 3

    def __init__(self, data=None, **kw):
        super().__init__(data, **kw)
        self.source = SignalVoltage(m=3)
        self.starS = Star(m=3)
        self.ground = Ground()
        self.connect(self.source.plug_p, self.currentSensor.plug_p)
        self.connect(self.source.plug_n, self.starS.plug_p)
        self.connect(self.starS.pin_n, self.ground.p)
        self.v_abc_ref = RealOutput(shape=3, unit="V", description="Phase voltage references (inverse Park)")
        self.connect(self.v_abc_ref, self.source.v)

    def equations(self):
        gamma = self._controller()
        self.eq(self.v_abc_ref, inverse_park(ca.vertcat(self.v_sd_ref, self.v_sq_ref), gamma))


class PdeL4(_PdeFoc):
    """PDE level 4: field-oriented control, space vector PWM and a two-level inverter on a DC source.

    The stator-frame voltage reference ``v_ref`` is the input of :class:`SVPWM` (carrier ``f_pwm``,
    default 10 kHz; sampled at every period start; linear up to ``|v_ref| = V_dc/sqrt(3)``, clipped
    beyond), which fires the six transistors of :class:`Polyphase2Level` (ideal GTO thyristors
    with anti-parallel diodes, MSL characteristics Ron = 1e-5 Ohm, Goff = 1e-5 S). The DC source
    is an ideal ``V_dc`` (default 270 V) with its minus rail grounded. The d/q controller is that
    of :class:`PdeL3`, continuous (it sees the PWM current ripple; the modulator samples its output
    once per carrier period).

    Ports, parameters, variables: :class:`PdeL3`, plus
    Parameters
    ----------
    V_dc : V
        DC bus voltage (structural: it is also the modulator's uMax). f_pwm : Hz carrier frequency
        (structural).
    Components: currentSensor, pwm (PWM, SVPWM), inverter (Polyphase2Level), dcSource, ground, starM.
    """

    partial = False
    level = 4
    V_dc = Parameter(270.0, unit="V", min=0.0, description="DC bus voltage")
    f_pwm = Parameter(10e3, unit="Hz", min=0.0, description="PWM carrier frequency")

    def __init__(self, data=None, **kw):
        super().__init__(data, **kw)
        self.pwm = PWM(pwmType="SVPWM", f=self.f_pwm, uMax=self.V_dc)
        self.inverter = Polyphase2Level(m=3)
        self.dcSource = ConstantVoltage(V=self.V_dc)
        self.ground = Ground()
        self.connect(self.dcSource.p, self.inverter.dc_p)
        self.connect(self.dcSource.n, self.inverter.dc_n, self.ground.p)
        self.connect(self.pwm.fire_p, self.inverter.fire_p)
        self.connect(self.pwm.fire_n, self.inverter.fire_n)
        self.connect(self.inverter.ac, self.currentSensor.plug_p)
        self.connect(self.v_ref, self.pwm.u)

    def equations(self):
        self._controller()
