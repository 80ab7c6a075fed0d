"""FMI 2.0 export: validity, agreement with Model.simulate, parameters, robustness of the C wrapper."""
from __future__ import annotations

import re
import shutil
import zipfile

import numpy as np
import pytest

import vlvl as vl
from vlvl.apps.fmu import export_fmu
from vlvl.apps.scenarios import build_model
from vlvl.mechanics.translational import Fixed, Force, Mass, Spring

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.fmi2 import FMU2Model, FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None and shutil.which("cc") is None,
                                reason="needs a C compiler")

RUNS = {"bouncing-mass": (3.0, ["h", "v"]), "oscillator": (5.0, ["mass.s", "mass.v"])}
TOL = 1e-8   # relative tolerance given to the FMU integrators (CS: embedded TR-BDF2, ME: fmpy's CVODE)


class Driven(vl.Component):
    """Mass on a spring driven by a force input; position as an output."""

    f = vl.RealInput(unit="N", description="Driving force")
    pos = vl.RealOutput(unit="m", description="Mass position")

    def __init__(self, **kw):
        super().__init__(**kw)
        self.fixed = Fixed()
        self.spring = Spring(c=10.0)
        self.mass = Mass(m=2.0, s=vl.Start(0.0, fixed=True), v=vl.Start(0.0, fixed=True))
        self.force = Force()
        self.connect(self.fixed.flange, self.spring.flange_a)
        self.connect(self.spring.flange_b, self.mass.flange_a)
        self.connect(self.force.flange, self.mass.flange_b)
        self.connect(self.f, self.force.f)

    def equations(self):
        self.eq(self.pos, self.mass.s)


class Implicit(vl.Component):
    """x' = -k z with z^3 + z = x: an implicit algebraic unknown left to Newton."""

    x = vl.Variable(1.0, fixed=True)
    z = vl.Variable(0.5)
    k = vl.Parameter(2.0)

    def equations(self):
        self.eq(self.der(self.x), -self.k * self.z)
        self.eq(self.z ** 3 + self.z, self.x)


@pytest.fixture(scope="module")
def models():
    return {name: vl.compile(build_model(name)) for name in RUNS}


@pytest.fixture(scope="module")
def fmus(models, tmp_path_factory):
    d = tmp_path_factory.mktemp("fmu")
    out = {}
    for name, m in models.items():
        for kind in ("me", "cs"):
            out[name, kind] = export_fmu(m, d / f"{name}_{kind}.fmu", kind=kind, stop_time=RUNS[name][0])
    return out


def _grid_rows(r):
    """Indices of the result rows that are not event rows (fmpy records both limits at events)."""
    t = r["time"]
    return np.r_[np.diff(t) > 0, True] & np.r_[True, np.diff(t) > 0]


def _max_rel(r, res, names):
    keep = _grid_rows(r)
    errs = {}
    for n in names:
        ref = np.interp(r["time"][keep], res.t, res[n])
        errs[n] = float(np.max(np.abs(r[n][keep] - ref)) / np.max(np.abs(ref)))
    return errs


@pytest.mark.parametrize("kind", ["me", "cs"])
@pytest.mark.parametrize("name", list(RUNS))
def test_fmu_is_valid(fmus, name, kind):
    path = fmus[name, kind]
    assert validate_fmu(path) == []
    with zipfile.ZipFile(path) as zf:
        files = set(zf.namelist())
    md = read_model_description(path)
    ident = (md.coSimulation or md.modelExchange).modelIdentifier
    assert f"binaries/linux64/{ident}.so" in files
    for f in ("sources/vlvl_fmu.c", "sources/vlvl_model.c", "sources/vlvl_model.h", "sources/model_data.h",
              "sources/fmi2Functions.h", "sources/fmi2FunctionTypes.h", "sources/fmi2TypesPlatform.h"):
        assert f in files


@pytest.mark.parametrize("kind", ["cs", "me"])
@pytest.mark.parametrize("name", list(RUNS))
def test_fmu_reproduces_simulate(models, fmus, name, kind):
    t_end, names = RUNS[name]
    res = models[name].simulate(t_end, 0.01, event_rows=False)
    r = simulate_fmu(fmus[name, kind], stop_time=t_end, output_interval=0.01, output=names,
                     relative_tolerance=TOL)
    errs = _max_rel(r, res, names)
    assert max(errs.values()) < 1e-4, errs


