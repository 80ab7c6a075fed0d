"""Shared runner: compile an example, simulate it over the reference span, compare with the reference."""
from __future__ import annotations

import dataclasses
import importlib.util
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import vlvl  # noqa: E402
from vlvl.apps.validation import TOLERANCE, compare, load_reference  # noqa: E402


def example_files():
    """Every example model file, sorted by name."""
    return sorted(p for p in HERE.glob("*.py") if not p.name.startswith("_"))


def load_example(path):
    path = Path(path)
    spec = importlib.util.spec_from_file_location("msl_" + path.stem.replace(".", "_"), path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


VENDORED = ROOT / "tests" / "data" / "refdata" / "msl"


def reference_folder(path):
    """Root holding the reference of the example at ``path``: the vendored copy in the repository
    (``tests/data/refdata/msl/<Model>``) if present, else the shared one (``reference_root()``)."""
    stem = Path(path).stem
    return VENDORED if (VENDORED / stem).is_dir() else None


def has_reference(path):
    """True if a reference folder for the example exists (vendored or shared)."""
    from vlvl.apps.validation import reference_root
    return reference_folder(path) is not None or (reference_root() / Path(path).stem).is_dir()


def truncate_reference(ref, t_end):
    """The reference restricted to ``t <= t_end`` (for examples that simulate a leading part only)."""
    keep = ref.t <= t_end + 1e-12
    return dataclasses.replace(ref, t=ref.t[keep], signals={k: v[keep] for k, v in ref.signals.items()},
                               stop_time=t_end)


def run(path, verbose=False):
    """Compile and simulate the example at ``path``; return (comparisons, result, timings)."""
    mod = load_example(path)
    ref = load_reference(Path(path).stem, reference_folder(path))
    t0 = time.perf_counter()
    model = vlvl.compile(mod.build())
    t_compile = time.perf_counter() - t0
    kw = dict(t_start=ref.start_time, t_end=ref.stop_time, dt_out=ref.interval,
              rtol=min(1e-8, ref.tolerance * 1e-2), atol=1e-10)
    kw.update(getattr(mod, "SIMULATE", {}))
    if kw["t_end"] < ref.stop_time:      # an example may compare a leading part of the span only
        ref = truncate_reference(ref, kw["t_end"])
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    t_sim = time.perf_counter() - t0
    tol = getattr(mod, "TOLERANCE", TOLERANCE)
    switched = list(getattr(mod, "SWITCHED", ()))    # piecewise-constant signals: instants and levels
    tube_ref = dataclasses.replace(ref, compared=[c for c in ref.compared if c not in switched])
    comps = compare(res, tube_ref, tol=tol, rename=getattr(mod, "RENAME", None))
    if switched:
        from _switching import compare_switched
        comps += [compare_switched(res.t, res[name], ref.t, ref.signals[name], name, ref.interval, tol)
                  for name in switched]
    if verbose:
        for c in comps:
            print(f"  {c.name:45s} max dev {c.max_deviation:9.2e}  {'ok' if c.passed else 'FAIL'}")
        print(f"  compile {t_compile:.3f} s, simulate {t_sim:.3f} s, {res.stats['steps']} steps, "
              f"{res.stats['events']} events")
    return comps, res, {"compile": t_compile, "simulate": t_sim}


def main(path):
    comps, _, _ = run(path, verbose=True)
    return 0 if all(c.passed for c in comps) else 1
