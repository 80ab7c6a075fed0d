"""MCAP logs of simulation results, readable by Foxglove and the ``mcap`` tools.

Layout of a file written by :func:`write_mcap`:

* one channel per bus group, topic ``/<group>``, JSON messages with a JSON
  schema (``jsonschema`` encoding). The group is the first component of a
  recorded name (``mass.flange_a.s`` -> group ``mass``, property
  ``flange_a.s``); derivatives follow their variable (``der(mass.s)`` ->
  group ``mass``, property ``der(s)``); root-level names go to group
  ``model``. Properties are numbers; a non-finite value (possible only in a
  failed run's partial result) is written as ``null``.
* one message per result row on every channel; log and publish time are the
  simulation time in nanoseconds. Event instants appear twice (left and right
  limit) with the same time stamp, in that order (``sequence`` increases).
* metadata records ``run`` (model, vlvl version, rows, time span, ...),
  ``solver_stats``, ``parameters`` and ``events``, values stringified, plus
  any records passed in ``metadata``.
* chunked, indexed, with a summary and CRCs (data CRC included).
"""
from __future__ import annotations

import json
import math
import os
import re

import numpy as np

ROOT_GROUP = "model"
_DER = re.compile(r"^der\((.*)\)$")


def split_name(name: str) -> tuple[str, str]:
    """``(group, property)`` of a recorded name.

    >>> split_name("mass.flange_a.s")
    ('mass', 'flange_a.s')
    >>> split_name("der(der(mass.s))")
    ('mass', 'der(der(s))')
    >>> split_name("h")
    ('model', 'h')
    """
    depth, inner = 0, name
    while True:
        m = _DER.match(inner)
        if not m:
            break
        depth, inner = depth + 1, m.group(1)
    level = 0
    cut = -1
    for k, ch in enumerate(inner):
        if ch == "[":
            level += 1
        elif ch == "]":
            level -= 1
        elif ch == "." and level == 0:
            cut = k
            break
    if cut < 0:
        group, rest = ROOT_GROUP, inner
    else:
        group, rest = inner[:cut], inner[cut + 1:]
    for _ in range(depth):
        rest = f"der({rest})"
    return group, rest


def group_names(names) -> dict[str, list[tuple[str, str]]]:
    """Group -> [(property, full name)], groups and properties in recording order."""
    out: dict[str, list[tuple[str, str]]] = {}
    for n in names:
        g, prop = split_name(n)
        out.setdefault(g, []).append((prop, n))
    return out


def _time_ns(t: np.ndarray) -> tuple[np.ndarray, int]:
    """Simulation time in integer nanoseconds, shifted to be non-negative (returns the shift)."""
    ns = np.round(np.asarray(t, dtype=float) * 1e9).astype(np.int64)
    offset = int(-ns.min()) if ns.size and ns.min() < 0 else 0
    return ns + offset, offset


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return str(int(v))
    return str(v)


def _schema(group: str, props, units: dict, model) -> bytes:
    descr = {}
    if model is not None:
        try:
            descr = {vi.name: vi for vi in model.variables()}
        except Exception:  # noqa: BLE001 - descriptions are a convenience only
            descr = {}
    properties = {}
    for prop, full in props:
        entry = {"type": "number"}
        unit = units.get(full, "")
        info = descr.get(full)
        text = "; ".join(x for x in ((info.description if info else ""), (f"unit {unit}" if unit else ""),
                                     (info.kind if info else "")) if x)
        if text:
            entry["description"] = text
        properties[prop] = entry
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": f"vlvl.bus.{group}",
              "type": "object", "properties": properties}
    return json.dumps(schema).encode()


def write_mcap(result, path, *, model=None, metadata=None):
    """Write ``result`` to an MCAP file at ``path`` and return ``path``.

    Parameters
    ----------
    result : vlvl.Result
        The run to log (a partial result of a failed run is fine).
    model : vlvl.Model, optional
        Adds variable descriptions to the schemas and the model's states and
        inputs to the ``run`` record.
    metadata : dict, optional
        Extra metadata. A value that is a dict becomes its own record
        (``{"scenario": {"name": ...}}``); other values go into the ``run``
        record. Values are stringified.
    """
    from mcap.writer import CompressionType, Writer  # the mcap package is a core dependency

    import vlvl
    names = result.names()
    groups = group_names(names)
    t = np.asarray(result.t, dtype=float)
    ns, offset = _time_ns(t)
    units = dict(getattr(result, "units", {}) or {})
    values = np.column_stack([result[n] for n in names]) if names else np.zeros((len(t), 0))
    path = os.fspath(path)
    parent = os.path.dirname(os.path.abspath(path))
    os.makedirs(parent, exist_ok=True)

    run = {"model": result.model_name, "vlvl_version": vlvl.__version__, "rows": len(t),
           "variables": len(names), "channels": len(groups),
           "t_start": float(t[0]) if len(t) else 0.0, "t_end": float(t[-1]) if len(t) else 0.0,
           "time_unit": "s (log_time in ns)", "partial": bool(result.stats.get("partial", False))}
    if offset:
        run["log_time_offset_ns"] = offset
    if model is not None:
        run["model"] = model.name
        run["states"] = ", ".join(model.states())
        run["inputs"] = ", ".join(model.inputs())
    extra_records = {}
    for key, val in (metadata or {}).items():
        if isinstance(val, dict):
            extra_records[str(key)] = {str(k): _fmt(v) for k, v in val.items()}
        else:
            run[str(key)] = val

    with open(path, "wb") as fh:
        w = Writer(fh, compression=CompressionType.ZSTD, enable_crcs=True, enable_data_crcs=True)
        w.start(profile="", library=f"vlvl {vlvl.__version__}")
        channels = []
        col = {n: k for k, n in enumerate(names)}
        for g, props in groups.items():
            sid = w.register_schema(name=f"vlvl.bus.{g}", encoding="jsonschema",
                                    data=_schema(g, props, units, model))
            cid = w.register_channel(topic=f"/{g}", message_encoding="json", schema_id=sid,
                                     metadata={"group": g})
            channels.append((cid, [p for p, _ in props], np.array([col[n] for _, n in props], dtype=int)))
        for k in range(len(t)):
            row = values[k]
            stamp = int(ns[k])
            for cid, props, idx in channels:
                msg = {p: (float(v) if math.isfinite(v) else None) for p, v in zip(props, row[idx])}
                w.add_message(channel_id=cid, log_time=stamp, publish_time=stamp, sequence=k,
                              data=json.dumps(msg, allow_nan=False).encode())
        w.add_metadata("run", {k: _fmt(v) for k, v in run.items()})
        w.add_metadata("solver_stats", {str(k): _fmt(v) for k, v in result.stats.items()})
        w.add_metadata("parameters", {str(k): _fmt(v) for k, v in result.params.items()})
        w.add_metadata("events", {f"{i + 1}": f"t={te!r}: {desc}" for i, (te, desc) in enumerate(result.events)})
        for name, rec in extra_records.items():
            w.add_metadata(name, rec)
        w.finish()
    return path