@pytest.mark.parametrize("kind,tol", [("cs", 1e-6), ("me", 1e-6)])
def test_bouncing_mass_event_times(models, fmus, kind, tol):
    res = models["bouncing-mass"].simulate(3.0, 0.01)
    ref = np.array([e[0] for e in res.events])
    log = []
    simulate_fmu(fmus["bouncing-mass", kind], stop_time=3.0, output_interval=0.01, relative_tolerance=TOL,
                 debug_logging=True, logger=lambda *a: log.append(a[-1].decode()))
    fired = np.array([float(re.search(r"t = ([-0-9.eE+]+)", m).group(1)) for m in log if "fires" in m])
    assert len(ref) >= 5 and len(fired) == len(ref)
    assert np.max(np.abs(fired - ref)) < tol


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_parameters_and_starts_through_start_values(models, fmus, kind):
    m = models["oscillator"]
    params = {"spring.c": 80.0, "mass.m": 0.5}
    res = m.simulate(5.0, 0.01, params=params, event_rows=False)
    base = m.simulate(5.0, 0.01, event_rows=False)
    r = simulate_fmu(fmus["oscillator", kind], stop_time=5.0, output_interval=0.01, output=["mass.s"],
                     relative_tolerance=TOL, start_values=params)
    assert _max_rel(r, res, ["mass.s"])["mass.s"] < 1e-4
    assert _max_rel(r, base, ["mass.s"])["mass.s"] > 0.1      # the parameter really changed the result
    mb = models["bouncing-mass"]
    res = mb.simulate(3.0, 0.01, params={"e": 0.9}, start={"h": 1.5}, event_rows=False)
    r = simulate_fmu(fmus["bouncing-mass", kind], stop_time=3.0, output_interval=0.01, output=["h", "v"],
                     relative_tolerance=TOL, start_values={"e": 0.9, "h": 1.5})
    assert max(_max_rel(r, res, ["h", "v"]).values()) < 1e-4


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_two_runs_identical(fmus, kind):
    a = simulate_fmu(fmus["bouncing-mass", kind], stop_time=3.0, output_interval=0.01, output=["h", "v"])
    b = simulate_fmu(fmus["bouncing-mass", kind], stop_time=3.0, output_interval=0.01, output=["h", "v"])
    assert np.array_equal(a["h"], b["h"]) and np.array_equal(a["v"], b["v"])


def _slave(path, tmp_path, guid=None, cls=FMU2Slave, name="inst"):
    md = read_model_description(path)
    d = extract(path, unzipdir=tmp_path / ("x_" + name))
    ident = (md.coSimulation or md.modelExchange).modelIdentifier
    return md, cls(guid=guid or md.guid, unzipDirectory=d, modelIdentifier=ident, instanceName=name)


def _callbacks(log):
    """FMI callbacks collecting the log messages (fmpy's default callbacks share one logger proxy)."""
    from fmpy import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackFunctions,
                           fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy
    cb = fmi2CallbackFunctions()
    cb.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, cat, msg: log.append((status, msg.decode())))
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(fmpy.fmi2.byref(cb))
    return cb


def test_wrong_guid_is_an_error(fmus, tmp_path):
    log = []
    cb = _callbacks(log)
    md, fmu = _slave(fmus["oscillator", "cs"], tmp_path, guid="{00000000-0000-0000-0000-000000000000}")
    with pytest.raises(Exception):
        fmu.instantiate(callbacks=cb, loggingOn=True)
    assert any("wrong GUID" in m for _s, m in log)
    fmu2 = _slave(fmus["oscillator", "cs"], tmp_path, name="other")[1]
    fmu2.instantiate(callbacks=cb)          # the right GUID works
    fmu2.freeInstance()


@pytest.fixture(scope="module")
def driven(tmp_path_factory):
    m = vl.compile(Driven())
    d = tmp_path_factory.mktemp("driven")
    return m, {k: export_fmu(m, d / f"driven_{k}.fmu", kind=k, stop_time=2.0) for k in ("cs", "me")}


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_input_model(driven, kind):
    m, paths = driven
    assert validate_fmu(paths[kind]) == []
    inp = np.array([(0.0, 1.0), (2.0, 1.0)], dtype=[("time", float), ("f", float)])
    r = simulate_fmu(paths[kind], stop_time=2.0, output_interval=0.01, input=inp, relative_tolerance=TOL)
    res = m.simulate(2.0, 0.01, inputs={"f": 1.0}, event_rows=False)
    assert _max_rel(r, res, ["pos"])["pos"] < 1e-4


