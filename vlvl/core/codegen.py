"""Compile CasADi functions to native code (C code generation + system compiler).

:func:`compiled` turns a CasADi :class:`casadi.Function` into an *external*
function backed by a shared library that is generated with
:class:`casadi.CodeGenerator`, compiled with the system C compiler and cached
on disk under a content hash.

Derivatives
-----------
A CasADi external function only has derivatives if the shared library exports
functions with the names CasADi looks up (``casadi/core/external.cpp``):

``jac_<name>``
    full Jacobian (``External::has_jacobian`` / ``get_jacobian``),
``fwd1_<name>``
    one forward directional derivative (``has_forward(1)``); requests for more
    directions are served by mapping ``fwd1`` serially,
``adj1_<name>``
    one reverse (adjoint) directional derivative (``has_reverse(1)``).

Without them CasADi raises an error when a derivative is needed (finite
differences are only used with the ``enable_fd`` option, which is not set
here), so there is no silent fall back to finite differences.

In addition, ``External::factory`` serves any factory request whose name is
exported by the library.  IDAS (CasADi 3.8) builds its residual and Jacobian
through ``oracle.factory("daeF", ...)`` and ``oracle.factory("jacF", ...)``.
For functions in the integrator DAE scheme (inputs ``t, x, z, p, u``, outputs
``ode, alg, ...``) these two factory functions are generated from the symbolic
function too, so IDAS evaluates a single compiled sparse Jacobian instead of a
wrapper that calls ``fwd1_<name>`` once per Jacobian colour.  The library is
checked once with a probe integrator; if a future CasADi asks for different
signatures, the library is rebuilt without the factory functions.

Environment variables
---------------------
``VLVL_CACHE_DIR``
    cache directory (default ``~/.cache/vlvl/codegen``).
``VLVL_CC``
    compiler command (may contain arguments).  If set but not found, code
    generation is disabled (useful to force the pure-CasADi path).
``VLVL_CODEGEN``
    default of ``vl.compile(codegen=None)``: ``0`` (off), ``1`` (on where a compiler is
    found: the default), ``wait`` (compile before the first run); see :func:`default_mode`.
``VLVL_CFLAGS``
    optimisation flags replacing the default ``-O1`` (``-shared -fPIC`` are
    always added). ``-O1`` compiles the generated straight-line code about
    1.5x faster than ``-O2`` at nearly the same speed of the result.

Model DAE functions
-------------------
For the DAE function of a model (:meth:`vlvl.core.model.Model._dae_function`)
only what IDAS calls is generated: the function itself and the ``daeF``/``jacF``
factories (``derivatives=False``): the ``jac_``/``fwd1_``/``adj1_`` functions are
about two thirds of the C source and are never called on that path. If the probe
integrator does not accept the library, it is rebuilt with them.
:func:`compile_in_background` starts the compiler as a separate process and
returns at once, so that a first simulation runs on the CasADi virtual machine
while the library is built; a library already in the cache is loaded at once.

Concurrent builders
-------------------
Processes that build the same library at the same time (the workers of a campaign or of a
parallel test run compiling one model) take an exclusive lock on ``<library>.lock`` in the
cache directory (``flock``, released by the system if the holder dies): the first compiles,
the others wait for it and load its library instead of compiling it again. Where ``fcntl``
is missing (Windows) there is no lock and each builder compiles (the atomic rename keeps the
cache consistent either way).
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import casadi as ca
import numpy as np

__all__ = ["BackgroundBuild", "CodegenWarning", "DeferredBuild", "compile_in_background", "compiled", "compiler_available",
           "default_cache_dir", "default_mode", "find_compiler", "generate_source", "reset_stats", "stats"]

#: Optimisation flags used unless ``VLVL_CFLAGS`` is set.
DEFAULT_OPT_FLAGS = ("-O1",)
#: Flags always passed to build a loadable shared library.
SHARED_FLAGS = ("-shared", "-fPIC")
#: Wall-clock limit for one compiler invocation in seconds.
COMPILE_TIMEOUT = 900.0

_DAE_IN = ["t", "x", "z", "p", "u"]
_DAE_OUT = ["ode", "alg"]
#: Factory functions requested by CasADi's IDAS interface (``create_function`` calls).
_IDAS_FACTORIES = (
    ("daeF", _DAE_IN, ["ode", "alg"]),
    ("jacF", _DAE_IN, ["jac:ode:x", "jac:alg:x", "jac:ode:z", "jac:alg:z"]),
)
_CG_NAME = "vlvl_codegen"
_LIB_SUFFIX = ".dll" if sys.platform.startswith("win") else ".so"

_STATS = {"compiles": 0, "cache_hits": 0, "fallbacks": 0, "compile_seconds": 0.0}


class CodegenWarning(RuntimeWarning):
    """Code generation or compilation failed; the pure CasADi function is used instead."""


# --------------------------------------------------------------------------- helpers
def stats() -> dict:
    """Counters of this process.

    Returns
    -------
    dict
        Copy of the counters ``compiles`` (compiler invocations that produced a
        library), ``cache_hits`` (libraries reused from the disk cache),
        ``fallbacks`` (calls that returned the function unchanged) and
        ``compile_seconds`` (total wall time spent in the compiler).
    """
    return dict(_STATS)


def reset_stats() -> None:
    """Reset the counters returned by :func:`stats` to zero."""
    for k in _STATS:
        _STATS[k] = type(_STATS[k])(0)


def default_cache_dir() -> Path:
    """Directory holding compiled libraries.

    Returns
    -------
    pathlib.Path
        ``$VLVL_CACHE_DIR`` if set, else ``$XDG_CACHE_HOME/vlvl/codegen``
        (``~/.cache/vlvl/codegen`` by default).
    """
    env = os.environ.get("VLVL_CACHE_DIR")
    if env:
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "vlvl" / "codegen"


def find_compiler() -> list[str] | None:
    """Locate the C compiler.

    Returns
    -------
    list of str or None
        Command prefix (resolved executable followed by any extra arguments)
        or ``None`` if no compiler is available.  ``$VLVL_CC`` takes
        precedence (and disables code generation if it cannot be found), then
        ``$CC``, ``gcc``, ``cc`` and ``clang``.
    """
    env = os.environ.get("VLVL_CC")
    if env is not None and env.strip():
        candidates = [env]
    else:
        candidates = [c for c in (os.environ.get("CC"), "gcc", "cc", "clang") if c]
    for cand in candidates:
        try:
            parts = shlex.split(cand)
        except ValueError:
            continue
        if not parts:
            continue
        exe = shutil.which(parts[0])
        if exe:
            return [exe, *parts[1:]]
    return None


def compiler_available() -> bool:
    """Whether a C compiler usable by :func:`compiled` was found.

    Returns
    -------
    bool
        ``True`` if :func:`find_compiler` returns a command.
    """
    return find_compiler() is not None


def default_mode() -> bool | str:
    """What ``vl.compile(codegen=None)`` does: ``True`` (background build) where a C compiler is
    found, else ``False``. ``VLVL_CODEGEN`` overrides it: ``0``/``off``/``false`` (never),
    ``1``/``on``/``true`` (where a compiler is found), ``wait`` (compile before the first run).

    Returns
    -------
    bool or str
        ``True``, ``False`` or ``"wait"``.
    """
    env = os.environ.get("VLVL_CODEGEN", "").strip().lower()
    if env in ("0", "off", "false", "no"):
        return False
    if not compiler_available():
        return False
    return "wait" if env == "wait" else True


def _opt_flags() -> list[str]:
    env = os.environ.get("VLVL_CFLAGS")
    return shlex.split(env) if env is not None else list(DEFAULT_OPT_FLAGS)


def _is_dae_scheme(fn: ca.Function) -> bool:
    return fn.name_in() == _DAE_IN and fn.name_out()[:2] == _DAE_OUT


def _derivatives(fn: ca.Function) -> list[ca.Function]:
    """``jac_``, ``fwd1_`` and ``adj1_`` functions under the names CasADi's external looks up."""
    name = fn.name()
    out = []
    for expected, make in ((f"jac_{name}", fn.jacobian), (f"fwd1_{name}", lambda: fn.forward(1)),
                           (f"adj1_{name}", lambda: fn.reverse(1))):
        d = make()
        if d.name() != expected:  # naming convention of CasADi 3.6+; rename defensively otherwise
            args = d.mx_in()
            d = ca.Function(expected, args, d.call(args), d.name_in(), d.name_out())
        out.append(d)
    return out


