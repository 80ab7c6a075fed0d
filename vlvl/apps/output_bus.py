"""The output bus of a compiled model and name selection by pattern (shared by the FMU export, the
CSV writer and the MCAP logger).

Output bus. The signals recorded under a bus port of the root component (``bus.kinematics.r_0[1]``,
``bus.tanks.theta1_norm[2,1]`` ...; for a vehicle, its :class:`~vlvl.buses.VehicleBus`) plus the
root's declared outputs. Groups are the second name segment (``bus.kinematics``, ``bus.mass``,
``bus.tanks``, ``bus.tvc``, ``bus.legs``, ``bus.contact``).

Patterns. A pattern selects recorded names:

* an exact name (``body.r_0[3]``);
* a prefix at a name boundary: ``bus.mass`` selects ``bus.mass.m``, ``bus.mass.I[1]`` ...;
  ``body.r_0`` selects ``body.r_0[1..3]``;
* a glob with ``*`` (any characters, dots included) and ``?`` (one character); brackets are
  literal (``tanksAssembly.tank[*].pendulum1.theta[1]``).
"""
from __future__ import annotations

import re

from ..core import VlvlError


def _pattern_regex(pattern: str):
    out = []
    for ch in pattern:
        out.append(".*" if ch == "*" else "." if ch == "?" else re.escape(ch))
    return re.compile("^" + "".join(out) + "$")


def match_names(patterns, names, *, what: str = "name") -> list[str]:
    """Names (in the order of ``names``) selected by any of ``patterns``; a pattern that selects
    nothing is a :class:`~vlvl.VlvlError` naming it (with close names)."""
    if isinstance(patterns, str):
        patterns = [patterns]
    names = list(names)
    chosen = set()
    for pat in patterns:
        pat = str(pat).strip()
        if not pat:
            raise VlvlError(f"empty {what} pattern")
        if "*" in pat or "?" in pat:
            rx = _pattern_regex(pat)
            hit = {n for n in names if rx.match(n)}
        else:
            hit = {n for n in names if n == pat or n.startswith(pat + ".") or n.startswith(pat + "[")}
        if not hit:
            import difflib
            close = difflib.get_close_matches(pat, names, n=3, cutoff=0.6)
            raise VlvlError(f"{what} pattern '{pat}' matches nothing" +
                            (f"; did you mean {', '.join(close)}?" if close else ""))
        chosen |= hit
    return [n for n in names if n in chosen]


def bus_ports(model) -> list[str]:
    """Names of the root component's bus ports (``["bus"]`` for a vehicle)."""
    return list(getattr(model.flat, "bus_ports", []) or [])


def output_bus_names(model, names=None) -> list[str]:
    """The model's output bus: recorded names under a root bus port plus the root's declared outputs,
    in recording order (``names`` defaults to ``model.output_names``)."""
    names = list(model.output_names if names is None else names)
    prefixes = tuple(f"{b}." for b in bus_ports(model))
    declared = set(model.outputs())
    return [n for n in names if (prefixes and n.startswith(prefixes)) or n in declared]


def bus_group(name: str, model) -> tuple[str, str] | None:
    """``(group, signal)`` of an output-bus name: ``bus.kinematics.r_0[1]`` -> ``("bus.kinematics", "r_0[1]")``,
    ``vehicle.bus.mass.m`` -> ``("vehicle.bus.mass", "m")``; None for other names."""
    for b in bus_ports(model):
        if name.startswith(b + "."):
            rest = name[len(b) + 1:]
            group, sep, sig = rest.partition(".")
            return (f"{b}.{group}", sig) if sep else (b, rest)
    return None
