"""``vlvl linearize MODEL``: trim, linearize and export a state-space model for MATLAB."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..core.errors import VlvlError


def add_parser(sub, model_help="model name"):
    p = sub.add_parser(
        "linearize", description="Trim a model (optionally), linearize it exactly (automatic differentiation "
        "of the index-reduced DAE) and write A, B, C, D with the state, input and output names to a .mat file "
        "(MATLAB: S = load('lin.mat'); sys = ss(S.A, S.B, S.C, S.D, 'StateName', S.StateName, "
        "'InputName', S.InputName, 'OutputName', S.OutputName)).")
    p.add_argument("model", metavar="MODEL", help=model_help)
    p.add_argument("--trim", metavar="PRESET", help="trim preset of the model (e.g. hover); default: the "
                   "initial point")
    p.add_argument("--inputs", metavar="NAME", nargs="+", help="linearization inputs (default: every Real input)")
    p.add_argument("--outputs", metavar="NAME", nargs="+", help="linearization outputs (default: the model's "
                   "outputs, or its states)")
    p.add_argument("--t", metavar="S", type=float, default=0.0, help="time of the point (default 0)")
    p.add_argument("--out", metavar="LIN.mat", required=True, help=".mat file to write")
    p.add_argument("--plots", action="store_true", help="also write a pole map and a Bode diagram of the first "
                   "channel next to the .mat file")
    p.set_defaults(func=run)
    return p


def run(args, reg, compile_fn) -> int:
    model = compile_fn(reg.model(args.model))
    out = Path(args.out)
    if not out.parent.exists():
        raise VlvlError(f"cannot write '{out}': folder '{out.parent}' does not exist")
    if args.trim:
        point = model.trim(args.trim, t=args.t)
        print(f"trimmed '{args.trim}': " + ", ".join(f"{k} = {v:.6g}" for k, v in point.inputs.items()
                                                      if v != 0.0) + f" (residual {point.residual:.2g})")
    else:
        point = model.operating_point(t=args.t)
    lin = model.linearize(point, inputs=args.inputs, outputs=args.outputs)
    lin.to_mat(out)
    print(f"wrote {out}: {lin.nx} states, {len(lin.input_names)} inputs, {len(lin.output_names)} outputs")
    poles = lin.poles()
    osc = poles[poles.imag > 1e-9]
    if osc.size:
        print("oscillatory poles: " + ", ".join(
            f"{abs(p) / (2 * np.pi):.4g} Hz (zeta {-p.real / abs(p):.3g})" for p in osc))
    if args.plots:
        from .linear_plots import bode_plot, pole_map
        stem = out.with_suffix("")
        files = [pole_map(lin, f"{stem}_poles.png")]
        if lin.input_names and lin.output_names:
            files.append(bode_plot(lin, f"{stem}_bode.png", 0, 0))
        print("wrote " + ", ".join(str(f) for f in files))
    return 0
