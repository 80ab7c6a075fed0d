"""docs/architecture.md: imports go downward only (core -> domain libraries -> subsystems -> vehicles ->
apps). Every import of a vlvl package in every module is checked against the layer table; the two
sanctioned exceptions (``Model.export_fmu`` and ``Result.to_mcap`` import their app lazily inside the
method) must stay inside a function."""
import ast
import pathlib

LAYER = {"core": 0, "mechanics": 1, "electrical": 1, "blocks": 1, "multibody": 1,
         "tanks": 2, "buses": 2, "tvc": 2, "legs": 2, "contact": 2, "vehicles": 3, "apps": 4, "campaign": 4}
SANCTIONED = {("core/model.py", "apps.fmu"), ("core/result.py", "apps.mcap_log")}
ROOT = pathlib.Path(__file__).resolve().parents[2] / "vlvl"


def _imports(tree, rel):
    """(node, imported vlvl module path as a list, at module level?) for every import."""
    top = set(id(n) for n in tree.body)
    for node in ast.walk(tree):
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(rel[:-1])[:len(rel) - node.level]
                targets.append(base + (node.module.split(".") if node.module else []))
            elif node.module and node.module.startswith("vlvl."):
                targets.append(node.module.split(".")[1:])
        elif isinstance(node, ast.Import):
            targets += [a.name.split(".")[1:] for a in node.names if a.name.startswith("vlvl.")]
        for t in targets:
            if t:
                yield node, t, id(node) in top


def test_every_package_is_in_the_layer_table():
    pkgs = {p.name for p in ROOT.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    assert pkgs == set(LAYER), pkgs ^ set(LAYER)


def test_imports_go_downward_only():
    upward = []
    for f in sorted(ROOT.rglob("*.py")):
        rel = f.relative_to(ROOT).parts
        if len(rel) == 1:
            continue                       # vlvl/__init__.py: the front door re-exports every layer
        tree = ast.parse(f.read_text())
        for node, target, at_top in _imports(tree, rel):
            if target[0] in LAYER and LAYER[target[0]] > LAYER[rel[0]]:
                key = ("/".join(rel), ".".join(target))
                if key in SANCTIONED and not at_top:
                    continue
                upward.append(f"{key[0]}:{node.lineno} imports vlvl.{key[1]}")
    assert not upward, "\n".join(upward)
