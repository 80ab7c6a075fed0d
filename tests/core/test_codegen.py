"""Tests for vlvl.core.codegen: compiled externals with derivatives, disk cache, fallback."""
import os
import warnings

import casadi as ca
import numpy as np
import pytest

from vlvl.core import codegen

needs_cc = pytest.mark.skipif(not codegen.compiler_available(), reason="no C compiler available")

N_OUT = 40
OPTS = {"abstol": 1e-10, "reltol": 1e-10, "max_num_steps": 20000, "calc_ic": True,
        "disable_internal_warnings": True, "show_eval_warnings": False}


def oscillator_dae(name="dae"):
    """Damped oscillator with an algebraic force, in vlvl's time-scaled DAE scheme.

    x = [pos, vel], z = [f], p = [k, d, a], u = [dt, c]; real time is c + dt*t.
    """
    t, x, z, p, u = ca.SX.sym("t"), ca.SX.sym("x", 2), ca.SX.sym("z"), ca.SX.sym("p", 3), ca.SX.sym("u", 2)
    k, d, a = p[0], p[1], p[2]
    dt, c = u[0], u[1]
    treal = c + dt * t
    ode = dt * ca.vertcat(x[1], -k * x[0] - d * x[1] + z)
    alg = z - a * ca.sin(x[0]) * ca.cos(treal) - 0.1 * z ** 3
    return ca.Function(name, [t, x, z, p, u], [ode, alg, ca.SX(0, 1), ca.SX(0, 1)],
                       ["t", "x", "z", "p", "u"], ["ode", "alg", "quad", "zero"])


def integrate(dae):
    grid = [float(j + 1) for j in range(N_OUT)]
    integ = ca.integrator("idas_test", "idas", dae, 0.0, grid, OPTS)
    U = np.vstack([np.full(N_OUT, 0.1), np.arange(N_OUT) * 0.0])  # dt = 0.1, c = 0
    out = integ(x0=[1.0, 0.0], z0=0.0, p=[4.0, 0.3, 0.5], u=U)
    return integ, np.asarray(out["xf"]), np.asarray(out["zf"])


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.delenv("VLVL_CC", raising=False)
    monkeypatch.setenv("VLVL_CACHE_DIR", str(tmp_path / "cg"))
    codegen.reset_stats()
    return tmp_path / "cg"


@needs_cc
def test_compiled_matches_sx_integration(cache):
    f = oscillator_dae()
    ext = codegen.compiled(f)
    assert ext.class_name() == "External"
    assert ext.name_in() == f.name_in() and ext.name_out() == f.name_out()
    _, xs, zs = integrate(f)
    integ, xe, ze = integrate(ext)
    np.testing.assert_allclose(xe, xs, rtol=0, atol=1e-10)
    np.testing.assert_allclose(ze, zs, rtol=0, atol=1e-10)
    # derivatives come from the library, not finite differences or wrappers
    for d in (ext.jacobian(), ext.forward(1), ext.reverse(1)):
        assert d.class_name() == "External"
    assert integ.get_function("jacF").class_name() == "External"
    assert integ.get_function("daeF").class_name() == "External"
    assert integ.stats()["n_call_jacF"] > 0


@needs_cc
def test_derivative_values(cache):
    f = oscillator_dae()
    ext = codegen.compiled(f)
    args = [ca.DM([0.3]), ca.DM([0.7, -0.2]), ca.DM([0.1]), ca.DM([4.0, 0.3, 0.5]), ca.DM([0.1, 2.0])]
    for fs, fe in ((f.jacobian(), ext.jacobian()), (f.forward(1), ext.forward(1)), (f.reverse(1), ext.reverse(1))):
        n = fs.n_in()
        full = args + [ca.DM(fs.sparsity_in(i), np.linspace(0.2, 1.0, fs.nnz_in(i))) for i in range(len(args), n)]
        for a, b in zip(fs.call(full), fe.call(full)):
            np.testing.assert_allclose(np.array(a), np.array(b), rtol=1e-12, atol=1e-14)