def test_nan_input_is_an_error(driven, tmp_path):
    _m, paths = driven
    md, fmu = _slave(paths["cs"], tmp_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    log = []
    cb = _callbacks(log)
    fmu.instantiate(callbacks=cb)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(0.0, 0.1)
    with pytest.raises(Exception):
        fmu.setReal([vr["f"]], [float("nan")])
    assert any("not finite" in m for _s, m in log)
    fmu.freeInstance()


def test_instances_are_independent_and_reusable(driven, tmp_path):
    _m, paths = driven
    finals = []
    cb = _callbacks([])
    for cycle in range(3):     # fmpy unloads the library in freeInstance: new objects per cycle
        md, a = _slave(paths["cs"], tmp_path, name=f"a{cycle}")
        _md, b = _slave(paths["cs"], tmp_path, name=f"b{cycle}")
        vr = {v.name: v.valueReference for v in md.modelVariables}
        a.instantiate(callbacks=cb)
        b.instantiate(callbacks=cb)
        for fmu, force in ((a, 1.0), (b, -2.0)):
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            fmu.setReal([vr["f"]], [force])
        t = 0.0
        for _ in range(20):
            a.doStep(t, 0.05)
            b.doStep(t, 0.05)
            t += 0.05
        pa, pb = a.getReal([vr["pos"]])[0], b.getReal([vr["pos"]])[0]
        assert pa == pytest.approx(-0.5 * pb, rel=1e-5)   # linear model, forces 1 and -2 (adaptive steps differ)
        a.reset()          # reset and run again must give the same
        a.setupExperiment(startTime=0.0)
        a.enterInitializationMode()
        a.exitInitializationMode()
        a.setReal([vr["f"]], [1.0])
        t = 0.0
        for _ in range(20):
            a.doStep(t, 0.05)
            t += 0.05
        assert a.getReal([vr["pos"]])[0] == pa
        finals.append(pa)
        a.terminate()
        b.terminate()
        a.freeInstance()
        b.freeInstance()
    assert finals[0] == finals[1] == finals[2]


def test_directional_derivative_matches_finite_differences(driven, tmp_path):
    _m, paths = driven
    md, fmu = _slave(paths["me"], tmp_path, cls=FMU2Model)
    assert md.modelExchange.providesDirectionalDerivative
    vr = {v.name: v.valueReference for v in md.modelVariables}
    cb = _callbacks([])
    fmu.instantiate(callbacks=cb)
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.newDiscreteStates()
    fmu.enterContinuousTimeMode()
    x = np.array([0.3, -0.7])
    fmu.setContinuousStates(x.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.fmi2Real)), 2)
    fmu.setReal([vr["f"]], [0.4])
    der_vrs = [d.variable.valueReference for d in md.derivatives]
    state_vrs = [d.variable.derivative.valueReference for d in md.derivatives]
    unknowns = der_vrs + [vr["pos"]]
    for known in state_vrs + [vr["f"]]:
        dd = fmu.getDirectionalDerivative(unknowns, [known], [1.0])
        base = np.array(fmu.getReal(unknowns))
        h = 1e-6
        if known in state_vrs:
            k = state_vrs.index(known)
            xp = x.copy()
            xp[k] += h
            fmu.setContinuousStates(xp.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.fmi2Real)), 2)
            pert = np.array(fmu.getReal(unknowns))
            fmu.setContinuousStates(x.ctypes.data_as(fmpy.fmi2.POINTER(fmpy.fmi2.fmi2Real)), 2)
        else:
            fmu.setReal([known], [0.4 + h])
            pert = np.array(fmu.getReal(unknowns))
            fmu.setReal([known], [0.4])
        assert np.allclose(dd, (pert - base) / h, atol=1e-5)
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_implicit_algebraic_unknowns(tmp_path, kind):
    m = vl.compile(Implicit())
    assert m.partition_info(m.default_dummies)["zrem"]
    path = export_fmu(m, tmp_path / f"implicit_{kind}.fmu", kind=kind, stop_time=2.0)
    assert validate_fmu(path) == []
    res = m.simulate(2.0, 0.01, event_rows=False)
    r = simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["x", "z"], relative_tolerance=TOL)
    assert max(_max_rel(r, res, ["x", "z"]).values()) < 1e-4
    r2 = simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["x", "z"], relative_tolerance=TOL,
                      start_values={"k": 1.0, "x": 2.0})
    res2 = m.simulate(2.0, 0.01, params={"k": 1.0}, start={"x": 2.0}, event_rows=False)
    assert max(_max_rel(r2, res2, ["x", "z"]).values()) < 1e-4


