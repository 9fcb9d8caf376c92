"""The paper's Section 6 conclusion through the real workflow (``vbicheck run``).

Paper (Section 6, "Comparison of DAF with code values"), Example 2, bridge f1 = 3.2 Hz:
"the DAF recommended by AASHTO may underestimate the dynamic increment ... DAF recommended
by AS 5100.2 [5] covers the good road surface condition but may underestimate DAF for
bridges with average to poor road surface condition. SIA 160E [25] provides a good
estimation of the DAF for most bridges." Its Figs. 13/15 give DAF 1.44 for 35 m/s (good
surface) against AASHTO LRFD 1.33, AS 5100.2 1.4 and SIA 160 1.8 (2-4 Hz).

vbicheck does not reproduce "AS 5100.2 covers the good surface" at 35 m/s (DAF 1.414 >
1.4); the tests below assert what vbicheck gives, and tests/validation/README.md documents
the deviation.

One run of ``vbicheck run examples/paper-example-2.toml --json -`` (which calls
``vbicheck.workflow.run_case(vbicheck.case.load_case(...))``) serves every test here.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

CASE = Path(__file__).parents[1] / "examples" / "paper-example-2.toml"


@pytest.fixture(scope="module")
def run_result():
    r = CliRunner().invoke(app, ["run", str(CASE), "--json", "-", "--quiet"])
    return r, json.loads(r.stdout)


def check(data: dict, code: str, speed: float, surface: str) -> dict:
    (c,) = [c for c in data["checks"] if c["code"] == code and c["surface"] == surface
            and c["speed"] == pytest.approx(speed) and c["effect"] ==
            "deflection:span-1"]
    return c


def test_bridge_is_in_the_sia160_plateau(run_result) -> None:
    _, data = run_result
    # f1 = pi/(2 L^2) sqrt(EI/m) = 3.2 Hz for L = 40 m, EI = 1.275e11 N m^2, m = 12000 kg/m
    assert data["bridge"]["frequencies_hz"][0] == pytest.approx(3.2, abs=0.01)


def test_good_surface_35_m_s_exceeds_aashto_and_sia160_covers_it(run_result) -> None:
    _, data = run_result
    a = check(data, "aashto-lrfd", 35.0, "good")
    assert a["allowance"] == pytest.approx(1.33)
    assert a["verdict"] == "exceeded" and a["daf"] > 1.33
    s = check(data, "sia160", 35.0, "good")
    assert s["allowance"] == pytest.approx(1.8)
    assert s["verdict"] == "covered" and s["daf"] == a["daf"]
    assert "SIA 160" in s["citation"] and "AASHTO LRFD" in a["citation"]


def test_average_surface_exceeds_as5100_2(run_result) -> None:
    _, data = run_result
    c = check(data, "as5100.2", 35.0, "average")
    assert c["allowance"] == pytest.approx(1.4)
    assert c["verdict"] == "exceeded" and c["daf"] > 1.4


def test_sia160_covers_the_good_surface_at_every_speed(run_result) -> None:
    # "SIA 160E provides a good estimation of the DAF for most bridges"
    _, data = run_result
    good = [c for c in data["checks"] if c["code"] == "sia160" and c["surface"] == "good"]
    assert good and all(c["verdict"] == "covered" for c in good)


def test_overall_verdict_fail_and_exit_1(run_result) -> None:
    r, data = run_result
    assert data["verdict"] == "fail"
    assert r.exit_code == 1, r.output


def test_as5100_2_on_the_good_surface_is_exceeded_at_35_m_s_unlike_the_paper(run_result) -> None:
    # The paper says AS 5100.2 (1.4) "covers the good road surface condition"; its own
    # Section 5.1 DAF for good at 35 m/s is 1.40, equal to the allowance in two digits.
    # vbicheck gives 1.414 (1 % above, inside the 3 % band of that paper row), so the
    # check is exceeded at 35 m/s and covered at 15 and 25 m/s: the deviation from the
    # paper's text is documented in tests/validation/README.md (Section 6). The paper's
    # 1.4 is AS 5100.2's W80 wheel / A160 axle value (local effects): covering the span's
    # deflection, it shows its margin but passes nothing (incomplete, not covered).
    _, data = run_result
    verdicts = {}
    for v in (15.0, 25.0, 35.0):
        c = check(data, "as5100.2", v, "good")
        assert c["allowance"] == pytest.approx(1.4, abs=1e-12)
        verdicts[v] = c["verdict"]
    assert verdicts == {15.0: "incomplete", 25.0: "incomplete", 35.0: "exceeded"}
    # it covers at 15 and 25 m/s, as the paper says
    assert all(check(data, "as5100.2", v, "good")["margin"] > 0 for v in (15.0, 25.0))
    c = check(data, "as5100.2", 35.0, "good")
    # pinned within 2e-3 (twice the 0.1 % accuracy target of a DAF)
    assert c["daf"] == pytest.approx(1.4143, rel=2e-3)
    assert c["margin"] == pytest.approx(1.4 - c["daf"], abs=1e-12) and c["margin"] < -0.01
