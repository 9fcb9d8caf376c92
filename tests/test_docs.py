"""The project documents itself: docs/ and README agree with the code.

- every key of the case-file JSON Schema is documented in ``docs/case-file.md`` (first
  column of its tables) and nothing that is not a key is documented as one;
- no documentation file points at material outside the repository (users do not have it).
"""

from __future__ import annotations

import re
from pathlib import Path

from vbicheck.case import json_schema

ROOT = Path(__file__).parents[1]


def schema_keys(schema: dict) -> set[str]:
    """Dotted key paths of every property in the schema (unions and arrays walked)."""
    defs = schema.get("$defs", {})
    out: set[str] = set()

    def resolve(node: dict) -> dict:
        while "$ref" in node:
            node = defs[node["$ref"].split("/")[-1]]
        return node

    def walk(node: dict, path: str) -> None:
        node = resolve(node)
        for variant in node.get("anyOf", []) + node.get("oneOf", []) + node.get("allOf", []):
            walk(variant, path)
        if node.get("type") == "array" and isinstance(node.get("items"), dict):
            walk(node["items"], path)
        if isinstance(node.get("additionalProperties"), dict):
            walk(node["additionalProperties"], path)
        for key, value in node.get("properties", {}).items():
            p = f"{path}.{key}" if path else key
            out.add(p)
            walk(value, p)

    walk(schema, "")
    return out


def documented_keys(text: str) -> set[str]:
    """Backticked names in the first column of the Markdown tables."""
    return set(re.findall(r"^\| `([^`]+)` \|", text, flags=re.M))


def test_every_case_file_key_is_documented_and_nothing_else() -> None:
    keys = schema_keys(json_schema())
    documented = documented_keys((ROOT / "docs" / "case-file.md").read_text(encoding="utf-8"))
    assert keys - documented == set(), "keys of the schema missing from docs/case-file.md"
    assert documented - keys == set(), "docs/case-file.md documents keys the schema lacks"


def test_documentation_points_at_nothing_outside_the_repository() -> None:
    files = [ROOT / "README.md", *(ROOT / "docs").glob("*.md"), *(ROOT / "codes").rglob("*.md"),
             *(ROOT / "codes").rglob("*.toml"), *(ROOT / "vehicles").rglob("*.md"),
             *(ROOT / "vehicles").rglob("*.toml")]
    bad = [f"{f.relative_to(ROOT)}: {m.group(0)}" for f in files if f.exists()
           for m in re.finditer(r"(\.\./)+shared/|shared/(reference|spec|guide)/",
                                f.read_text(encoding="utf-8"))]
    assert bad == []
