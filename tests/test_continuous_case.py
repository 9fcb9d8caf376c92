"""Continuous bridges in case files, results and the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.case import parse_case
from vbicheck.cli import app
from vbicheck.core.bridge import Bridge, ContinuousBridge
from vbicheck.errors import CaseFileError
from vbicheck.workflow import run_case

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "continuous" / "three-span-half-car.toml"

VEHICLE = """
[vehicle]
model = "sprung-mass"
mass = 40000.0
stiffness = 4.0e6
damping = 4.0e4

[surface]
classes = ["good"]

[analysis]
speeds = [25.0]
"""


def case_text(bridge: str, analysis: str = "") -> str:
    text = "[bridge]\n" + bridge + VEHICLE
    return text.replace("[analysis]\n", "[analysis]\n" + analysis)


def test_one_span_list_is_the_simply_supported_case():
    simple = parse_case(case_text("span = 40.0\nmass_per_length = 12000.0\n"
                                  "flexural_rigidity = 1.275e11\n"))
    listed = parse_case(case_text("spans = [40.0]\nmass_per_length = [12000.0]\n"
                                  "flexural_rigidity = 1.275e11\n"))
    assert isinstance(listed.bridge, Bridge) and listed.bridge == simple.bridge
    a, b = run_case(simple).to_json_dict(), run_case(listed).to_json_dict()
    for key in ("daf", "daf_moment", "dlc", "effects"):
        assert a["results"][0][key] == b["results"][0][key]


def test_continuous_case_with_values_per_span_and_sections():
    case = parse_case(case_text(
        "spans = [20.0, 30.0]\nmass_per_length = [10000.0, 12000.0]\n"
        "flexural_rigidity = [8e10, 1.2e11]\n", "sections = [10.0, 35.5]\n"))
    b = case.bridge
    assert isinstance(b, ContinuousBridge)
    assert b.spans == (20.0, 30.0) and b.masses == (10000.0, 12000.0)
    assert case.settings.sections == (10.0, 35.5)
    d = run_case(case).to_json_dict()
    assert d["bridge"]["spans"] == [20.0, 30.0] and d["bridge"]["supports"] == [0.0, 20.0, 50.0]
    names = list(d["bridge"]["effects"])
    assert names[:2] == ["deflection:span-1", "moment:span-1"]
    assert {"moment:support-2", "reaction:support-3", "deflection:x=10", "moment:x=35.5"} <= set(
        names)
    row = d["results"][0]
    assert set(row["effects"]) == set(names)
    for name, e in row["effects"].items():
        assert set(e) >= {"daf", "static", "max_deterministic", "max_rms"}
        assert e["static"] == d["bridge"]["effects"][name] > 0
    # the span-1 keys keep their meaning
    assert row["daf"] == row["effects"]["deflection:span-1"]["daf"]
    assert row["daf_moment"] == row["effects"]["moment:span-1"]["daf"]


@pytest.mark.parametrize("bridge, analysis, where", [
    ("mass_per_length = 1.2e4\nflexural_rigidity = 1e11\n", "", "span"),
    ("span = 30.0\nspans = [30.0]\nmass_per_length = 1.2e4\nflexural_rigidity = 1e11\n", "",
     "spans"),
    ("spans = [20.0, 30.0]\nmass_per_length = [1.2e4, 1.2e4, 1.2e4]\n"
     "flexural_rigidity = 1e11\n", "", "mass_per_length"),
    ("spans = [20.0, 30.0]\nmass_per_length = 1.2e4\nflexural_rigidity = 1e11\n",
     "sections = [50.0]\n", "analysis.sections"),
    ("spans = [20.0, 30.0]\nmass_per_length = 1.2e4\nflexural_rigidity = 1e11\n",
     "sections = [5.0, 5.0]\n", "sections"),
    ("spans = [20.0, 30.0]\nmass_per_length = 1.2e4\nflexural_rigidity = 1e11\n",
     "sections = [20.0]\n", "20: support 2, where the deflection is zero"),
])
def test_bad_continuous_input_names_the_field(bridge, analysis, where):
    with pytest.raises(CaseFileError) as exc:
        parse_case(case_text(bridge, analysis))
    assert where in str(exc.value)


def test_info_lists_supports_and_effects():
    res = CliRunner().invoke(app, ["info", str(EXAMPLE), "--json", "-"])
    assert res.exit_code == 0, res.output
    b = json.loads(res.stdout)["bridge"]
    assert b["supports"] == [0.0, 25.0, 60.0, 85.0]
    assert "moment:support-3" in b["effects"] and "deflection:x=42.5" in b["effects"]
    text = CliRunner().invoke(app, ["info", str(EXAMPLE)]).stdout
    assert "continuous over 3 spans" in text and "moment:support-2" in text


def test_sweep_scales_every_span_and_varies_the_number_of_spans():
    from vbicheck.batch import sweep

    case = parse_case(case_text("spans = [20.0, 30.0]\nmass_per_length = 12000.0\n"
                                "flexural_rigidity = 1.275e11\n"))
    result = sweep(case, [25.0], spans=[30.0, 60.0], span_counts=[1, 3])
    frame = result.frame
    assert sorted(set(zip(frame["n_spans"], frame["span"], strict=True))) == [
        (1, 30.0), (1, 60.0), (3, 30.0), (3, 60.0)]
    # one span of 30 m is the simple span: f1 = (pi/L)^2 sqrt(EI/m) / (2 pi)
    f1 = frame[(frame["n_spans"] == 1) & (frame["span"] == 30.0)]["f1"].iloc[0]
    assert f1 == pytest.approx((3.141592653589793 / 30.0) ** 2 * (1.275e11 / 12000.0) ** 0.5
                               / (2 * 3.141592653589793), rel=1e-12)
    # equal spans share the simple span's fundamental frequency (FE error < 1e-6)
    f3 = frame[(frame["n_spans"] == 3) & (frame["span"] == 30.0)]["f1"].iloc[0]
    assert f3 == pytest.approx(f1, rel=1e-6)
    # the scaled two-span bridge keeps its proportions: 20 + 30 -> 40 + 60
    assert case.bridge.with_span(60.0).spans == (40.0, 60.0)


def test_the_hogging_moment_governs_a_provision_end_to_end(tmp_path):
    # Two 40 m spans, the paper's half car at 15 m/s on a good surface: the moment over the
    # interior support amplifies most of all effects (1.156 against 1.132 for the reaction
    # under it, tests/test_continuous_dynamics.py), so AASHTO LRFD's one allowance (1.33,
    # every effect) is governed by it, with the least margin; the CLI's JSON names it
    text = EXAMPLE.read_text(encoding="utf-8")
    text = text.replace("spans = [25.0, 35.0, 25.0]", "spans = [40.0, 40.0]")
    text = text.replace('classes = ["smooth", "very-good", "good", "average", "poor"]',
                        'classes = ["good"]')
    text = text.replace("speeds = [15.0, 25.0, 35.0]", "speeds = [15.0]")
    text = text.replace("sections = [12.5, 42.5]", "sections = []")
    text = text.replace('codes = ["aashto-lrfd", "aashto-standard", "jtg-d60"]',
                        'codes = ["aashto-lrfd"]')
    assert 'codes = ["aashto-lrfd"]' in text
    path = tmp_path / "two-span.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "r.json"
    res = CliRunner().invoke(app, ["run", str(path), "--json", str(out), "--quiet"])
    assert res.exit_code == 0, res.output  # 1.16 < 1.33: covered
    data = json.loads(out.read_text(encoding="utf-8"))
    (row,) = data["results"]
    dafs = {name: e["daf"] for name, e in row["effects"].items()
            if not name.startswith("deflection")}
    assert max(dafs, key=dafs.get) == "moment:support-2"
    (gov,) = [x for x in data["governing"] if x["code"] == "aashto-lrfd"]
    assert gov["check"]["effect"] == "moment:support-2" and gov["check"]["verdict"] == "covered"
    assert gov["check"]["daf"] == pytest.approx(dafs["moment:support-2"], rel=1e-12)
    assert gov["check"]["margin"] == pytest.approx(1.33 - dafs["moment:support-2"], rel=1e-9)


def test_the_json_lists_the_checks_not_compared_beside_a_governing_one(tmp_path):
    """AASHTO Standard gives no length for the shear and reaction at an interior support:
    those checks are not applicable beside compared ones. The report and the console
    counted them as excluded; the JSON's `governing[].excluded` left them out (a tester's
    finding): now the three agree."""
    text = EXAMPLE.read_text(encoding="utf-8")
    for old, new in (("spans = [25.0, 35.0, 25.0]", "spans = [30.0, 30.0]"),
                     ('classes = ["smooth", "very-good", "good", "average", "poor"]',
                      'classes = ["good"]'),
                     ("speeds = [15.0, 25.0, 35.0]", "speeds = [20.0]"),
                     ("sections = [12.5, 42.5]", "sections = []")):
        assert old in text
        text = text.replace(old, new)
    path = tmp_path / "two-span.toml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "r.json"
    res = CliRunner().invoke(app, ["run", str(path), "--json", str(out), "--quiet"])
    assert res.exit_code == 1, res.output  # 2 x 30 m on good at 20 m/s: fails
    data = json.loads(out.read_text(encoding="utf-8"))
    (gov,) = [x for x in data["governing"] if x["code"] == "aashto-standard"]
    na = [c for c in data["checks"]
          if c["code"] == "aashto-standard" and c["verdict"] == "not applicable"]
    assert gov["check"] is not None and len(na) == 2  # shear and reaction at support 2
    assert sorted(e["effect"] for e in gov["excluded"]) == sorted(c["effect"] for c in na)
    assert {e["verdict"] for e in gov["excluded"]} == {"not applicable"}


def test_info_names_the_hogging_sections(tmp_path):
    """A section 1 m from support 2 has its moment's larger static extreme hogging: a
    provision takes it by its negative-moment rule. `info` said nothing of it (a tester's
    finding); it names it, and its JSON lists it."""
    text = EXAMPLE.read_text(encoding="utf-8").replace("sections = [12.5, 42.5]",
                                                       "sections = [12.5, 24.0, 42.5]")
    path = tmp_path / "c.toml"
    path.write_text(text, encoding="utf-8")
    res = CliRunner().invoke(app, ["info", str(path)])
    assert res.exit_code == 0, res.output
    (line,) = [ln for ln in res.stdout.splitlines() if ln.startswith("hogging")]
    assert line.endswith(": moment:x=24")
    out = tmp_path / "i.json"
    assert CliRunner().invoke(app, ["info", str(path), "--json", str(out)]).exit_code == 0
    assert json.loads(out.read_text(encoding="utf-8"))["bridge"]["hogging_sections"] == [
        "moment:x=24"]
