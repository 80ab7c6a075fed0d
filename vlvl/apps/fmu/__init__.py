"""FMI 2.0 export of a compiled vlvl model (Model Exchange or Co-Simulation).

``export_fmu(model, path, fmi_version="2.0", kind="cs")`` writes a self-contained FMU:

* ``modelDescription.xml`` (variables with units, descriptions, causality, variability, initial,
  start values; ModelStructure with dependencies from the CasADi sparsity; DefaultExperiment),
* ``sources/``: the generic C wrapper ``vlvl_fmu.c`` (FMI functions, Newton for implicit algebraic
  unknowns, event iteration, and for Co-Simulation an embedded Radau IIA (or TR-BDF2) integrator
  with event location), the CasADi-generated model functions ``vlvl_model.c/.h``, the model data header
  ``model_data.h`` and the FMI 2.0 headers, so the binary can be rebuilt on any platform,
* ``binaries/<platform>/<modelIdentifier>.so`` built here with the system C compiler.

The consistent initial point for the default parameters is computed in Python at export time
(``Simulation.initialize``) and gives the state start values; at ``fmi2ExitInitializationMode`` the
FMU recomputes, in C, from the (possibly changed) parameters and start values: the initial
equations (minimum-norm Newton on the free states), the implicit algebraic unknowns (Newton), every
eliminated unknown, the relations and the discrete variables (initial event iteration).
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from .build import (CROSS, FmuExportError, cleanup, compile_binary, compile_cross, copy_static, generate_casadi,
                    model_data_header, platform_dir, tmpdir, write_fmu)
from .description import KIND_CODE, build_variables, model_description, new_guid
from .functions import build_functions

__all__ = ["export_fmu", "FmuExportError", "FmuExportWarning"]


def _identifier(name: str) -> str:
    s = re.sub(r"[^A-Za-z0-9_]", "_", name or "model")
    if not re.match(r"[A-Za-z_]", s):
        s = "m_" + s
    return s


class FmuExportWarning(RuntimeWarning):
    """The FMU works, with a documented limitation for this model."""


def _warn_limitations(model, dummies):
    import warnings
    from ...core.index_reduction import selection_has_choice
    red = model.reduced
    if red.index_reduced and selection_has_choice(red, dummies):
        warnings.warn(f"{model.name}: the FMU keeps the state selection of the initial point; "
                      "model.simulate re-selects states dynamically (e.g. a pendulum passing the horizontal), "
                      "the FMU fails with a Newton/integrator error if the selected states become singular",
                      FmuExportWarning, stacklevel=3)



def select_interface(model, outputs=None, parameters_as_inputs=()):
    """(output names, parameter names exported as inputs) of an FMU of ``model``; see :func:`export_fmu`."""
    from ...core import VlvlError
    from ..output_bus import match_names, output_bus_names
    inputs = set(model.inputs())
    try:
        if outputs is None:
            outs = output_bus_names(model)
        else:
            outs = match_names(outputs, [n for n in model.output_names if n not in inputs], what="FMU output")
        pnames = [fp.name for fp in model.flat.parameters]
        pins = match_names(parameters_as_inputs, pnames, what="parameter") if parameters_as_inputs else []
    except VlvlError as exc:
        raise FmuExportError(f"{model.name}: {exc}") from None
    return [n for n in outs if n not in inputs], pins


def export_fmu(model, path, fmi_version: str = "2.0", kind: str = "cs", *, model_identifier: str | None = None,
               start_time: float = 0.0, stop_time: float = 1.0, tolerance: float = 1e-6,
               step_size: float | None = None, cs_method: str = "auto", cross_platforms=("win64",),
               keep_sources: str | None = None, outputs=None, parameters_as_inputs=()) -> str:
    """Export ``model`` (a compiled :class:`vlvl.Model`) as an FMI 2.0 FMU at ``path``.

    Parameters
    ----------
    fmi_version : "2.0"
        Only FMI 2.0 is supported.
    kind : "cs", "me" or "both"
        Co-Simulation (embedded integrator), Model Exchange, or one FMU with both interfaces.
    model_identifier : str, optional
        Name of the shared library (default: the model name made a C identifier).
    start_time, stop_time, tolerance, step_size
        DefaultExperiment; ``tolerance`` is also the CS integrator's relative tolerance unless the
        importer sets one with ``fmi2SetupExperiment``.
    cs_method : "auto", "radau5" or "trbdf2"
        Co-Simulation integrator: 3-stage Radau IIA (order 5; one real and one complex n x n
        Newton system) or TR-BDF2 (order 2; one real n x n system). "auto" is Radau IIA, which was
        faster and more accurate in every measurement (benchmarks/bench_fmu.py).
    cross_platforms : tuple of str
        Further platforms to build binaries for when a cross compiler is installed
        (``win64``: ``x86_64-w64-mingw32-gcc``); silently skipped otherwise. ``()`` to disable.
    keep_sources : str, optional
        Directory to copy the generated sources to (for inspection).
    outputs : list of str, optional
        Patterns (:func:`vlvl.apps.output_bus.match_names`: exact names, prefixes such as
        ``bus.mass``, globs with ``*``) of the recorded variables that become FMU outputs
        (``causality="output"``, with unit and description). Default: the output bus (every signal
        under a bus port of the root, e.g. a vehicle's ``bus.kinematics.*``, ``bus.mass.*``,
        ``bus.tanks.*`` ...) and the root's declared outputs. Every other recorded variable stays
        ``local``.
    parameters_as_inputs : list of str
        Patterns of tunable parameters exported as FMU inputs (``causality="input"``,
        ``variability="discrete"``: set between communication steps, or in event mode for Model
        Exchange), e.g. ``["dryBody.m", "r_gimbal"]`` (paper §2.3).

    Returns the path written.

    Limitations (documented in docs/simulink.md): the state selection is fixed to the one at the
    default initial point (no dynamic state selection); only states take start values; FMU state
    get/set is not provided.
    """
    if str(fmi_version) not in ("2", "2.0"):
        raise FmuExportError(f"FMI version {fmi_version} export is not implemented; only FMI 2.0 (fmi_version='2.0')")
    kind = str(kind).lower()
    if kind not in ("cs", "me", "both"):
        raise FmuExportError(f"kind must be 'cs', 'me' or 'both', not {kind!r}")
    if cs_method not in ("auto", "radau5", "trbdf2"):
        raise FmuExportError(f"cs_method must be 'auto', 'radau5' or 'trbdf2', not {cs_method!r}")
    from ...core.simulator import Simulation
    path = Path(path)
    L = model.layout
    zero_inputs = {n: 0.0 for n, *_ in L.inputs}
    sim = Simulation(model, t_start=start_time, t_end=start_time + max(stop_time - start_time, 1e-6),
                     dt_out=None, inputs=zero_inputs, params=None, start=None, rtol=1e-8, atol=1e-10,
                     progress=False, max_events=1, event_rows=False, detect_dt=None, chunk=16)
    w0, d0, u0, dummies = sim.initialize()
    w0 = np.asarray(w0, dtype=float)
    _warn_limitations(model, dummies)
    fns = build_functions(model, dummies)
    states, zrem = fns.states, fns.zrem
    x0 = w0[states]
    reinit_w = {k for k, _t, _c in getattr(model, "reinit_targets", [])}
    reinit_states = {i for i, j in enumerate(states) if j in reinit_w}
    out_names, par_inputs = select_interface(model, outputs, parameters_as_inputs)
    vars_, state_pos, deriv_pos = build_variables(model, fns, x0, reinit_states, outputs=out_names,
                                                  param_inputs=par_inputs)
    ident = _identifier(model_identifier or model.name)
    guid = new_guid()
    # u: ta = 0, tb = 1 so that the polynomial normalization is regular; c0 carries the value
    u_start = np.zeros(len(L.uin))
    if L.uin:
        u_start[1] = 1.0
    reals = [v for v in vars_ if v.vtype == "Real"]
    ints = [v for v in vars_ if v.vtype == "Integer"]
    bools = [v for v in vars_ if v.vtype == "Boolean"]
    fp = list(model.flat.parameters)
    sizes = {"NX": len(states), "NZ": len(zrem), "NW": len(L.w), "NP": len(L.p), "ND": L.nd, "NDV": len(L.dv),
             "NR": len(L.r), "NC": len(L.c), "NU": len(L.uin), "NY": len(model.output_names),
             "NV": len(fns.real_input_u), "NREAL": len(reals), "NINT": len(ints), "NBOOL": len(bools),
             "VLVL_RADAU": int(cs_method in ("radau5", "auto")), "NIE": len(model.flat.initial_equations)}
    arrays = [
        ("int", "vlvl_states", states), ("int", "vlvl_zrem", zrem), ("int", "vlvl_zcol", fns.z_columns),
        ("double", "vlvl_x0", x0), ("double", "vlvl_z0", w0[zrem]), ("double", "vlvl_p0", L.p_values),
        ("double", "vlvl_u0", u_start), ("double", "vlvl_dv_start", L.dv_start),
        ("double", "vlvl_r0", np.asarray(d0, dtype=float)[len(L.dv):len(L.dv) + len(L.r)]),
        ("int", "vlvl_strict", model.relation_strict), ("int", "vlvl_time_only", model.relation_time_only),
        ("int", "vlvl_v_index", fns.real_input_u),
        ("int", "vlvl_real_kind", [KIND_CODE[v.kind] for v in reals]),
        ("int", "vlvl_real_index", [v.index for v in reals]),
        ("str", "vlvl_real_name", [v.name for v in reals]),
        ("int", "vlvl_int_index", [v.index for v in ints]),
        ("int", "vlvl_bool_index", [v.index for v in bools]),
        ("double", "vlvl_pmin", [p.min if p.min is not None else 0.0 for p in fp]),
        ("double", "vlvl_pmax", [p.max if p.max is not None else 0.0 for p in fp]),
        ("int", "vlvl_pmin_set", [p.min is not None for p in fp]),
        ("int", "vlvl_pmax_set", [p.max is not None for p in fp]),
        ("int", "vlvl_state_fixed", [bool(model.reduced.unknowns[j].fixed) for j in states]),
        ("double", "vlvl_x_nominal", [abs(model.reduced.unknowns[j].nominal or 1.0) or 1.0 for j in states]),
    ]
    work = tmpdir()
    try:
        src = work / "sources"
        src.mkdir()
        copy_static(src)
        generate_casadi(fns.functions, src)
        (src / "model_data.h").write_text(model_data_header(guid=guid, model_identifier=ident, kind=kind,
                                                            sizes=sizes, arrays=arrays, tol=float(tolerance)))
        lib = work / "bin" / (ident + (".dll" if platform_dir().startswith("win") else
                                       ".dylib" if platform_dir().startswith("darwin") else ".so"))
        compile_binary(src, lib)
        extra = {}
        for plat in cross_platforms or ():
            if plat not in CROSS:
                raise FmuExportError(f"no cross compiler known for platform {plat!r} (known: {', '.join(CROSS)})")
            if plat != platform_dir():
                b = compile_cross(src, work, ident, plat)
                if b is not None:
                    extra[plat] = b
        md = model_description(model, fns, vars_, state_pos, deriv_pos, guid=guid, model_identifier=ident,
                               kind=kind, n_ind=len(L.r), directional=True,
                               experiment=(start_time, stop_time, tolerance, step_size),
                               source_files=["vlvl_fmu.c", "vlvl_model.c"],
                               description=(model.flat.description if hasattr(model.flat, "description")
                                            else "") or f"vlvl model {model.name}")
        what = {"cs": "Co-Simulation", "me": "Model Exchange", "both": "Model Exchange and Co-Simulation"}[kind]
        readme = (f"vlvl FMU of {model.name} (FMI 2.0 {what}).\n"
                  "Rebuild: cc -shared -fPIC -O2 -Isources sources/vlvl_fmu.c sources/vlvl_model.c "
                  f"-o {ident}.so -lm   (MSVC: cl /LD /O2 /Isources sources\\vlvl_fmu.c sources\\vlvl_model.c "
                  f"/Fe:{ident}.dll)\n")
        write_fmu(path, md, src, lib, ident, {"documentation/index.txt": readme,
                                              "resources/vlvl.txt": f"model {model.name}\n"}, extra)
        if keep_sources:
            import shutil
            shutil.copytree(src, keep_sources, dirs_exist_ok=True)
    finally:
        cleanup(work)
    return str(path)