def generate_source(fn: ca.Function, *, integrator_factories: bool = True, derivatives: bool = True,
                    evaluation_only: bool = False) -> str:
    """C source of ``fn``, its derivatives and (optionally) the IDAS factory functions.

    Parameters
    ----------
    fn : casadi.Function
        Function to generate (SX or MX without non-generatable nodes).
    integrator_factories : bool, optional
        Also emit the ``daeF``/``jacF`` functions requested by the IDAS
        interface when ``fn`` follows the DAE scheme ``(t, x, z, p, u) ->
        (ode, alg, ...)``.
    derivatives : bool, optional
        Also emit ``jac_``/``fwd1_``/``adj1_`` (external derivatives).
    evaluation_only : bool, optional
        Emit ``fn`` alone (a function only evaluated numerically, never differentiated
        or handed to an integrator).

    Returns
    -------
    str
        Complete, self-contained C translation unit.
    """
    cg = ca.CodeGenerator(_CG_NAME, {"with_header": False})
    cg.add(fn)
    if evaluation_only:
        return cg.dump()
    if derivatives or not (integrator_factories and _is_dae_scheme(fn)):
        for d in _derivatives(fn):
            cg.add(d)
    if integrator_factories and _is_dae_scheme(fn):
        for fname, s_in, s_out in _IDAS_FACTORIES:
            cg.add(fn.factory(fname, s_in, s_out))
    return cg.dump()


