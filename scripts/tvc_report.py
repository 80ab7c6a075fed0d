"""Generate docs/tvc.md (and its figures in docs/tvc/) from runs of the single-EMA bench.

    PYTHONPATH=. python scripts/tvc_report.py            # writes docs/tvc.md and docs/tvc/*.png
    PYTHONPATH=. python scripts/tvc_report.py --vehicle  # only the Callisto section (marked block)

Every number in docs/tvc.md comes from a run made here. The document is a list of sections, one
function per topic (``SECTIONS`` below): a helper adding a topic (PMSM levels, FOC/PWM PDEs,
Callisto integration, benchmarks) adds its own function and entry, without touching the others.
A section function takes the shared :class:`Runs` cache and returns markdown text.
"""
from __future__ import annotations

import functools
import math
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import vlvl as vl  # noqa: E402
import vlvl.tvc as tvc  # noqa: E402
from vlvl.tvc.assemblies import EmaTestBench, bench_gains, structural_mode_frequency  # noqa: E402
from vlvl.tvc.interfaces import FAMILIES  # noqa: E402
from vlvl.tvc.parameters import PROVENANCE, EmaBenchParameters  # noqa: E402

DOCS = ROOT / "docs"
FIGS = DOCS / "tvc"
STEP = 0.010


class Runs:
    """Bench runs by (variants, options), made once."""

    @functools.lru_cache(maxsize=None)
    def get(self, mpt="MptBasic", motor="MotorL1", pde="PdeL2", t_end=0.3, forceFeedback=False, **data):
        bench = EmaTestBench(mpt=getattr(tvc, mpt), motor=getattr(tvc, motor), pde=getattr(tvc, pde),
                             forceFeedback=forceFeedback, data=EmaBenchParameters(**data))
        t0 = time.perf_counter()
        model = vl.compile(bench)
        t1 = time.perf_counter()
        res = model.simulate(t_end=t_end, dt_out=2e-4, inputs={"x_ref": STEP})
        res.compile_s, res.sim_s = t1 - t0, time.perf_counter() - t1
        return res


def overshoot(x):
    return (float(np.max(x)) - STEP) / STEP


def settling(t, x, band=0.01):
    out = np.flatnonzero(np.abs(x - STEP) > band * STEP)
    return float(t[out[-1]]) if out.size else 0.0


def rise(t, x, level):
    k = np.flatnonzero(x >= level * STEP)
    return float(t[k[0]]) if k.size else float("nan")


def uniform(t, y, dt):
    tt = np.arange(t[0], t[-1], dt)
    keep = np.concatenate([np.diff(t) > 0, [True]])
    return tt, np.interp(tt, t[keep], y[keep])


def damping(t, y, period):
    """Damping ratio of the oscillation on ``y`` (log decrement of the detrended peaks)."""
    dt = period / 50.0
    tt, yy = uniform(t, y, dt)
    res = (yy - np.convolve(yy, np.ones(50) / 50, mode="same"))[50:-50]
    pk = [i for i in range(1, len(res) - 1) if res[i] > res[i - 1] and res[i] >= res[i + 1] and res[i] > 0]
    a = res[pk]
    delta = float(np.mean(np.log(a[:-1] / a[1:])[:3]))
    return delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)


def hf_rms(res):
    _, F = uniform(res.t, res["bus.F"], 1e-4)
    hf = F - np.convolve(F, np.ones(21) / 21, mode="same")
    return float(np.sqrt(np.mean(hf[20:-20] ** 2)))


def plot(name, title, curves, ylabel):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    fig = Figure(figsize=(8, 4.2), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(1, 1, 1)
    for label, t, y in curves:
        ax.plot(t, y, label=label)
    ax.set_title(title)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.4)
    ax.legend(fontsize=8)
    FIGS.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIGS / f"{name}.png")
    return f"![{title}](tvc/{name}.png)"