@needs_cc
def test_plain_function_without_dae_scheme(cache):
    x = ca.SX.sym("x", 3)
    f = ca.Function("g", [x], [ca.sin(x) * x[0], ca.dot(x, x)], ["x"], ["y", "n"])
    ext = codegen.compiled(f)
    assert ext.class_name() == "External"
    xm = ca.MX.sym("x", 3)
    J = ca.Function("J", [xm], [ca.jacobian(ext(xm)[0], xm)])
    Jref = ca.Function("Jr", [xm], [ca.jacobian(f(xm)[0], xm)])
    np.testing.assert_allclose(np.array(J([0.1, 0.2, 0.3])), np.array(Jref([0.1, 0.2, 0.3])), atol=1e-14)


@needs_cc
def test_second_call_hits_cache(cache):
    ext1 = codegen.compiled(oscillator_dae())
    assert codegen.stats()["compiles"] == 1
    libs = sorted(cache.glob("dae-*.so"))
    assert len(libs) == 1
    mtime = os.stat(libs[0]).st_mtime_ns
    ext2 = codegen.compiled(oscillator_dae())  # identical function, built anew
    st = codegen.stats()
    assert st["compiles"] == 1 and st["cache_hits"] == 1
    assert os.stat(libs[0]).st_mtime_ns == mtime
    assert sorted(cache.glob("dae-*.so")) == libs
    assert not [p for p in cache.iterdir() if p.name.startswith(".build-")]
    np.testing.assert_array_equal(integrate(ext1)[1], integrate(ext2)[1])


@needs_cc
def test_explicit_cache_dir_and_distinct_functions(cache, tmp_path):
    other = tmp_path / "explicit"
    e1 = codegen.compiled(oscillator_dae(), cache_dir=other)
    x = ca.SX.sym("x")
    f2 = ca.Function("dae", [x], [2 * x])  # same name, different content -> different library
    e2 = codegen.compiled(f2, cache_dir=other)
    assert codegen.stats()["compiles"] == 2
    assert len(list(other.glob("dae-*.so"))) == 2
    assert not cache.exists()
    # both libraries export a symbol "dae": each external must use its own
    assert float(e2(3.0)) == 6.0
    np.testing.assert_allclose(integrate(e1)[1], integrate(oscillator_dae())[1], atol=1e-10)


def test_fallback_without_compiler(cache, monkeypatch):
    monkeypatch.setenv("VLVL_CC", "/nonexistent/cc")
    assert not codegen.compiler_available()
    f = oscillator_dae()
    with pytest.warns(codegen.CodegenWarning, match="not found"):
        out = codegen.compiled(f)
    assert out is f
    assert codegen.stats()["fallbacks"] == 1 and codegen.stats()["compiles"] == 0
    assert not cache.exists()


@needs_cc
def test_fallback_when_compilation_fails(cache, monkeypatch):
    monkeypatch.setenv("VLVL_CFLAGS", "--definitely-not-a-flag")
    f = oscillator_dae()
    with pytest.warns(codegen.CodegenWarning, match="compilation failed"):
        out = codegen.compiled(f)
    assert out is f
    assert not list(cache.glob("*.so"))
    assert not [p for p in cache.iterdir() if p.name.startswith(".build-")]


@needs_cc
def test_external_is_returned_unchanged(cache):
    ext = codegen.compiled(oscillator_dae())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert codegen.compiled(ext) is ext


@needs_cc
def test_mismatching_integrator_factories_are_dropped(cache, monkeypatch):
    # emulate a CasADi whose IDAS requests other signatures under the name "jacF"
    bad = (("daeF", codegen._DAE_IN, ["ode", "alg"]), ("jacF", codegen._DAE_IN, ["jac:ode:x"]))
    monkeypatch.setattr(codegen, "_IDAS_FACTORIES", bad)
    f = oscillator_dae()
    ext = codegen.compiled(f)
    assert ext.class_name() == "External"
    assert codegen.stats()["compiles"] == 2  # rebuilt without the factory functions
    integ, xe, _ = integrate(ext)
    np.testing.assert_allclose(xe, integrate(f)[1], rtol=0, atol=1e-10)
    assert integ.get_function("jacF").class_name() != "External"


