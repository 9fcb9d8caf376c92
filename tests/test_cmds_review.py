"""``vbicheck review``: an empty folder is one invalid entry, nothing in a folder is
skipped without a word (tests of the cmds fixes)."""

from __future__ import annotations

import csv
import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.batch import collect_submissions
from vbicheck.cli import app
from vbicheck.errors import InputError

CASES = Path(__file__).resolve().parent / "cases"
GOOD = CASES / "good" / "bridge-a-very-good-surface.toml"
FAILING = CASES / "failing" / "bridge-d-iso-b.toml"
runner = CliRunner()


def _review(tmp_path, *args):
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    res = runner.invoke(app, ["review", *map(str, args), "--json", str(out / "r.json"),
                              "--junit", str(out / "r.xml"), "--summary", str(out / "r.csv"),
                              "-q"])
    data = json.loads((out / "r.json").read_text(encoding="utf-8"))
    cases = ET.parse(out / "r.xml").getroot().iter("testcase")
    with open(out / "r.csv", encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    return res, data, list(cases), rows


def test_an_empty_folder_is_one_invalid_entry_and_the_rest_complete(tmp_path):
    (tmp_path / "emptydir").mkdir()
    res, data, cases, rows = _review(tmp_path, GOOD, tmp_path / "emptydir")
    assert res.exit_code == 1, res.output  # an invalid entry: as for a missing file
    verdicts = {s["submission"].rsplit("/", 1)[-1]: s["verdict"] for s in data["submissions"]}
    assert verdicts == {GOOD.name: "pass", "emptydir": "invalid"}
    assert data["invalid"] == 1 and data["passed"] == 1 and data["total"] == 2
    empty = next(s for s in data["submissions"] if s["verdict"] == "invalid")
    assert "no *.toml case files" in empty["message"]
    assert [c.find("error") is not None for c in cases] == [False, True]
    assert [r["verdict"] for r in rows] == ["pass", "invalid"]
    assert "emptydir" in res.stdout and "INVALID" in res.stdout
    assert "1 passed, 0 failed, 0 incomplete, 1 invalid" in res.stdout


def test_only_empty_folders_is_still_nothing_to_review(tmp_path):
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
    res = runner.invoke(app, ["review", str(tmp_path / "a"), str(tmp_path / "b")])
    assert res.exit_code == 2 and res.stderr.startswith("error: ")
    assert "no *.toml case files" in res.stderr and res.stdout == ""
    with pytest.raises(InputError, match="nothing to review"):
        collect_submissions([tmp_path / "a"])
