"""Finite derivatives at the singular points of ``sqrt`` and ``atan2``.

``d sqrt(u) = du / (2 sqrt(u))`` is ``0 / 0 = NaN`` where ``u = 0``; the same holds for ``atan2(y, x)``
at ``x = y = 0``. A magnitude ``sqrt(a^2 + b^2)`` (a space phasor, a velocity norm, ``ToPolar``) with
``a = b = 0`` at the start therefore puts NaN into the Jacobian: the initialization Newton step and
IDAS's iteration matrix become NaN and the failure is blamed on whatever equation turns NaN next.

The value at those points is finite (``sqrt(0) = 0``, ``atan2(0, 0) = 0``), only the derivative is not.
:func:`guard_singular` rewrites every such node as ``if_else(u == 0, 0, sqrt(u))`` (and likewise for
``atan2``): the value is unchanged everywhere, NaN for ``sqrt`` of a negative number stays NaN (it is a
modelling error, reported by the simulator), and the derivative at the singular point is 0, the
minimum-norm element of the subdifferential of ``|v|`` at ``v = 0``.
"""
from __future__ import annotations

import casadi as ca

_SINGULAR = (ca.OP_SQRT, ca.OP_ATAN2)


def _guarded(op, a, b=None):
    if op == ca.OP_SQRT:
        return ca.if_else(a == 0, 0.0, ca.sqrt(a))
    return ca.if_else(ca.logic_and(a == 0, b == 0), 0.0, ca.atan2(a, b))


def guard_singular(exprs: list) -> list:
    """Rewrite ``sqrt`` and ``atan2`` nodes of scalar SX expressions (see module doc); same order.

    Expressions without such nodes are returned unchanged (the same objects).
    """
    orig = list(exprs)
    exprs = [e if isinstance(e, ca.SX) else ca.SX(e) for e in orig]
    if not exprs:
        return orig
    todo = [k for k, e in enumerate(exprs) if not e.is_constant() and not e.is_symbolic()]
    if not todo:
        return orig
    vec = ca.vertcat(*[exprs[k] for k in todo])
    syms = ca.symvar(vec)
    f = ca.Function("guard", syms, [vec], {"allow_free": True, "max_io": 0}) if syms else None
    if f is None:
        return orig
    n = f.n_instructions()
    ids = [f.instruction_id(k) for k in range(n)]
    if not any(op in _SINGULAR for op in ids):
        return orig
    work, touched = {}, set()
    out = [None] * vec.numel()
    changed = [False] * vec.numel()
    for k, op in enumerate(ids):
        o = f.instruction_output(k)
        i = f.instruction_input(k)
        if op == ca.OP_INPUT:
            work[o[0]] = syms[i[0]]
            touched.discard(o[0])
        elif op == ca.OP_OUTPUT:
            out[o[1]] = work[i[0]]
            changed[o[1]] = i[0] in touched
        elif op == ca.OP_CONST:
            work[o[0]] = ca.SX(f.instruction_constant(k))
            touched.discard(o[0])
        elif op in _SINGULAR:
            work[o[0]] = _guarded(op, work[i[0]], work[i[1]] if op == ca.OP_ATAN2 else None)
            touched.add(o[0])
        elif len(i) in (1, 2):
            work[o[0]] = ca.SX.unary(op, work[i[0]]) if len(i) == 1 else \
                ca.SX.binary(op, work[i[0]], work[i[1]])
            if any(j in touched for j in i):
                touched.add(o[0])
            else:
                touched.discard(o[0])     # work slots are reused by later instructions
        else:   # an operation this rewrite does not know: keep the expressions as they are
            return orig
    # outputs never written by an instruction are structural zeros of the vector
    res = list(orig)
    for j, k in enumerate(todo):
        if changed[j]:
            res[k] = out[j]
    return res