def _fallback(fn: ca.Function, reason: str) -> ca.Function:
    _STATS["fallbacks"] += 1
    warnings.warn(f"vlvl codegen: {reason}; using the uncompiled CasADi function '{fn.name()}'",
                  CodegenWarning, stacklevel=3)
    return fn


@contextlib.contextmanager
def _build_lock(target: Path):
    """Exclusive lock of the build of ``target`` across processes (see Concurrent builders)."""
    try:
        import fcntl
    except ImportError:           # no flock (Windows): builders do not wait for each other
        yield
        return
    with open(_lock_path(target), "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _lock_path(target: Path) -> str:
    return str(target) + ".lock"


def _build(source: str, cmd: list[str], target: Path) -> None:
    """Compile ``source`` to ``target`` via a private temporary file and an atomic rename; a
    builder of the same target in another process is waited for (its library is used)."""
    target.parent.mkdir(parents=True, exist_ok=True)
    with _build_lock(target):
        if target.exists():       # built by another process while this one waited
            _STATS["cache_hits"] += 1
            return
        _build_locked(source, cmd, target)


def _build_locked(source: str, cmd: list[str], target: Path) -> None:
    tmpdir = tempfile.mkdtemp(prefix=".build-", dir=target.parent)
    try:
        src = os.path.join(tmpdir, _CG_NAME + ".c")
        lib = os.path.join(tmpdir, _CG_NAME + _LIB_SUFFIX)
        with open(src, "w") as fh:
            fh.write(source)
        t0 = time.perf_counter()
        proc = subprocess.run([*cmd, src, "-o", lib, "-lm"], capture_output=True, text=True,
                              timeout=COMPILE_TIMEOUT, cwd=tmpdir)
        _STATS["compile_seconds"] += time.perf_counter() - t0
        if proc.returncode != 0 or not os.path.exists(lib):
            msg = (proc.stderr or proc.stdout).strip().splitlines()[-5:]
            raise RuntimeError(f"compiler exited with status {proc.returncode}: " + " | ".join(msg))
        os.replace(lib, target)  # atomic: concurrent builders of the same hash just overwrite
        _STATS["compiles"] += 1
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)


