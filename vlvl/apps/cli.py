"""The ``vlvl`` command line.

::

    vlvl scenarios                          list the named scenarios
    vlvl models                             list the named models
    vlvl run SCENARIO [--out DIR] [--t-end S] [--dt S] [--set PATH=VALUE ...] [--no-plots]
    vlvl info MODEL                         model summary: states, events, parameters, inputs, outputs
    vlvl export-fmu MODEL OUT.fmu [--kind cs|me|both] [--stop-time S] [--tolerance TOL] [--step-size S]
                                  [--output PATTERN ...] [--parameter-input PATTERN ...]

SCENARIO and MODEL are registered names (built-ins, providers, installed packages' entry points
``vlvl.scenarios`` / ``vlvl.models``) or a user's own ``path/to/file.py:Name``.

Exit codes: 0 success, 1 a modelling or simulation error (one-line message on
stderr; a failed run still writes its partial CSV and MCAP), 2 a usage error
(unknown scenario or model, malformed argument).
"""
from __future__ import annotations

import argparse
import difflib
import os
import sys
import time as _time
import warnings
from pathlib import Path

import numpy as np

from .. import __version__
from ..core import SimulationError, ValidityWarning, VlvlError, compile as _compile
from ..core.errors import OutputPathError, check_writable
from .scenarios import Registry, UnknownNameError

EXIT_OK, EXIT_ERROR, EXIT_USAGE = 0, 1, 2


# ------------------------------------------------------------------ helpers
def _set_value(text: str) -> tuple[str, float]:
    """``PATH=VALUE`` with a numeric value (argparse type)."""
    path, sep, value = text.partition("=")
    path, value = path.strip(), value.strip()
    if not sep or not path or not value:
        raise argparse.ArgumentTypeError(f"expected PATH=VALUE, got '{text}'")
    try:
        return path, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{path}: value '{value}' is not a number") from None