# ------------------------------------------------------------------ sections
def section_levels(runs):
    return """## Levels and package layout

`vlvl/tvc/` follows the shape of `vlvl/tanks/`: contracts (`interfaces.py`), the variants of each
component, assemblies, the bench. One concept per module:

| component | variants (module) | physics |
|---|---|---|
| mechanical power transmission (roller screw, lead `p`) | `MptFunctional`, `MptBasic`, `MptAdvanced` (`mpt.py`, `backlash.py`) | Eq. 5 ideal ratio; + screw inertia, nut mass, viscous friction, nut-screw spring-damper; + Stribeck friction Eq. 6 with exact stick/slip (MSL friction state machine of `vlvl.mechanics`), backlash with preload Eqs. 7-8 |
| electric motor | `MotorL1` (`motor.py`); `MotorL2`, `MotorL3` (`motor_pmsm.py`, tvc-electric) | demanded torque on the rotor inertia; PMSM space phasors; + losses |
| power drive electronics | `PdeL1`, `PdeL2` (`pde.py`); `PdeL3`, `PdeL4` (`pde_foc.py`, tvc-electric) | pass-through; second-order torque loop Eq. 24; FOC; + PWM inverter |
| EMA controller | `EmaController`, `ema_gains` (`control.py`) | Fig. 18: P position loop, P(I) speed loop, gains from imposed poles, band-pass/notch force feedback |
| structural compliance | `StructuralCompliance` (`compliance.py`) | anchorage + screw-engine link as one spring-damper, always present |
| assemblies | `EmaBody`, `Ema`, `EngineBay`, `EmaDrive`, `EngineLoad`, `EmaTestBench` (`assemblies.py`) | §5.5 |

Signs: the stroke `x = flange_b.s - support.s` is positive in extension; a positive motor torque
extends the actuator; the actuator force `F` (load sensor) is positive when it pushes the engine
along `+x`. Rotor angle and speed are relative to the housing.
"""


def section_interfaces(runs):
    rows = "\n".join(f"| {fam} | {', '.join(f['pde'])} | {', '.join(f['motor'])} |" for fam, f in FAMILIES.items())
    return f"""## Interfaces

Contracts in `vlvl/tvc/interfaces.py`: `MptContract` (`flange_a` rotational screw shaft, `flange_b`
translational rod end, `support` housing; parameter `p`), `MotorContract` (`flange`, outputs
`tau_em` N.m and `i_q` A) with the families `MotorTorqueContract` (`tau_ref` input) and
`MotorPhaseContract` (`plug_sp`, `plug_sn`, `phi_m`, `w_m`), `PdeContract` (`tau_ref` = C*) with
`PdeTorqueContract` (`tau` output) and `PdePhaseContract` (`plug_p`, `plug_n`, `phi_m`, `w_m` inputs).
`TvcContract`/`NoTvc` moved here from `vlvl.vehicles.interfaces` (still importable there).

| family | PDE levels | motor levels |
|---|---|---|
{rows}

A PDE and a motor of different families are refused at construction (`check_family`, a
`SlotError` naming both variants and the levels that fit); `connect_pde_motor` writes the links.
The EMA bus carries `x_ref`, `x`, `x_load`, `v`, `w_m`, `tau_cmd` (C*), `tau_em`, `i_q`, `F`.
"""


def section_parameters(runs):
    d = EmaBenchParameters()
    lines = ["## Bench parameters: public, paper, assumed", "",
             "`vlvl/tvc/parameters.py`; *public* values are checked against the vendored "
             "`tests/data/refdata/ema/vega_p80_tvc_ema_parameters.csv` (SizingLab sizing course, Vega P80) "
             "by `tests/tvc/test_parameters_scenario.py`.", "",
             "| name | value | unit | status | source / reason |", "|---|---|---|---|---|"]
    for name, (status, unit, why) in PROVENANCE.items():
        lines.append(f"| `{name}` | {getattr(d, name):.6g} | {unit} | {status} | {why} |")
    lines += ["", f"Derived: engine mass reflected at the actuator `M_s = J/L^2` = {d.M_s:.1f} kg; rotor + screw "
                  f"reflected `M_m = (J_rotor + J_screw)(2 pi/p)^2` = "
                  f"{(d.J_rotor + d.J_screw) * (2 * math.pi / d.p) ** 2:.1f} kg; flex seal at the actuator "
                  f"`K/L^2` = {d.K_flexseal / d.L_arm ** 2:.4g} N/m; structural mode "
                  f"`sqrt(c_struct (1/M_m + 1/M_s))` = {structural_mode_frequency(d):.1f} rad/s."]
    return "\n".join(lines) + "\n"