def _probe_inputs(fn: ca.Function) -> list[ca.DM]:
    rng = np.random.default_rng(12345)
    return [ca.DM(fn.sparsity_in(i), rng.uniform(0.5, 1.5, fn.nnz_in(i))) for i in range(fn.n_in())]


def _same_values(fn: ca.Function, ext: ca.Function) -> bool:
    args = _probe_inputs(fn)
    a, b = fn.call(args), ext.call(args)
    for x, y in zip(a, b):
        x, y = np.asarray(ca.DM(x).nonzeros()), np.asarray(ca.DM(y).nonzeros())
        if x.shape != y.shape or not np.allclose(x, y, rtol=1e-9, atol=1e-12, equal_nan=True):
            return False
    return True


def _integrator_accepts(ext: ca.Function) -> bool:
    """Construct (not run) an IDAS integrator: fails if the exported factories do not match."""
    try:
        ca.integrator("vlvl_codegen_probe", "idas", ext, 0.0, [1.0], {})
    except RuntimeError:
        return False
    return True


# --------------------------------------------------------------------------- public
def _target(fn, source, cmd, directory):
    digest = hashlib.sha256("\0".join([source, *cmd]).encode()).hexdigest()
    return directory / f"{fn.name()}-{digest[:40]}{_LIB_SUFFIX}"


def compiled(fn: ca.Function, *, cache_dir: str | os.PathLike | None = None,
             derivatives: bool = True, evaluation_only: bool = False, _generated=None) -> ca.Function:
    """Native-code version of a CasADi function, including its derivatives.

    The C code of ``fn`` together with ``jac_<name>``, ``fwd1_<name>`` and
    ``adj1_<name>`` (and, for DAE-scheme functions, the ``daeF``/``jacF``
    factory functions IDAS requests) is generated, compiled with the system
    C compiler into ``<cache_dir>/<name>-<sha256>.so`` and loaded with
    :func:`casadi.external`.  The hash covers the generated source, the
    compiler and its flags, so an identical function is compiled only once
    (per cache directory) and later calls just load the library.

    Parameters
    ----------
    fn : casadi.Function
        Function to compile.  Its name must be a valid C identifier (CasADi
        enforces this for all function names).
    cache_dir : str or os.PathLike, optional
        Directory for the compiled libraries; defaults to
        :func:`default_cache_dir`.
    derivatives : bool, optional
        Export the external derivatives. For a DAE-scheme function with the
        IDAS factories, ``False`` builds only what IDAS calls (retried with
        derivatives if the probe integrator refuses the library).

    Returns
    -------
    casadi.Function
        External function with the same signature, values and derivatives as
        ``fn``.  If no compiler is available, code generation or compilation
        fails, or the compiled function does not reproduce ``fn`` at a test
        point, a :class:`CodegenWarning` is emitted and ``fn`` itself is
        returned.

    Notes
    -----
    Compilation runs in a private temporary directory inside the cache
    directory and the library is moved into place with :func:`os.replace`, so
    concurrent processes never see partially written files.
    """
    if fn.class_name() == "External":
        return fn
    cmd0 = find_compiler()
    if cmd0 is None:
        env = os.environ.get("VLVL_CC")
        why = f"compiler VLVL_CC={env!r} not found" if env else "no C compiler (gcc/cc/clang) found"
        return _fallback(fn, why)
    cmd = [*cmd0, *_opt_flags(), *SHARED_FLAGS]
    directory = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()

    use_factories = _is_dae_scheme(fn) and not evaluation_only
    with_deriv = (derivatives or not use_factories) and not evaluation_only
    while True:
        if _generated is not None:      # the caller generated this very source already
            source, target = _generated
            _generated = None
        else:
            try:
                source = generate_source(fn, integrator_factories=use_factories, derivatives=with_deriv,
                                         evaluation_only=evaluation_only)
            except Exception as exc:  # noqa: BLE001 - any CasADi failure means: no codegen
                return _fallback(fn, f"C code generation failed ({exc})")
            target = _target(fn, source, cmd, directory)
        if target.exists():
            _STATS["cache_hits"] += 1
        else:
            try:
                _build(source, cmd, target)
            except subprocess.TimeoutExpired:
                return _fallback(fn, f"compilation timed out after {COMPILE_TIMEOUT:.0f} s")
            except (OSError, RuntimeError) as exc:
                return _fallback(fn, f"compilation failed ({exc})")
        try:
            ext = ca.external(fn.name(), str(target))
        except RuntimeError as exc:
            return _fallback(fn, f"loading {target} failed ({exc})")
        if use_factories and not _integrator_accepts(ext):
            if not with_deriv:
                with_deriv = True      # maybe IDAS wants derivatives: full library first
                continue
            use_factories = False  # CasADi asks IDAS factories with other signatures: plain library
            continue
        break
    try:
        ok = _same_values(fn, ext)
    except RuntimeError as exc:
        return _fallback(fn, f"evaluating the compiled function failed ({exc})")
    if not ok:
        return _fallback(fn, f"compiled function {target.name} does not reproduce '{fn.name()}'")
    return ext


