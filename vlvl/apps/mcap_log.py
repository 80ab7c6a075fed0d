"""MCAP logs of simulation results, readable by Foxglove and the ``mcap`` tools.

Layout of a file written by :func:`write_mcap`:

* JSON channels (``jsonschema`` encoding; properties are numbers, a non-finite value of a failed
  run's partial result is ``null``), laid out by :func:`channel_layout`: with a model that has an
  output bus (a vehicle), one channel per bus group (``/bus/kinematics``, ``/bus/mass``,
  ``/bus/tanks``, ``/bus/tvc`` ...; ``/vehicle/bus/...`` for a vehicle named ``vehicle`` in a
  scenario) and one per subsystem for every other recorded variable (``/tanksAssembly``,
  ``/dryBody``; the vehicle's own small parts in ``/model``); otherwise one channel per top-level
  component (``mass.flange_a.s`` -> ``/mass``, property ``flange_a.s``; ``der(mass.s)`` -> ``/mass``,
  ``der(s)``; root-level names -> ``/model``).
* one message per result row on every channel; log and publish time are the simulation time in
  nanoseconds. Event instants appear twice (left and right limit) with the same time stamp, in that
  order (``sequence`` increases).
* metadata records ``run`` (model, vlvl version, rows, time span, ...), ``solver_stats``,
  ``parameters`` and ``events``, values stringified, plus any records passed in ``metadata``.
* chunked, indexed, with a summary and CRCs (data CRC included).

3-D playback (Foxglove): the logger draws what the model declares. Components declare frames and
shapes with ``visuals()`` (:mod:`vlvl.buses.visuals`; collected at compile time into
``model.flat.visuals``): :class:`~vlvl.vehicles.GenericVehicle` the frame ``body`` (F_S, from
``body.r_0`` and the quaternion ``body.Q``) with its body cylinder and the ``engine`` nozzle at
``r_gimbal``; each tank ``tank[k]`` at ``r_tank`` with its own shape and its pendulum masses
``tank[k].pendulum<i>`` (at ``r_m``, spheres scaled by the cube root of the mass); later legs and
TVC declare theirs. Nothing vehicle-specific lives here.

* channel ``/tf``, schema ``foxglove.FrameTransform`` (the official JSON schema of
  ``@foxglove/schemas`` 2.1.0, package data ``vlvl/apps/foxglove_schemas/``): per result row one
  transform per declared frame (parent -> frame; a rotation given as an MSL quaternion ``Q`` of the
  parent-to-frame matrix ``R`` is the frame's orientation ``R^T``: Foxglove ``(x, y, z, w) =
  (Q[1], Q[2], Q[3], Q[4])``, normalized);
* channel ``/scene``, schema ``foxglove.SceneUpdate``: one entity per frame with shapes (id = the
  frame id), sent with the first row and again only when a scaled size (rounded to 1 cm) changes;
* a metadata record ``foxglove`` (topics, frames, the vehicle's path prefix, schema source).

Time stamps (``log_time``, ``publish_time`` and the messages' ``timestamp``) are the simulation time
in ns, as for the bus channels. Without a model (``res.to_mcap(path)``) there is no output bus and
no 3-D scene: pass ``model=``.
"""
from __future__ import annotations

import json
import math
import os
import re

import numpy as np

from ..core.errors import OutputPathError, output_path, open_output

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
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": f"vlvl.{group}",
              "type": "object", "properties": properties}
    return json.dumps(schema).encode()