class PivotSwap(vl.Component):
    """a z1 + z2 = 1, z1 - a z2 = 0 with a = 2 before t = 1 and 1e-9 after: an algebraic loop whose
    pivot entry (an ``a``) nearly vanishes at the time event, so the pivot order the FMU keeps for
    its sparse LU is no longer usable and has to be chosen again. z1 = a / (1 + a^2),
    z2 = 1 / (1 + a^2), and x' = z1 gives x = 0.4 t before the event and 0.4 + 1e-9 (t - 1) after."""

    x = vl.Variable(0.0, fixed=True)
    z1 = vl.Variable(0.5)
    z2 = vl.Variable(0.5)

    def equations(self):
        import casadi as ca
        a = ca.if_else(self.time >= 1.0, 1e-9, 2.0)
        self.eq(a * self.z1 + self.z2, 1.0)
        self.eq(self.z1 - a * self.z2, 0.0)
        self.eq(self.der(self.x), self.z1)


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_sparse_lu_chooses_a_new_pivot_order(tmp_path, kind):
    m = vl.compile(PivotSwap())
    assert len(m.partition_info(m.default_dummies)["zrem"]) == 2
    path = export_fmu(m, tmp_path / f"pivot_{kind}.fmu", kind=kind, stop_time=2.0)
    log = []
    r = simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["x", "z1", "z2"], relative_tolerance=TOL,
                     debug_logging=kind == "cs", logger=lambda *a: log.append(a[-1].decode()))
    keep = np.abs(r["time"] - 1.0) > 1e-6      # at t = 1 itself CS reports the left limit, ME both
    t, x, z1, z2 = r["time"][keep], r["x"][keep], r["z1"][keep], r["z2"][keep]
    a = np.where(t >= 1.0, 1e-9, 2.0)
    assert np.max(np.abs(z1 - a / (1 + a * a))) < 1e-10
    assert np.max(np.abs(z2 - 1 / (1 + a * a))) < 1e-10
    assert np.max(np.abs(x - np.where(t >= 1.0, 0.4 + 1e-9 * (t - 1.0), 0.4 * t))) < 1e-7
    if kind == "cs":      # the kept order failed at the event and a new one was chosen
        stats = [ln for ln in log if "pivot order" in ln]
        assert stats and int(re.search(r"\((\d+) with a new pivot order\)", stats[-1]).group(1)) >= 2


def test_unsupported_requests_are_errors(models, tmp_path):
    with pytest.raises(vl.VlvlError, match="FMI version"):
        export_fmu(models["oscillator"], tmp_path / "x.fmu", fmi_version="3.0")
    with pytest.raises(vl.VlvlError, match="kind"):
        export_fmu(models["oscillator"], tmp_path / "x.fmu", kind="xx")


class Timed(vl.Component):
    """A relation on time alone (a time event) and a counter with reinit (state events)."""

    t1 = vl.Parameter(0.37, unit="s")
    x = vl.Variable(0.0, fixed=True)
    n = vl.Integer(0)

    def equations(self):
        import casadi as ca
        self.eq(self.der(self.x), ca.if_else(self.time >= self.t1, 2.0, 1.0))
        self.when(self.x > 1.0, self.assign(self.n, self.pre(self.n) + 1), self.reinit(self.x, 0.0))


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_time_events_and_discrete_variables(tmp_path, kind):
    m = vl.compile(Timed())
    assert m.relation_time_only.any()
    path = export_fmu(m, tmp_path / f"timed_{kind}.fmu", kind=kind, stop_time=3.0)
    assert validate_fmu(path) == []
    res = m.simulate(3.0, 0.01, event_rows=False)
    log = []
    r = simulate_fmu(path, stop_time=3.0, output_interval=0.01, output=["x", "n"], relative_tolerance=TOL,
                     debug_logging=True, logger=lambda *a: log.append(a[-1].decode()))
    keep = _grid_rows(r)
    assert np.max(np.abs(r["x"][keep] - np.interp(r["time"][keep], res.t, res["x"]))) < 1e-6
    assert np.array_equal(r["n"][keep], np.interp(r["time"][keep], res.t, res["n"]))
    assert r["n"][-1] == 5
    if kind == "me":     # the time event is announced with nextEventTime and hit exactly
        assert any(re.search(r"event at t = 0\.37($|[^0-9])", m_) for m_ in log)