def _positive(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not v > 0 or v == float("inf"):
        raise argparse.ArgumentTypeError(f"{text} must be a positive finite number")
    return v


def _error(message: str, code: int = EXIT_ERROR) -> int:
    lines = str(message).strip().splitlines() or ["unknown error"]
    sys.stderr.write(f"vlvl: error: {lines[0]}\n")
    for line in lines[1:]:
        sys.stderr.write(f"  {line}\n")
    sys.stderr.flush()
    return code


def _check_overrides(model, overrides: dict):
    """Every ``--set`` path must name a tunable parameter (or a vector/matrix of them)."""
    known = model.parameters()
    for path in overrides:
        if path in known or any(n.startswith(path + "[") for n in known):
            continue
        close = difflib.get_close_matches(path, list(known), n=3, cutoff=0.6)
        listing = list(known)[:12]
        more = f" ... ({len(known)} in all; see 'vlvl info')" if len(known) > 12 else ""
        hint = f" (did you mean {', '.join(close)}?)" if close else ""
        raise VlvlError(f"--set {path}: unknown parameter path '{path}' in model {model.name}{hint}; "
                        f"tunable parameters: {', '.join(listing) or '(none)'}{more}")


def _unit_label(units: dict, names) -> str:
    us = sorted({units.get(n, "") for n in names} - {""})
    return ", ".join(us)


def _true_intervals(t, flag):
    """(start, end) of the intervals where a Boolean signal is true."""
    on = np.asarray(flag) > 0.5
    out, start = [], None
    for k in range(len(t)):
        if on[k] and start is None:
            start = t[k]
        elif not on[k] and start is not None:
            out.append((start, t[k]))
            start = None
    if start is not None:
        out.append((start, t[-1]))
    return out


def write_plots(result, plots, out_dir, stem, shade=None) -> list[Path]:
    """One PNG per ``(title, [signal names])`` entry: ``out_dir/stem_<k>.png`` (k from 1).

    ``shade`` names a Boolean signal whose true intervals are shaded in every plot.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    paths = []
    units = dict(getattr(result, "units", {}) or {})
    for k, (title, signals) in enumerate(plots, start=1):
        present = [s for s in signals if s in result]
        for s in signals:
            if s not in present:
                sys.stderr.write(f"vlvl: warning: plot '{title}': '{s}' is not recorded, skipped\n")
        if not present:
            continue
        fig = Figure(figsize=(8, 4.5), dpi=100)
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(1, 1, 1)
        for s in present:
            y = result[s]
            if y.ndim == 1:
                ax.plot(result.t, y, label=s + (f" [{units[s]}]" if units.get(s) else ""))
            else:
                for j in range(y.shape[1]):
                    ax.plot(result.t, y[:, j], label=f"{s}[{j + 1}]")
        for te, _ in result.events[:200]:
            ax.axvline(te, color="0.85", linewidth=0.6, zorder=0)
        if shade and shade in result:
            for j, (a, b) in enumerate(_true_intervals(result.t, result[shade])):
                ax.axvspan(a, b, color="tab:orange", alpha=0.15, zorder=0,
                           label=f"{shade} true" if j == 0 else None)
        ax.set_title(title)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(_unit_label(units, present))
        ax.grid(True, alpha=0.4)
        ax.legend(loc="best", fontsize="small")
        fig.tight_layout()
        p = Path(out_dir) / f"{stem}_{k}.png"
        fig.savefig(p)
        paths.append(p)
    return paths


def _bus_names(res, model=None):
    """The output bus (names under a bus port of the root, and its declared outputs) when the model
    has one, else everything recorded."""
    names = res.names()
    if model is not None:
        from .output_bus import output_bus_names
        bus = output_bus_names(model, names)
    else:
        bus = [n for n in names if n.startswith("bus.")]
    return bus or names


def _file_stem(name: str) -> str:
    """File-name stem of a scenario name (``path/file.py:Name`` -> ``Name``)."""
    stem = name.rpartition(":")[2] if ":" in name else name
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in stem) or "run"


def _write_logs(res, model, scenario, out_dir, metadata) -> tuple[Path, Path]:
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(f"cannot write to the output folder '{out_dir}': {exc.strerror or exc}") from exc
    stem = _file_stem(scenario.name)
    csv_path = out_dir / f"{stem}.csv"
    mcap_path = out_dir / f"{stem}.mcap"
    res.to_csv(csv_path, names=_bus_names(res, model))
    res.to_mcap(mcap_path, model=model, metadata=metadata)
    return csv_path, mcap_path


# ------------------------------------------------------------------ commands
def _cmd_scenarios(args, reg: Registry) -> int:
    scs = reg.scenarios()
    width = max((len(s.name) for s in scs), default=0)
    for s in scs:
        print(f"{s.name:<{width}}  {s.description}")
    return EXIT_OK


def _cmd_models(args, reg: Registry) -> int:
    for n in reg.model_names():
        print(n)
    return EXIT_OK


def _cmd_run(args, reg: Registry) -> int:
    scenario = reg.scenario(args.scenario)
    out_dir = Path(args.out) if args.out else Path("out") / _file_stem(scenario.name)
    check_writable(out_dir, what="output folder", folder=True)   # before compiling and simulating
    t_end = args.t_end if args.t_end is not None else scenario.t_end
    dt_out = args.dt if args.dt is not None else scenario.dt_out
    overrides = dict(args.set or [])
    params = dict(scenario.params)
    params.update(overrides)

    t0 = _time.perf_counter()
    model = _compile(scenario.build())
    compile_time = _time.perf_counter() - t0
    _check_overrides(model, overrides)
    metadata = {"scenario": scenario.name, "t_end": t_end, "dt_out": dt_out,
                "overrides": ", ".join(f"{k}={v!r}" for k, v in overrides.items()),
                "compile_time_s": compile_time}
    print(f"{scenario.name}: model {model.name} compiled in {compile_time:.2f} s; simulating to t = {t_end:g} s")
    try:
        with warnings.catch_warnings():        # reported below from res.metadata, one line per component
            warnings.simplefilter("ignore", ValidityWarning)
            res = model.simulate(t_end=t_end, dt_out=dt_out, inputs=scenario.inputs, params=params,
                                 progress=True, **scenario.solver_options())
    except SimulationError as exc:
        partial = exc.result
        if partial is not None and len(partial.t):
            csv_path, mcap_path = _write_logs(partial, model, scenario, out_dir, metadata)
            sys.stderr.write(f"vlvl: partial result up to t = {partial.t[-1]:g} s written to "
                             f"{csv_path} and {mcap_path}\n")
        return _error(str(exc))

    _report_validity(res)
    csv_path, mcap_path = _write_logs(res, model, scenario, out_dir, metadata)
    pngs = [] if args.no_plots else write_plots(res, scenario.plots, out_dir, _file_stem(scenario.name),
                                                 shade=getattr(scenario, "shade", None))
    print(f"output folder: {out_dir.resolve()}")
    print(f"  {mcap_path.name}, {csv_path.name}" + "".join(f", {p.name}" for p in pngs))
    st = res.stats
    print(f"compile {compile_time:.2f} s, simulate {res.t[-1] - res.t[0]:g} s in {st.get('wall_time', 0.0):.2f} s wall "
          f"(real-time factor {st.get('real_time_factor', float('nan')):.3g}), {len(res.events)} events, "
          f"{len(res.t)} rows")
    return EXIT_OK


def _report_validity(res):
    """One ``vlvl: warning:`` line per component that left its declared validity range."""
    from ..core.simulator import validity_summary
    for text in validity_summary(res.metadata.get("validity", [])):
        sys.stderr.write(f"vlvl: warning: {text}\n")


def _cmd_info(args, reg: Registry) -> int:
    model = _compile(reg.model(args.model))
    info = {v.name: v for v in model.variables()}

    def line(name, extra=""):
        v = info.get(name)
        unit = f" [{v.unit}]" if v is not None and v.unit else ""
        desc = f"  {v.description}" if v is not None and v.description else ""
        return f"  {name}{unit}{extra}{desc}"

    print(model.summary())
    states = model.states()
    algs = [v.name for v in model.variables() if v.kind == "algebraic"]
    print(f"\nstates ({len(states)}):")
    print("\n".join(line(n) for n in states) or "  (none)")
    print(f"\nalgebraic unknowns ({len(algs)}):")
    print("\n".join(line(n) for n in algs) or "  (none)")
    events = model.events()
    print(f"\nevents ({len(events)}):")
    print("\n".join(f"  {e}" for e in events) or "  (none)")
    pinfo = model.parameter_info()
    print(f"\nparameters ({len(pinfo)}):")
    print("\n".join(f"  {p.name} = {p.value:g}" + (f" {p.unit}" if p.unit else "")
                    + (f"  {p.description}" if p.description else "") for p in pinfo) or "  (none)")
    ins = model.inputs()
    print(f"\ninputs ({len(ins)}):")
    print("\n".join(line(n) for n in ins) or "  (none)")
    outs = model.outputs()
    print(f"\noutputs ({len(outs)}):")
    print("\n".join(line(n) for n in outs) or "  (none)")
    return EXIT_OK


def _cmd_export_fmu(args, reg: Registry) -> int:
    check_writable(args.out, what="FMU")   # before compiling
    model = _compile(reg.model(args.model))
    opts = {"stop_time": args.stop_time, "tolerance": args.tolerance, "step_size": args.step_size}
    opts = {k: v for k, v in opts.items() if v is not None}
    if args.output:
        opts["outputs"] = list(args.output)
    if args.parameter_input:
        opts["parameters_as_inputs"] = list(args.parameter_input)
    out = model.export_fmu(args.out, fmi_version=args.fmi, kind=args.kind, **opts)
    import xml.etree.ElementTree as ET
    import zipfile
    with zipfile.ZipFile(out or args.out) as z:
        md = ET.fromstring(z.read("modelDescription.xml"))
    caus = [v.get("causality") for v in md.iter("ScalarVariable")]
    what = {"cs": "co-simulation", "me": "model exchange", "both": "model exchange and co-simulation"}[args.kind]
    print(f"wrote {out or args.out} (FMI {args.fmi}, {what}): {caus.count('input')} inputs, "
          f"{caus.count('output')} outputs, {caus.count('parameter')} parameters")
    return EXIT_OK


def _fmi_version(text: str) -> str:
    """``--fmi`` value: only 2.0 is implemented."""
    if text.strip() in ("2", "2.0"):
        return "2.0"
    raise argparse.ArgumentTypeError(f"FMI {text} export is not implemented; use --fmi 2.0 (the default)")



# ------------------------------------------------------------------ parser
_EPILOG = """commands:
  scenarios            list the named scenarios
  models               list the named models
  run SCENARIO         simulate a scenario; write SCENARIO.mcap, SCENARIO.csv and PNG plots
  info MODEL           print a model's summary: states, events, parameters, inputs, outputs
  export-fmu MODEL OUT.fmu
                       export a model as an FMU (outputs: the vehicle's output bus)
  linearize MODEL --out LIN.mat [--trim PRESET]
                       trim and linearize a model; A, B, C, D for MATLAB
  campaign SCENARIO --runs N --seed S [--workers K] [--scheduler ADDR]
                       Monte-Carlo campaign on Dask; table, summary and plots

SCENARIO and MODEL may also be your own path/to/file.py:Name (a Scenario, a component class or a
function returning either); installed packages add theirs with the entry-point groups
'vlvl.scenarios' and 'vlvl.models'.

exit codes: 0 success, 1 model or simulation error, 2 usage error (unknown name, bad argument)"""


def _names_text(kind: str, names) -> str:
    names = list(names)
    return f"{kind}: " + (", ".join(names) if names else "(none)") + "; or path/to/file.py:Name"


def build_parser(registry: Registry | None = None) -> argparse.ArgumentParser:
    """The argument parser; ``--help`` of run/info/export-fmu lists the names of ``registry``."""
    try:
        models = registry.model_names() if registry is not None else []
        scenarios = registry.scenario_names() if registry is not None else []
    except VlvlError:
        models, scenarios = [], []
    p = argparse.ArgumentParser(
        prog="vlvl", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Acausal plant models of vertical-landing vehicles: run scenarios, inspect and export models.",
        epilog=_EPILOG)
    p.add_argument("--version", action="version", version=f"vlvl {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", help="one of the commands below; "
                           "'vlvl COMMAND --help' for its options")

    s = sub.add_parser("scenarios", description="List the named scenarios.")
    s.set_defaults(func=_cmd_scenarios)
    m = sub.add_parser("models", description="List the named models.")
    m.set_defaults(func=_cmd_models)

    r = sub.add_parser("run", description="Compile and simulate a scenario; write DIR/SCENARIO.mcap, "
                       "DIR/SCENARIO.csv and DIR/SCENARIO_<k>.png. A model given as file.py:Name runs "
                       "with its defaults (--t-end, default 1 s).",
                       epilog=_names_text("scenarios", scenarios))
    r.add_argument("scenario", metavar="SCENARIO", help="scenario name (see 'vlvl scenarios') or file.py:Name")
    r.add_argument("--out", metavar="DIR", help="output folder (default: ./out/SCENARIO)")
    r.add_argument("--t-end", metavar="S", type=_positive, help="end time in s (default: the scenario's)")
    r.add_argument("--dt", metavar="S", type=_positive, help="output grid step in s (default: the scenario's)")
    r.add_argument("--set", metavar="PATH=VALUE", type=_set_value, action="append",
                   help="override a parameter by dotted path (numbers only); repeatable")
    r.add_argument("--no-plots", action="store_true", help="do not write PNG plots")
    r.set_defaults(func=_cmd_run)

    i = sub.add_parser("info", description="Print a model's summary: "
                       "states, algebraic unknowns, events, parameters, inputs, outputs.",
                       epilog=_names_text("models", models))
    i.add_argument("model", metavar="MODEL", help="model name (see 'vlvl models') or file.py:Name")
    i.set_defaults(func=_cmd_info)

    e = sub.add_parser("export-fmu", description="Export a model as a self-contained FMI 2.0 FMU. Its outputs "
                       "are the model's output bus (a vehicle's bus.kinematics.*, bus.mass.*, bus.tanks.* ...) "
                       "unless --output selects others.", epilog=_names_text("models", models))
    e.add_argument("model", metavar="MODEL", help="model name (see 'vlvl models') or file.py:Name")
    e.add_argument("out", metavar="OUT.fmu", help="FMU file to write")
    e.add_argument("--fmi", type=_fmi_version, default="2.0", metavar="2.0",
                   help="FMI version; only 2.0 is implemented (default)")
    e.add_argument("--kind", choices=["cs", "me", "both"], default="cs",
                   help="co-simulation (cs, default), model exchange (me) or both in one FMU")
    e.add_argument("--stop-time", metavar="S", type=_positive, help="DefaultExperiment stopTime (default 1 s)")
    e.add_argument("--tolerance", metavar="TOL", type=_positive,
                   help="DefaultExperiment tolerance, also the CS integrator's (default 1e-6)")
    e.add_argument("--step-size", metavar="S", type=_positive, help="DefaultExperiment stepSize")
    e.add_argument("--output", metavar="PATTERN", action="append",
                   help="recorded variables to export as outputs instead of the output bus: a name, a prefix "
                        "(bus.mass) or a glob (tanksAssembly.tank[*].pendulum1.theta*); repeatable")
    e.add_argument("--parameter-input", metavar="PATTERN", action="append",
                   help="tunable parameters to export as (discrete) inputs, e.g. dryBody.m; repeatable")
    e.set_defaults(func=_cmd_export_fmu)

    from . import linearize_cmd
    lz = linearize_cmd.add_parser(sub)
    lz.set_defaults(func=lambda args, reg: linearize_cmd.run(args, reg, _compile))
    from . import campaign_cmd
    campaign_cmd.add_parser(sub)
    return p


def _exit_code(code) -> int:
    if code is None:
        return EXIT_OK
    if isinstance(code, int):
        return code
    sys.stderr.write(f"{code}\n")
    return EXIT_ERROR


def main(argv=None, *, registry: Registry | None = None) -> int:
    """Entry point of the ``vlvl`` console script; returns the exit code.

    ``argv`` defaults to ``sys.argv[1:]``; ``registry`` (default ``Registry()``)
    supplies the scenarios and models, e.g. extra ones in tests.
    """
    try:
        reg = registry if registry is not None else Registry()
    except VlvlError as exc:
        return _error(str(exc))
    parser = build_parser(reg)
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:   # --help, --version and usage errors: return instead of exiting
        return _exit_code(exc.code)
    if args.command is None:
        parser.print_help()
        return EXIT_USAGE
    try:
        return args.func(args, reg)
    except UnknownNameError as exc:
        return _error(str(exc), EXIT_USAGE)
    except VlvlError as exc:
        return _error(str(exc))
    except OSError as exc:   # a file that cannot be read or written: one line, no traceback
        where = f" '{exc.filename}'" if getattr(exc, "filename", None) else ""
        return _error(f"cannot access{where}: {exc.strerror or exc}")
    except KeyboardInterrupt:
        sys.stderr.write("vlvl: interrupted\n")
        return 130
    except BrokenPipeError:
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at interpreter exit
        except OSError:
            pass
        return EXIT_ERROR


if __name__ == "__main__":
    raise SystemExit(main())
