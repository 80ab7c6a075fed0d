#!/usr/bin/env python3
"""Keep the vendored reference data ``tests/data/refdata/`` in sync with the shared ``refdata`` folder.

The tests and docs read only the vendored copy, so a fresh clone runs the whole validation. This
script mirrors every file of the source folder (default ``$VLVL_SHARED_REFDATA`` or the nearest
``shared/refdata`` beside the repository or one of its ancestors, e.g. ``<repo>/../shared/refdata``) into
``tests/data/refdata/`` under the same sub-path; every sub-folder is picked up, so a new MSL
reference (``msl/<Model>/``) needs no change here. The top-level ``README.md`` of the source is
stored as ``SOURCE_README.md`` (the licence and provenance notes); ``README.md`` of the vendored
folder is written by this script and states where the data come from.

Usage::

    python scripts/sync_refdata.py            # copy new and changed files, report what changed
    python scripts/sync_refdata.py --check    # report drift only; exit status 1 if any
    python scripts/sync_refdata.py --source /path/to/refdata

Files present only in the vendored copy are reported as drift by ``--check`` and removed by a
sync only with ``--prune`` (another branch may have vendored a reference before it reached the
shared folder).
"""
from __future__ import annotations

import argparse
import filecmp
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEST = ROOT / "tests" / "data" / "refdata"


def default_source() -> Path:
    """``$VLVL_SHARED_REFDATA``, else the nearest ``shared/refdata`` beside the repository or an ancestor."""
    env = os.environ.get("VLVL_SHARED_REFDATA")
    if env:
        return Path(env)
    for parent in ROOT.parents:
        cand = parent / "shared" / "refdata"
        if cand.is_dir():
            return cand
    return ROOT.parent / "shared" / "refdata"


SOURCE_README = "SOURCE_README.md"
SKIP_NAMES = {"__pycache__", ".DS_Store"}

README = """# Vendored reference data

Copied from the project's shared `refdata` folder by `python scripts/sync_refdata.py` (same sub-paths);
`python scripts/sync_refdata.py --check` reports any drift. Tests and docs read only this copy
(`vlvl.apps.validation.reference_root()` points here unless `$VLVL_REFDATA` is set).

## Licences and provenance
- `msl/`: MAP-LIB_ReferenceResults (github.com/modelica/MAP-LIB_ReferenceResults, branch v4.1.0, commit
  6db6c501435f128346e7dcd56c4593aa2251c964), reference results of the Modelica Standard Library made by the
  Modelica Association with Dymola. BSD-3-Clause, Copyright (c) Modelica Association.
- `reference-fmus/`: outputs and model descriptions of github.com/modelica/Reference-FMUs (commit
  1258711a41e28b1c25e058abd04f6214beefa3cb). BSD-2-Clause, Copyright (c) Modelica Association Project FMI.
- `slosh/`, `ema/`, `callisto/`: public figures and analytic tables compiled from the cited literature
  (sources named in each file).

These are data files only: no Modelica or C source of those projects is included.
The full notes of the source folder, with the per-model table and signal conventions, are in
[`SOURCE_README.md`](SOURCE_README.md).
"""


def _files(folder: Path) -> dict[str, Path]:
    out = {}
    if not folder.is_dir():
        return out
    for p in sorted(folder.rglob("*")):
        if p.is_file() and not any(part in SKIP_NAMES for part in p.relative_to(folder).parts):
            out[p.relative_to(folder).as_posix()] = p
    return out


def plan(source: Path, dest: Path):
    """Compare ``source`` with ``dest``: (missing, changed, extra) relative paths in the vendored copy."""
    src = _files(source)
    src = {(SOURCE_README if rel == "README.md" else rel): p for rel, p in src.items()}
    dst = {rel: p for rel, p in _files(dest).items() if rel != "README.md"}
    missing = sorted(r for r in src if r not in dst)
    changed = sorted(r for r in src if r in dst and not filecmp.cmp(src[r], dst[r], shallow=False))
    extra = sorted(r for r in dst if r not in src)
    readme = dest / "README.md"
    if not readme.is_file() or readme.read_text() != README:
        changed.append("README.md")
    return src, missing, changed, extra


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--source", type=Path, default=None, help="shared refdata folder")
    ap.add_argument("--dest", type=Path, default=DEST, help="vendored copy (default tests/data/refdata)")
    ap.add_argument("--check", action="store_true", help="report drift, change nothing; exit 1 on drift")
    ap.add_argument("--prune", action="store_true", help="delete vendored files absent from the source")
    args = ap.parse_args(argv)
    args.source = args.source or default_source()
    if not args.source.is_dir():
        print(f"sync_refdata: error: source folder {args.source} does not exist", file=sys.stderr)
        return 2
    src, missing, changed, extra = plan(args.source, args.dest)
    for tag, rels in (("missing", missing), ("changed", changed), ("only in vendored copy", extra)):
        for rel in rels:
            print(f"{tag}: {rel}")
    if args.check:
        drift = bool(missing or changed or extra)
        print("refdata: drift" if drift else f"refdata: in sync ({len(src)} files)")
        return 1 if drift else 0
    for rel in missing + changed:
        target = args.dest / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        if rel == "README.md":
            target.write_text(README)
            continue
        shutil.copyfile(src[rel], target)
    if args.prune:
        for rel in extra:
            (args.dest / rel).unlink()
    print(f"refdata: {len(missing)} added, {len(changed)} updated"
          + (f", {len(extra)} removed" if args.prune else f", {len(extra)} only in the vendored copy"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
