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

3D playback (Foxglove), when the result comes from a vehicle (it records
``<prefix>body.r_0[1..3]`` and ``<prefix>body.Q[1..4]``, ``prefix`` e.g. ``""`` for a
bare ``Callisto`` or ``"vehicle."`` in the ``callisto-slosh`` scenario), see
:func:`vehicle_frames`:

* channel ``/tf``, schema ``foxglove.FrameTransform`` (the official JSON schema of
  ``@foxglove/schemas``, JSON messages): per result row ``world -> body``
  (translation ``body.r_0``, rotation = the orientation of F_S in the world, i.e.
  ``R^T`` for MSL's world-to-body ``R``; with MSL's ``Q = [n sin(phi/2); cos(phi/2)]``
  this is the Foxglove quaternion ``(x, y, z, w) = (Q[1], Q[2], Q[3], Q[4])``,
  normalized), ``body -> tank[k]`` (translation ``tanksAssembly.tank[k].r_tank``,
  identity rotation) and ``tank[k] -> tank[k].pendulum<i>`` (translation
  ``tanksAssembly.tank[k].pendulum<i>.r_m``: the pendulum mass position in the tank
  frame; identity rotation) and, for a vehicle with legs, ``body -> leg[k].foot``
  (translation ``legsAssembly.leg[k].r_foot``, the foot in F_S; identity rotation);
* channel ``/scene``, schema ``foxglove.SceneUpdate``: the vehicle body (cylinder
  along ``z_S`` from the base, 13 m x 1.1 m unless ``<prefix>height`` /
  ``<prefix>diameter`` are recorded parameters or ``geometry=`` says otherwise), the
  tanks (cylinders from ``r_tank`` up, length = fill height of the full tank =
  ``fill / fillFraction``) and the pendulum masses (spheres, radius scaled by the
  cube root of the mass, the largest 0.8 of the tank radius, rounded to 1 cm) and
  the feet of the legs (spheres of 0.15 m radius on the ``leg[k].foot`` frames);
  sent with the first row and again only when the geometry (a rounded radius)
  changes;
* a metadata record ``foxglove`` (topics, frames, schema source).