@needs_cc
def test_concurrent_processes_share_one_library(cache):
    import subprocess
    import sys
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    script = ("import sys; sys.path.insert(0, %r)\n"
              "from tests.core.test_codegen import oscillator_dae\n"
              "from vlvl.core import codegen\n"
              "import warnings; warnings.simplefilter('error')\n"
              "e = codegen.compiled(oscillator_dae())\n"
              "assert e.class_name() == 'External'\n" % root)
    env = dict(os.environ, VLVL_CACHE_DIR=str(cache))
    procs = [subprocess.Popen([sys.executable, "-c", script], env=env, stderr=subprocess.PIPE, text=True)
             for _ in range(3)]
    for p in procs:
        _, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
    assert len(list(cache.glob("dae-*.so"))) == 1
    assert not [p for p in cache.iterdir() if p.name.startswith(".build-")]


def _counting_compiler(tmp_path):
    """A VLVL_CC that logs each invocation and takes a second longer than gcc (so that concurrent
    builders overlap), and the log it writes."""
    import shutil
    log = tmp_path / "cc.log"
    cc = tmp_path / "cc_counting"
    cc.write_text(f"#!/bin/sh\necho x >> {log}\nsleep 1\nexec {shutil.which('gcc') or shutil.which('cc')} \"$@\"\n")
    cc.chmod(0o755)
    return str(cc), log


@needs_cc
@pytest.mark.parametrize("how", ["compiled", "background"])
def test_concurrent_builders_of_one_library_compile_it_once(cache, tmp_path, how):
    """Three processes build the same library at the same time (synchronously, or each with its
    detached background builder): the first compiles it, the others wait for its lock and load
    it, so the compiler runs as often as for one process alone."""
    import subprocess
    import sys
    if sys.platform == "win32":
        pytest.skip("no flock on Windows: concurrent builders each compile")
    cc, log = _counting_compiler(tmp_path)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    build = ("codegen.compiled(oscillator_dae())" if how == "compiled" else
             "codegen.compile_in_background(oscillator_dae(), evaluation_only=True).wait()")
    script = ("import sys; sys.path.insert(0, %r)\n"
              "from tests.core.test_codegen import oscillator_dae\n"
              "from vlvl.core import codegen\n"
              "e = %s\n"
              "assert e.class_name() == 'External'\n" % (root, build))

    def run(n, directory):
        env = dict(os.environ, VLVL_CACHE_DIR=str(directory), VLVL_CC=cc)
        procs = [subprocess.Popen([sys.executable, "-c", script], env=env, stderr=subprocess.PIPE, text=True)
                 for _ in range(n)]
        for p in procs:
            _, err = p.communicate(timeout=300)
            assert p.returncode == 0, err
        runs = len(log.read_text().split()) if log.exists() else 0
        log.unlink(missing_ok=True)
        return runs

    alone = run(1, tmp_path / "alone")
    assert alone >= 1
    assert run(3, cache) == alone
    assert not [p for p in cache.iterdir() if p.name.startswith(".build-")]


@needs_cc
def test_evaluation_only_library_has_the_function_alone(cache):
    x = ca.SX.sym("x", 3)
    f = ca.Function("rec", [x], [ca.vertcat(ca.sin(x[0]) * x[1], x[2] ** 2)])
    src = codegen.generate_source(f, evaluation_only=True)
    assert "jac_rec" not in src and "fwd1_rec" not in src and "adj1_rec" not in src
    ext = codegen.compiled(f, evaluation_only=True)
    assert ext.class_name() == "External"
    v = [0.3, -1.2, 2.5]
    assert np.allclose(np.asarray(ext(v)).ravel(), np.asarray(f(v)).ravel(), rtol=0, atol=1e-15)


