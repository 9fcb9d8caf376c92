"""``vbicheck validate``: the table, the exit status, JSON, the HTML/PDF validation report."""

from __future__ import annotations

import io
import json

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app
from vbicheck.validation import ValidationItem


def _item(group, name, reference, value, tolerance, kind="relative", unit="", status=None,
          note=""):
    dev = (value - reference) / reference if kind == "relative" else value - reference
    passed = abs(dev) <= tolerance
    return ValidationItem(group=group, name=name, source=f"source of {name}",
                          reference=reference, value=value, deviation=dev, tolerance=tolerance,
                          tolerance_kind=kind, passed=passed, unit=unit, note=note,
                          status=status or ("pass" if passed else "fail"))


GOOD = [
    _item("closed form", "beam frequency, mode 1", 20.1068, 20.1069, 1e-4, unit="rad/s"),
    _item("paper", "5.1: half car, 35 m/s, good: DAF", 1.40, 1.414, 0.042, "absolute"),
    _item("paper", "5.1: DLC poor", 2.49, 2.57, 0.0747, "absolute",
          status="documented deviation", note="DLC increments 4-5 % above the paper's"),
    _item("invariant", "smooth surface: RMS deflection", 0.0, 0.0, 1e-15, "absolute", "m"),
    _item("Monte Carlo", "sigma of deflection", 1.0e-3, 1.05e-3, 0.173, unit="m"),
]
BAD = GOOD + [_item("Monte Carlo", "sigma of axle force", 3.0e5, 4.0e5, 0.173, unit="N")]


@pytest.fixture
def stub(monkeypatch):
    calls = []

    def install(items):
        def fake(quick=False):
            calls.append(quick)
            return list(items)

        monkeypatch.setattr("vbicheck.validation.run_validation", fake)
        return calls

    return install


def test_table_and_exit_0_when_every_case_agrees(stub):
    calls = stub(GOOD)
    r = CliRunner().invoke(app, ["validate", "--quick", "-q"])
    assert r.exit_code == 0, r.output
    assert calls == [True]
    lines = r.output.splitlines()
    assert lines[0].split() == ["group", "case", "reference", "vbicheck", "unit", "deviation",
                                "tolerance", "result"]
    row = next(line for line in lines if "beam frequency" in line)
    assert "20.107" in row and "rad/s" in row and "+4.97e-4 %" in row and "±0.01 %" in row
    assert row.rstrip().endswith("pass")
    assert "documented deviation: 5.1: DLC poor: DLC increments" in r.output
    assert "PASS: all 4 validation cases agree" in r.output
    # the Monte Carlo ensembles' source (size and seed) is on the console, once each
    assert r.output.count("Monte Carlo: source of sigma of deflection") == 1


def test_exit_1_when_a_case_fails(stub):
    stub(BAD)
    r = CliRunner().invoke(app, ["validate", "-q"])
    assert r.exit_code == 1
    assert "FAIL: 1 of 6 validation cases" in r.output
    assert next(line for line in r.output.splitlines() if "axle force" in line).endswith("FAIL")


def test_json_to_stdout(stub):
    stub(GOOD)
    r = CliRunner().invoke(app, ["validate", "--json", "-", "-q"])
    assert r.exit_code == 0
    data = json.loads(r.output)
    assert data["verdict"] == "pass" and data["quick"] is False
    assert data["counts"] == {"pass": 4, "documented deviation": 1}
    first = data["items"][0]
    assert {"group", "name", "source", "reference", "value", "deviation", "tolerance",
            "tolerance_kind", "passed", "unit", "note", "status"} <= set(first)


def test_bad_date_fails_before_running(stub):
    calls = stub(GOOD)
    r = CliRunner().invoke(app, ["validate", "--html", "x.html", "--date", "tomorrow"])
    assert r.exit_code == 2
    assert r.output.strip().splitlines()[-1].startswith("error: --date: 'tomorrow'")
    assert calls == []


def test_html_validation_report(stub, tmp_path):
    stub(BAD)
    target = tmp_path / "validation.html"
    r = CliRunner().invoke(app, ["validate", "--html", str(target), "--date", "2024-05-31",
                                 "-q"])
    assert r.exit_code == 1
    html = target.read_text(encoding="utf-8")
    assert html.count('class="validation-row') == len(BAD)
    for title in ("Closed forms", "The paper&#39;s published numbers", "Invariants",
                  "Monte Carlo agreement", "Audit trail"):
        assert title in html
    assert "status-documented-deviation" in html and "status-fail" in html
    assert "FAIL: 1 of 6" in html and "2024-05-31" in html


def test_pdf_validation_report(stub, tmp_path):
    pytest.importorskip("weasyprint", exc_type=ImportError)
    pypdf = pytest.importorskip("pypdf")
    stub(GOOD)
    target = tmp_path / "validation.pdf"
    r = CliRunner().invoke(app, ["validate", "--report", str(target), "--date", "2024-05-31",
                                 "-q"])
    assert r.exit_code == 0, r.output
    reader = pypdf.PdfReader(io.BytesIO(target.read_bytes()))
    text = " ".join(" ".join(p.extract_text() for p in reader.pages).split())
    assert "vbicheck validation report" in text
    assert "beam frequency, mode 1" in text and "documented deviation" in text
    assert "page 1 of" in text


@pytest.mark.slow
def test_real_quick_validation_passes():
    """The real cases (the same the test suite asserts): every one within tolerance."""
    r = CliRunner().invoke(app, ["validate", "--quick", "--json", "-", "-q"])
    data = json.loads(r.output)
    assert r.exit_code == 0, [i for i in data["items"] if i["status"] == "fail"]
    groups = {i["group"] for i in data["items"]}
    assert groups == {"closed form", "paper", "invariant", "Monte Carlo"}