Time stamps (``log_time``, ``publish_time`` and the messages' ``timestamp``) are
the simulation time in ns, as for the bus channels.
"""
from __future__ import annotations

import base64
import json
import math
import os
import re
import zlib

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
    schema = {"$schema": "https://json-schema.org/draft/2020-12/schema", "title": f"vlvl.bus.{group}",
              "type": "object", "properties": properties}
    return json.dumps(schema).encode()


# ------------------------------------------------------------------ Foxglove 3D playback
#: Source of the embedded Foxglove schemas (also vendored as tests/apps/data/foxglove/*.json).
FOXGLOVE_SCHEMA_SOURCE = "@foxglove/schemas 2.1.0 (npm, MIT license), dist/jsonschema"
TF_TOPIC = "/tf"
SCENE_TOPIC = "/scene"
WORLD_FRAME = "world"
BODY_FRAME = "body"

# The official JSON schemas (compact JSON, zlib, base64) of @foxglove/schemas 2.1.0.
_FOXGLOVE_SCHEMAS_Z = {
    "foxglove.FrameTransform": (
        "eNqtVE2L2zAQ/SvCFNqAkzjdw7KBHAr9uBVaQnvohkWxx45aW3IlOXay5L93JH9EsXfXaalPkvXm6c0bzTx6mukUvKUXiypJxR5m"
        "HyXNYC0pV7GQmed7EahQslwzwRH3juj2jGxBlwCc6FIQCTFI4CGQ2BAowji5eU9UTkOYkfUOnLgIYsYRovFvLhQz1ITyiAjJgGtq"
        "9yImlIQ7lkY1IymZ3iEpJTnFi3T9F6kNbVrHZJhATYtMCbMkZufSSDDgPeoRtYCarQ6olUrRaAh3lCdnRldbn5ZKUWAGTKuW6p7f"
        "8w8VzfIU1NJspuQ7plD70Ah+U60WPjmsAp8cV8HEmsAivIfpw1kGooIzyiflajHxjRGCoXKqe4CJ8b6vL6O5Min3b2ygF56OiH3r"
        "iKXkLphGkEhwbGu8MLzHKa2Y6gmc3Qa3Jgu7GGSyuD6TqcXevJAKvt9Xocgy/IOP9xNwkFRDRLYHstM6V8v5PME8i+0MUfO2CbrF"
        "VEW/kEIfctMjYvsTQo37XIocpGagvOUjthC+d42FtpsetO0vAxpEKgidGLQAEpCIyhhnWZF5y+Dke3wchWu02a7v2u906rfuutVp"
        "32/X4YirLXuwlj2wyLlNacl4MpgCn00hmi5w/TZktlb/yOXU2VA5r682ujervqHHQt4MKN2ZgHXNBbctXt/RZe7jLMglKNNuPLmc"
        "RkM9r9vGfu6dvfxIKscIXmRbW8FL1dVZq0n+MB5xuIw4jkcc3QgMkfC7YBKwTD9QornU0GzMSdPNTxr/pcAuktwc92/42g3PvzF+"
        "ZLo+Yfn/cXxP0wKudrtDX+V0hy7H0WWLfrYmhmbTPz6PnmETDzrxsp+cCm9OfwDx/sLE"
    ),
    "foxglove.SceneUpdate": (
        "eNrtXOtvGzcS/1cI4YDKqCU7SXvA+ZvjpKlxTuKLnRS41LCoXUrihbvcklw9XPh/v5nhPqWVJfmRw7nbD2myS84M5/kjd8Q/O046"
        "JTpHnZGej5Weiv5FIGLxOQm5E539TihsYGTipI5h0HHMUnrDnGZuIpiIYb4UloXSJoovRMhkzDh79YZZpAMU/hboKIJxMP0dPDEw"
        "O2TDBZs4l9ijg4OxdJN02IdRB7kMxV96NvwGJNwiQRH18D8icPDvxOhEGOTbOfoTRFQC5aN/ZEO5MXwBI6UTkX/euMy3KP7iTUZg"
        "ZbknIDmPQ1ysERHMYokRU6lTqxYsSYdK2gksJlfCRkmdjIR1PEoqkhZDcwlx0MpMK4LKHBk7MRYGRkUyllEadY4Ob/c78eZR8Hc+"
        "93//R/7f7e3yui9zOZkekZlzFffZxxiWHnEXTGQ8Ls0vuFFSGBjMY/hDWlaslc2kUmyYERFhv3Ob62k7s1zi2BUR4SFKl0vGeED/"
        "A1OB2kbaRDBFx+LjqHP0teTz/vjy5NfTD++uT9/A+wCcxpFW6sSJs/AOPpfWFUtdMGQBjy2PMAYSGeCSHZtwS8/BalMZgk8MZDiA"
        "hZacj8/OSo4v1nDkoKk6R1TuCs/O7RXoUIYVY1tnYM6Kmk5DpDJC08wmMpiwKLXO24/JERvg7AEDcw0qmhmAiYC+EX+k0gjg8rXi"
        "uZntiP3ViueQ+UrJwRre6mjzIkzuGaar2YhNpU05qEwJzDD11NNnkK0yq0V8gR4IOSbRFqwDjhOlyslEoclkBHJNQVyvIjSCnXAj"
        "Sq2PDP4Js4wYCSPiQPSfb7B7naHFaNnX2/jZLysK6uzuoRC1FQHAfrn5KIMYAQUmgBiJF2gzGLs2JGdQUspnGIqUdJQcCVL4HQYJ"
        "UyhQvhZsY5THNMSZiMcgN1oBhGRdIxRHv8QoGhTeNNhjfOSKeC71BT6rUxWin/PUaYhxGYArL7LSFfbZv4XRbMpVKiBSQnjrhG0g"
        "AOM5RBLElhxCfKTwUjHpMEtkNoAAMrV07h1F6eCbqJp8qLUSfLWu/jYRwNY08P4mRAK8LANaZAeMaRw2knNg6+OwO+LKij0UYqSV"
        "0jM/gt7ZRAToTYRDBrkDDxjkZ1gCKgJXUSp2hbYzqdjDNUXCcYA6fKd09U+x+IIKPufSNOSrb2LhnROXyK3VgSQ4REbZmFFg9uZ4"
        "AglQek9x42gSdiXbI6OcxGqOPw5DiX+FxJtaYXpFzcs1Vl1ZEYp5UIN81lehIfqW/CMV5EKgWz3brTYc45TzPH03qLtI7ei4RliU"
        "AQorQBTitlHhWCwaOZ/ji2V+8JD0kudR4vEDRBiH+EEYqY0ECfjKmD7zSRBzWWVIBKFjy1Es0ZBbbB4QP84BcxtBqKe/zUqkF7Nh"
        "NV9ghjavGhYEDCHOY01qy2mgBFhkE8gEGxnPKxaN02goVsNi7utyjHsEcITF5hmL+oybzTNuqjOWvH3eQaZIBn29YoFGZf0rBb82"
        "cdN2oXxVKq1q0EfXm4/QbXVWjN5KX8Xo2ebRs3z0Ws0imavl14VT1rWOVgD8NXLXiiriZv6VyllEC1HoFKRCCdkdrLOZ2Jts5Bpy"
        "E8HDBwmGBApCDxUrJxZopU2jv57Qm9WdLTytkdrokVvI+CkvZZDb3UyImB1S4nuBIo43z39ncM5aCsPNFF7j1LUE+GYCxyqZ8HUU"
        "lvwXZ2NJHXaQdJN7Y5zXXHnFHesOtewVuWEbirAvCcXehZwgHe64uzqBGfcpoAxZIf7CAsTjcaq4wcE2euKaChu7SgyQFGsqK75r"
        "y2JbFp9XWZQ3YidfvYAJ9WhRGo+WOJ5zzKV9fo76oEq4VdJoC+E9CyE67/qKhrVoqaDZZCLMrgeGNOdeRc2zw7ImlJKJ1TL8ruUs"
        "47+moPm3bUlrS1pb0lg3h8h7y8HT1rc76tuWOaStcE9S4XxpWt60LZSMQ2F23Lhls+63ecsm7/s652RQeYTfYEwaB3R6G+hYfN8d"
        "XSbH2l1d9r7PLvHgXnHHRpBku3aP4Qc7kCoR+GmDNqTZ8f5NDzNBe0baVs62corlQPrBsqFOIWTADkM9f36+OtTO6ejaBlyJzXQP"
        "ey/2GX0BLlpfls5da4pD0pSAWDcCz73Zy3NO9iqbU9Mwdr/o5EkEArq5NHxekQafrxHlYdvljHULKJ4WUNR8uOo+d+ym80JaRxvw"
        "cMf99BnMuN9uWhhqXhrlHy4BTMTgHL77zwuysYdmXZsYStXYF/bG8BkV4kIsiIHUCmouyZmu9oWdnX54e31x+en0/I62sJNiAUgI"
        "FjjGriN7xChIX/Re7rN+v7/PunHvxV4vrrV/EYOzjx/P72gCO1HUnJRotRjreB3ZfRb3Dhton15clrRfrrTZQNRPZYjdUk3Cv+y9"
        "2mc/9X4mVr69bDdY99HIsSSYRkqu9VgUPUG+x6IFYi0Qe1ZAzE1k8A2c3m7xQRhjrxyPKA4T+bWMp9xIjl3SG7unToverVnWRzUo"
        "KFIvJ886mrB6oB1hMpaiBB4qm3U40Uav1iw100bhjk8bwAdEHisXiWd9G08oreM+jAHbEACAcDY8b8jqUNbAXL9ThaHIfdVUWiik"
        "l8rKUwZ2vvSCyQ4h3jh3y2BvmHtn2DdkPpudfKFVMAPfB9tdaCXRAxDhVaomkpxNwBeJcJ+djmNt0GdGbECDvdfFOu6JKHGLfgsH"
        "HwwHM+PteCjUaNXjzKIQL5/evT5Gk0bctTZ6BBstxSH2QlLK8rZjXYiQIir2fdPjhE8rfeW+7QObUwc+cQ72qBmS2nM3APU7u8Mb"
        "KobA1sFsQ5hzo5UWQcydM3KYOuoI4gu7n/UYBzymZk0Ep0CATzWkiTBNFJYhysrFRGz/7P8e/x6fjpgGAO58r3CmAdyRzHECNXQD"
        "6MjJ4nEepJBQjHiq8CmoCTu84RkaAOyD7f3A21esBdL4egjgOIPGH3ovropclSmPdWd03PoBqeBz7wIIUYvl562rew2/ePC7i2wj"
        "Vpbs1YpdFL084xbBWxpy1VsICdQ3Zw7pjdWOG7TLbNYZVOd7btQcbehz7mgweJoaOkpwUvkdWynd4x4IlzuHUoJ299DuHv4qu4cW"
        "MX93xPwF1xn436cVKDdPPlimwLdBhVi8OG6nFKTWLEElmJ66hz06lnnVy49M9p4Eb9sJT1rA3QLu1kZrAfcUFCjmVcRdHGq0iPv/"
        "C3FnUPs+YDrHwD5TL6FqMd+xvF7CjHshaWTFFB8K9V2bJojtUM/XNU3g+42/MSMi0mZv/ZEgPp8veonisW9LHCk9s/74rzdH7/hx"
        "3vZVtID8eQHyIaTKoeZm118yUwQVv6HGvOkw71nRr3AYVH+9zNUMkr7/ZF89Ti9+gzzSsbsu+jzu1MMvMNSf+HcnQo4nBFjB6fzn"
        "PswEIN7eo31xKCT7n39xeFAHAyqlRWaPgMxIkRt/bo6VdV3dL8Ou6vdNx205MCCeDWAA47COASIdgiPuBALe45R7oQDIs8QPYgIR"
        "ieYh3S4ADgyoDmSDNM0V+/zpzOO0oQhxAF018FQna16e9lStLeJ/mebIor1u6+5InIG12PnjGJ4kapF30PkAan9csOsJltcbHlwB"
        "EWNg53dNowk1ICxoz64eo/rWlbsLbvVGI2RFVqzfn5PbKrZOcLo2C29fijBLSQBgZfXKNouaKg5UN7I7HaykRm3GBVgMad+PGQ9k"
        "Kusn3jhH8HUAhAZYMQdYKQeV244q56B0bU8o+XXROHgn26/vcTDDQVfd/D7CUEyFQgfsR/oGMAkH+D4+EHHv88VBqAN78JsYHvx6"
        "eXl+8JpbGdhrPbqmf74/ff+WGFv6UVKhG7+YruiP+2xA/zgYKzfqDUFTZjHY67NPmXEpUPzyIDyKe3Uq6ictgE4ye9vs+AVquaEL"
        "ePLlECXSWIUQ6WfpSqNCMwFALkgQb+NAY38w+g634u8/rSjtbW1dO9mHnVbXV/k0PiitNiguB8LvkuAL+VVVHq9n1/5RIzSefK1D"
        "k/X+2JUI8X5Z85ZMNat4kpBgDVDecTlecWUa3X5WuXNs6ZKsyv1Sxd1H+Q0O5Q9fqz8Pypt3q9+J89OtAuFucyMfD0N/dQPd5bWy"
        "mvI6zcqVfVe3/wXwW/6D"
    ),
}


def foxglove_schema(name: str) -> dict:
    """The official JSON schema of ``name`` (``"foxglove.FrameTransform"`` or ``"foxglove.SceneUpdate"``)."""
    return json.loads(zlib.decompress(base64.b64decode(_FOXGLOVE_SCHEMAS_Z[name])))


def _param_vec(params: dict, base: str):
    try:
        return [float(params[f"{base}[{i}]"]) for i in (1, 2, 3)]
    except KeyError:
        return None


def vehicle_frames(names, params=None) -> dict | None:
    """The frame tree of a vehicle result, or ``None`` if ``names`` has no ``body.r_0``/``body.Q``.

    Returns ``{"prefix", "r_0": [3 names], "Q": [4 names], "tanks": [{"index", "frame",
    "path", "r_tank", "pendula": [{"frame", "r_m": [3 names], "m": name or None}]}]}``.
    The vehicle with the shortest prefix wins if there are several.
    """
    params = dict(params or {})
    have = set(names)
    prefixes = []
    for n in names:
        if not n.endswith("body.r_0[1]"):
            continue
        p = n[:-len("body.r_0[1]")]
        if p and not p.endswith("."):
            continue
        if all(f"{p}body.r_0[{i}]" in have for i in (1, 2, 3)) and all(f"{p}body.Q[{i}]" in have for i in (1, 2, 3, 4)):
            prefixes.append(p)
    if not prefixes:
        return None
    p = min(prefixes, key=lambda x: (x.count("."), len(x)))
    tank_re = re.compile(r"^" + re.escape(p) + r"tanksAssembly\.tank\[(\d+)\]\.r_tank\[1\]$")
    tanks = []
    for key in params:
        m = tank_re.match(key)
        if not m:
            continue
        k = int(m.group(1))
        path = f"{p}tanksAssembly.tank[{k}]"
        r_tank = _param_vec(params, f"{path}.r_tank")
        if r_tank is None:
            continue
        pendula = []
        i = 1
        while all(f"{path}.pendulum{i}.r_m[{j}]" in have for j in (1, 2, 3)):
            mname = f"{path}.pendulum{i}.m"
            pendula.append({"frame": f"tank[{k}].pendulum{i}",
                            "r_m": [f"{path}.pendulum{i}.r_m[{j}]" for j in (1, 2, 3)],
                            "m": mname if mname in have else None})
            i += 1
        tanks.append({"index": k, "frame": f"tank[{k}]", "path": path, "r_tank": r_tank, "pendula": pendula})
    tanks.sort(key=lambda d: d["index"])
    legs = []
    k = 1
    while all(f"{p}legsAssembly.leg[{k}].r_foot[{j}]" in have for j in (1, 2, 3)):
        legs.append({"index": k, "frame": f"leg[{k}].foot",
                     "r_foot": [f"{p}legsAssembly.leg[{k}].r_foot[{j}]" for j in (1, 2, 3)]})
        k += 1
    return {"prefix": p, "r_0": [f"{p}body.r_0[{i}]" for i in (1, 2, 3)],
            "Q": [f"{p}body.Q[{i}]" for i in (1, 2, 3, 4)], "tanks": tanks, "legs": legs}


def _stamp(ns: int) -> dict:
    return {"sec": int(ns // 1_000_000_000), "nsec": int(ns % 1_000_000_000)}


def _vec3(v) -> dict:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


_IDENTITY_Q = {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
_TANK_COLORS = [(0.25, 0.45, 0.95), (0.95, 0.55, 0.15), (0.30, 0.75, 0.35), (0.70, 0.35, 0.85)]


def _transform(ns, parent, child, translation, rotation=None) -> dict:
    return {"timestamp": _stamp(ns), "parent_frame_id": parent, "child_frame_id": child,
            "translation": _vec3(translation), "rotation": dict(rotation or _IDENTITY_Q)}


def _cylinder(z0, length, diameter, color, alpha) -> dict:
    return {"pose": {"position": {"x": 0.0, "y": 0.0, "z": float(z0 + 0.5 * length)}, "orientation": dict(_IDENTITY_Q)},
            "size": {"x": float(diameter), "y": float(diameter), "z": float(length)},
            "bottom_scale": 1.0, "top_scale": 1.0,
            "color": {"r": color[0], "g": color[1], "b": color[2], "a": alpha}}


def _entity(ns, frame, ident, *, cylinders=(), spheres=(), meta=None) -> dict:
    return {"timestamp": _stamp(ns), "frame_id": frame, "id": ident, "lifetime": {"sec": 0, "nsec": 0},
            "frame_locked": True,
            "metadata": [{"key": str(k), "value": str(v)} for k, v in (meta or {}).items()],
            "arrows": [], "cubes": [], "spheres": list(spheres), "cylinders": list(cylinders), "lines": [],
            "triangles": [], "texts": [], "models": []}


def _first_finite(x, default):
    x = np.asarray(x, dtype=float)
    ok = x[np.isfinite(x)]
    return float(ok[0]) if ok.size else default


class _Foxglove:
    """Per-row FrameTransform and SceneUpdate messages of a vehicle result."""

    def __init__(self, frames, result, params, geometry):
        geometry = dict(geometry or {})
        p = frames["prefix"]
        try:
            from ..vehicles.callisto import CALLISTO_DIAMETER, CALLISTO_HEIGHT
        except ImportError:  # pragma: no cover - the vehicles library is part of vlvl
            CALLISTO_HEIGHT, CALLISTO_DIAMETER = 13.0, 1.1  # noqa: N806
        self.frames = frames
        self.length = float(geometry.get("body_length", params.get(f"{p}height", params.get(f"{p}length",
                                                                                              CALLISTO_HEIGHT))))
        self.diameter = float(geometry.get("body_diameter", params.get(f"{p}diameter", CALLISTO_DIAMETER)))
        tank_radius = geometry.get("tank_radius", max(0.5 * self.diameter - 0.03, 0.5 * 0.9 * self.diameter))
        names = set(result.names())
        self.r0 = np.column_stack([result[n] for n in frames["r_0"]])
        self.Q = np.column_stack([result[n] for n in frames["Q"]])
        self.tanks = []
        pend_masses = []
        for tk in frames["tanks"]:
            path = tk["path"]
            R = float(tank_radius[tk["index"]] if isinstance(tank_radius, dict) else tank_radius)
            R = float(params.get(f"{path}.radius", R))
            length = None
            if f"{path}.fill" in names and f"{path}.fillFraction" in names:
                ff = np.asarray(result[f"{path}.fillFraction"], dtype=float)
                fill = np.asarray(result[f"{path}.fill"], dtype=float)
                ok = np.isfinite(ff) & np.isfinite(fill) & (ff > 1e-9)
                if ok.any():
                    length = float(fill[ok][0] / ff[ok][0])
            if length is None:
                length = float(params.get(f"{path}.length", 1.0))
            pend = []
            for pd in tk["pendula"]:
                r_m = np.column_stack([result[n] for n in pd["r_m"]])
                m = np.asarray(result[pd["m"]], dtype=float) if pd["m"] else np.ones(len(result.t))
                pend.append((pd["frame"], r_m, m))
                pend_masses.append(m[np.isfinite(m)])
            self.tanks.append((tk, R, length, pend))
        self.feet = [(lg["frame"], np.column_stack([result[n] for n in lg["r_foot"]]))
                     for lg in frames.get("legs", [])]
        allm = np.concatenate(pend_masses) if pend_masses else np.zeros(0)
        self.m_max = float(allm.max()) if allm.size and allm.max() > 0 else 1.0
        self._last_geometry = None

    def frame_ids(self) -> list[str]:
        out = [WORLD_FRAME, BODY_FRAME]
        for tk, _, _, pend in self.tanks:
            out.append(tk["frame"])
            out += [f for f, _, _ in pend]
        out += [f for f, _ in self.feet]
        return out

    def transforms(self, k, ns) -> list[dict]:
        """FrameTransform messages of row ``k`` (none for a non-finite body pose)."""
        r0, q = self.r0[k], self.Q[k]
        qn = float(np.linalg.norm(q))
        if not (np.all(np.isfinite(r0)) and np.all(np.isfinite(q)) and qn > 0.0):
            return []
        q = q / qn
        # MSL: R = from_Q(Q) maps world to body; its transpose, the body orientation in the world
        # (what Foxglove's parent -> child rotation is), is the Hamilton rotation of (Q[1..3], Q[4])
        out = [_transform(ns, WORLD_FRAME, BODY_FRAME, r0,
                          {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])})]
        for tk, _, _, pend in self.tanks:
            out.append(_transform(ns, BODY_FRAME, tk["frame"], tk["r_tank"]))
            for frame, r_m, _ in pend:
                if np.all(np.isfinite(r_m[k])):
                    out.append(_transform(ns, tk["frame"], frame, r_m[k]))
        for frame, r_foot in self.feet:
            if np.all(np.isfinite(r_foot[k])):
                out.append(_transform(ns, BODY_FRAME, frame, r_foot[k]))
        return out

    def _geometry(self, k):
        spheres = []
        for _, R, _, pend in self.tanks:
            for _, _, m in pend:
                mk = m[k] if math.isfinite(m[k]) else 0.0
                spheres.append(round(0.8 * R * (max(mk, 0.0) / self.m_max) ** (1.0 / 3.0), 2))
        return tuple(spheres)

    def scene(self, k, ns) -> dict | None:
        """SceneUpdate of row ``k`` if the geometry changed since the last one sent, else ``None``."""
        geo = self._geometry(k)
        if geo == self._last_geometry:
            return None
        self._last_geometry = geo
        entities = [_entity(ns, BODY_FRAME, "vehicle",
                            cylinders=[_cylinder(0.0, self.length, self.diameter, (0.75, 0.75, 0.78), 0.25)],
                            meta={"length_m": self.length, "diameter_m": self.diameter})]
        s = 0
        for j, (tk, R, length, pend) in enumerate(self.tanks):
            color = _TANK_COLORS[j % len(_TANK_COLORS)]
            entities.append(_entity(ns, tk["frame"], tk["frame"],
                                    cylinders=[_cylinder(0.0, length, 2.0 * R, color, 0.4)],
                                    meta={"radius_m": R, "length_m": length, "path": tk["path"]}))
            for frame, _, m in pend:
                radius = max(geo[s], 0.01)
                s += 1
                sphere = {"pose": {"position": _vec3((0.0, 0.0, 0.0)), "orientation": dict(_IDENTITY_Q)},
                          "size": _vec3((2 * radius, 2 * radius, 2 * radius)),
                          "color": {"r": 0.9, "g": 0.15, "b": 0.1, "a": 1.0}}
                entities.append(_entity(ns, frame, frame, spheres=[sphere],
                                        meta={"mass_kg": float(m[k]) if math.isfinite(m[k]) else "nan"}))
        for frame, _ in self.feet:
            foot = {"pose": {"position": _vec3((0.0, 0.0, 0.0)), "orientation": dict(_IDENTITY_Q)},
                    "size": _vec3((0.3, 0.3, 0.3)), "color": {"r": 0.2, "g": 0.2, "b": 0.22, "a": 1.0}}
            entities.append(_entity(ns, frame, frame, spheres=[foot], meta={"kind": "leg foot"}))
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
    geometry : dict, optional
        3D playback geometry overrides: ``body_length``, ``body_diameter`` (m) and
        ``tank_radius`` (m, a number or ``{k: radius}``).
    foxglove : bool
        Write the ``/tf`` and ``/scene`` channels of a vehicle result (default True).
    """
    from mcap.writer import CompressionType, Writer  # the mcap package is a core dependency

    import vlvl
    names = result.names()
    groups = group_names(names)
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
        for g, props in groups.items():
            sid = w.register_schema(name=f"vlvl.bus.{g}", encoding="jsonschema",
                                    data=_schema(g, props, units, model))
            cid = w.register_channel(topic=f"/{g}", message_encoding="json", schema_id=sid,
                                     metadata={"group": g})
            channels.append((cid, [p for p, _ in props], np.array([col[n] for _, n in props], dtype=int)))
        frames = vehicle_frames(names, result.params) if foxglove else None
        fox = _Foxglove(frames, result, dict(result.params), geometry) if frames else None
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
                                        "frames": ", ".join(fox.frame_ids()), "vehicle_prefix": frames["prefix"],
                                        "scene_updates": str(sc_seq), "schemas": FOXGLOVE_SCHEMA_SOURCE})
        w.add_metadata("run", {k: _fmt(v) for k, v in run.items()})
        w.add_metadata("solver_stats", {str(k): _fmt(v) for k, v in result.stats.items()})
        w.add_metadata("parameters", {str(k): _fmt(v) for k, v in result.params.items()})
        w.add_metadata("events", {f"{i + 1}": f"t={te!r}: {desc}" for i, (te, desc) in enumerate(result.events)})
        for name, rec in extra_records.items():
            w.add_metadata(name, rec)
        w.finish()
    return path
