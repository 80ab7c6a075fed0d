"""The on-disk cache of compiled models, keyed by the content of the flat model.

``vl.compile`` spends most of its time after flattening (relations, alias elimination, index
reduction, the CasADi functions: about 6 of 7 s on callisto-slosh). Everything those stages produce
is a function of

* the flat model (:class:`~vlvl.core.flat.FlatDAE`: every variable, parameter value, equation,
  event clause and their metadata, straight out of :func:`~vlvl.core.flatten.flatten`),
* the compile options that change the model (``tearing``),
* the code that compiles it (the source of the ``vlvl`` package) and the versions of Python,
  CasADi and NumPy,

so a model compiled once is stored under the SHA-256 of all of these and a later compile of the
same content loads it (callisto-slosh: flatten 0.8 s + key 0.1 s + load 0.15 s instead of 7 s).
A change of any parameter value, equation, start value, unit or description, of vlvl's code or of
a library version gives another key: there is no stale hit to invalidate by hand. The options that
do not change the compiled content (``name``, ``codegen``) are applied after loading, and so is what
the root component gives besides its equations (its ``trim_presets``).

Location and control
--------------------
``<cache>/models/<key>.vlvlmodel`` with ``<cache>`` the codegen cache directory
(:func:`vlvl.core.codegen.default_cache_dir`: ``$VLVL_CACHE_DIR`` or ``~/.cache/vlvl/codegen``).
``vl.compile(..., cache=False)`` or ``VLVL_MODEL_CACHE=0`` turns it off; ``VLVL_MODEL_CACHE_MB``
bounds its size (default 512 MB; the least recently used models go first). A file that cannot be
read (truncated, another format) is a miss and is replaced. Files are written to a temporary name
and renamed, so parallel compiles of the same model (pytest-xdist, Dask workers) are safe.

The entries are pickles (:mod:`vlvl.core.serialization`): the cache directory must be the user's
own, as for any cache of pickled objects.
"""
from __future__ import annotations

import hashlib
import io
import os
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from . import serialization

__all__ = ["cache_dir", "enabled", "key", "load", "store"]

_SUFFIX = ".vlvlmodel"
_DEFAULT_MB = 512
_code_digest: str | None = None     # memo of a pure function of the installed files (not state)


def enabled(option: bool | None) -> bool:
    """``option`` if given, else the environment (``VLVL_MODEL_CACHE``; on unless 0/off/false/no)."""
    if option is not None:
        return bool(option)
    return os.environ.get("VLVL_MODEL_CACHE", "1").strip().lower() not in ("0", "off", "false", "no")


def cache_dir() -> Path:
    """Directory of the cached models (``models`` under the codegen cache directory)."""
    from .codegen import default_cache_dir
    return default_cache_dir() / "models"


def _code_fingerprint() -> str:
    """SHA-256 of the vlvl package's source and of the versions the compiled content depends on."""
    global _code_digest
    if _code_digest is None:
        h = hashlib.sha256()
        root = Path(__file__).resolve().parent.parent
        for path in sorted(root.rglob("*.py")):
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
        h.update(repr((sys.version_info[:3], ca.__version__, np.__version__,
                       serialization.FORMAT)).encode())
        _code_digest = h.hexdigest()
    return _code_digest


def key(flat, **options) -> str | None:
    """The cache key of a flat model compiled with ``options``; None if the flat model cannot be
    pickled (a Python object among its data): such a model is compiled and not cached."""
    buf = io.BytesIO()
    pickler = serialization._SXPickler(buf)
    try:
        with ca.global_pickle_context():
            pickler.dump(flat)
    except Exception:  # noqa: BLE001 - anything unpicklable: no caching, the compile goes on
        return None
    h = hashlib.sha256()
    h.update(_code_fingerprint().encode())
    h.update(repr(sorted(options.items())).encode())
    h.update(buf.getvalue())
    if pickler.sx:
        h.update(serialization.sx_batch(pickler.sx).serialize().encode())
    return h.hexdigest()


def load(digest: str) -> dict | None:
    """The state of the model stored under ``digest``, or None (not cached, or unreadable: removed)."""
    path = cache_dir() / (digest + _SUFFIX)
    try:
        payload = path.read_bytes()
    except OSError:
        return None
    try:
        state = serialization.loads(payload)
        if not isinstance(state, dict):
            raise ValueError("not a model state")
    except Exception:  # noqa: BLE001 - a damaged entry is a miss and is rewritten by the compile
        try:
            path.unlink()
        except OSError:
            pass
        return None
    try:
        os.utime(path)                  # least recently used goes first
    except OSError:
        pass
    return state


def store(digest: str, state: dict) -> bool:
    """Write ``state`` under ``digest`` (atomically); False if the cache directory is not writable
    or the state cannot be pickled (the model is then simply not cached)."""
    directory, tmp = cache_dir(), None
    try:
        payload = serialization.dumps(state)
        directory.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=_SUFFIX)
        with os.fdopen(fd, "wb") as fh:
            fh.write(payload)
        os.replace(tmp, directory / (digest + _SUFFIX))
    except Exception:  # noqa: BLE001 - caching is an optimisation: never fail a compile for it
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        return False
    _evict(directory)
    return True


def _limit_bytes() -> int:
    try:
        mb = float(os.environ.get("VLVL_MODEL_CACHE_MB", _DEFAULT_MB))
    except ValueError:
        mb = _DEFAULT_MB
    return int(max(mb, 0.0) * 1e6)


def _evict(directory: Path) -> None:
    """Remove the least recently used entries beyond the size limit (and stale temporary files)."""
    entries, total, now = [], 0, time.time()
    for path in directory.iterdir():
        try:
            st = path.stat()
        except OSError:
            continue
        if path.name.startswith(".tmp-"):
            if now - st.st_mtime > 3600:        # left behind by a killed process
                try:
                    path.unlink()
                except OSError:
                    pass
            continue
        if path.suffix == _SUFFIX:
            entries.append((st.st_mtime, st.st_size, path))
            total += st.st_size
    limit = _limit_bytes()
    for _, size, path in sorted(entries):
        if total <= limit:
            break
        try:
            path.unlink()
            total -= size
        except OSError:
            pass
