#!/usr/bin/env python3
"""Generate ``docs/errors.md``: every vlvl error class with an example that raises it.

Each example below is executed; the page shows its code and the message it actually produced, so
the documentation cannot drift (``tests/docs/test_errors_doc.py`` re-runs the examples and compares
the page with a fresh rendering). Run ``python scripts/errors_doc.py`` after changing a message.
"""
from __future__ import annotations

import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import vlvl as vl  # noqa: E402
from vlvl.core import errors as _errors  # noqa: E402
from vlvl.core.inputs import InputError  # noqa: E402

OUT = ROOT / "docs" / "errors.md"

#: (class name, what the example shows, code, volatile). The code must raise the named class.
#: ``volatile``: the message carries solver figures (step sizes, times) that other changes may
#: move; the test checks its class and first words only.
EXAMPLES = [
    ("ModelDefinitionError", "a comparison written as an equation", '''
class Lag(vl.Component):
    x = vl.Variable(0.0, fixed=True)
    y = vl.Variable(0.0)

    def equations(self):
        self.eq(self.der(self.x), 1.0 - self.x)
        self.eq(self.y == 2 * self.x)          # should be self.eq(self.y, 2 * self.x)

vl.compile(Lag())
''', False),
    ("MemberError", "a typo in equations()", '''
class Lag(vl.Component):
    T = vl.Parameter(0.5, unit="s", min=0.0, min_exclusive=True)
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.Tt * self.der(self.x), 1.0 - self.x)

vl.compile(Lag())
''', False),
    ("ConnectError", "a port connected to itself", '''
from vlvl.mechanics.translational import Mass

class Loop(vl.Component):
    def __init__(self):
        super().__init__()
        self.mass = Mass(m=1.0)
        self.connect(self.mass.flange_a, self.mass.flange_a)

Loop()
''', False),
    ("SlotError", "a slot filled with something that is not a component", '''
class Suspension(vl.Component):
    partial = True

class Car(vl.Component):
    suspension = vl.Slot(Suspension, default=None)

Car(suspension=42)
''', False),
    ("ParameterError", "a quantity that physics makes strictly positive", '''
from vlvl.mechanics.translational import Mass

Mass(m=0.0)
''', False),
    ("ParameterError", "a parameter assertion: an inertia tensor no body can have", '''
from vlvl.multibody import Body, World

class Satellite(vl.Component):
    def __init__(self):
        super().__init__()
        self.world = World()
        self.body = Body(free=True, m=10.0, r_CM=[0, 0, 0], I_11=1.0, I_22=1.0, I_33=3.0)

vl.compile(Satellite())
''', False),
    ("ArgumentError", "a run argument out of range", '''
from vlvl.mechanics.translational import Fixed, Mass, Spring

class Oscillator(vl.Component):
    def __init__(self):
        super().__init__()
        self.fixed = Fixed()
        self.spring = Spring(c=100.0)
        self.mass = Mass(m=1.0, s=vl.Start(0.1, fixed=True), v=vl.Start(0.0, fixed=True))
        self.connect(self.fixed.flange, self.spring.flange_a)
        self.connect(self.spring.flange_b, self.mass.flange_a)

vl.compile(Oscillator()).simulate(t_end=1.0, dt_out=1e-12)
''', False),
    ("InputError", "an input value that is not a number", '''
class Lag(vl.Component):
    u = vl.RealInput()
    x = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(0.5 * self.der(self.x), self.u - self.x)

vl.compile(Lag()).simulate(t_end=1.0, inputs={"u": "full throttle"})
''', False),
    ("OutputPathError", "a result written where no file can be", '''
class Decay(vl.Component):
    x = vl.Variable(1.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), -self.x)

res = vl.compile(Decay()).simulate(t_end=1.0)
res.to_csv("no/such/folder/decay.csv")
''', False),
    ("StructuralError", "a variable that no equation determines", '''
class Missing(vl.Component):
    x = vl.Variable(0.0, fixed=True)
    y = vl.Variable(description="never determined")

    def equations(self):
        self.eq(self.der(self.x), -self.x + self.y)

vl.compile(Missing())
''', False),
    ("StructuralError", "a closed kinematic loop whose links cannot meet", '''
from vlvl.multibody import BodyBox, FixedTranslation, Revolute, World

class FourBar(vl.Component):
    """Crank 0.2 m, coupler 0.6 m, rocker 0.5 m: the pivot 2 m away is out of reach."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.world = World()
        self.ground = FixedTranslation(r=[2.0, 0.0, 0.0])
        links = [BodyBox(r=[length, 0.0, 0.0], width=0.02) for length in (0.2, 0.6, 0.5)]
        joints = [Revolute(n=[0, 0, 1], phi=vl.Start(1.0, fixed=True))] + [Revolute(n=[0, 0, 1]) for _ in range(3)]
        for k, (j, b) in enumerate(zip(joints, links + [None])):
            setattr(self, f"j{k + 1}", j)
            if b is not None:
                setattr(self, f"link{k + 1}", b)
        self.connect(self.world.frame_b, self.j1.frame_a, self.ground.frame_a)
        for j, b, nxt in zip(joints, links, joints[1:]):
            self.connect(j.frame_b, b.frame_a)
            self.connect(b.frame_b, nxt.frame_a)
        self.connect(self.j4.frame_b, self.ground.frame_b)

vl.compile(FourBar())
''', False),
    ("InitializationError", "fixed start values that contradict an equation", '''
class Circle(vl.Component):
    x = vl.Variable(1.0, fixed=True)
    y = vl.Variable(1.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.x), -self.y)
        self.eq(self.x ** 2 + self.y ** 2, 1.0, description="unit circle")

vl.compile(Circle()).simulate(t_end=1.0)
''', False),
    ("SimulationError", "an algebraic equation that loses its real solution (y^2 = x with x < 0 after t = 1)", '''
class Fold(vl.Component):
    x = vl.Variable(1.0, fixed=True)
    y = vl.Variable(1.0)

    def equations(self):
        self.eq(self.der(self.x), -1.0)
        self.eq(self.y ** 2, self.x, description="y^2 = x")

vl.compile(Fold()).simulate(t_end=2.0)
''', True),
    ("ZenoError", "a bouncing ball whose impacts accumulate", '''
class Ball(vl.Component):
    h = vl.Variable(1.0, fixed=True)
    v = vl.Variable(0.0, fixed=True)

    def equations(self):
        self.eq(self.der(self.h), self.v)
        self.eq(self.der(self.v), -9.81)
        self.when(self.h < 0, self.reinit(self.v, -0.8 * self.pre(self.v)), description="impact")

vl.compile(Ball()).simulate(t_end=6.0, dt_out=0.01)
''', True),
]