@needs_cc
@pytest.mark.parametrize("mode", ["wait", True])
def test_model_codegen_compiles_dae_and_reconstruction(cache, mode):
    """codegen="wait" and background codegen: the DAE and the reconstruction of the explicitly
    solved unknowns run as compiled libraries and reproduce the VM run (mass-spring-damper,
    closed form within 1e-6)."""
    import vlvl as vl
    from tests.core.models import MassSpringDamper, msd_solution

    plain = vl.compile(MassSpringDamper())
    cg = vl.compile(MassSpringDamper(), codegen=mode)
    ref = plain.simulate(t_end=2.0, dt_out=0.01)
    cg.simulate(t_end=0.1, dt_out=0.01)          # background mode: the VM runs while gcc builds
    if mode is True:       # one compiler at a time: the reconstruction waits for the DAE library
        assert list(cg._deferred_builds) and all(k[0] == "dae" for k in cg._pending_builds)
    assert cg.refresh_codegen(wait=True) == 0
    infos = [v for k, v in cg._integrators.items() if isinstance(k, tuple) and k[0] == "partition"]
    assert infos and all(i["reconstruct_eval"].class_name() == "External" for i in infos if i["elim"])
    assert all(i["reconstruct"].class_name() != "External" for i in infos)     # symbolic, for the FMU
    assert any(i["elim"] for i in infos)
    res = cg.simulate(t_end=2.0, dt_out=0.01)
    for name in ("mass.s", "spring.f", "damper.f", "mass.a"):
        assert np.allclose(res[name], ref[name], rtol=1e-9, atol=1e-12), name
    assert np.max(np.abs(res["mass.s"] - msd_solution(res.t))) < 1e-6


def test_default_mode_follows_the_compiler_and_the_environment(cache, monkeypatch):
    import vlvl as vl
    from tests.core.models import MassSpringDamper
    from vlvl.core.errors import ArgumentError

    monkeypatch.delenv("VLVL_CODEGEN", raising=False)
    assert codegen.default_mode() is codegen.compiler_available()
    monkeypatch.setenv("VLVL_CODEGEN", "0")
    assert codegen.default_mode() is False
    assert vl.compile(MassSpringDamper())._codegen is False
    monkeypatch.setenv("VLVL_CODEGEN", "wait")
    assert codegen.default_mode() == ("wait" if codegen.compiler_available() else False)
    # no compiler: the default is the CasADi VM, without a warning (an explicit True warns)
    monkeypatch.setenv("VLVL_CODEGEN", "1")
    monkeypatch.setenv("VLVL_CC", "no-such-compiler-vlvl")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = vl.compile(MassSpringDamper())
        assert model._codegen is False
        res = model.simulate(t_end=0.2, dt_out=0.01)
    assert res["mass.s"][0] == pytest.approx(0.1)
    with pytest.raises(ArgumentError, match="codegen"):
        vl.compile(MassSpringDamper(), codegen="fast")


@needs_cc
def test_default_compile_builds_in_the_background(cache, monkeypatch):
    import vlvl as vl
    from tests.core.models import MassSpringDamper, msd_solution

    monkeypatch.delenv("VLVL_CODEGEN", raising=False)
    generated = []
    real = codegen.generate_source
    monkeypatch.setattr(codegen, "generate_source", lambda fn, **kw: generated.append(fn.name()) or real(fn, **kw))
    model = vl.compile(MassSpringDamper(c=123.0))
    assert model._codegen is True
    model.simulate(t_end=0.1, dt_out=0.01)                     # starts the build, runs on the VM
    assert model.refresh_codegen(wait=True) == 0
    # each library's C code is generated once: at the cache lookup, not again when its build starts
    assert sorted(generated) == ["dae", "reconstruct"], generated
    res = model.simulate(t_end=1.0, dt_out=0.01)
    dae = [v for k, v in model._integrators.items() if isinstance(k, tuple) and k[0] == "dae"]
    assert dae and all(f.class_name() == "External" for f in dae)
    assert np.max(np.abs(res["mass.s"] - msd_solution(res.t, c=123.0))) < 1e-6


@needs_cc
def test_a_long_run_builds_the_c_beside_it_and_switches(cache, monkeypatch):
    """Background codegen: a run still going after ``BUILD_DURING_RUN_AFTER`` starts the deferred
    build and continues on the compiled functions once it is done (the poll made blocking here,
    so the switch comes at the second chunk); the solution is continuous across the switch."""
    import vlvl as vl
    from tests.core.models import MassSpringDamper, msd_solution
    from vlvl.core import simulator

    monkeypatch.delenv("VLVL_CODEGEN", raising=False)
    monkeypatch.setattr(simulator, "BUILD_DURING_RUN_AFTER", 0.0)
    monkeypatch.setattr(simulator, "BUILD_POLL_INTERVAL", 0.0)
    monkeypatch.setattr(codegen.BackgroundBuild, "poll", lambda self: self.wait())
    model = vl.compile(MassSpringDamper(c=321.0))
    assert model._codegen is True
    res = model.simulate(t_end=5.0, dt_out=0.01)
    started, switched = res.stats["codegen_started_at"], res.stats["codegen_in_use_from"]
    assert started is not None and switched is not None and 0.0 < started < switched < 5.0, (started, switched)
    dae = [v for k, v in model._integrators.items() if isinstance(k, tuple) and k[0] == "dae"]
    assert dae and all(f.class_name() == "External" for f in dae)
    assert np.max(np.abs(res["mass.s"] - msd_solution(res.t, c=321.0))) < 1e-6
    # a short run (the default threshold) leaves the build for after it
    monkeypatch.undo()
    monkeypatch.delenv("VLVL_CODEGEN", raising=False)
    res = vl.compile(MassSpringDamper(c=322.0)).simulate(t_end=0.5, dt_out=0.01)
    assert res.stats["codegen_started_at"] is None


