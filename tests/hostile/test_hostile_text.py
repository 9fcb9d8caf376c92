"""Issue 14, items 17-19: JUnit, CSV and terminal output that other tools read safely."""

from __future__ import annotations

import csv
import io
import json
import xml.etree.ElementTree as ET
from pathlib import Path

from hostile_helpers import GOOD, vbicheck

from vbicheck.safeio import console_text, csv_cell, csv_text, xml_text

OSC = "\x1b]0;pwned\x07\x1b]52;c;ZXZpbA==\x07\x1b[31m"
NASTY = "=HYPERLINK(\"http://x\")\ufffe\uffff\x01\x0b" + OSC + "end"


def _with_title(tmp_path: Path, title: str, name: str = "nasty.toml") -> Path:
    d = tmp_path / "subs"
    d.mkdir(exist_ok=True)
    text = GOOD.read_text(encoding="utf-8").splitlines()
    body = [ln for ln in text if not ln.startswith("title")]
    (d / name).write_text(f"title = {json.dumps(title)}\n" + "\n".join(body) + "\n",
                          encoding="utf-8")
    return d


def test_review_outputs_are_well_formed_and_inert(tmp_path):
    d = _with_title(tmp_path, NASTY)
    out = tmp_path / "out"
    out.mkdir()
    res = vbicheck("review", d, "--junit", out / "r.xml", "--summary", out / "s.csv",
                   "--json", out / "r.json")
    assert res.returncode == 0, res.stderr
    # JUnit: well-formed although the title holds U+FFFE, U+FFFF and control characters
    root = ET.parse(out / "r.xml").getroot()
    title = next(p.get("value") for p in root.iter("property") if p.get("name") == "title")
    assert title.startswith("=HYPERLINK") and "\ufffe" not in title and "\x01" not in title
    # CSV: the formula is text for a spreadsheet; numbers stay numbers
    rows = list(csv.DictReader(io.StringIO((out / "s.csv").read_text(encoding="utf-8"))))
    assert rows[0]["title"].startswith("'=HYPERLINK")
    assert not any(ch in rows[0]["title"] for ch in "\x01\x0b\x1b")
    assert float(rows[0]["governing_margin"]) > 0 and float(rows[0]["governing_daf"]) > 1
    # terminal: no escape sequence reaches stdout or stderr
    assert "\x1b" not in res.stdout + res.stderr and "\x07" not in res.stdout + res.stderr


def test_run_prints_a_title_without_its_escape_sequences(tmp_path):
    d = _with_title(tmp_path, "Bridge " + OSC + "B")
    res = vbicheck("run", d / "nasty.toml")
    assert res.returncode == 0, res.stderr
    assert res.stdout.splitlines()[0] == "Bridge B"


def test_the_text_cleaners():
    assert xml_text("a\ufffe\uffff\ud800\x00\x1fb\tc\n") == "a\\ud800b\tc\n"
    ET.fromstring(f"<x a='{xml_text(chr(0xFFFE) + chr(0xDCFF) + 'z')}'/>")
    assert console_text("a\x1b]0;t\x07b\x1b[1mc\x9b31md\x07e") == "abcde"
    for formula in ("=1+2", "+1+2", "-A1", "@SUM(A1)", "\tx", "\rx"):
        assert csv_cell(formula).startswith("'")
    assert csv_cell("-0.5") == "-0.5" and csv_cell(-0.5) == -0.5 and csv_cell(None) is None
    assert csv_text(["a", "b"], [{"a": "=x", "b": 1.25}]) == "a,b\n'=x,1.25\n"
