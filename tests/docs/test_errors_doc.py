"""docs/errors.md is generated from executed examples: it lists every error class and cannot drift."""
import importlib.util
import re
from pathlib import Path

import vlvl as vl

ROOT = Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location("errors_doc", ROOT / "scripts" / "errors_doc.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _mask(text):
    """Blank the message blocks marked volatile (solver figures), keep their first words."""
    return re.sub(r"(<!-- volatile[^>]*-->\n```text\n)([^\n]{0,24})[^`]*(```)", r"\1\2...\n\3", text)


def test_errors_page_is_generated_and_every_class_has_a_raising_example():
    doc = _script()
    raised = []
    fresh = doc.render(raised)
    classes = {c.__name__: c for c in doc.error_classes()}
    for name, exc in raised:
        assert type(exc) is classes[name], f"{name} example raised {type(exc).__name__}: {exc}"
        assert isinstance(exc, vl.VlvlError)
    missing = set(classes) - {name for name, _ in raised} - {"VlvlError"}
    assert not missing, f"error classes without an example: {missing}"
    page = (ROOT / "docs" / "errors.md").read_text()
    assert _mask(page) == _mask(fresh), "docs/errors.md is stale: run python scripts/errors_doc.py"
