"""Parameter set of the single-EMA test bench: public Vega P80 figures plus documented assumptions.

The public figures come from ``refdata/ema/vega_p80_tvc_ema_parameters.csv`` (SizingLab
``sizing_course`` Vega laboratory, citing the ESA Vega presentation and Van Thuyne et al., ESMATS
2009); the test ``tests/tvc/test_parameters.py`` checks every ``public`` value below against the
vendored copy ``tests/data/refdata/ema/``. Everything the public sources do not give is
``assumed``, with the reason in :data:`PROVENANCE` (``docs/tvc.md`` prints the table).

The paper's EMAs are direct drive (footnote 11: no reduction gearbox), so the 1.3 gear ratio of
the course is not used: the lead ``p`` = 10 mm acts directly on the motor shaft.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields

DEG = math.pi / 180.0


@dataclass(frozen=True)
class EmaBenchParameters:
    """Values of the ``ema-step`` bench (SI units). See :data:`PROVENANCE` for each one."""

    # engine load (public)
    J_engine: float = 1400.0                  # kg.m2, nozzle inertia about the pivot
    K_flexseal: float = 15200.0 / DEG         # N.m/rad
    D_flexseal: float = 174.0 / DEG           # N.m.s/rad
    L_arm: float = 1.35                       # m, lever arm of the actuator about the pivot
    # EMA (public)
    J_rotor: float = 2.75e-3                  # kg.m2
    p: float = 0.010                          # m, roller screw lead
    F_max: float = 48.0e3                     # N
    v_max: float = 0.22                       # m/s
    # closed-loop requirement (public): 2nd order, xi = 0.7, w0 = 2.9/0.072
    zeta: float = 0.7
    omega_n: float = 2.9 / 0.072              # rad/s
    # assumed
    omega_i: float = 2.0                      # rad/s, integral pole of the speed loop
    K_t: float = 1.5                          # N.m/A
    J_screw: float = 1.5e-3                   # kg.m2
    m_nut: float = 15.0                       # kg
    c_ns: float = 1.0e8                       # N/m
    d_ns: float = 3.0e4                       # N.s/m
    F_cl: float = 200.0                       # N
    F_p: float = 1000.0                       # N.s/m
    F_st: float = 100.0                       # N
    d_st: float = 1.0                         # 1
    v_ref: float = 0.005                      # m/s
    x0: float = 1.0e-4                        # m (paper §8.2)
    c_struct: float = 3.0e7                   # N/m
    d_struct: float = 1.0e4                   # N.s/m
    w_i: float = 2 * math.pi * 100.0          # rad/s, PDE L2 current loop
    xi_i: float = 0.7                         # 1
    K_F: float = 3.0e-3                       # N.m/N, force feedback gain
    zeta_f: float = 1.0                       # 1, force filter damping
    w_f_ratio: float = 4.0                    # 1, filter centre / structural mode frequency
    step: float = 0.010                       # m, stroke command of the bench (paper §8.2)

    @property
    def M_s(self) -> float:
        """Engine inertia reflected at the actuator, ``J_engine / L_arm^2`` (kg)."""
        return self.J_engine / self.L_arm ** 2

    def as_dict(self) -> dict:
        return asdict(self)


#: name -> (status, unit, source or reason). status: "public" (the refdata CSV quantity is named),
#: "paper" (a value the paper gives) or "assumed" (the reason is given).
PROVENANCE = {
    "J_engine": ("public", "kg.m2", "nozzle_inertia_J"),
    "K_flexseal": ("public", "N.m/rad", "flexseal_stiffness_K (15200 N.m/deg)"),
    "D_flexseal": ("public", "N.m.s/rad", "flexseal_viscous_damping (174 N.m.s/deg)"),
    "L_arm": ("public", "m", "lever_arm_nominal"),
    "J_rotor": ("public", "kg.m2", "motor_inertia_J_mot"),
    "p": ("public", "m", "roller_screw_pitch (10 mm/rev; direct drive, the 1.3 gear of the course is not used)"),
    "F_max": ("public", "N", "max_actuator_force_F_load (not a model parameter: sizing check of the bench)"),
    "v_max": ("public", "m/s", "max_actuator_speed (sizing check of the bench)"),
    "zeta": ("public", "1", "dynamic_requirement_step (closed loop modelled as 2nd order, xi = 0.7)"),
    "omega_n": ("public", "rad/s", "dynamic_requirement_step (w0 = 2.9/0.072 s)"),
    "omega_i": ("assumed", "rad/s", "slow integral pole of the speed loop (about omega_n/20): removes the "
                                     "static error left by friction and a mismatch of the load compensation"),
    "K_t": ("assumed", "N.m/A", "torque constant for the equivalent current of EM L1 (a 3.8 kg class PMSM)"),
    "J_screw": ("assumed", "kg.m2", "steel roller screw about 50 mm x 0.4 m (0.5 m r^2)"),
    "m_nut": ("assumed", "kg", "nut, rod and rod end of a 48 kN class actuator"),
    "c_ns": ("assumed", "N/m", "nut-screw axial stiffness (roller screws: 1e8-1e9 N/m)"),
    "d_ns": ("assumed", "N.s/m", "nut-screw damping, about 0.4 of critical on the nut mass"),
    "F_cl": ("assumed", "N", "Coulomb friction (about 0.4 % of F_max)"),
    "F_p": ("assumed", "N.s/m", "viscous friction at the screw"),
    "F_st": ("assumed", "N", "Stribeck excess of static friction"),
    "d_st": ("assumed", "1", "Stribeck decay"),
    "v_ref": ("assumed", "m/s", "Stribeck reference speed"),
    "x0": ("paper", "m", "backlash of the advanced MPT, x0 = 0.1 mm (paper §8.2)"),
    "c_struct": ("assumed", "N/m", "anchorage and screw-engine connection in series (structural mode about 30 Hz)"),
    "d_struct": ("assumed", "N.s/m", "structural damping (a few % of critical on the structural mode)"),
    "w_i": ("assumed", "rad/s", "PDE L2 current loop natural frequency (100 Hz)"),
    "xi_i": ("assumed", "1", "PDE L2 current loop damping"),
    "K_F": ("assumed", "N.m/N", "force feedback gain (tuned on the bench, Fig. 28)"),
    "zeta_f": ("assumed", "1", "damping of the band-pass force filter (wide band)"),
    "w_f_ratio": ("assumed", "1", "band-pass centre above the structural mode: in the mode band the filter "
                                  "acts as a derivative of the force (damping), it rolls off above"),
    "step": ("paper", "m", "10 mm stroke step (paper §8.2)"),
}

assert set(PROVENANCE) == {f.name for f in fields(EmaBenchParameters)}
