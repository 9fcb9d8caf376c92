"""Imports flow one way (docs/architecture.md): each layer imports only the layers below it.

Read from the source with ``ast`` (imports inside functions count too), so a lazy import
cannot hide a layering violation.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).parents[1] / "vbicheck"

#: first-level module or package of vbicheck -> the layer it belongs to
LAYER_OF = {
    "errors": 0, "limits": 0, "units": 0, "verdicts": 0, "resources": 0, "safeio": 0,
    "forking": 0,
    "core": 1,
    "quantities": 2, "messages": 2, "provisions": 2, "case": 2, "vehicles": 2, "profiles": 2,
    "compare": 3, "results": 3, "workflow": 3, "properties": 3, "verification": 3,
    "validation": 3, "junit": 4, "batch": 4,
    "report": 5,
    "cli": 6,
}
#: what a layer may import beyond the layers below it (one-way exceptions, each with a reason)
ALLOWED_UP = {
    # the batch runner writes each submission's report when asked (--reports)
    ("batch", "report"),
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    rel = path.relative_to(PACKAGE).parts
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level == 0:
                mod = node.module or ""
                if mod.startswith("vbicheck."):
                    out.add(mod.split(".")[1])
                continue
            base = list(rel[:-1])[: len(rel) - node.level]
            parts = base + ((node.module or "").split(".") if node.module else [])
            if parts:
                out.add(parts[0])
            elif node.module is None:  # from . import x (at the package root)
                out.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.name.startswith("vbicheck."):
                    out.add(a.name.split(".")[1])
    return out


def test_every_module_has_a_layer() -> None:
    tops = {p.stem if p.is_file() else p.name for p in PACKAGE.iterdir()
            if (p.suffix == ".py" and p.stem != "__init__") or (p / "__init__.py").exists()}
    assert tops - set(LAYER_OF) == set(), "give the new module a layer in LAYER_OF"


def test_imports_flow_one_way() -> None:
    bad = []
    for path in PACKAGE.rglob("*.py"):
        rel = path.relative_to(PACKAGE).parts
        top = rel[0][:-3] if rel[0].endswith(".py") else rel[0]
        if top == "__init__":
            continue
        for target in _imports(path):
            if target not in LAYER_OF or target == top:
                continue
            if LAYER_OF[target] > LAYER_OF[top] and (top, target) not in ALLOWED_UP:
                bad.append(f"{path.relative_to(PACKAGE)} imports vbicheck.{target}")
    assert bad == []