# --------------------------------------------------------------------------- background builds
#: The detached builder of :class:`BackgroundBuild` (run as ``python -c``): compiles, moves the
#: library into the cache on success, leaves the compiler's messages in ``compiler.log`` otherwise.
_BUILDER = """
import os, shutil, subprocess, sys
if hasattr(os, "nice"):
    os.nice(10)          # a background job: the user's simulation goes first on a shared core
cmd, src, lib, target, tmpdir, timeout = sys.argv[1:-5], *sys.argv[-5:]
try:                     # one builder per library at a time (codegen: Concurrent builders)
    import fcntl
    lock = open(target + ".lock", "a")
    fcntl.flock(lock, fcntl.LOCK_EX)
except (ImportError, OSError):
    lock = None
if os.path.exists(target):          # another process built it meanwhile
    shutil.rmtree(tmpdir, ignore_errors=True)
    sys.exit(3)
with open(os.path.join(tmpdir, "compiler.log"), "wb") as log:
    try:
        rc = subprocess.run([*cmd, src, "-o", lib, "-lm"], stdout=log, stderr=log, cwd=tmpdir,
                            timeout=float(timeout)).returncode
    except subprocess.TimeoutExpired:
        log.write(b"compilation timed out")
        rc = 124
if rc == 0 and os.path.exists(lib):
    os.replace(lib, target)
    shutil.rmtree(tmpdir, ignore_errors=True)
sys.exit(rc)
"""


#: Exit status of the builder when another process built the library while it waited.
_BUILT_ELSEWHERE = 3


class BackgroundBuild:
    """A library compiled by a separate, detached process (see :func:`compile_in_background`).

    :meth:`poll` returns ``None`` while the compiler runs, then the external function (or the
    original function, with a :class:`CodegenWarning`, if the build failed). :meth:`wait`
    blocks. The builder runs in its own session and moves the library into the cache itself,
    so a build still running when the interpreter exits finishes on its own (the library lands
    in the cache for the next process) and the exit does not wait for it.
    """

    def __init__(self, fn, source, cmd, target, derivatives, evaluation_only=False):
        self.fn, self.target, self.derivatives = fn, target, derivatives
        self.source = source
        self.evaluation_only = evaluation_only
        self.result = None
        target.parent.mkdir(parents=True, exist_ok=True)
        self.tmpdir = tempfile.mkdtemp(prefix=".build-", dir=target.parent)
        src = os.path.join(self.tmpdir, _CG_NAME + ".c")
        lib = os.path.join(self.tmpdir, _CG_NAME + _LIB_SUFFIX)
        with open(src, "w") as fh:
            fh.write(source)
        self.t0 = time.perf_counter()
        self.proc = subprocess.Popen(
            [sys.executable, "-c", _BUILDER, *cmd, src, lib, str(target), self.tmpdir, str(COMPILE_TIMEOUT)],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            cwd=self.tmpdir, start_new_session=True)

    def _finish(self):
        _STATS["compile_seconds"] += time.perf_counter() - self.t0
        # status 3: another process held the lock and built the library (nothing compiled here)
        built_elsewhere = self.proc.returncode == _BUILT_ELSEWHERE
        ok = self.proc.returncode in (0, _BUILT_ELSEWHERE) and self.target.exists()
        if not ok:
            try:
                with open(os.path.join(self.tmpdir, "compiler.log"), errors="replace") as fh:
                    err = fh.read()
            except OSError:
                err = ""
        shutil.rmtree(self.tmpdir, ignore_errors=True)
        if not ok:
            msg = err.strip().splitlines()[-5:]
            self.result = _fallback(self.fn, f"compilation failed (status {self.proc.returncode}: "
                                    + " | ".join(msg) + ")")
        else:
            _STATS["cache_hits" if built_elsewhere else "compiles"] += 1
            # the library is in the cache now: load and check it as for a synchronous build
            self.result = compiled(self.fn, cache_dir=self.target.parent, derivatives=self.derivatives,
                                   evaluation_only=self.evaluation_only, _generated=(self.source, self.target))
            self.source = None
        return self.result

    def poll(self):
        if self.result is not None:
            return self.result
        if self.proc.poll() is None:
            return None
        return self._finish()

    def wait(self, timeout: float | None = COMPILE_TIMEOUT):
        if self.result is not None:
            return self.result
        try:
            self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        return self._finish()


