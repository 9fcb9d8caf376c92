"""Schema additions: the optional ``[project]`` table, ``effect = "auto"`` and ``codes = []``."""

from __future__ import annotations

from pathlib import Path

import pytest

from vbicheck.case import ProjectInfo, json_schema, parse_case
from vbicheck.errors import CaseFileError

ROOT = Path(__file__).resolve().parents[1]
BASE = (ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8")

PROJECT = """
[project]
project = "A9 widening"
structure = "Bridge 12, span 3"
client = "Roads authority"
document_number = "R-0042"
revision = "B"
prepared_by = "A. Engineer"
checked_by = "B. Checker"
approved_by = "C. Approver"
date = "2024-05-01"
"""


def _error(text: str) -> str:
    with pytest.raises(CaseFileError) as info:
        parse_case(text, "sub.toml")
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("sub.toml: ")
    return msg


def test_project_absent_gives_empty_fields():
    case = parse_case(BASE)
    assert case.project == ProjectInfo()
    assert all(v == "" for v in vars(case.project).values())


def test_project_table_is_carried_frozen():
    case = parse_case(BASE + PROJECT)
    p = case.project
    assert (p.project, p.structure, p.client, p.document_number, p.revision) == (
        "A9 widening", "Bridge 12, span 3", "Roads authority", "R-0042", "B")
    assert (p.prepared_by, p.checked_by, p.approved_by, p.date) == (
        "A. Engineer", "B. Checker", "C. Approver", "2024-05-01")
    with pytest.raises(AttributeError):
        p.client = "someone else"  # type: ignore[misc]


def test_project_date_accepts_a_toml_date_and_refuses_non_iso_text():
    assert parse_case(BASE + "\n[project]\ndate = 2024-05-01\n").project.date == "2024-05-01"
    for bad in ("2024-13-45", "20240501", "1 May 2024", "2024-02-30"):
        msg = _error(BASE + f'\n[project]\ndate = "{bad}"\n')
        assert f"project.date: '{bad}': not a date; give an ISO date YYYY-MM-DD" in msg


def test_project_fields_are_text_and_known():
    assert "project.client: 3: must be text in quotes" in _error(
        BASE + "\n[project]\nclient = 3\n")
    assert "project.owner: unknown key" in _error(BASE + '\n[project]\nowner = "x"\n')
    assert "...: must be at most 200 characters" in _error(
        BASE + f'\n[project]\nproject = "{"x" * 201}"\n')


def test_effect_auto_is_the_default():
    assert parse_case(BASE).check.effect == "deflection"  # the paper's example says so
    omitted = BASE.replace('effect = "deflection"', "")
    assert omitted != BASE
    assert parse_case(omitted).check.effect == "auto"  # issue 8: each provision's effects
    msg = _error(BASE.replace('effect = "deflection"', 'effect = "stress"'))
    assert "check.effect: 'stress': must be one of 'auto', 'deflection', 'moment', 'both'" in msg


def test_empty_codes_list_stays_accepted():
    text = BASE.replace('codes = ["aashto-lrfd", "as5100.2", "sia160"]', "codes = []")
    assert text != BASE
    assert parse_case(text).check.codes == ()


def test_json_schema_lists_project_and_keeps_required():
    schema = json_schema()
    # [vehicle] or a convoy [[vehicles]]: one of the two is required
    assert set(schema["required"]) == {"bridge", "surface"}
    assert {"required": ["vehicle"]} in schema["oneOf"]
    assert "project" in schema["properties"]
