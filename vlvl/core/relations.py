"""Relation extraction: turn every piecewise expression into an event.

Comparisons (``<``, ``<=``, ``>``, ``>=``) and the kinks ``abs``, ``min``,
``max`` and ``sign`` that depend on continuous quantities are replaced by
discrete relation symbols held constant between events, and each gets a
zero-crossing indicator ``g`` with ``relation = (g > 0)``. IDAS therefore never
integrates across a discontinuity or a kink: the simulator stops at the
crossing, updates the relation and restarts (Modelica's relation semantics).

The rewrite works on the SX instruction list, so it sees every node of the
expression graph, including those built by library code.
"""
from __future__ import annotations

from dataclasses import dataclass

import casadi as ca


@dataclass
class Relation:
    """A discrete relation ``sym = (indicator > 0)`` (or ``>= 0`` if not strict)."""

    sym: ca.SX
    indicator: ca.SX
    strict: bool
    component: str
    description: str


_REL = {ca.OP_LT: True, ca.OP_LE: False}


class RelationExtractor:
    """Rewrites expressions, sharing relation symbols between identical indicators."""

    def __init__(self, continuous_names: set[str]):
        self.continuous = continuous_names
        self.relations: list[Relation] = []
        self.warnings: list[str] = []

    def _relation(self, g: ca.SX, strict: bool, component: str, what: str) -> ca.SX:
        for rel in self.relations:
            if rel.strict == strict and ca.is_equal(rel.indicator, g, 20):
                return rel.sym
        sym = ca.SX.sym(f"rel[{len(self.relations) + 1}]")
        self.relations.append(Relation(sym, g, strict, component, what))
        return sym

    def rewrite(self, exprs: list, components: list[str]) -> list:
        """Return the expressions with relations replaced; ``components[i]`` names the origin of ``exprs[i]``."""
        if not exprs:
            return []
        exprs = [ca.SX(e) for e in exprs]
        syms = ca.symvar(ca.vertcat(*exprs))
        if not syms:
            return exprs
        f = ca.Function("f", [ca.vertcat(*syms)], exprs, {"allow_free": True})
        work: dict[int, ca.SX] = {}
        cont: dict[int, bool] = {}
        out: list = [None] * len(exprs)
        pending_origin = ""
        for k in range(f.n_instructions()):
            op = f.instruction_id(k)
            ins = f.instruction_input(k)
            outs = f.instruction_output(k)
            if op == ca.OP_INPUT:
                s = syms[ins[1]]
                work[outs[0]] = s
                cont[outs[0]] = s.name() in self.continuous
            elif op == ca.OP_CONST:
                work[outs[0]] = ca.SX(f.instruction_constant(k))
                cont[outs[0]] = False
            elif op == ca.OP_OUTPUT:
                out[outs[0]] = work[ins[0]]
            else:
                args = [work[i] for i in ins]
                c = any(cont[i] for i in ins)
                if c and op in _REL:
                    a, b = args
                    r = self._relation(b - a, _REL[op], pending_origin, f"{a} {'<' if _REL[op] else '<='} {b}")
                    work[outs[0]] = r
                    cont[outs[0]] = False
                    continue
                if c and op == ca.OP_FABS:
                    a, = args
                    r = self._relation(a, False, pending_origin, f"abs({a})")
                    work[outs[0]] = ca.if_else(r, a, -a)
                elif c and op == ca.OP_FMIN:
                    a, b = args
                    r = self._relation(b - a, False, pending_origin, f"min({a}, {b})")
                    work[outs[0]] = ca.if_else(r, a, b)
                elif c and op == ca.OP_FMAX:
                    a, b = args
                    r = self._relation(a - b, False, pending_origin, f"max({a}, {b})")
                    work[outs[0]] = ca.if_else(r, a, b)
                elif c and op == ca.OP_SIGN:
                    a, = args
                    r = self._relation(a, True, pending_origin, f"sign({a})")
                    work[outs[0]] = ca.if_else(r, 1.0, -1.0)
                else:
                    if c and op in (ca.OP_FLOOR, ca.OP_CEIL, ca.OP_FMOD, ca.OP_EQ, ca.OP_NE):
                        self.warnings.append(f"discontinuous operation (op {op}) on a continuous "
                                             f"quantity generates no event: {args}")
                    work[outs[0]] = ca.SX.unary(op, args[0]) if len(args) == 1 else \
                        ca.SX.binary(op, args[0], args[1])
                cont[outs[0]] = c
        return out

    def rewrite_attributed(self, exprs: list, components: list[str]) -> list:
        """Rewrite, then name each new relation after the first expression that uses it."""
        before = len(self.relations)
        out = self.rewrite(exprs, components)
        new = self.relations[before:]
        if not new:
            return out
        # one Jacobian pattern instead of a depends_on per (relation, expression): rows of the
        # stacked expressions, mapped back to the expression they belong to
        owner, pieces = [], []
        for k, e in enumerate(out):
            if e is not None and e.numel():
                pieces.append(ca.vec(e))
                owner += [k] * e.numel()
        if not pieces:
            return out
        pattern = ca.jacobian_sparsity(ca.vertcat(*pieces), ca.vertcat(*[rel.sym for rel in new]))
        colind, rows = pattern.colind(), pattern.row()
        for j, rel in enumerate(new):
            if colind[j + 1] > colind[j]:
                rel.component = components[owner[min(rows[colind[j]:colind[j + 1]])]]
        return out
