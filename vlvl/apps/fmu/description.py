"""Variables of an exported FMU and its ``modelDescription.xml`` (FMI 2.0).

Value references are per type (Real, Integer, Boolean). Every Real variable has a *kind* that tells
the C wrapper where its value lives:

====  ==========  ================================================================
code  kind        value
====  ==========  ================================================================
0     out         ``y[index]`` (generated ``vlvl_out``: every recorded variable)
1     param       ``p[index]``
2     input       ``u[index]`` (the ``c0`` entry of a Real input polynomial)
3     deriv       ``xdot[index]``
4     state       ``x[index]``
====  ==========  ================================================================

Integer and Boolean variables are inputs (kind 2, ``u[index]``).
"""
from __future__ import annotations

import re
import uuid
from dataclasses import dataclass, field
from xml.sax.saxutils import quoteattr

import numpy as np

KIND_CODE = {"out": 0, "param": 1, "input": 2, "deriv": 3, "state": 4}

_IDENT = r"(?:[A-Za-z_][A-Za-z0-9_]*(?:\[\d+(?:,\d+)*\])?)"
_STRUCTURED = re.compile(rf"^(?:{_IDENT}(?:\.{_IDENT})*|der\({_IDENT}(?:\.{_IDENT})*(?:,\d+)?\))$")


def fmi_name(name: str) -> str:
    """vlvl name -> FMI structured name: ``der(der(x))`` becomes ``der(x,2)``."""
    n = 0
    s = name
    while s.startswith("der(") and s.endswith(")"):
        inner = s[4:-1]
        m = re.match(r"^(.*),(\d+)$", inner)
        if m and not m.group(1).startswith("der("):
            n += int(m.group(2))
            s = m.group(1)
            break
        n += 1
        s = inner
    if n == 0:
        return name
    return f"der({s})" if n == 1 else f"der({s},{n})"


def der_name(state_fmi_name: str) -> str:
    return fmi_name(f"der({state_fmi_name})")


def is_structured(name: str) -> bool:
    return bool(_STRUCTURED.match(name))


@dataclass
class FmuVar:
    """One scalar variable of the modelDescription: name, type, causality, variability and where its value lives."""

    name: str
    vtype: str                 # Real, Integer, Boolean
    kind: str
    index: int
    causality: str
    variability: str
    initial: str | None = None
    start: float | None = None
    unit: str = ""
    description: str = ""
    derivative_of: int | None = None     # position (0-based) of the state variable in the variable list
    reinit: bool = False
    vmin: float | None = None
    vmax: float | None = None
    vr: int = 0
    deps: list = field(default_factory=list)