_DRIVER = r"""
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "fmi2Functions.h"
static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c, fmi2String m, ...) {
    (void)e; (void)n; (void)s; (void)c; (void)m;
}
#define SYM(T, name) T *name = (T *)dlsym(h, #name)
int main(int argc, char **argv) {
    void *h = dlopen(argv[1], RTLD_NOW);
    const char *guid = argv[2];
    int cycles = atoi(argv[3]), me = atoi(argv[4]), k, j, bad = 0;
    fmi2ValueReference xs = (fmi2ValueReference)atoi(argv[5]), xd = (fmi2ValueReference)atoi(argv[6]);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    SYM(fmi2InstantiateTYPE, fmi2Instantiate); SYM(fmi2FreeInstanceTYPE, fmi2FreeInstance);
    SYM(fmi2SetupExperimentTYPE, fmi2SetupExperiment); SYM(fmi2ResetTYPE, fmi2Reset);
    SYM(fmi2EnterInitializationModeTYPE, fmi2EnterInitializationMode);
    SYM(fmi2ExitInitializationModeTYPE, fmi2ExitInitializationMode);
    SYM(fmi2DoStepTYPE, fmi2DoStep); SYM(fmi2GetRealTYPE, fmi2GetReal); SYM(fmi2SetRealTYPE, fmi2SetReal);
    SYM(fmi2GetDirectionalDerivativeTYPE, fmi2GetDirectionalDerivative);
    fmi2Type type = me ? fmi2ModelExchange : fmi2CoSimulation;
    if (fmi2Instantiate("x", type, "{bad}", NULL, &cb, 0, 1)) bad++;
    if (fmi2Instantiate("x", type, guid, "http://host/x", &cb, 0, 1)) bad++;
    for (k = 0; k < cycles; k++) {
        fmi2Component a = fmi2Instantiate("a", type, guid, "file:///tmp", &cb, 0, k == 0);
        fmi2Component b = fmi2Instantiate("b", type, guid, NULL, &cb, 0, 0);
        double v, one = 1.0, nan = NAN;
        if (!a || !b) return 3;
        fmi2SetupExperiment(a, 0, 0, 0.0, 1, 1.0); fmi2EnterInitializationMode(a); fmi2ExitInitializationMode(a);
        if (!me) for (j = 0; j < 10; j++) fmi2DoStep(a, 0.1 * j, 0.1, 1);
        fmi2GetReal(a, &xs, 1, &v);
        fmi2GetDirectionalDerivative(a, &xd, 1, &xs, 1, &one, &v);
        if (fmi2SetReal(a, &xs, 1, &nan) != fmi2Error) bad++;
        fmi2Reset(b); fmi2SetupExperiment(b, 0, 0, 0.0, 1, 1.0);
        fmi2EnterInitializationMode(b); fmi2ExitInitializationMode(b);
        if (!me) fmi2DoStep(b, 0.0, 0.5, 1);
        fmi2FreeInstance(a); fmi2FreeInstance(b);
    }
    dlclose(h);
    return bad;
}
"""


@pytest.mark.skipif(shutil.which("valgrind") is None or shutil.which("gcc") is None, reason="needs valgrind and gcc")
@pytest.mark.parametrize("kind", ["cs", "me"])
def test_no_leaks_under_valgrind(fmus, tmp_path, kind):
    """1000 instantiate/initialize/step/free cycles of two instances, wrong GUID and resource location."""
    import subprocess
    from vlvl.apps.fmu.build import C_DIR
    path = fmus["bouncing-mass", kind]
    md = read_model_description(path)
    d = extract(path, unzipdir=tmp_path / "fmu")
    ident = (md.coSimulation or md.modelExchange).modelIdentifier
    (tmp_path / "driver.c").write_text(_DRIVER)
    subprocess.run(["gcc", "-O1", f"-I{C_DIR}", str(tmp_path / "driver.c"), "-o", str(tmp_path / "driver"), "-ldl",
                    "-lm"], check=True)
    der = md.derivatives[0].variable
    proc = subprocess.run(["valgrind", "--leak-check=full", "--error-exitcode=9", str(tmp_path / "driver"),
                           f"{d}/binaries/linux64/{ident}.so", md.guid, "1000", "1" if kind == "me" else "0",
                           str(der.derivative.valueReference), str(der.valueReference)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "All heap blocks were freed" in proc.stderr


@pytest.mark.parametrize("method", ["radau5", "trbdf2"])
def test_cs_integrators(models, tmp_path, method):
    """Both embedded integrators reproduce simulate (bouncing mass: events; oscillator: smooth)."""
    for name in RUNS:
        t_end, names = RUNS[name]
        path = export_fmu(models[name], tmp_path / f"{name}_{method}.fmu", kind="cs", cs_method=method,
                          stop_time=t_end)
        res = models[name].simulate(t_end, 0.01, event_rows=False)
        r = simulate_fmu(path, stop_time=t_end, output_interval=0.01, output=names, relative_tolerance=TOL)
        assert max(_max_rel(r, res, names).values()) < 1e-4


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_index_reduced_chain(tmp_path, kind):
    """A chain of nonlinear spring-dampers (index reduction, dummy derivatives, 16 coupled states)."""
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "examples"))
    import chain
    m = vl.compile(chain.build(8))
    assert m.reduced.index_reduced
    path = export_fmu(m, tmp_path / f"chain_{kind}.fmu", kind=kind, stop_time=1.0)
    assert validate_fmu(path) == []
    res = m.simulate(1.0, 0.002, event_rows=False)
    names = ["mass[8].s", "mass[1].s", "mass[4].v"]
    r = simulate_fmu(path, stop_time=1.0, output_interval=0.002, output=names, relative_tolerance=TOL)
    assert max(_max_rel(r, res, names).values()) < 1e-4