# ------------------------------------------------------------------ channel layout
def channel_layout(names, model=None) -> dict[str, list[tuple[str, str]]]:
    """Topic -> [(property, full name)] of the JSON channels.

    With a model that has an output bus (``model.flat.bus_ports``, e.g. a vehicle's ``bus``): one
    channel per bus group (``bus.kinematics.r_0[1]`` -> topic ``/bus/kinematics``, property
    ``r_0[1]``; ``vehicle.bus.mass.m`` -> ``/vehicle/bus/mass``); every other recorded variable goes
    to the channel of its subsystem: the component directly below the bus owner that contains it if
    that component has sub-components of its own (``/tanksAssembly``, ``/dryBody``), else the bus
    owner's channel (``/model`` at the root, ``/vehicle`` for a vehicle named so). Without a bus (or
    without a model): one channel per top-level component, as :func:`group_names`.
    """
    from .output_bus import bus_group, bus_ports
    buses = bus_ports(model) if model is not None else []
    if not buses:
        return {f"/{g}": props for g, props in group_names(names).items()}
    comps = set(getattr(model.flat, "components", {}) or {})
    owners = sorted({b.rpartition(".")[0] for b in buses}, key=len, reverse=True)

    def inner(n):
        m = _DER.match(n)
        depth = 0
        while m:
            depth, n = depth + 1, m.group(1)
            m = _DER.match(n)
        return n, depth

    out: dict[str, list[tuple[str, str]]] = {}
    for n in names:
        bg = bus_group(inner(n)[0], model)
        if bg is not None:
            group, sig = bg
            base, depth = inner(n)
            sig = base[len(group) + 1:] if base.startswith(group + ".") else sig
            for _ in range(depth):
                sig = f"der({sig})"
            out.setdefault("/" + group.replace(".", "/"), []).append((sig, n))
            continue
        base, depth = inner(n)
        owner = next((o for o in owners if o == "" or base.startswith(o + ".")), None)
        if owner is None:
            g, prop = split_name(n)
            out.setdefault(f"/{g}", []).append((prop, n))
            continue
        rest = base[len(owner) + 1:] if owner else base
        child, sep, _ = _split_top(rest)
        sub = f"{owner}.{child}" if owner else child
        if sep and any(c.startswith(sub + ".") for c in comps):
            topic, prop = "/" + sub.replace(".", "/"), rest[len(child) + 1:]
        else:
            topic, prop = "/" + (owner.replace(".", "/") if owner else ROOT_GROUP), rest
        for _ in range(depth):
            prop = f"der({prop})"
        out.setdefault(topic, []).append((prop, n))
    return out


def _split_top(name: str):
    """``("a[2]", ".", "b.c")`` of ``"a[2].b.c"`` (dots inside brackets do not split)."""
    level = 0
    for k, ch in enumerate(name):
        if ch == "[":
            level += 1
        elif ch == "]":
            level -= 1
        elif ch == "." and level == 0:
            return name[:k], ".", name[k + 1:]
    return name, "", ""


# ------------------------------------------------------------------ Foxglove 3D playback
#: Source of the Foxglove schemas shipped as package data (vlvl/apps/foxglove_schemas/*.json).
FOXGLOVE_SCHEMA_SOURCE = "@foxglove/schemas 2.1.0 (npm, MIT license), dist/jsonschema"
TF_TOPIC = "/tf"
SCENE_TOPIC = "/scene"
WORLD_FRAME = "world"
BODY_FRAME = "body"


def foxglove_schema(name: str) -> dict:
    """The official JSON schema of ``name`` (``"foxglove.FrameTransform"`` or ``"foxglove.SceneUpdate"``),
    read from the package data ``vlvl/apps/foxglove_schemas/<Name>.json``."""
    from importlib import resources
    short = name.split(".", 1)[1] if name.startswith("foxglove.") else name
    text = resources.files("vlvl.apps").joinpath("foxglove_schemas", f"{short}.json").read_text(encoding="utf-8")
    return json.loads(text)