def build_variables(model, fns, x0, reinit_states, outputs=None, param_inputs=()):
    """List of :class:`FmuVar` in ModelVariables order (value references assigned).

    ``outputs``: recorded names that get ``causality="output"`` (default: the root's declared
    outputs); ``param_inputs``: names of tunable parameters exported as (discrete) inputs."""
    L, red = model.layout, model.reduced
    states = fns.states
    info = model._var_info
    outputs = set(model.outputs() if outputs is None else outputs)
    param_inputs = set(param_inputs)
    input_names = {n: (vt, idx) for (n, vt, idx, _b) in L.inputs}
    out_index = {n: k for k, n in enumerate(model.output_names)}
    state_of_name = {L.w_names[j]: k for k, j in enumerate(states)}
    state_fmi = [fmi_name(L.w_names[j]) for j in states]
    deriv_of_name = {der_name(s): k for k, s in enumerate(state_fmi)}
    vars_: list[FmuVar] = []
    seen = set()

    extra = getattr(model.flat, "extra_names", {}) or {}

    def unit_desc(n):
        vi = info.get(n)
        if not vi and n in extra:      # a bus signal under another joined bus's name
            n = extra[n]
            vi = info.get(n)
        if not vi:
            return "", ""
        desc = vi.description or ""
        m = re.match(r"^bus signal \((.+)\)$", desc)
        if m:   # a bus node: describe it by the signal that writes it
            idx = re.search(r"(\[[\d,]+\])$", n)
            src = m.group(1) + (idx.group(1) if idx and not m.group(1).endswith("]") else "")
            si = info.get(src)
            if si is not None and si.description:
                desc = f"{si.description} (from {src})"
        return vi.unit or "", desc

    # parameters
    for k, fp in enumerate(model.flat.parameters):
        if fp.name in param_inputs:
            # a parameter turned into an input (paper §2.3): piecewise constant, changed between
            # communication steps (CS) or in event mode (ME)
            vars_.append(FmuVar(fmi_name(fp.name), "Real", "param", k, "input", "discrete", None,
                                float(L.p_values[k]), fp.unit or "", fp.description or "",
                                vmin=fp.min, vmax=fp.max))
        else:
            vars_.append(FmuVar(fmi_name(fp.name), "Real", "param", k, "parameter", "tunable", "exact",
                                float(L.p_values[k]), fp.unit or "", fp.description or "",
                                vmin=fp.min, vmax=fp.max))
        seen.add(vars_[-1].name)
    # inputs
    for n, (vt, idx) in input_names.items():
        unit, desc = unit_desc(n)
        typ = {"real": "Real", "boolean": "Boolean", "integer": "Integer"}[vt]
        vars_.append(FmuVar(fmi_name(n), typ, "input", idx, "input",
                            "continuous" if vt == "real" else "discrete", None, 0.0, unit, desc))
        seen.add(vars_[-1].name)
    deriv_pos = {}
    state_pos = {}
    dv_names = set(L.dv_names)
    for n, i in out_index.items():
        fn = fmi_name(n)
        if n in input_names or fn in seen:
            continue
        unit, desc = unit_desc(n)
        caus = "output" if n in outputs else "local"
        var = "discrete" if n in dv_names else "continuous"
        if fn in deriv_of_name:
            k = deriv_of_name[fn]
            v = FmuVar(fn, "Real", "deriv", k, caus, "continuous", "calculated", None, unit,
                       desc or f"derivative of {state_fmi[k]}")
            deriv_pos[k] = len(vars_)
        elif n in state_of_name:
            k = state_of_name[n]
            j = states[k]
            fixed = bool(red.unknowns[j].fixed)
            v = FmuVar(fn, "Real", "state", k, caus, "continuous",
                       "exact" if (fixed or caus == "output") else "approx", float(x0[k]), unit, desc,
                       reinit=k in reinit_states)
            state_pos[k] = len(vars_)
        else:
            v = FmuVar(fn, "Real", "out", i, caus, var, "calculated", None, unit, desc)
        vars_.append(v)
        seen.add(fn)
    for k in range(len(states)):
        if k not in deriv_pos:
            unit, _ = unit_desc(L.w_names[states[k]])
            vars_.append(FmuVar(der_name(state_fmi[k]), "Real", "deriv", k, "local", "continuous", "calculated",
                                None, "", f"derivative of {state_fmi[k]}"))
            deriv_pos[k] = len(vars_) - 1
        if k not in state_pos:
            raise RuntimeError(f"FMU export: state {state_fmi[k]} is not a recorded variable")
        vars_[deriv_pos[k]].derivative_of = state_pos[k]
    counters = {"Real": 0, "Integer": 0, "Boolean": 0}
    for v in vars_:
        v.vr = counters[v.vtype]
        counters[v.vtype] += 1
    return vars_, state_pos, deriv_pos


# SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) of the unit symbols vlvl uses
_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_UNITS = {
    "kg": (1, 0, 0, 0, 0, 0, 0, 0), "g": (1, 0, 0, 0, 0, 0, 0, 0), "m": (0, 1, 0, 0, 0, 0, 0, 0),
    "s": (0, 0, 1, 0, 0, 0, 0, 0), "A": (0, 0, 0, 1, 0, 0, 0, 0), "K": (0, 0, 0, 0, 1, 0, 0, 0),
    "mol": (0, 0, 0, 0, 0, 1, 0, 0), "cd": (0, 0, 0, 0, 0, 0, 1, 0), "rad": (0, 0, 0, 0, 0, 0, 0, 1),
    "N": (1, 1, -2, 0, 0, 0, 0, 0), "J": (1, 2, -2, 0, 0, 0, 0, 0), "W": (1, 2, -3, 0, 0, 0, 0, 0),
    "Pa": (1, -1, -2, 0, 0, 0, 0, 0), "Hz": (0, 0, -1, 0, 0, 0, 0, 0), "C": (0, 0, 1, 1, 0, 0, 0, 0),
    "V": (1, 2, -3, -1, 0, 0, 0, 0), "Ohm": (1, 2, -3, -2, 0, 0, 0, 0), "F": (-1, -2, 4, 2, 0, 0, 0, 0),
    "H": (1, 2, -2, -2, 0, 0, 0, 0), "Wb": (1, 2, -2, -1, 0, 0, 0, 0), "T": (1, 0, -2, -1, 0, 0, 0, 0),
    "S": (-1, -2, 3, 2, 0, 0, 0, 0), "1": (0,) * 8,
}
_FACTOR = {"g": 1e-3}