def error_classes() -> list[type]:
    """Every public error class: VlvlError, its subclasses in vlvl.core.errors, and InputError."""
    out = [c for c in vars(_errors).values() if isinstance(c, type) and issubclass(c, _errors.VlvlError)]
    out.append(InputError)
    order = {c: (len([b for b in c.__mro__ if issubclass(b, _errors.VlvlError)]), c.__name__) for c in out}
    return sorted(set(out), key=lambda c: order[c])


def run_example(code: str):
    """Execute ``code``; return the exception it raised (an AssertionError if it raised none)."""
    ns = {"vl": vl, "__name__": "errors_doc_example"}
    try:
        exec(compile(textwrap.dedent(code), "<example>", "exec"), ns)  # noqa: S102 - our own examples
    except Exception as exc:  # noqa: BLE001 - the point is to catch what it raises
        return exc
    return AssertionError("the example raised nothing")


def _parents(cls) -> str:
    bases = [b.__name__ for b in cls.__bases__ if b is not object]
    return ", ".join(bases)


def render(raised: list | None = None) -> str:
    """The page; ``raised`` (a list) receives ``(class name, exception)`` of every example."""
    lines = ["# Errors", "",
             "Generated by `python scripts/errors_doc.py` from examples it executes (checked by "
             "`tests/docs/test_errors_doc.py`).", "",
             "Every error vlvl raises derives from `vlvl.VlvlError`. Messages name the component path "
             "(dotted, 1-based indices), the port, parameter, input or argument concerned and what is "
             "wrong. `SimulationError` (and `ZenoError`) carry `time`, `component` and the partial "
             "`result` of the run. Several classes also derive from the built-in exception of the same "
             "meaning (`MemberError` from `AttributeError`, `ArgumentError` from `ValueError`, "
             "`OutputPathError` from `OSError`), so generic handlers keep working. The CLI prints "
             "any of them as one line, `vlvl: error: <message>`, and exits with status 1.", "",
             "## Classes", "", "| class | derives from | raised when |", "|---|---|---|"]
    for cls in error_classes():
        doc = (cls.__doc__ or "").strip().splitlines()[0].replace("``", "`")
        where = "vlvl.core.inputs" if cls is InputError else "vlvl"
        lines.append(f"| `{where}.{cls.__name__}` | {_parents(cls)} | {doc} |")
    lines += ["", "## Examples", ""]
    for name, what, code, volatile in EXAMPLES:
        exc = run_example(code)
        if raised is not None:
            raised.append((name, exc))
        lines += [f"### {name}: {what}", "", "```python", "import vlvl as vl", "", textwrap.dedent(code).strip(),
                  "```", "", f"raises `{type(exc).__name__}`:", ""]
        if volatile:
            lines.append("<!-- volatile: solver figures in this message may change -->")
        lines += ["```text", str(exc).strip(), "```", ""]
    return "\n".join(lines).rstrip() + "\n"


def main() -> int:
    OUT.write_text(render())
    print(f"wrote {OUT}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