def _stamp(ns: int) -> dict:
    return {"sec": int(ns // 1_000_000_000), "nsec": int(ns % 1_000_000_000)}


def _vec3(v) -> dict:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


_IDENTITY_Q = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}


def _transform(ns, parent, child, translation, rotation=None) -> dict:
    return {"timestamp": _stamp(ns), "parent_frame_id": parent, "child_frame_id": child,
            "translation": _vec3(translation), "rotation": dict(rotation or _IDENTITY_Q)}


def _color(c) -> dict:
    c = tuple(c) + (1.0,) * (4 - len(c))
    return {"r": float(c[0]), "g": float(c[1]), "b": float(c[2]), "a": float(c[3])}


def _entity(ns, frame, ident, *, cylinders=(), spheres=(), cubes=(), meta=None) -> dict:
    return {"timestamp": _stamp(ns), "frame_id": frame, "id": ident, "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": True,
            "metadata": [{"key": str(k), "value": str(v)} for k, v in (meta or {}).items()],
            "arrows": [], "cubes": list(cubes), "spheres": list(spheres), "cylinders": list(cylinders), "lines": [],
            "triangles": [], "texts": [], "models": []}


class _Scene:
    """Per-row FrameTransform and SceneUpdate messages from the visuals the model declares."""

    def __init__(self, visuals, result):
        self.n = len(result.t)
        names = set(result.names())
        params = dict(result.params)

        def series(path, entry):
            if isinstance(entry, (int, float, np.floating, np.integer)):
                return np.full(self.n, float(entry))
            full = f"{path}.{entry}" if path else str(entry)
            if full in names:
                return np.asarray(result[full], dtype=float)
            if full in params:
                return np.full(self.n, float(params[full]))
            return None

        frames, order = {}, []
        for path, vf in visuals:
            tr = [series(path, e) for e in vf.translation]
            rot = [series(path, e) for e in vf.rotation] if vf.rotation else None
            if any(x is None for x in tr) or (rot is not None and any(x is None for x in rot)):
                continue        # its signals are not recorded: not drawn
            shapes = []
            for sh in vf.shapes:
                scale = series(path, sh.scale_by) if sh.scale_by else None
                shapes.append((sh, scale))
            meta = {}
            for k, v in vf.meta.items():
                sv = series(path, v) if isinstance(v, str) else None
                meta[k] = sv if sv is not None else v
            frames[vf.frame] = {"path": path, "parent": vf.parent, "t": np.column_stack(tr),
                                "q": np.column_stack(rot) if rot else None, "shapes": shapes, "meta": meta}
            order.append(vf.frame)
        # keep only frames whose chain reaches the world
        def rooted(f, seen=()):
            fr = frames.get(f)
            if fr is None or f in seen:
                return False
            return fr["parent"] == WORLD_FRAME or rooted(fr["parent"], seen + (f,))
        self.order = [f for f in order if rooted(f)]
        self.frames = {f: frames[f] for f in self.order}
        scaled = [np.nanmax(np.abs(sc)) for f in self.order for _, sc in self.frames[f]["shapes"]
                  if sc is not None and np.any(np.isfinite(sc))]
        self.scale_max = max(scaled) if scaled and max(scaled) > 0 else 1.0
        body = self.frames.get(BODY_FRAME)
        self.vehicle_prefix = (body["path"] + ".") if body and body["path"] else ""
        self._last = None

    def __bool__(self):
        return bool(self.order)

    def frame_ids(self) -> list[str]:
        return [WORLD_FRAME] + self.order

    def transforms(self, k, ns) -> list[dict]:
        out = []
        for f in self.order:
            fr = self.frames[f]
            r = fr["t"][k]
            if not np.all(np.isfinite(r)):
                continue
            rot = None
            if fr["q"] is not None:
                q = fr["q"][k]
                qn = float(np.linalg.norm(q))
                if not (np.all(np.isfinite(q)) and qn > 0.0):
                    continue
                q = q / qn
                # MSL: R = from_Q(Q) maps parent to frame coordinates; its transpose, the frame's
                # orientation in the parent (Foxglove's rotation), is the Hamilton rotation (Q[1..3], Q[4])
                rot = {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])}
            out.append(_transform(ns, fr["parent"], f, r, rot))
        return out

    def _geometry(self, k):
        geo = []
        for f in self.order:
            for sh, sc in self.frames[f]["shapes"]:
                if sc is None:
                    geo.append(None)
                else:
                    v = sc[k] if math.isfinite(sc[k]) else 0.0
                    geo.append(round(float(sh.size[0]) * (max(v, 0.0) / self.scale_max) ** (1.0 / 3.0), 2))
        return tuple(geo)

    def scene(self, k, ns) -> dict | None:
        """SceneUpdate of row ``k`` if the geometry changed since the last one sent, else ``None``."""
        geo = self._geometry(k)
        if geo == self._last:
            return None
        self._last = geo
        entities, s = [], 0
        for f in self.order:
            fr = self.frames[f]
            cyl, sph, cub = [], [], []
            for sh, _ in fr["shapes"]:
                g = geo[s]
                s += 1
                off = np.asarray(sh.offset, dtype=float)
                if sh.kind in ("cylinder", "cone"):
                    d, length = float(sh.size[0]), float(sh.size[1])
                    pos = off + np.array([0.0, 0.0, 0.5 * length * (1.0 if sh.direction >= 0 else -1.0)])
                    top = 0.0 if sh.kind == "cone" else 1.0
                    # a cone's apex is at the offset (nozzle throat at the gimbal), its base away from it
                    bottom, topscale = ((top, 1.0) if sh.direction >= 0 else (1.0, top)) if sh.kind == "cone" \
                        else (1.0, 1.0)
                    cyl.append({"pose": {"position": _vec3(pos), "orientation": dict(_IDENTITY_Q)},
                                "size": {"x": d, "y": d, "z": length}, "bottom_scale": bottom,
                                "top_scale": topscale, "color": _color(sh.color)})
                elif sh.kind == "sphere":
                    d = max(g, 0.02) if g is not None else float(sh.size[0])
                    sph.append({"pose": {"position": _vec3(off), "orientation": dict(_IDENTITY_Q)},
                                "size": _vec3((d, d, d)), "color": _color(sh.color)})
                else:
                    cub.append({"pose": {"position": _vec3(off), "orientation": dict(_IDENTITY_Q)},
                                "size": _vec3(sh.size), "color": _color(sh.color)})
            if not (cyl or sph or cub):
                continue
            meta = {}
            for key, v in fr["meta"].items():
                meta[key] = (float(v[k]) if math.isfinite(v[k]) else "nan") if isinstance(v, np.ndarray) else v
            entities.append(_entity(ns, f, f, cylinders=cyl, spheres=sph, cubes=cub, meta=meta))
        return {"deletions": [], "entities": entities}