def base_unit(unit: str):
    """``{exponent name: value}`` and factor of a unit string such as ``N.s/m`` or ``m/s2``; None if unknown."""
    if not unit:
        return None
    exps = [0] * 8
    factor = 1.0
    num, *dens = unit.split("/")
    if len(dens) > 1:
        return None
    for part, sign in [(num, 1)] + [(d, -1) for d in dens]:
        for tok in part.split("."):
            m = re.fullmatch(r"([A-Za-z]+|1)(-?\d+)?", tok.strip())
            if not m or m.group(1) not in _UNITS:
                return None
            e = int(m.group(2) or 1) * sign
            for i, b in enumerate(_UNITS[m.group(1)]):
                exps[i] += b * e
            factor *= _FACTOR.get(m.group(1), 1.0) ** e
    attrs = {n: e for n, e in zip(_BASE, exps) if e}
    return attrs, factor


def _fmt(x: float) -> str:
    return repr(float(x)) if np.isfinite(x) else "0.0"


def model_description(model, fns, vars_, state_pos, deriv_pos, *, guid, model_identifier, kind, n_ind,
                      directional, experiment, source_files, description=""):
    """The modelDescription.xml text (``kind``: "me", "cs" or "both").

    With parameters exported as inputs the Outputs and Derivatives carry no ``dependencies``
    attribute (FMI 2.0: they then depend on every known), because the generated sparsity covers the
    states and the input signals only."""
    all_deps = not any(v.kind == "param" and v.causality == "input" for v in vars_)
    L = model.layout
    names = [v.name for v in vars_]
    naming = "structured" if all(is_structured(n) for n in names) else "flat"
    units = sorted({v.unit for v in vars_ if v.unit})
    pos1 = {id(v): k + 1 for k, v in enumerate(vars_)}     # 1-based ScalarVariable index
    nx = len(fns.states)
    # column index of F = [xdot; y] rows: xdot k -> k, y i -> nx + i
    input_pos = {}
    real_inputs = [n for (n, vt, _i, _b) in L.inputs if vt == "real"]
    for k, n in enumerate(real_inputs):
        for j, v in enumerate(vars_):
            if v.kind == "input" and v.name == fmi_name(n):
                input_pos[k] = j + 1

    def deps_of(row):
        d = [state_pos[k] + 1 for k in np.flatnonzero(fns.sp_x[row])] if nx else []
        d += [input_pos[k] for k in np.flatnonzero(fns.sp_v[row])] if fns.sp_v.shape[1] else []
        return " ".join(str(x) for x in sorted(d))

    def row_of(v):
        if v.kind == "deriv":
            return v.index
        if v.kind == "out":
            return nx + v.index
        return None

    out = ['<?xml version="1.0" encoding="UTF-8"?>']
    out.append(
        f'<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(model.name)} guid="{guid}"'
        f' description={quoteattr(description)} generationTool="vlvl"'
        f' variableNamingConvention="{naming}" numberOfEventIndicators="{n_ind}">')
    common = (f'modelIdentifier="{model_identifier}" canNotUseMemoryManagementFunctions="false"'
              f' canGetAndSetFMUstate="false" canSerializeFMUstate="false"'
              f' providesDirectionalDerivative="{"true" if directional else "false"}"')
    files = "".join(f'<File name="{f}"/>' for f in source_files)
    if kind in ("me", "both"):
        out.append(f'  <ModelExchange {common} completedIntegratorStepNotNeeded="true">')
        out.append(f'    <SourceFiles>{files}</SourceFiles>')
        out.append('  </ModelExchange>')
    if kind in ("cs", "both"):
        out.append(f'  <CoSimulation {common} canHandleVariableCommunicationStepSize="true"'
                   f' canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false">')
        out.append(f'    <SourceFiles>{files}</SourceFiles>')
        out.append('  </CoSimulation>')
    if units:
        out.append('  <UnitDefinitions>')
        for u in units:
            bu = base_unit(u)
            if bu is None:
                out.append(f'    <Unit name={quoteattr(u)}/>')
                continue
            attrs, factor = bu
            txt = " ".join(f'{k}="{v}"' for k, v in attrs.items())
            if factor != 1.0:
                txt += f' factor="{factor!r}"'
            out.append(f'    <Unit name={quoteattr(u)}><BaseUnit {txt}/></Unit>')
        out.append('  </UnitDefinitions>')
    out.append('  <LogCategories>')
    for c, d in (("logEvents", "Events: time, relations that changed, when clauses that fired"),
                 ("logStatusWarning", "Warnings"), ("logStatusError", "Errors"),
                 ("logAll", "Everything, including every FMI call")):
        out.append(f'    <Category name="{c}" description="{d}"/>')
    out.append('  </LogCategories>')
    t0, t1, tol, step = experiment
    out.append(f'  <DefaultExperiment startTime="{_fmt(t0)}" stopTime="{_fmt(t1)}" tolerance="{tol:g}"'
               + (f' stepSize="{step:g}"' if step else '') + '/>')
    out.append('  <ModelVariables>')
    for k, v in enumerate(vars_):
        attrs = [f'name={quoteattr(v.name)}', f'valueReference="{v.vr}"']
        if v.description:
            attrs.append(f'description={quoteattr(v.description)}')
        attrs += [f'causality="{v.causality}"', f'variability="{v.variability}"']
        if v.initial and v.causality != "input":
            attrs.append(f'initial="{v.initial}"')
        out.append(f'    <!-- index {k + 1} -->')
        out.append(f'    <ScalarVariable {" ".join(attrs)}>')
        ta = []
        if v.vtype == "Real" and v.unit:
            ta.append(f'unit={quoteattr(v.unit)}')
        if v.start is not None and v.initial != "calculated":
            ta.append(f'start="{_fmt(v.start) if v.vtype == "Real" else (str(int(v.start)) if v.vtype == "Integer" else ("true" if v.start else "false"))}"')
        if v.derivative_of is not None:
            ta.append(f'derivative="{v.derivative_of + 1}"')
        if v.reinit:
            ta.append('reinit="true"')
        if v.vmin is not None and v.vtype == "Real":
            ta.append(f'min="{_fmt(v.vmin)}"')
        if v.vmax is not None and v.vtype == "Real":
            ta.append(f'max="{_fmt(v.vmax)}"')
        out.append(f'      <{v.vtype} {" ".join(ta)}/>')
        out.append('    </ScalarVariable>')
    out.append('  </ModelVariables>')
    out.append('  <ModelStructure>')
    outs = [v for v in vars_ if v.causality == "output"]
    if outs:
        out.append('    <Outputs>')
        for v in outs:
            r = row_of(v)
            dep = deps_of(r) if r is not None else (str(state_pos[v.index] + 1) if v.kind == "state" else "")
            out.append(f'      <Unknown index="{pos1[id(v)]}"' + (f' dependencies="{dep}"/>' if all_deps else '/>'))
        out.append('    </Outputs>')
    if nx:
        out.append('    <Derivatives>')
        for k in range(nx):
            v = vars_[deriv_pos[k]]
            out.append(f'      <Unknown index="{deriv_pos[k] + 1}"'
                       + (f' dependencies="{deps_of(k)}"/>' if all_deps else '/>'))
        out.append('    </Derivatives>')
    init = set()
    for v in vars_:
        if v.causality == "output" and v.initial in ("approx", "calculated"):
            init.add(pos1[id(v)])
    for k in range(nx):
        for j in (state_pos[k], deriv_pos[k]):
            if vars_[j].initial in ("approx", "calculated"):
                init.add(j + 1)
    if init:
        out.append('    <InitialUnknowns>')
        for i in sorted(init):
            out.append(f'      <Unknown index="{i}"/>')
        out.append('    </InitialUnknowns>')
    out.append('  </ModelStructure>')
    out.append('</fmiModelDescription>')
    return "\n".join(out) + "\n"


def new_guid() -> str:
    return "{" + str(uuid.uuid4()) + "}"
