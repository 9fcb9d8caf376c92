"""The verdict is a promise (issue 8): exact exit status for pass, fail and incomplete.

Each case is the paper's Example 2 vehicle with a bridge and provision chosen so that the
verdict is known without the analysis' numbers mattering: a provision outside its valid
range, a provision that includes the amplification in its load model, lift-off rows only.
"""

from __future__ import annotations

import dataclasses
import json
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()
EXAMPLE = (Path(__file__).parents[1] / "examples" / "example-2-defaults.toml").read_text()


def _case(tmp_path: Path, *, span: float = 40.0, codes: str, classes: str = '["good"]',
          speeds: str = "[25.0]") -> Path:
    text = (EXAMPLE.replace("span = 40.0", f"span = {span}")
            .replace('classes = ["smooth", "very-good", "good", "average", "poor"]',
                     f"classes = {classes}")
            .replace("speeds = [15.0, 25.0, 35.0]", f"speeds = {speeds}"))
    text = re.sub(r"^codes = \[.*$", f"codes = {codes}", text, flags=re.M)
    path = tmp_path / "case.toml"
    path.write_text(text)
    return path


def _run(path: Path) -> tuple[int, dict]:
    res = runner.invoke(app, ["run", str(path), "--json", "-", "--quiet"])
    return res.exit_code, json.loads(res.stdout)


def test_only_provision_out_of_range_is_incomplete_exit_3(tmp_path: Path) -> None:
    # 60 m span: f1 = 0.9 Hz, below SIA 160's valid range (the defect seen in issue 8)
    code, data = _run(_case(tmp_path, span=60.0, codes='["sia160"]'))
    assert code == 3
    assert data["verdict"] == "incomplete"
    assert {c["verdict"] for c in data["checks"]} == {"not applicable"}
    assert any("sia160" in r for r in data["verdict_reasons"])


def test_only_an_included_provision_is_incomplete_exit_3(tmp_path: Path) -> None:
    code, data = _run(_case(tmp_path, codes='["en1991-2-lm1"]'))
    assert (code, data["verdict"]) == (3, "incomplete")
    assert {c["verdict"] for c in data["checks"]} == {"included"}


def test_no_codes_requested_is_incomplete_exit_3(tmp_path: Path) -> None:
    code, data = _run(_case(tmp_path, codes="[]"))
    assert (code, data["verdict"]) == (3, "incomplete")
    assert "nothing was compared" in data["verdict_reasons"][0]


def test_lift_off_rows_never_pass_and_never_govern(tmp_path: Path) -> None:
    # the poor class lifts a wheel off at 35 m/s (Example 2): the only row is invalid
    code, data = _run(_case(tmp_path, codes='["sia160"]', classes='["poor"]',
                            speeds="[35.0]"))
    assert data["results"][0]["lift_off"] is True
    assert {c["verdict"] for c in data["checks"]} == {"invalid"}
    assert (code, data["verdict"]) == (3, "incomplete")
    (g,) = data["governing"]
    assert g["check"] is None and g["excluded"]


def test_a_valid_exceedance_fails_exit_1_and_a_covered_case_passes_exit_0(tmp_path: Path) -> None:
    # good class at 35 m/s: DAF 1.414 > AASHTO 1.33 (paper Section 6)
    code, data = _run(_case(tmp_path, codes='["aashto-lrfd"]', speeds="[35.0]"))
    assert (code, data["verdict"]) == (1, "fail")
    # very good class at 15 m/s: DAF about 1.12, far below 1.33 (margin >> error estimate)
    code, data = _run(_case(tmp_path, codes='["aashto-lrfd"]', classes='["very-good"]',
                            speeds="[15.0]"))
    assert (code, data["verdict"]) == (0, "pass")
    assert all(c["verdict"] == "covered" for c in data["checks"])


def test_report_name_with_html_suffix_is_refused(tmp_path: Path) -> None:
    res = runner.invoke(app, ["run", str(_case(tmp_path, codes='["aashto-lrfd"]')),
                              "--report", str(tmp_path / "x.html")])
    assert res.exit_code == 2 and "--html" in res.output
    assert not (tmp_path / "x.html").exists()


def test_version() -> None:
    from vbicheck import __version__

    res = runner.invoke(app, ["--version"])
    assert res.exit_code == 0 and res.stdout.strip() == f"vbicheck {__version__}"


def test_a_margin_within_the_error_estimate_is_refined_until_decided(tmp_path: Path) -> None:
    # Paper Example 2, average class at 35 m/s: deflection DAF 1.801 against SIA 160's 1.8
    # (f1 = 3.2 Hz), a margin of -0.001 inside the first run's error estimate (1.8e-3)
    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    text = (Path(__file__).parents[1] / "examples" / "paper-example-2.toml").read_text()
    text = re.sub(r"^classes = .*$", 'classes = ["average"]', text, flags=re.M)
    text = re.sub(r"^speeds = .*$", "speeds = [35.0]", text, flags=re.M)
    text = re.sub(r"^codes = .*$", 'codes = ["sia160"]', text, flags=re.M)
    path = tmp_path / "edge.toml"
    path.write_text(text)
    case = load_case(path)
    coarse = run_case(case, max_refinements=0)
    (c,) = coarse.checks
    assert c.verdict == "incomplete" and abs(c.margin) <= c.error
    assert coarse.verdict == "incomplete"
    fine = run_case(case)
    (f,) = fine.checks
    assert fine.refinements >= 1
    # decided: the refined error estimate is smaller than the margin, and the refined DAF
    # lies within the first run's error estimate of the first DAF
    assert f.verdict in ("covered", "exceeded") and abs(f.margin) > f.error
    assert abs(f.daf - c.daf) <= c.error
    assert fine.coarse_resolution.frequency_points == coarse.resolution.frequency_points