def section_control(runs):
    d = EmaBenchParameters()
    g = bench_gains(d)
    g0 = tvc.ema_gains(d.zeta, d.omega_n, d.p, d.J_rotor + d.J_screw, d.M_s)
    res = runs.get(mpt="MptFunctional", pde="PdeL1", J_screw=0.0, c_struct=1e10, d_struct=2e5)
    return f"""## EMA controller (Fig. 18) and its gains

`C* = K_w (K_x (x_ref - x) - w_m) + K_i integral(...) + K_ff x_ref - K_F H(s) F`. `ema_gains(zeta,
omega_n, p, J_m, M_s, omega_i=0, K_s=0, D_s=0)` places the poles of the closed loop of the synthesis
model (Eq. 3, with the load spring/damper when given) at `(s^2 + 2 zeta omega_n s + omega_n^2)(s + omega_i)`.

* Paper form (P-P loops, Eq. 3, `omega_i = K_s = 0`), zeta = {d.zeta}, omega_n = {d.omega_n:.2f} rad/s:
  `K_x` = {g0.K_x:.5g} rad/(s.m), `K_w` = {g0.K_w:.5g} N.m.s/rad. With the flex seal these loops
  would leave a static error of the spring force over the loop stiffness.
* Bench (flex seal `K/L^2`, `D/L^2` included, slow integral pole `omega_i` = {d.omega_i} rad/s, load
  compensation `K_ff = (p/(2 pi)) K/L^2`): `K_x` = {g.K_x:.5g}, `K_w` = {g.K_w:.5g}, `K_i` = {g.K_i:.5g} N.m/rad,
  `K_ff` = {g.K_ff:.5g} N.m/m.
* Checked (tests/tvc/test_control.py): the eigenvalues of an independent state-space model of the
  loop equal the imposed poles to 1e-7 omega_n; the simulated bench with a rigid screw and a stiff
  structure follows the designed loop within 0.2 % of the step. Designed loop on the bench:
  overshoot {100 * overshoot(res['bus.x']):.2f} %, 1 % settling {settling(res.t, res['bus.x']):.3f} s.
* Force feedback: band-pass `2 zeta_f w_f s / (s^2 + 2 zeta_f w_f s + w_f^2)` (or the notch `1 - H`) on
  the load-sensor force, gain `K_F`, subtracted from C*. Centred `w_f_ratio` = {d.w_f_ratio} times above
  the structural mode, it acts as a derivative of the force in the mode band (see Fig. 28 below).
"""


