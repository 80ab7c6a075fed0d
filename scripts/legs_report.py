"""Generate docs/legs.md: the landing-legs model, its parameters (public vs assumed), signs and frames,
with every number measured by this script from runs of the current code.

    PYTHONPATH=. python scripts/legs_report.py [--out docs/legs.md]

Runs (about 10 minutes on a shared 2-core machine, most of it the Callisto scenario):
1. one LegSimple on a structure at rest without gravity (deployment, push-off window, latch, loop
   residual, gas-spring closed form, energy balance);
2. the loaded JointRRP / JointRRR mechanisms of tests/multibody/test_loop_assemblies.py against their
   Lagrangian reference;
3. the ``callisto-legs`` scenario (paper Fig. 34) and the compile time of Callisto with and without legs.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import vlvl  # noqa: E402
import vlvl as vl  # noqa: E402
from vlvl.legs import GasSpring, LegGeometry, LegSimple, assembly_mass_properties  # noqa: E402
from vlvl.multibody import Fixed, World  # noqa: E402

DEG = 180.0 / math.pi


class LegOnFixedStructure(vl.Component):
    """One leg on a structure at rest, no gravity (free fall seen from the vehicle)."""

    def __init__(self, delay=0.05, **kw):
        super().__init__(**kw)
        self.world = World(g=0.0, n=[0.0, 0.0, -1.0])
        self.fixed = Fixed(r=[0.0, 0.0, 0.0])
        self.leg = LegSimple(delay=delay)
        self.deployCmd = vl.BooleanInput(description="Deployment command")
        self.connect(self.fixed.frame_b, self.leg.frame_struct)
        self.connect(self.deployCmd, self.leg.deployCmd)


def _event(res, text):
    return next(t for t, what in res.events if text in what)


def _kinetic(res, root):
    E = np.zeros(len(res.t))
    P = res.params
    for b in root.leg.leg_bodies():
        p = b.path
        m = P[f"{p}.m"]
        rc = np.array([P[f"{p}.r_CM[{i}]"] for i in (1, 2, 3)])
        inertia = np.array([[P[f"{p}.I_11"], P[f"{p}.I_21"], P[f"{p}.I_31"]],
                            [P[f"{p}.I_21"], P[f"{p}.I_22"], P[f"{p}.I_32"]],
                            [P[f"{p}.I_31"], P[f"{p}.I_32"], P[f"{p}.I_33"]]])
        R, v0, w = res[f"{p}.frame_a.R"], res[f"{p}.v_0"], res[f"{p}.w_a"]
        for k in range(len(res.t)):
            vcm = v0[k] + R[k].T @ np.cross(w[k], rc)
            E[k] += 0.5 * m * vcm @ vcm + 0.5 * w[k] @ inertia @ w[k]
    return E


def single_leg():
    root = LegOnFixedStructure(delay=0.05)
    t0 = time.perf_counter()
    model = vlvl.compile(root)
    tc = time.perf_counter() - t0
    res = model.simulate(t_end=1.4, dt_out=0.002, inputs={"deployCmd": lambda t: t >= 0.1}, rtol=1e-8, atol=1e-10)
    g = LegGeometry()
    P = model.parameters()
    lam = res["leg.lambda"]
    t_rel = _event(res, "leg.cmdDelay: ")
    t_po = _event(res, "lambda_pushoff becomes false")
    t_lat = _event(res, "final latch")
    bc = res["leg.jointRRP.frame_im.r_0"] - res["leg.jointRRP.frame_a.r_0"]
    loop = float(np.max(np.abs(np.linalg.norm(bc, axis=1) - g.l_secondary)))
    stroke_cf = np.array([g.stroke(v) for v in lam])
    F_cf = GasSpring.force(res["leg.stroke"], P["leg.A_piston"], P["leg.p0"], P["leg.V0"], P["leg.n_gas"], P["leg.p_amb"])
    A, p0, V0, n, pa = P["leg.A_piston"], P["leg.p0"], P["leg.V0"], P["leg.n_gas"], P["leg.p_amb"]
    x = res["leg.stroke"]
    W_gas = p0 * V0 / (n - 1.0) * (1.0 - (V0 / (V0 + A * x)) ** (n - 1.0)) - pa * A * x
    lp = P["leg.lambda_pushoff"]
    W_push = P["leg.tau_pushoff"] * lp - 0.5 * P["leg.c_pushoff"] * lp ** 2
    KE = _kinetic(res, root)
    k = (res.t > t_po + 1e-6) & (res.t < t_lat - 1e-6)
    lam_k = lam[(res.t > t_rel + 1e-6) & (res.t <= t_lat)]
    return {
        "compile_s": tc, "rtf": res.stats["real_time_factor"], "steps": res.stats["steps"],
        "t_rel": t_rel, "t_po": t_po, "t_lat": t_lat, "lam_max_deg": float(np.max(lam)) * DEG,
        "lam_end_deg": float(lam[-1]) * DEG, "overshoot_deg": (float(np.max(lam)) - g.lambda_latch) * DEG,
        "monotonic": bool(np.all(np.diff(lam_k) >= 0.0)), "loop": loop,
        "stroke_err": float(np.max(np.abs(x - stroke_cf))), "stroke_end": float(x[-1]),
        "F_err_rel": float(np.max(np.abs(res["leg.F_strut"] - F_cf)) / np.max(F_cf)),
        "F0": float(res["leg.F_strut"][0]), "F_end": float(res["leg.F_strut"][-1]),
        "KE_latch": float(KE[k][-1]), "W_gas": float(W_gas[k][-1]), "W_push": float(W_push),
        "energy_err_rel": float(np.max(np.abs(KE[k] - (W_gas[k] + W_push))) / KE[k][-1]),
        "pushoff_T0": float(np.max(res["leg.pushOff.T"])),
        "lambda_d_latch": float(res["leg.lambda_d"][np.searchsorted(res.t, t_lat) - 1]),
        "foot_end": res["leg.r_foot"][-1].copy(),
    }


def loop_assemblies():
    sys.path.insert(0, str(ROOT / "tests" / "multibody"))
    import casadi as ca

    import test_loop_assemblies as T
    out = {}
    for name, cls, lag, q0, w0, coord in (
            ("JointRRP (slider-crank)", T.LoadedSliderCrank, lambda: T._slider_crank_lagrangian(), 0.4, 6.0,
             "jointRRP.jointUSP.prismatic.s"),
            ("JointRRR (four-bar)", T.LoadedFourbar, lambda: T._fourbar_lagrangian(+1.0), 0.5, 3.0,
             "jointRRR.jointUSR.revolute.phi")):
        res = vlvl.compile(cls()).simulate(t_end=2.0, dt_out=0.002, **T.TOL)
        q, points, V, c = lag()
        th, thd, E = T._pendulum_like_reference(q, points, V, q0, w0, res.t)
        cf = ca.Function("c", [q], [c])
        c_ref = np.array([float(cf(v)) for v in th])
        Et = np.array([0.5 * float(E(a)[0]) * w ** 2 + float(E(a)[1]) for a, w in zip(res["crank.phi"], res["crank.w"])])
        out[name] = {"phi_err": float(np.max(np.abs(res["crank.phi"] - th))),
                     "w_err": float(np.max(np.abs(res["crank.w"] - thd))),
                     "coord_err": float(np.max(np.abs(res[coord] - c_ref))),
                     "energy_rel": float(np.ptp(Et) / np.max(np.abs(Et))), "range": float(np.ptp(res["crank.phi"]))}
    return out


def scenario():
    from vlvl.apps.scenarios import get_scenario
    from vlvl.vehicles import Callisto
    t0 = time.perf_counter()
    vlvl.compile(Callisto(enable_legs=False))
    t_nolegs = time.perf_counter() - t0
    sc = get_scenario("callisto-legs")
    t0 = time.perf_counter()
    model = vlvl.compile(sc.build())
    t_legs = time.perf_counter() - t0
    res = model.simulate(t_end=sc.t_end, dt_out=sc.dt_out, inputs=sc.inputs, params=sc.params)
    lam = res["legsAssembly.bus.lambda"]
    w = res["bus.kinematics.w"]
    out = {"compile_nolegs": t_nolegs, "compile_legs": t_legs, "rtf": res.stats["real_time_factor"],
           "wall": res.stats["wall_time"], "events": len(res.events), "steps": res.stats["steps"]}
    out["t_rel"] = [float(res.t[int(np.argmax(res[f"legsAssembly.bus.released[{k}]"] > 0.5))]) for k in range(1, 5)]
    out["t_lat"] = [next(t for t, what in res.events if f"leg[{k}].lock" in what) for k in range(1, 5)]
    out["lam_end_deg"] = [float(v) * DEG for v in lam[-1]]
    out["w_peak"] = [float(np.max(np.abs(w[:, i]))) for i in range(3)]
    out["w_end"] = [float(v) for v in w[-1]]
    out["euler_end_deg"] = [float(v) * DEG for v in res["bus.kinematics.euler"][-1]]
    out["rcm0"] = res["bus.mass.r_CM"][0].copy()
    out["rcm1"] = res["bus.mass.r_CM"][-1].copy()
    out["m"] = float(res["bus.mass.m"][0])
    out["I0"] = res["bus.mass.I"][0].copy()
    out["I1"] = res["bus.mass.I"][-1].copy()
    out["z_base_end"] = float(res["bus.kinematics.r_0"][-1][2])
    out["foot_z_end"] = [float(res[f"legsAssembly.bus.r_foot_0[{k},3]"][-1]) for k in range(1, 5)]
    out["F_strut_end"] = [float(v) for v in res["legsAssembly.bus.F_strut"][-1]]
    return out


def _fmt(v, nd=3):
    return f"{v:.{nd}g}"


def render(single, loops, sc) -> str:
    g = LegGeometry()
    leg = LegSimple()
    P = {k: leg.parameter_value(k) for k in ("A_piston", "p0", "V0", "n_gas", "p_amb", "tau_pushoff", "c_pushoff",
                                             "lambda_pushoff", "c_lock", "d_lock")}
    az = [k * math.pi / 2 for k in range(4)]
    mS, rS, IS = assembly_mass_properties(g, az, 0.0)
    mD, rD, ID = assembly_mass_properties(g, az, g.lambda_latch)
    foot = g.foot(g.lambda_latch)
    lines = []
    w = lines.append
    w("# Landing legs (vlvl.legs): model, parameters, signs, measurements")
    w("")
    w("Generated by `scripts/legs_report.py` from runs of the current code; do not edit the numbers by hand.")
    w("Paper: §6 (Figs. 22-24) and §8.3 (Fig. 34) of `VLVLib_IAC-22-D2-IPB-5`.")
    w("")
    w("## Model")
    w("")
    w("`LegSimple` (`vlvl/legs/leg.py`) is one deployable leg with one degree of freedom, the deployment angle")
    w("`lambda` at the hinge A of the primary strut:")
    w("")
    w("* **Primary strut**: telescopic. Its outer tube turns about A (`hinge`, a `Revolute`); its inner tube")
    w("  carries the foot at its tip and slides in the outer tube (the prismatic joint of the loop). The")
    w("  pneumatic force `F_p` (`GasSpring`, polytropic, `vlvl/legs/gas_spring.py`) acts along it, on the")
    w("  `axis`/`bearing` flanges of the loop's `JointRRP`:")
    w("  `V = V0 + A x`, `p = p0 (V0/V)^n`, `F_p = A (p - p_amb)` with `x` the stroke.")
    w("* **Secondary strut**: a rigid link from the hinge B on the structure to the joint C on the inner tube.")
    w("  The loop A - C - B (revolute at B, revolute at C, prismatic along the primary strut) is closed by")
    w("  `JointRRP` with its analytic solution: no constraint equation, no extra state; the stroke follows")
    w("  from `lambda` in closed form, `c = |AC| = -(d.u) - sqrt((d.u)^2 - |d|^2 + l_secondary^2)`, `d = A - B`,")
    w("  `u` the strut direction (`vlvl/legs/geometry.py`).")
    w("* **Dead centre when stowed**: A, C and B are aligned, `d(stroke)/d(lambda) = 0`: neither `F_p` nor the")
    w("  weight of the strut produces a moment about A, the deployment cannot start by itself (paper §6.1).")
    w("* **Push-off spring** at A (`PushOffSpring`): `T = tau0 - c lambda` while the latched command is true and")
    w("  `lambda < 1 deg`; zero otherwise (paper §6.2).")
    w("* **Deployment lock** at A (`DeploymentLock`): holds the stowed leg (`T = -c lambda - d lambda'`) until")
    w("  the command reaches the leg; at `lambda_latch` the final latch engages for good (`latched`), `T =")
    w("  -c (lambda - lambda_latch) - d lambda'`: the leg cannot fold back. The end stop at `lambda_latch` is")
    w("  also written as a smooth, event-free spring so that the integrator, which advances with the relations")
    w("  of the last event until it locates the next one, never carries the leg past its stop into a")
    w("  configuration where the loop cannot close.")
    w("* **Command**: `deployCmd` (Boolean) is latched (`cmdLatch`, a later false does not stow the leg) and")
    w("  delayed by the leg's parameter `delay` (`cmdDelay`): `released` rises `delay` after the first rising")
    w("  edge. Every switch is an exact event.")
    w('* **`deployed=True`** (structural) starts the leg at `lambda_latch` with the latch engaged: a vehicle')
    w('  standing on its legs, or landing with them out (`callisto-standing`; `LegsAssembly(leg_kw={"deployed":')
    w('  True})`, `callisto_legs(deployed=True)`); the command then changes nothing.')
    w("* **`frame_ground`** is the foot frame (on the strut axis, `l_foot` beyond C), where a ground contact")
    w("  connects; unconnected, the foot is free.")
    w("")
    w("`LegsAssembly` (`vlvl/legs/assembly.py`, paper Fig. 24) puts `nLegs` legs (default four, 90 deg apart,")
    w("`leg[1]` on `+x_S`) on the structure frame, each with its own `delay`, and writes the bus. It holds the")
    w("legs' mass properties on the bus; `GenericVehicle` adds them to `bus.mass` (a third part of its")
    w("`MassPropertiesAggregator`).")
    w("")
    w("## Frames and signs")
    w("")
    w("* F_S: origin on the axis in the base plane, `z_S` towards the nose. Leg frame of leg k: rotated by its")
    w("  azimuth `psi_k` about `z_S`; `x_L` radially outward, `z_L = z_S`, `y_L = z_L x x_L`.")
    w("* `lambda`: rotation of the primary strut about `-y_L`; 0 stowed (strut along `-z_S`), positive when the")
    w("  foot swings outward. `stroke`: extension of the primary strut from its stowed length (positive out).")
    w("* `F_strut` (= `F_p`): positive extends the strut. `f_foot`: the load on the leg at the foot (what is")
    w("  connected to `frame_ground` pushes the leg with it), resolved in F_S. `r_foot`: foot relative to the F_S")
    w("  origin, in F_S; `r_foot_0`: in the world.")
    w("* Bus (`legsAssembly.bus.*`, per leg k): `lambda[k]`, `lambda_d[k]`, `stroke[k]`, `F_strut[k]`,")
    w("  `released[k]`, `latched[k]` (0/1), `r_foot[k,1..3]`, `r_foot_0[k,1..3]`, `f_foot[k,1..3]`; totals")
    w("  `m_legs`, `r_CM_legs` (F_S), `I_legs` (about `r_CM_legs`, F_S). Each leg's own bus:")
    w("  `legsAssembly.leg[k].bus.*` (same names, scalars/3-vectors, Booleans `released`, `latched`).")
    w("")
    w("## Parameters: public and assumed")
    w("")
    w("Public (`../shared/refdata/callisto/CALLISTO_public_data.md`): vehicle 13 m x 1.1 m; legs deployable,")
    w("titanium/CFRP structure, deployed shortly before touchdown, Helium-based pneumatic deployment; four legs")
    w("(paper Fig. 24); scenario of Fig. 34 (13 m free fall, command at 0.1 s, 0.1 s per leg). **Everything")
    w("else is assumed** (no public source: leg geometry, masses, damper data are NOT FOUND); the values are")
    w("plausible engineering choices for a 13 m x 1.1 m, ~3.5-4 t vehicle with a 4-5 m footprint, and, as the")
    w("paper says of its own values, `T_s` and `F_p` do not resemble the actual CALLISTO ones.")
    w("")
    w("| quantity | value | status, reasoning |")
    w("|---|---|---|")
    w(f"| hinge A (radial, height) | ({g.r_A[0]}, {g.r_A[1]}) m | assumed: on the aft-bay skin (radius 0.55 m + fitting), top of the 2.5 m aft bay |")
    w(f"| hinge B (radial, height) | ({g.r_B[0]}, {g.r_B[1]}) m | assumed: same line as A (stowed dead centre), bottom of the aft bay |")
    w(f"| secondary strut length | {g.l_secondary} m | assumed; loop toggle at {g.lambda_singular * DEG:.1f} deg, {(g.lambda_singular - g.lambda_latch) * DEG:.1f} deg beyond the latch |")
    w(f"| A to C stowed (prismatic offset) | {g.c0:.3f} m | derived |")
    w(f"| C to foot | {g.l_foot} m | assumed: foot {-foot[1]:.2f} m below the base when deployed |")
    w(f"| latch angle `lambda_latch` | {g.lambda_latch * DEG:.1f} deg | assumed |")
    w(f"| stroke at the latch | {g.stroke_deployed:.4f} m | derived |")
    w(f"| foot when deployed (radial, height) | ({foot[0]:.3f}, {foot[1]:.3f}) m | derived: footprint diameter {2 * foot[0]:.2f} m |")
    w(f"| foot when stowed (radial, height) | ({g.foot(0.0)[0]:.3f}, {g.foot(0.0)[1]:.3f}) m | derived |")
    w(f"| outer / inner tube lengths | {g.l_outer} / {g.l_inner} m | assumed |")
    w(f"| masses: outer tube, inner tube, foot pad, secondary strut | {g.m_outer}, {g.m_inner}, {g.m_foot}, {g.m_secondary} kg | assumed: {g.mass:.0f} kg per leg, {4 * g.mass:.0f} kg for four (4-5 % of the landing mass) |")
    w(f"| piston area `A_piston` | {P['A_piston']:.4g} m2 | assumed (40 mm bore) |")
    w(f"| stowed pressure `p0`, volume `V0` | {P['p0'] / 1e5:.1f} bar (abs.), {P['V0'] * 1e3:.2f} L | assumed |")
    w(f"| polytropic exponent `n_gas` | {P['n_gas']} | assumed: between isothermal (1) and adiabatic helium (5/3), a fast stroke |")
    w(f"| ambient pressure `p_amb` | {P['p_amb']:.0f} Pa | sea level |")
    w(f"| push-off `tau0`, `c`, window | {P['tau_pushoff']} N.m, {P['c_pushoff']} N.m/rad, {P['lambda_pushoff'] * DEG:.1f} deg | assumed (window: paper §6.2) |")
    w(f"| hold / latch stiffness, damping | {P['c_lock']:.3g} N.m/rad, {P['d_lock']:.3g} N.m.s/rad | assumed (stiff lock, damped impact) |")
    w("")
    w(f"Mass properties of the four legs (F_S): stowed m = {mS:.1f} kg, CoM z = {rS[2]:.3f} m, "
      f"I_11 = I_22 = {IS[0, 0]:.1f}, I_33 = {IS[2, 2]:.1f} kg.m2 (about their CoM); deployed CoM z = {rD[2]:.3f} m, "
      f"I_11 = {ID[0, 0]:.1f}, I_33 = {ID[2, 2]:.1f} kg.m2.")
    w("")
    w("**Dry mass.** The assumed Callisto dry body (2600 kg, `docs/callisto.md`) is the dry vehicle with its legs")
    w("stowed. With `Callisto(enable_legs=True)` the legs are separate bodies and `dryBody` keeps the rest")
    w("(`dry_body_without_legs`: mass, CoM and inertia of the stowed legs subtracted), so the stowed vehicle has")
    w("the same total mass properties with and without legs.")
    w("")
    w("**Default off.** `Callisto()` keeps `enableLegs = False`: the four leg loops multiply the compile time of the")
    w(f"vehicle (measured below: {sc['compile_nolegs']:.0f} s without, {sc['compile_legs']:.0f} s with legs on this")
    w("machine); the deployment and touchdown scenarios ask for `Callisto(enable_legs=True)`.")
    w("")
    w("## Measurements")
    w("")
    w("### One leg on a structure at rest, no gravity (command at 0.1 s, delay 0.05 s; rtol 1e-8)")
    w("")
    w("| quantity | value |")
    w("|---|---|")
    w(f"| release (event) | {single['t_rel']:.6f} s |")
    w(f"| end of the push-off window (lambda = 1 deg, event) | {single['t_po']:.4f} s |")
    w(f"| final latch (event) | {single['t_lat']:.4f} s (deployment {single['t_lat'] - single['t_rel']:.3f} s after release) |")
    w(f"| rate at the latch | {single['lambda_d_latch']:.3f} rad/s |")
    w(f"| lambda monotonic between release and latch | {single['monotonic']} |")
    w(f"| overshoot of the lock at the impact | {single['overshoot_deg']:.3f} deg; final lambda {single['lam_end_deg']:.3f} deg |")
    w(f"| loop residual max abs(abs(BC) - l_secondary) | {single['loop']:.1e} m |")
    w(f"| stroke vs closed form (geometry.stroke(lambda)) | {single['stroke_err']:.1e} m; final stroke {single['stroke_end']:.4f} m |")
    w(f"| F_p vs polytropic closed form | {single['F_err_rel']:.1e} relative; F_p {single['F0']:.0f} N stowed, {single['F_end']:.0f} N latched |")
    w(f"| energy balance before the latch: KE = W_gas + W_push | KE {single['KE_latch']:.2f} J = {single['W_gas']:.2f} + {single['W_push']:.3f} J, max error {single['energy_err_rel']:.1e} relative |")
    w(f"| compile, real-time factor | {single['compile_s']:.1f} s, {single['rtf']:.2f} ({single['steps']} steps) |")
    w("")
    w("Tests: `tests/legs/test_leg_simple.py` (these checks with bounds), `tests/legs/test_gas_spring.py`")
    w("(a mass on the gas spring: polytropic invariant `p V^n`, energy with the polytropic potential),")
    w("`tests/legs/test_assembly.py` (three legs on a free body without gravity: per-leg delays in `lambda(t)`,")
    w("all latched, bus mass properties against the closed form, linear and angular momentum conserved to")
    w("1e-6 of their scale), `tests/legs/test_vehicle_legs.py` (Callisto wiring, dry-body bookkeeping, errors).")
    w("")
    w("### Multibody prerequisites: JointRRP / JointRRR with loaded inner frames")
    w("")
    w("`JointRRP` now has the `axis`/`bearing` flanges of its prismatic joint and accepts bodies and loads on")
    w("`frame_ia`, `frame_im`, `frame_ib`; `JointRRR` (internally `JointUSR`, analytic revolute angle) is new.")
    w("The MSL reference `ModelicaTest.MultiBody.Joints.JointRRP` (examples/msl, all 126 signals, static and")
    w("massless) still passes. The loaded cases have no MSL reference; they are compared with an independent")
    w("Lagrangian solution (closed-form circle-intersection kinematics, scipy DOP853 at rtol 1e-11), 2 s:")
    w("")
    w("| mechanism (bodies on frame_ia, frame_im, frame_ib; spring on axis/bearing) | crank angle range | max crank angle error | max rate error | max loop-coordinate error | energy drift (relative) |")
    w("|---|---|---|---|---|---|")
    for name, d in loops.items():
        w(f"| {name} | {d['range']:.2f} rad | {d['phi_err']:.1e} rad | {d['w_err']:.1e} rad/s | {d['coord_err']:.1e} | {d['energy_rel']:.1e} |")
    w("")
    w("### Scenario `callisto-legs` (paper Fig. 34)")
    w("")
    w("`python -m vlvl.apps.cli run callisto-legs` (writes MCAP, CSV and PNGs): free fall from 13 m, command at")
    w("0.1 s, delays 0, 0.1, 0.2, 0.3 s, no aerodynamics, attitude uncontrolled, tanks full, `NoContact`,")
    w("1.5 s (the feet would reach the ground at about 1.6 s). Default tolerances (rtol 1e-8).")
    w("")
    w("| quantity | leg 1 | leg 2 | leg 3 | leg 4 |")
    w("|---|---|---|---|---|")
    w("| released [s] | " + " | ".join(f"{v:.3f}" for v in sc["t_rel"]) + " |")
    w("| latched [s] | " + " | ".join(f"{v:.3f}" for v in sc["t_lat"]) + " |")
    w("| lambda at 1.5 s [deg] | " + " | ".join(f"{v:.3f}" for v in sc["lam_end_deg"]) + " |")
    w("| foot height at 1.5 s [m] | " + " | ".join(f"{v:.3f}" for v in sc["foot_z_end"]) + " |")
    w("| F_p at 1.5 s [N] | " + " | ".join(f"{v:.0f}" for v in sc["F_strut_end"]) + " |")
    w("")
    w(f"* Body rates: peak |w| = {', '.join(f'{v:.4f}' for v in sc['w_peak'])} rad/s about x_S, y_S, z_S; at 1.5 s "
      f"{', '.join(f'{v:.1e}' for v in sc['w_end'])} rad/s (the total angular momentum is zero; with four identical")
    w("  legs latched the vehicle stops turning).")
    w(f"* Euler angles left at 1.5 s (psi, theta, phi): {', '.join(f'{v:.4f}' for v in sc['euler_end_deg'])} deg.")
    w(f"* Mass properties on the bus: m = {sc['m']:.1f} kg; CoM z {sc['rcm0'][2]:.4f} m stowed -> {sc['rcm1'][2]:.4f} m deployed; "
      f"I_11 {sc['I0'][0]:.0f} -> {sc['I1'][0]:.0f} kg.m2.")
    w(f"* Base height at 1.5 s: {sc['z_base_end']:.3f} m.")
    w(f"* Cost: compile {sc['compile_legs']:.0f} s (Callisto without legs: {sc['compile_nolegs']:.0f} s), simulation "
      f"{sc['wall']:.0f} s wall for 1.5 s (real-time factor {sc['rtf']:.3g}), {sc['steps']} steps, {sc['events']} events.")
    w("")
    w("## Limitations")
    w("")
    w("* No aerodynamic load on the legs (as in the paper's Fig. 34), no friction in the hinges or the strut,")
    w("  no gas flow (closed volume), no structural flexibility beyond the stiff lock.")
    w("* The touchdown shock absorption of the real primary strut is not modelled: once latched the leg is")
    w("  rigid up to the lock stiffness; the ground contact (vlvl.contact) supplies the compliance at the foot.")
    w("* `JointUSR`/`JointRRR` return the revolute angle in (-pi, pi] around `atan2(B, A)` (see its docstring).")
    w("* Compile time of a vehicle with legs is dominated by the core's alias elimination (~1300 flat equations")
    w("  per leg); see the performance issue.")
    w("")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "legs.md"))
    args = ap.parse_args(argv)
    single = single_leg()
    print("single leg done", flush=True)
    loops = loop_assemblies()
    print("loop assemblies done", flush=True)
    sc = scenario()
    print("scenario done", flush=True)
    Path(args.out).write_text(render(single, loops, sc))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