@needs_cc
def test_unpickled_model_uses_cached_libraries_and_never_starts_a_compiler(cache, monkeypatch):
    import pickle
    import vlvl as vl
    from tests.core.models import MassSpringDamper, msd_solution

    model = vl.compile(MassSpringDamper(c=77.0), codegen=True)
    other = pickle.loads(pickle.dumps(model))        # as a Dask worker gets it
    assert other._codegen == "cached"
    res = other.simulate(t_end=1.0, dt_out=0.01)
    assert not other._pending_builds and not other._deferred_builds
    assert not list(cache.glob("*.so")) and not list(cache.glob(".build-*"))
    assert np.max(np.abs(res["mass.s"] - msd_solution(res.t, c=77.0))) < 1e-6
    model.simulate(t_end=0.1, dt_out=0.01)           # the original builds ...
    assert model.refresh_codegen(wait=True) == 0
    again = pickle.loads(pickle.dumps(model))        # ... and a later worker loads the library
    again.simulate(t_end=0.1, dt_out=0.01)
    dae = [v for k, v in again._integrators.items() if isinstance(k, tuple) and k[0] == "dae"]
    assert dae and all(f.class_name() == "External" for f in dae)


@needs_cc
def test_background_build_finishes_after_the_interpreter_exits(cache):
    """The builder is detached: a build still running at exit lands in the cache afterwards."""
    import subprocess
    import sys
    import time
    script = ("import casadi as ca\n"
              "from vlvl.core import codegen\n"
              "x = ca.SX.sym('x', 30)\n"
              "e = x\n"
              "for i in range(300):\n"
              "    e = ca.sin(e) * x + ca.cos(e[::-1])\n"
              "f = ca.Function('exit_probe', [x], [ca.sum1(e)])\n"
              "b = codegen.compile_in_background(f, evaluation_only=True)\n"
              "print(type(b).__name__, b.proc.poll() is None)\n")
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300,
                         env=dict(os.environ, VLVL_CACHE_DIR=str(cache), PYTHONPATH=root))
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["BackgroundBuild", "True"]      # still compiling at exit
    for _ in range(600):
        if list(cache.glob("exit_probe-*.so")):
            break
        time.sleep(0.5)
    assert len(list(cache.glob("exit_probe-*.so"))) == 1
    assert not list(cache.glob(".build-*"))


@needs_cc
def test_reconstruction_build_starts_when_the_dae_library_is_cached(cache, monkeypatch):
    """One run per process (the CLI): with the DAE library already cached, the reconstruction's
    library is built during that run, not deferred to a run that never comes."""
    import vlvl as vl
    from tests.core.models import MassSpringDamper

    first = vl.compile(MassSpringDamper(c=91.0), codegen=True)
    first.simulate(t_end=0.1, dt_out=0.01)
    first._dae_function(first.default_dummies)
    pending = dict(first._pending_builds)
    assert pending and all(k[0] == "dae" for k in pending)
    for build in pending.values():
        build.wait()                             # the DAE library is in the cache now
    libs = set(cache.glob("*.so"))
    again = vl.compile(MassSpringDamper(c=91.0), codegen=True)     # a new process would do this
    again.simulate(t_end=0.1, dt_out=0.01)
    assert not again._deferred_builds
    assert [k for k in again._pending_builds if k[0] == "partition"]
    assert again.refresh_codegen(wait=True) == 0
    assert len(set(cache.glob("*.so")) - libs) == 1                 # the reconstruction library