def section_combinations(runs):
    lines = ["## Every available combination on the 10 mm step", "",
             "All 18 valid MPT x (EM, PDE) combinations on the bench, 0.3 s simulated (the suite runs the full "
             "step for 13 of them and the first 3 ms of every PdeL4 one: tests/tvc/test_combinations.py). Wall "
             "times were measured on a shared 2-core machine under load.", "",
             "| MPT | EM | PDE | overshoot [%] | 1 % settling [s] | final x [mm] | max F [kN] | compile [s] | simulate [s] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for mpt in ("MptFunctional", "MptBasic", "MptAdvanced"):
        for motor, pde in (("MotorL1", "PdeL1"), ("MotorL1", "PdeL2"), ("MotorL2", "PdeL3"), ("MotorL2", "PdeL4"),
                           ("MotorL3", "PdeL3"), ("MotorL3", "PdeL4")):
            try:
                getattr(tvc, motor), getattr(tvc, pde)
            except (AttributeError, ImportError):
                lines.append(f"| {mpt} | {motor} | {pde} | (variant not available) | | | | | |")
                continue
            r = runs.get(mpt=mpt, motor=motor, pde=pde)
            x = r["bus.x"]
            lines.append(f"| {mpt} | {motor} | {pde} | {100 * overshoot(x):.2f} | {settling(r.t, x):.3f} | "
                         f"{1e3 * r.final('bus.x'):.4f} | {np.max(np.abs(r['bus.F'])) / 1e3:.2f} | "
                         f"{r.compile_s:.1f} | {r.sim_s:.1f} |")
    r = runs.get(mpt="MptBasic", pde="PdeL2")
    fig = plot("ema_step", "ema-step: MotorL1 + MptBasic + PdeL2", [
        ("x_ref", r.t, 1e3 * np.full_like(r.t, STEP)), ("x (nut)", r.t, 1e3 * r["bus.x"]),
        ("x_load (engine attachment)", r.t, 1e3 * r["bus.x_load"])], "stroke [mm]")
    return "\n".join(lines) + "\n\n" + fig + "\n"


def section_figures(runs):
    d = EmaBenchParameters()
    period = 2 * math.pi / structural_mode_frequency(d)
    rigid = runs.get(mpt="MptFunctional", t_end=0.2, d_struct=0.0)
    off = runs.get(mpt="MptBasic", t_end=0.2, d_struct=0.0)
    on = runs.get(mpt="MptBasic", t_end=0.2, d_struct=0.0, forceFeedback=True)
    dx = lambda r: r["drive.ema.emaBody.mpt.x_s"] - r["bus.x_load"]      # noqa: E731
    z_off, z_on = damping(off.t, dx(off), period), damping(on.t, dx(on), period)
    f28 = plot("fig28", "Fig. 28: screw and load positions, no structural damping", [
        ("screw, infinite nut-screw stiffness", rigid.t, 1e3 * rigid["bus.x"]),
        ("screw x_s, finite stiffness", off.t, 1e3 * off["drive.ema.emaBody.mpt.x_s"]),
        ("load x_load, finite stiffness", off.t, 1e3 * off["bus.x_load"]),
        ("load x_load, force feedback", on.t, 1e3 * on["bus.x_load"])], "position [mm]")
    nofr = runs.get(mpt="MptBasic", F_p=0.0)
    fun = runs.get(mpt="MptFunctional")
    basic = runs.get(mpt="MptBasic")
    adv0 = runs.get(mpt="MptAdvanced", t_end=0.25, x0=0.0)
    adv = runs.get(mpt="MptAdvanced", t_end=0.25)
    f29 = plot("fig29", "Fig. 29: stroke step with the three MPT models", [
        ("functional", fun.t, 1e3 * fun["bus.x"]), ("basic", basic.t, 1e3 * basic["bus.x"]),
        ("advanced, x0 = 0", adv0.t, 1e3 * adv0["bus.x"]), ("advanced, x0 = 0.1 mm", adv.t, 1e3 * adv["bus.x"])],
        "stroke [mm]")
    l1 = runs.get(mpt="MptBasic", pde="PdeL1")
    l2 = runs.get(mpt="MptBasic", pde="PdeL2")
    t = np.linspace(0, 0.3, 601)
    d31 = np.max(np.abs(np.interp(t, l1.t, l1["bus.x"]) - np.interp(t, l2.t, l2["bus.x"])))
    f31 = plot("fig31", "Fig. 31: PDE L1 vs L2 (MotorL1, MptBasic)", [
        ("PDE L1", l1.t, 1e3 * l1["bus.x"]), ("PDE L2", l2.t, 1e3 * l2["bus.x"])], "stroke [mm]")
    t2 = np.linspace(0, 0.25, 501)
    d33 = np.max(np.abs(np.interp(t2, basic.t, basic["bus.x"]) - np.interp(t2, adv.t, adv["bus.x"])))
    stick = float(np.mean(adv["drive.ema.emaBody.mpt.friction.mode"] == 0))
    return f"""## Paper results reproduced (§8.2)

Assertions in `tests/tvc/test_figures.py`; numbers below from this run.

### Fig. 28: nut-screw compliance and force feedback

Without structural damping (`d_struct = 0`), MotorL1 + PdeL2: with the functional (rigid) screw the
screw is the nut; with the basic MPT the screw thread `x_s` and the load `x_load` differ by up to
{1e3 * np.max(np.abs(dx(off))):.3f} mm and oscillate at the structural mode (period {1e3 * period:.1f} ms
predicted). Measured damping ratio of that oscillation (log decrement): **{z_off:.3f} without, {z_on:.3f}
with force feedback** (x{z_on / z_off:.2f}).

{f28}

### Fig. 29 and Fig. 33: the three MPT models

| model | overshoot [%] | rise to 10 % of the load [ms] | force ripple above ~500 Hz, rms [N] |
|---|---|---|---|
| functional | {100 * overshoot(fun['bus.x']):.2f} | {1e3 * rise(fun.t, fun['bus.x_load'], 0.1):.2f} | {hf_rms(fun):.1f} |
| basic, no friction (`F_p = 0`) | {100 * overshoot(nofr['bus.x']):.2f} | {1e3 * rise(nofr.t, nofr['bus.x_load'], 0.1):.2f} | {hf_rms(nofr):.1f} |
| basic (viscous friction) | {100 * overshoot(basic['bus.x']):.2f} | {1e3 * rise(basic.t, basic['bus.x_load'], 0.1):.2f} | {hf_rms(basic):.1f} |
| advanced, x0 = 0 (Stribeck + Coulomb) | {100 * overshoot(adv0['bus.x']):.2f} | {1e3 * rise(adv0.t, adv0['bus.x_load'], 0.1):.2f} | {hf_rms(adv0):.1f} |
| advanced, x0 = 0.1 mm | {100 * overshoot(adv['bus.x']):.2f} | {1e3 * rise(adv.t, adv['bus.x_load'], 0.1):.2f} | {hf_rms(adv):.1f} |

Richer friction gives less overshoot (basic without friction > basic > advanced). The functional
model has no nut-screw compliance, so its overshoot is not comparable term by term with the
compliant ones (the compliance adds its own overshoot). The backlash x0 = 0.1 mm delays the load
and makes the nut chatter about the edge of the preload zone: the force drops by `2 k_e x0` =
{2 * d.c_ns / 2 * d.x0:.0f} N when the nut leaves it (Eq. 7 as printed). Basic vs advanced: the stroke
differs by at most {1e3 * d33:.3f} mm; the advanced screw is stuck {100 * stick:.1f} % of the time.

{f29}

### Fig. 31: PDE levels

PDE L1 (no dynamics) vs PDE L2 (Eq. 24, `w_i` = {d.w_i:.0f} rad/s, `xi_i` = {d.xi_i}): the strokes
differ by at most {1e3 * d31:.4f} mm; overshoot {100 * overshoot(l1['bus.x']):.2f} % vs
{100 * overshoot(l2['bus.x']):.2f} %. The Eq. 24 step response itself (overshoot and peak time vs the
analytic second-order values) is checked in `tests/tvc/test_pde_motor.py`.

{f31}
"""


def section_limits(runs):
    return """## Known limits

* The EMA is 1-D along its axis (the bench lever is linear); the 3-D attachment geometry is
  `vlvl/tvc/geometry.py` / `EngineMultibody` (tvc-vehicle).
* Motor torque and current are not saturated in the level 1 chain (the bench stays below the public
  48 kN / 0.22 m/s limits, checked in the tests).
* The advanced MPT costs one integrator restart per stick/slip and backlash event; with the screw's
  viscous coefficient above about 2000 N.s/m the MSL friction state machine needs failed IDAS
  attempts at each re-stick (seen in `vlvl.mechanics` too), which is why the bench uses 1000 N.s/m.
"""


VEHICLE_BEGIN, VEHICLE_END = "<!-- tvc-vehicle:begin -->", "<!-- tvc-vehicle:end -->"


def section_vehicle():
    """Callisto with the TVC: TvcSystemV1/V2, the per-leg gain design, the closed loop of ``callisto-tvc``
    started 2 deg off in pitch (the run of tests/vehicles/test_callisto_tvc.py) and its cost."""
    from vlvl.apps.scenarios import get_scenario
    from vlvl.tanks import NoTanks
    from vlvl.tvc.architecture import TvcSystemV1
    from vlvl.tvc.geometry import engine_axis
    from vlvl.vehicles.scenarios_tvc import CallistoTvcFlight
    DEG = math.pi / 180
    arch = TvcSystemV1()
    load, gains = arch.leg_loads[0], arch.ema1.ema.gains
    comp = CallistoTvcFlight(vehicle=dict(angles_start=[0.0, 2.0 * DEG, 0.0], tanksAssembly=NoTanks()))
    model = vl.compile(comp)
    r = model.simulate(t_end=3.0, dt_out=0.01)
    t = r.t
    cmd, act = r["vehicle.tvc.beta2_cmd"], r["vehicle.tvc.beta2_act"]
    err = np.abs(act - cmd)
    late = t > 0.5
    R = lambda name, k: np.array([[r[f"{name}.R[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])  # noqa: E731
    ax_err = max(float(np.max(np.abs(R("vehicle.tvc.engine.frame_a", k) @ R("vehicle.tvc.frame_engine", k).T
                                     @ np.array([0.0, 0.0, 1.0])
                                     - np.asarray(engine_axis(r["vehicle.tvc.beta1_act"][k], act[k]), float).ravel())))
                 for k in range(len(t)))
    theta = r["vehicle.bus.kinematics.euler"][:, 1]
    fig = plot("callisto_tvc_gimbal", "callisto-tvc (TvcSystemV1), 2 deg pitch error at start: gimbal angle beta2",
               [("beta2 command", t, cmd / DEG), ("beta2 actual (EMAs)", t, act / DEG),
                ("pitch theta", t, theta / DEG)], "deg")
    # cost: the same 3 s of the nominal flight against callisto-slosh (NoTvc), steady runs, same process
    walls = {}
    for label, build, params in (("NoTvc (callisto-slosh)", get_scenario("callisto-slosh").build,
                                  dict(get_scenario("callisto-slosh").params) or None),
                                 ("TvcSystemV1 (callisto-tvc)", lambda: CallistoTvcFlight(), None)):
        m = vl.compile(build())
        m.simulate(t_end=3.0, dt_out=0.02, params=params)
        t0 = time.perf_counter()
        res = m.simulate(t_end=3.0, dt_out=0.02, params=params)
        walls[label] = (time.perf_counter() - t0, res.stats["steps"], res.stats["jacobian_evaluations"])
    (w0, s0, j0), (w1, s1, j1) = walls.values()
    # the full flight of the registered scenario, as `vlvl run callisto-tvc` runs it
    sc = get_scenario("callisto-tvc")
    mf = vl.compile(sc.build())
    t0 = time.perf_counter()
    try:
        rf, failed = mf.simulate(t_end=sc.t_end, dt_out=sc.dt_out, inputs=sc.inputs or None,
                                 params=dict(sc.params) or None, progress=False, **sc.solver_options()), ""
    except vl.VlvlError as exc:
        rf, failed = exc.result, str(exc).splitlines()[0]
    wf = time.perf_counter() - t0
    sf = rf.stats
    if failed:
        flight = (f"Open: the full flight stops at t = {rf.t[-1]:.2f} s of {sc.t_end:g} s ({failed}); "
                  f"{wf:.1f} s of wall.")
    else:
        flight = (f"The full {sc.t_end:g} s flight (`vlvl run callisto-tvc`, which writes MCAP, CSV and PNGs) "
                  f"completes: {wf:.1f} s of wall (real-time factor {sc.t_end / wf:.2f}), {sf['events']} events, "
                  f"{sf['steps']} steps, {sf['option_fallbacks']} IDAS option fallbacks (a call retried with "
                  f"another option set)"
                  + (f", {sf['short_restarts']} short restarts (a failing interval retried on a short stretch "
                     f"into it)" if sf.get("short_restarts") else "")
                  + "; `benchmarks/bench_tvc.py --phases` times it phase by phase.")
    return f"""{VEHICLE_BEGIN}

## Callisto with the TVC (`TvcSystemV1`, scenario `callisto-tvc`)

*Generated by `scripts/tvc_report.py --vehicle`.*

`TvcSystemEma` (`vlvl/tvc/architecture.py`) is the 3-D `TvcArchitecture` (engine `EngineV1` on its
gimbal, two actuator legs closed through spherical cuts, exact inverse kinematics of the attachment
geometry) whose legs carry complete EMAs (`EmaStrokeActuator`: EMA controller of Fig. 18, PDE, motor,
MPT, structural compliance, load sensor). `TvcSystemV1` is EM L1 + MPT functional + PDE L2 (Fig. 21),
`TvcSystemV2` EM L3 + MPT advanced + PDE L4. The EMA data are the bench's (Vega P80 EMA, assumed for
Callisto); the gains are designed with Eq. 3 for the load each leg drives (`leg_loads`): engine inertia
about the gimbal axis J = {load['J']:.1f} kg.m2 (I_11 + m |r_CM|^2), lever arm {load['L']:.2f} m, i.e.
M_s = {load['M_s']:.0f} kg, K_s = {load['K_s']:.3g} N/m, D_s = {load['D_s']:.0f} N.s/m at the actuator;
imposed loop zeta = 0.7, omega_n = 40.3 rad/s, integral pole 2 rad/s: K_x = {gains.K_x:.0f} rad/(s.m),
K_w = {gains.K_w:.4f} N.m.s/rad, K_i = {gains.K_i:.4f} N.m/rad, K_ff = {gains.K_ff:.1f} N.m/m.

`Callisto(enable_tvc=True)` fills the TVC slot with `TvcSystemV1` (default `False`: `NoTvc`, the ideal
gimbal); `callisto-tvc` does so explicitly. Its controller (`TvcAttitudeController`) is the PD law of
`callisto-slosh` with gimbal outputs beta1 = -delta_x, beta2 = -delta_y and the thrust {{0, 0, T}} along
the engine axis.

Closed loop started 2 deg off in pitch (dry vehicle, 40 kN, 3 s; the run of
`tests/vehicles/test_callisto_tvc.py`): peak command beta2 {np.max(np.abs(cmd)) / DEG:.2f} deg; after
0.5 s the actual angle is within {np.max(err[late]) / DEG:.3f} deg of the command (the lag of the EMA loop
behind the moving command), {err[-1] / DEG:.4f} deg at 3 s. The engine axis from the frames equals the
axis of the actual gimbal angles within {ax_err:.1e}; pitch goes from 2 deg to {theta[-1] / DEG:.3f} deg
(minimum {np.min(theta) / DEG:.3f} deg).

{fig}

Cost (3 s of the nominal flight, steady runs of one process, machine shared): NoTvc {w0:.2f} s
({s0} steps, {j0} Jacobians), TvcSystemV1 {w1:.2f} s ({s1} steps, {j1} Jacobians): ratio {w1 / w0:.1f}x
(goal of issue 8: 1.5x). The first run of a fresh model costs more: IDAS's first option set (algebraic
unknowns in the error test) gives up on the TVC's closed loops after its 20000 steps before the simulator
falls back to `suppress_algebraic` (kept for the later runs of the model); `benchmarks/bench_tvc.py
--phases` shows where the time of the full 50 s flight goes.

The gimbal is centred during the coast (zero commands while `suppressSloshing` is true): commanded
by the PD law with the engine off, the EMAs swung the engine against the RCS and IDAS stopped in the
coast. {flight}

{VEHICLE_END}
"""


def splice_vehicle(text):
    doc = DOCS / "tvc.md"
    old = doc.read_text() if doc.exists() else ""
    if VEHICLE_BEGIN in old and VEHICLE_END in old:
        new = old[:old.index(VEHICLE_BEGIN)] + text.rstrip("\n") + old[old.index(VEHICLE_END) + len(VEHICLE_END):]
    else:
        new = (old.rstrip() + "\n\n" if old.strip() else "") + text
    doc.write_text(new)


SECTIONS = [section_levels, section_interfaces, section_parameters, section_control, section_combinations,
            section_figures, section_limits]


def main():
    if "--vehicle" in sys.argv:
        splice_vehicle(section_vehicle())
        print(f"wrote the Callisto section of {DOCS / 'tvc.md'}")
        return
    runs = Runs()
    parts = ["# Thrust vector control (paper §5, §8.2)", "",
             "Generated by `scripts/tvc_report.py` from runs of `vlvl.tvc.assemblies.EmaTestBench` "
             "(the `ema-step` scenario's bench); do not edit by hand.", ""]
    for section in SECTIONS:
        parts.append(section(runs))
    DOCS.mkdir(exist_ok=True)
    doc = DOCS / "tvc.md"
    previous = doc.read_text() if doc.exists() else ""
    doc.write_text("\n".join(parts))
    # sections generated by other scripts or options (marked blocks) are kept as they were
    for begin, end in (("<!-- tvc-electric:begin -->", "<!-- tvc-electric:end -->"), (VEHICLE_BEGIN, VEHICLE_END)):
        if begin in previous and end in previous:
            block = previous[previous.index(begin):previous.index(end) + len(end)]
            doc.write_text(doc.read_text().rstrip() + "\n\n" + block + "\n")
    print(f"wrote {DOCS / 'tvc.md'}")


if __name__ == "__main__":
    main()
