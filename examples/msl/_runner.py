"""Shared runner: compile an example, simulate it over the reference span, compare with the reference."""
from __future__ import annotations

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


def run(path, verbose=False):
    """Compile and simulate the example at ``path``; return (comparisons, result, timings)."""
    mod = load_example(path)
    ref = load_reference(Path(path).stem)
    t0 = time.perf_counter()
    model = vlvl.compile(mod.build())
    t_compile = time.perf_counter() - t0
    kw = dict(t_start=ref.start_time, t_end=ref.stop_time, dt_out=ref.interval,
              rtol=min(1e-8, ref.tolerance * 1e-2), atol=1e-10)
    kw.update(getattr(mod, "SIMULATE", {}))
    t0 = time.perf_counter()
    res = model.simulate(**kw)
    t_sim = time.perf_counter() - t0
    comps = compare(res, ref, tol=getattr(mod, "TOLERANCE", TOLERANCE), rename=getattr(mod, "RENAME", None))
    if verbose:
        for c in comps:
            print(f"  {c.name:45s} max dev {c.max_deviation:9.2e}  {'ok' if c.passed else 'FAIL'}")
        print(f"  compile {t_compile:.3f} s, simulate {t_sim:.3f} s, {res.stats['steps']} steps, "
              f"{res.stats['events']} events")
    return comps, res, {"compile": t_compile, "simulate": t_sim}


def main(path):
    comps, _, _ = run(path, verbose=True)
    return 0 if all(c.passed for c in comps) else 1