def compile_in_background(fn: ca.Function, *, cache_dir: str | os.PathLike | None = None,
                          derivatives: bool = False, evaluation_only: bool = False, start: bool = True):
    """Compiled ``fn`` if its library is cached, else a :class:`BackgroundBuild` already running.

    ``start=False`` only looks in the cache: a :class:`DeferredBuild` (started later with
    ``.start()``, without generating the code again) instead of starting the compiler.

    Returns
    -------
    casadi.Function, BackgroundBuild or DeferredBuild
        The external function (cache hit, loaded at once), ``fn`` itself with a
        :class:`CodegenWarning` (no compiler, code generation failed), the running build, or
        the build not started (not cached and ``start=False``).
    """
    if fn.class_name() == "External":
        return fn
    cmd0 = find_compiler()
    if cmd0 is None:
        return compiled(fn, cache_dir=cache_dir, derivatives=derivatives,    # warns and falls back
                        evaluation_only=evaluation_only)
    cmd = [*cmd0, *_opt_flags(), *SHARED_FLAGS]
    directory = Path(cache_dir).expanduser() if cache_dir is not None else default_cache_dir()
    use_factories = _is_dae_scheme(fn) and not evaluation_only
    try:
        source = generate_source(fn, integrator_factories=use_factories,
                                 derivatives=(derivatives or not use_factories) and not evaluation_only,
                                 evaluation_only=evaluation_only)
    except Exception as exc:  # noqa: BLE001
        return _fallback(fn, f"C code generation failed ({exc})")
    target = _target(fn, source, cmd, directory)
    build = DeferredBuild(fn, source, cmd, target, directory, derivatives, evaluation_only)
    if target.exists():
        return build.start()
    return build.start() if start else build


class DeferredBuild:
    """A build looked up but not started (``compile_in_background(..., start=False)``): the
    generated source and the library's place in the cache, so that starting it later does not
    generate the C code again (about 1 s on the touchdown model)."""

    def __init__(self, fn, source, cmd, target, directory, derivatives, evaluation_only):
        self.fn, self.source, self.cmd, self.target = fn, source, cmd, target
        self.directory, self.derivatives, self.evaluation_only = directory, derivatives, evaluation_only

    def start(self):
        """The compiled function if the library is in the cache by now (another process may
        have built it), else a running :class:`BackgroundBuild`."""
        if self.target.exists():
            return compiled(self.fn, cache_dir=self.directory, derivatives=self.derivatives,
                            evaluation_only=self.evaluation_only, _generated=(self.source, self.target))
        try:
            return BackgroundBuild(self.fn, self.source, self.cmd, self.target, self.derivatives,
                                   self.evaluation_only)
        except OSError as exc:
            return _fallback(self.fn, f"starting the compiler failed ({exc})")