def test_tunable_parameter_between_steps(models, fmus, tmp_path):
    """CS: spring.c changed at t = 1 s continues like a second simulate from the state at 1 s."""
    m = models["oscillator"]
    md, fmu = _slave(fmus["oscillator", "cs"], tmp_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert next(v for v in md.modelVariables if v.name == "spring.c").variability == "tunable"
    cb = _callbacks([])
    fmu.instantiate(callbacks=cb)
    fmu.setupExperiment(tolerance=TOL, startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    t, dt = 0.0, 0.01
    for _ in range(100):
        fmu.doStep(t, dt)
        t += dt
    s1, v1 = fmu.getReal([vr["mass.s"], vr["mass.v"]])
    fmu.setReal([vr["spring.c"]], [80.0])
    out = []
    for _ in range(100):
        fmu.doStep(t, dt)
        t += dt
        out.append(fmu.getReal([vr["mass.s"]])[0])
    fmu.terminate()
    fmu.freeInstance()
    first = m.simulate(1.0, dt, event_rows=False)
    assert s1 == pytest.approx(first.final("mass.s"), abs=1e-6 * 0.1)
    second = m.simulate(2.0, dt, t_start=1.0, params={"spring.c": 80.0},
                        start={"mass.s": s1, "mass.v": v1}, event_rows=False)
    ref = np.interp(1.0 + dt * np.arange(1, 101), second.t, second["mass.s"])
    assert np.max(np.abs(np.array(out) - ref)) < 1e-5 * 0.1


class DelayedDeploy(vl.Component):
    """A Boolean input fires a when clause; the output rises delay seconds later (a time event)."""

    delay = vl.Parameter(0.1, unit="s")
    u = vl.BooleanInput()
    y = vl.BooleanOutput()
    t_on = vl.Variable(1e30, discrete=True, unit="s")
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.when(self.u, self.assign(self.t_on, self.time))
        self.eq(self.y, self.time >= self.t_on + self.delay)
        self.eq(self.der(self.x), 1.0)


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_boolean_input_fires_when_clause(tmp_path, kind):
    m = vl.compile(DelayedDeploy())
    path = export_fmu(m, tmp_path / f"deploy_{kind}.fmu", kind=kind)
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert next(v for v in md.modelVariables if v.name == "u").type == "Boolean"
    inp = np.array([(0.0, False), (0.237, False), (0.237, True), (1.0, True)],
                   dtype=[("time", float), ("u", np.bool_)])
    r = simulate_fmu(path, stop_time=1.0, output_interval=0.01, input=inp, output=["y", "t_on"])
    assert r["t_on"][-1] == pytest.approx(0.237, abs=1e-9)
    t_rise = r["time"][np.flatnonzero(r["y"] > 0.5)[0]]
    # ME: the time event at 0.337 is hit exactly; CS: seen at the next communication point
    assert t_rise == pytest.approx(0.337 if kind == "me" else 0.34, abs=1e-9)


def test_differentiated_input_is_refused(tmp_path):
    """A Position source differentiates its input; FMI inputs have no derivatives: refuse, say why."""
    from vlvl.mechanics.translational import Position

    class Forced(vl.Component):
        s_ref = vl.RealInput(unit="m")

        def __init__(self, **kw):
            super().__init__(**kw)
            self.pos = Position()
            self.mass = Mass(m=1.0)
            self.connect(self.pos.flange, self.mass.flange_a)
            self.connect(self.s_ref, self.pos.s_ref)

    with pytest.raises(vl.VlvlError, match="differentiates the input"):
        export_fmu(vl.compile(Forced()), tmp_path / "forced.fmu")


def test_model_description_content(fmus):
    """Units with SI base units, descriptions, causality/variability/initial, states and derivatives."""
    md = read_model_description(fmus["oscillator", "cs"])
    units = {u.name: u for u in md.unitDefinitions}
    assert units["N"].baseUnit.kg == 1 and units["N"].baseUnit.m == 1 and units["N"].baseUnit.s == -2
    v = {x.name: x for x in md.modelVariables}
    assert v["spring.c"].causality == "parameter" and v["spring.c"].unit == "N/m"
    assert v["spring.c"].description == "Spring constant" and float(v["spring.c"].start) == 40.0
    assert v["mass.s"].initial == "exact" and float(v["mass.s"].start) == 0.1
    assert [d.variable.name for d in md.derivatives] == ["der(mass.s)", "der(mass.v)"]
    assert md.defaultExperiment.stopTime == "5.0"
    deps = {d.variable.name: [x.name for x in d.dependencies] for d in md.derivatives}
    assert deps["der(mass.s)"] == ["mass.v"] and set(deps["der(mass.v)"]) == {"mass.s", "mass.v"}


class Lag(vl.Component):
    """Two first-order lags: steady-state and y = y_start initial equations depend on parameters."""

    def __init__(self, **kw):
        super().__init__(**kw)
        from vlvl.blocks.continuous import FirstOrder
        from vlvl.blocks.sources import Constant
        self.src = Constant(k=2.0)
        self.f1 = FirstOrder(k=1.5, T=0.3, initType="SteadyState")
        self.f2 = FirstOrder(k=1.0, T=0.5, initType="InitialOutput", y_start=0.7)
        self.connect(self.src.y, self.f1.u)
        self.connect(self.f1.y, self.f2.u)


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_initial_equations_resolved_with_new_parameters(tmp_path, kind):
    m = vl.compile(Lag())
    assert len(m.flat.initial_equations) == 2
    path = export_fmu(m, tmp_path / f"lag_{kind}.fmu", kind=kind, stop_time=2.0)
    for params in ({}, {"src.k": 3.0, "f1.k": 2.0, "f2.y_start": -0.4}):
        res = m.simulate(2.0, 0.01, params=params, event_rows=False)
        r = simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["f1.y", "f2.y"],
                         relative_tolerance=TOL, start_values=params)
        assert r["f1.y"][0] == pytest.approx(res["f1.y"][0], abs=1e-12)     # steady state k_src * k
        assert r["f2.y"][0] == pytest.approx(res["f2.y"][0], abs=1e-12)     # y_start
        assert max(_max_rel(r, res, ["f1.y", "f2.y"]).values()) < 1e-4


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_zeno_is_an_error(models, fmus, kind):
    """Impacts accumulate at t = 4.064 s: like simulate (ZenoError), the FMU stops with an error."""
    with pytest.raises(vl.VlvlError, match="Zeno"):
        models["bouncing-mass"].simulate(6.0, 0.01)
    log = []
    with pytest.raises(Exception):
        simulate_fmu(fmus["bouncing-mass", kind], stop_time=6.0, output_interval=0.01, relative_tolerance=TOL,
                     debug_logging=True, logger=lambda *a: log.append(a[-1].decode()))
    assert any("Zeno" in m for m in log)


@pytest.mark.skipif(shutil.which("x86_64-w64-mingw32-gcc") is None or shutil.which("x86_64-w64-mingw32-objdump") is None,
                    reason="needs the mingw-w64 cross compiler")
def test_win64_binary_is_cross_compiled(fmus, tmp_path):
    import subprocess
    path = fmus["oscillator", "cs"]
    md = read_model_description(path)
    d = extract(path, unzipdir=tmp_path / "x")
    dll = tmp_path / "x" / "binaries" / "win64" / f"{md.coSimulation.modelIdentifier}.dll"
    assert dll.is_file()
    dump = subprocess.run(["x86_64-w64-mingw32-objdump", "-p", str(dll)], capture_output=True, text=True).stdout
    for fn in ("fmi2Instantiate", "fmi2DoStep", "fmi2GetDerivatives", "fmi2NewDiscreteStates"):
        assert fn in dump
    assert "vlvl_deriv" not in dump                       # model functions stay internal
    imports = set(re.findall(r"DLL Name: (\S+)", dump))
    assert imports <= {"KERNEL32.dll", "msvcrt.dll"}
    del d


class Parabola(vl.Component):
    """x(t) = x0 + v0 t - t^2 is positive only on (0.45, 0.65): two crossings in one communication step."""

    x = vl.Variable(-0.2925, fixed=True)
    v = vl.Variable(1.1, fixed=True)
    n_up = vl.Integer(0)
    n_down = vl.Integer(0)
    t_up = vl.Variable(-1.0, discrete=True)
    t_down = vl.Variable(-1.0, discrete=True)

    def equations(self):
        self.eq(self.der(self.x), self.v)
        self.eq(self.der(self.v), -2.0)
        self.when(self.x > 0, self.assign(self.n_up, self.pre(self.n_up) + 1), self.assign(self.t_up, self.time))
        self.when(self.x < 0, self.assign(self.n_down, self.pre(self.n_down) + 1),
                  self.assign(self.t_down, self.time))


@pytest.mark.parametrize("method", ["radau5", "trbdf2"])
def test_two_crossings_in_one_communication_step(tmp_path, method):
    m = vl.compile(Parabola())
    path = export_fmu(m, tmp_path / f"parabola_{method}.fmu", kind="cs", cs_method=method, cross_platforms=())
    r = simulate_fmu(path, stop_time=1.2, output_interval=0.4, output=["n_up", "n_down", "t_up", "t_down"],
                     relative_tolerance=TOL)
    assert r["n_up"][-1] == 1 and r["n_down"][-1] == 1
    assert r["t_up"][-1] == pytest.approx(0.45, abs=1e-9)
    assert r["t_down"][-1] == pytest.approx(0.65, abs=1e-9)


def test_both_interfaces_in_one_fmu(models, tmp_path):
    path = export_fmu(models["oscillator"], tmp_path / "osc_both.fmu", kind="both", stop_time=5.0,
                      cross_platforms=())
    assert validate_fmu(path) == []
    md = read_model_description(path)
    assert md.modelExchange is not None and md.coSimulation is not None
    res = models["oscillator"].simulate(5.0, 0.01, event_rows=False)
    for fmi_type in ("ModelExchange", "CoSimulation"):
        r = simulate_fmu(path, fmi_type=fmi_type, stop_time=5.0, output_interval=0.01, output=["mass.s"],
                         relative_tolerance=TOL)
        assert _max_rel(r, res, ["mass.s"])["mass.s"] < 1e-4


class SoftBall(vl.Component):
    """A ball on a stiff spring-damper ground: the relation h < 0 switches the equations (mode change)."""

    k = vl.Parameter(1e4)
    d = vl.Parameter(10.0)
    h = vl.Variable(1.0, fixed=True)
    v = vl.Variable(0.0, fixed=True)
    f = vl.Variable()

    def equations(self):
        import casadi as ca
        self.eq(self.der(self.h), self.v)
        self.eq(self.f, ca.if_else(self.h < 0, -self.k * self.h - self.d * self.v, 0.0))
        self.eq(self.der(self.v), -9.81 + self.f)


@pytest.mark.parametrize("kind", ["cs", "me"])
def test_relation_in_equations(tmp_path, kind):
    m = vl.compile(SoftBall())
    assert m.relation_in_equations.all()
    path = export_fmu(m, tmp_path / f"soft_{kind}.fmu", kind=kind, stop_time=3.0, cross_platforms=())
    res = m.simulate(3.0, 0.01, event_rows=False)
    r = simulate_fmu(path, stop_time=3.0, output_interval=0.01, output=["h", "v"], relative_tolerance=TOL)
    assert max(_max_rel(r, res, ["h", "v"]).values()) < 1e-4


def test_export_of_a_codegen_model(tmp_path, monkeypatch):
    """A model compiled with codegen (its reconstruction of the explicitly solved unknowns then a
    compiled library) exports the same FMU physics: the export builds on the symbolic functions."""
    monkeypatch.setenv("VLVL_CACHE_DIR", str(tmp_path / "cg"))
    m = vl.compile(Driven(), codegen="wait")
    res = m.simulate(2.0, 0.01, inputs={"f": 1.0}, event_rows=False)    # builds the libraries
    info = m.partition_info(m.default_dummies)
    assert info["elim"] and info["reconstruct_eval"].class_name() == "External"
    path = export_fmu(m, tmp_path / "driven_cg.fmu", kind="cs", stop_time=2.0, cross_platforms=())
    assert validate_fmu(path) == []
    r = simulate_fmu(path, stop_time=2.0, output_interval=0.01, output=["pos", "spring.f"],
                     relative_tolerance=TOL, input=np.array([(0.0, 1.0), (2.0, 1.0)],
                                                            dtype=[("time", float), ("f", float)]))
    assert max(_max_rel(r, res, ["pos", "spring.f"]).values()) < 1e-4
