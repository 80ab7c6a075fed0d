"""The flat DAE: the first inspectable stage of the compile pipeline.

``flatten(component) -> FlatDAE`` produces plain lists of scalar variables,
parameters and equations with their origin (component path), like a Modelica
tool's flat model. Every later stage reads and writes these data classes.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca


@dataclass
class FlatVar:
    """A scalar unknown of the flat model.

    ``kind`` is ``"continuous"``, ``"discrete"`` or ``"input"``; ``vtype`` is
    ``"real"``, ``"boolean"`` or ``"integer"``.
    """

    name: str
    sym: ca.SX
    kind: str = "continuous"
    vtype: str = "real"
    unit: str = ""
    description: str = ""
    start: float | None = None
    fixed: bool = False
    nominal: float | None = None
    min: float | None = None
    max: float | None = None
    component: str = ""


@dataclass
class FlatParam:
    """A scalar tunable parameter."""

    name: str
    sym: ca.SX
    value: float
    unit: str = ""
    description: str = ""
    min: float | None = None
    max: float | None = None
    component: str = ""
    min_exclusive: bool = False
    max_exclusive: bool = False


@dataclass
class FlatValidity:
    """A range in which a model is valid (``Component.valid_range``): checked on the recorded rows after
    a run; a value outside is reported (``res.metadata["validity"]`` and a :class:`ValidityWarning`),
    not an error."""

    names: list
    lo: float | None
    hi: float | None
    message: str
    component: str


@dataclass
class FlatAssert:
    """A condition on parameters that must hold for every run (Modelica ``assert``)."""

    condition: ca.SX
    message: str
    component: str


@dataclass
class FlatEq:
    """A scalar residual equation ``res = 0`` and where it comes from."""

    res: ca.SX
    component: str
    description: str = ""
    origin: str = "equation"   # equation | connect | unconnected | initial

    def label(self) -> str:
        """``component: description``; without a description the residual if it is short and plain,
        else the quantities it involves (a long CasADi expression with ``@1=...`` tells a user nothing)."""
        where = self.component or "(root)"
        what = self.description
        if not what:
            text = str(self.res)
            if len(text) <= 60 and "@" not in text and "#" not in text:
                what = f"0 = {text}"
            else:
                names = []
                for s in ca.symvar(self.res):
                    n = s.name().split("#", 1)[0]          # input polynomial coefficients -> the input
                    if n not in names and not n.startswith("inputs"):
                        names.append(n)
                what = "equation in " + (", ".join(names[:5]) + (" ..." if len(names) > 5 else "")
                                         if names else "constants only")
        if len(what) > 120:
            what = what[:117] + "..."
        return f"{where}: {what}"


@dataclass
class DiscreteEq:
    """A discrete assignment ``target := expr`` evaluated at every event iteration."""

    target: str
    expr: ca.SX
    component: str
    description: str = ""


@dataclass
class WhenClause:
    """``when condition then actions``: actions are (kind, target name, expression)."""

    condition: ca.SX
    actions: list
    component: str
    description: str = ""


@dataclass
class FlatDAE:
    """Flattened model: scalar variables, parameters, equations, events."""

    name: str
    t: ca.SX
    variables: list[FlatVar] = field(default_factory=list)
    parameters: list[FlatParam] = field(default_factory=list)
    equations: list[FlatEq] = field(default_factory=list)
    initial_equations: list[FlatEq] = field(default_factory=list)
    discrete_equations: list[DiscreteEq] = field(default_factory=list)
    whens: list[WhenClause] = field(default_factory=list)
    der: dict = field(default_factory=dict)        # variable name -> derivative symbol
    pre: dict = field(default_factory=dict)        # discrete variable name -> pre() symbol
    outputs: list[str] = field(default_factory=list)
    components: dict = field(default_factory=dict)  # path -> class name
    bound_parameters: dict = field(default_factory=dict)  # path -> expression of free parameters
    assertions: list[FlatAssert] = field(default_factory=list)  # parameter conditions (Modelica assert)
    validity: list = field(default_factory=list)                # FlatValidity: ranges checked after a run
    loops: list = field(default_factory=list)                   # kinematic loops cut automatically (core.loops)

    def var(self, name: str) -> FlatVar:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(name)

    @property
    def inputs(self) -> list[FlatVar]:
        return [v for v in self.variables if v.kind == "input"]

    def __str__(self) -> str:
        lines = [f"model {self.name}  // flattened by vlvl"]
        for p in self.parameters:
            lines.append(f"  parameter Real {p.name} = {p.value:g}" + (f" [{p.unit}]" if p.unit else ""))
        for v in self.variables:
            pre = {"discrete": "discrete ", "input": "input "}.get(v.kind, "")
            typ = {"boolean": "Boolean", "integer": "Integer"}.get(v.vtype, "Real")
            st = f"(start={v.start:g}{', fixed=true' if v.fixed else ''})" if v.start is not None else ""
            lines.append(f"  {pre}{typ} {v.name}{st}" + (f" [{v.unit}]" if v.unit else ""))
        lines.append("equation")
        for e in self.equations:
            lines.append(f"  0 = {e.res};  // {e.component or '(root)'} {e.description}".rstrip())
        for d in self.discrete_equations:
            lines.append(f"  {d.target} := {d.expr};  // {d.component}")
        for w in self.whens:
            acts = ", ".join(f"{k}({tgt}, {ex})" for k, tgt, ex in w.actions)
            lines.append(f"  when {w.condition} then {acts};  // {w.component}")
        if self.initial_equations:
            lines.append("initial equation")
            for e in self.initial_equations:
                lines.append(f"  0 = {e.res};  // {e.component}")
        lines.append(f"end {self.name};")
        return "\n".join(lines)