def test_a_refinement_with_modes_more_cuts_the_step_for_its_highest_mode(monkeypatch) -> None:
    # a refinement adds two modes (the case leaves them free) and divides the step by 1.5;
    # Example 2's seventh mode needs a step below 2.54 ms (FAST_MODE_PHASE), which 4.97 ms
    # / 1.5 = 3.3 ms is not: the refined run takes the shorter one, as resolve() would
    import vbicheck.workflow as wf
    from vbicheck.case import load_case
    from vbicheck.core.settings import FAST_MODE_PHASE

    case = load_case(Path(__file__).parents[1] / "examples" / "example-2-defaults.toml")
    case = dataclasses.replace(case, speeds=(35.0,), surfaces=case.surfaces[:1])
    assert case.bridge.modes is None
    first = wf.run_case(case, max_refinements=0).resolution
    monkeypatch.setattr(wf, "refinement_decides", lambda checks: True)
    r = wf.run_case(case, max_refinements=1)
    assert r.refinements == 1 and r.resolution.modes == first.modes + 2
    fastest = float(case.bridge.frequencies(r.resolution.modes)[-1])
    assert first.time_step / 1.5 > FAST_MODE_PHASE / fastest
    assert r.resolution.time_step == pytest.approx(FAST_MODE_PHASE / fastest)
    assert r.coarse_resolution == first


def test_document_control_options_override_the_case(tmp_path: Path) -> None:
    html = tmp_path / "r.html"
    res = runner.invoke(app, ["run", str(_case(tmp_path, codes='["aashto-lrfd"]')), "--quiet",
                              "--html", str(html), "--prepared-by", "A. Engineer",
                              "--document-number", "DC-0012", "--revision", "C"])
    assert res.exit_code in (0, 1, 3) and res.exit_code != 2, res.output
    text = html.read_text(encoding="utf-8")
    assert "A. Engineer" in text and "DC-0012" in text
    bad = runner.invoke(app, ["run", str(_case(tmp_path, codes='["aashto-lrfd"]')),
                              "--revision", "x" * 201])
    assert bad.exit_code == 2 and "--revision" in bad.output


def test_sweep_and_verify_accept_km_h(tmp_path: Path) -> None:
    case = _case(tmp_path, codes='["aashto-lrfd"]')
    res = runner.invoke(app, ["sweep", str(case), "--speeds-kmh", "54,90", "--csv", "-", "-q"])
    assert res.exit_code == 0, res.output
    speeds = sorted({float(line.split(",")[0]) for line in res.stdout.splitlines()[1:]})
    assert speeds == [pytest.approx(15.0), pytest.approx(25.0)]
    both = runner.invoke(app, ["sweep", str(case), "--speeds", "15", "--speeds-kmh", "54"])
    assert both.exit_code == 2
    res = runner.invoke(app, ["verify", str(case), "--speed-kmh", "90", "--monte-carlo", "10",
                              "--json", "-", "-q"])
    assert res.exit_code != 2, res.output
    assert json.loads(res.stdout)["speed"] == pytest.approx(25.0)


def _check(code: str, verdict: str, margin: float | None = 0.0, error: float | None = 1e-3):
    from vbicheck.compare import Check

    return Check(code=code, citation="", status="confirmed", effect="moment:span-1",
                 allowance=1.3, speed=20.0, surface="good", daf=1.3 - (margin or 0.0),
                 margin=margin, verdict=verdict, error=error,
                 undecided=verdict == "incomplete" and abs(margin or 0.0) <= (error or 0.0))


def test_refinement_runs_only_where_a_provision_verdict_depends_on_it() -> None:
    # an undecided check (margin within its error) matters only to a provision that no
    # decided check exceeds; an invalid (lift-off) row is not a numerical question
    from vbicheck.workflow import refinement_decides

    exceeded, covered = _check("a", "exceeded", -0.2), _check("a", "covered", 0.2)
    undecided = _check("a", "incomplete", 1e-4)
    assert not refinement_decides([exceeded, undecided])
    assert refinement_decides([covered, undecided])
    assert refinement_decides([undecided])
    assert not refinement_decides([covered, _check("a", "invalid", None, None)])
    assert not refinement_decides([covered, exceeded])
    # provision b still depends on its undecided check when a is exceeded
    assert refinement_decides([exceeded, undecided, _check("b", "covered", 0.3),
                               _check("b", "incomplete", -1e-4)])


def test_an_exceeded_provision_is_not_refined_for_its_undecided_checks() -> None:
    # Example 2 with vbicheck's defaults: every provision is exceeded by a decided check, and
    # support-shear checks of AS 5100.2-2017 and SIA 160 have margins inside their error
    # estimates (-0.008 at 25 m/s 'good', +0.031 at 35 m/s 'average' with a 3.7e-2 estimate):
    # they stay undecided, the run is not refined and the verdict is fail
    from vbicheck.case import load_case
    from vbicheck.compare import governing
    from vbicheck.workflow import run_case

    r = run_case(load_case(Path(__file__).parents[1] / "examples" / "example-2-defaults.toml"))
    assert r.refinements == 0 and r.verdict == "fail"
    undecided = [c for c in r.checks if c.verdict == "incomplete"]
    assert undecided and all(abs(c.margin) <= c.error for c in undecided)
    gov = governing(r.checks)
    assert {c.code for c in undecided} <= {k for k, g in gov.items() if g.verdict == "exceeded"}