def write_mcap(result, path, *, model=None, metadata=None, geometry=None, foxglove=True):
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
    geometry : list, optional
        Extra 3-D playback frames: ``(component path, VisualFrame)`` pairs added to those the model
        declares (:mod:`vlvl.buses.visuals`).
    foxglove : bool
        Write the ``/tf`` and ``/scene`` channels when the model declares visuals (default True).
    """
    from mcap.writer import CompressionType, Writer  # the mcap package is a core dependency

    import vlvl
    names = result.names()
    groups = channel_layout(names, model)
    t = np.asarray(result.t, dtype=float)
    ns, offset = _time_ns(t)
    units = dict(getattr(result, "units", {}) or {})
    values = np.column_stack([result[n] for n in names]) if names else np.zeros((len(t), 0))
    path = os.fspath(output_path(path, "MCAP log"))
    parent = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(parent, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(f"cannot write the MCAP log '{path}': cannot create folder '{parent}' "
                              f"({exc.strerror or exc})") from exc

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

    with open_output(path, "wb", what="MCAP log") as fh:
        w = Writer(fh, compression=CompressionType.ZSTD, enable_crcs=True, enable_data_crcs=True)
        w.start(profile="", library=f"vlvl {vlvl.__version__}")
        channels = []
        col = {n: k for k, n in enumerate(names)}
        for topic, props in groups.items():
            g = topic[1:].replace("/", ".")
            sid = w.register_schema(name=f"vlvl.{g}", encoding="jsonschema",
                                    data=_schema(g, props, units, model))
            cid = w.register_channel(topic=topic, message_encoding="json", schema_id=sid,
                                     metadata={"group": g})
            channels.append((cid, [p for p, _ in props], np.array([col[n] for _, n in props], dtype=int)))
        visuals = list(getattr(model.flat, "visuals", []) or []) if model is not None else []
        visuals += list(geometry or [])
        fox = _Scene(visuals, result) if (foxglove and visuals) else None
        fox = fox if fox else None
        if fox is not None:
            tf_sid = w.register_schema(name="foxglove.FrameTransform", encoding="jsonschema",
                                       data=json.dumps(foxglove_schema("foxglove.FrameTransform")).encode())
            tf_cid = w.register_channel(topic=TF_TOPIC, message_encoding="json", schema_id=tf_sid)
            sc_sid = w.register_schema(name="foxglove.SceneUpdate", encoding="jsonschema",
                                       data=json.dumps(foxglove_schema("foxglove.SceneUpdate")).encode())
            sc_cid = w.register_channel(topic=SCENE_TOPIC, message_encoding="json", schema_id=sc_sid)
            tf_seq = sc_seq = 0
        for k in range(len(t)):
            row = values[k]
            stamp = int(ns[k])
            for cid, props, idx in channels:
                msg = {p: (float(v) if math.isfinite(v) else None) for p, v in zip(props, row[idx])}
                w.add_message(channel_id=cid, log_time=stamp, publish_time=stamp, sequence=k,
                              data=json.dumps(msg, allow_nan=False).encode())
            if fox is not None:
                scene = fox.scene(k, stamp)
                if scene is not None:
                    w.add_message(channel_id=sc_cid, log_time=stamp, publish_time=stamp, sequence=sc_seq,
                                  data=json.dumps(scene, allow_nan=False).encode())
                    sc_seq += 1
                for tf in fox.transforms(k, stamp):
                    w.add_message(channel_id=tf_cid, log_time=stamp, publish_time=stamp, sequence=tf_seq,
                                  data=json.dumps(tf, allow_nan=False).encode())
                    tf_seq += 1
        if fox is not None:
            w.add_metadata("foxglove", {"tf_topic": TF_TOPIC, "scene_topic": SCENE_TOPIC,
                                        "frames": ", ".join(fox.frame_ids()), "vehicle_prefix": fox.vehicle_prefix,
                                        "scene_updates": str(sc_seq), "schemas": FOXGLOVE_SCHEMA_SOURCE})
        w.add_metadata("run", {k: _fmt(v) for k, v in run.items()})
        w.add_metadata("solver_stats", {str(k): _fmt(v) for k, v in result.stats.items()})
        w.add_metadata("parameters", {str(k): _fmt(v) for k, v in result.params.items()})
        w.add_metadata("events", {f"{i + 1}": f"t={te!r}: {desc}" for i, (te, desc) in enumerate(result.events)})
        for name, rec in extra_records.items():
            w.add_metadata(name, rec)
        w.finish()
    return path
