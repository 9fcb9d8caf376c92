"""Code-provision files: every file loads with complete metadata, spot values against the
reference notes, clear errors for malformed files, and user folders (--codes-dir).

"ref §N" below is section N of the project's reference notes on code provisions (kept by
the maintainers, not shipped): the values and their confirmation marks [C2] / [C1] / [R]
that the provision files transcribe; each file names the public source it was read from
(``source.transcribed_from``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from vbicheck.errors import InputError, NotApplicableError, ProvisionError
from vbicheck.provisions import (
    STATUSES,
    allowance_curve,
    get_provision,
    load_file,
    load_provisions,
)
from vbicheck.resources import codes_dir

FT = 0.3048  # m per international foot (exact by definition)

# Status per provision, from the reference notes' marks: [C2] -> confirmed,
# [C1] -> secondary source, [R] -> unconfirmed.
EXPECTED_STATUS = {
    "aashto-lrfd": "confirmed",             # ref §0/§2: Table 3.6.2.1-1 [C2]
    "aashto-lrfd-fatigue": "confirmed",     # ref §2 [C2]
    "aashto-lrfd-joints": "confirmed",      # ref §2 [C2]
    "aashto-standard": "confirmed",         # ref §3: US form [C2] (SI form [R], not used)
    "as5100.2": "secondary source",         # ref §4: 0.4 [C1]
    "as5100.2-m1600": "confirmed",          # ref §4: 0.30 [C2]
    "as5100.2-tri-axle": "secondary source",  # ref §4: 0.35 [C1]
    "sia160": "secondary source",           # ref §0/§5: [C1] secondary source only
    "ohbdc-1983": "unconfirmed",            # ref §6: numbers [R]
    "csa-s6": "unconfirmed",                # ref §6: [R]
    "csa-s6-joints": "unconfirmed",         # ref §6: [R]
    "jtg-d60": "confirmed",                 # ref §8: mu formula [C2]
    "jtg-d60-local": "secondary source",    # ref §8: clause list [C1]
    "en1991-2-lm1": "secondary source",     # ref §7: LM1 wording [R] + one implementation [C1]
    "en1991-2-lm2": "confirmed",            # ref §7: LM2 quote [C1] + implementation -> [C2]
    "en1991-2-fatigue-joint": "secondary source",  # ref §7: Expr. (4.7) [C1]
    "jra-steel": "confirmed",               # ref §9: steel [C2]
    "jra-concrete-t-load": "unconfirmed",   # ref §9: RC/PC [R]
    "jra-rc-l-load": "unconfirmed",         # ref §9: RC/PC [R]
    "jra-pc-l-load": "unconfirmed",         # ref §9: RC/PC [R]
    "irc6-rc": "confirmed",                 # ref §9: [C2, two implementations]
    "irc6-steel": "confirmed",              # ref §9: [C2, two implementations]
    # current editions (issue 8 item 4): values believed unchanged / "included" recalled [R]
    "as5100.2-2017": "unconfirmed",         # ref §4: 2017 same values as 2004 [R]
    "as5100.2-2017-m1600": "unconfirmed",   # ref §4 [R]
    "as5100.2-2017-tri-axle": "unconfirmed",  # ref §4 [R]
    "sia261": "unconfirmed",                # ref §5: "included" [R]
}


def shipped_files() -> list[Path]:
    return sorted(codes_dir().rglob("*.toml"))


# --------------------------------------------------------------------------------------
# every shipped file


@pytest.mark.parametrize("path", shipped_files(), ids=lambda p: p.stem)
def test_every_file_loads_with_complete_metadata(path: Path) -> None:
    p = load_file(path)
    assert p.id == path.stem
    # layout codes/<code>/<edition>/<id>.toml
    assert len(path.relative_to(codes_dir()).parts) == 3
    for text in (p.code, p.title, p.edition, p.clause, p.table,
                 p.applies_to.load_model, p.applies_to.load_effect, p.applies_to.limit_state,
                 p.source.transcribed_from, p.source.confidence, p.citation,
                 p.applies_to.effects_source):
        assert text.strip()
    assert p.status in STATUSES
    # the confidence mark goes with the status: nothing is confirmed that is not
    assert p.source.mark == {"confirmed": "C2", "secondary source": "C1",
                             "unconfirmed": "R"}[p.status]
    assert path.read_text().startswith("#") and "format = 2\n" in path.read_text()
    assert p.effects and set(p.effects) <= {"deflection", "moment", "shear", "reaction"}
    assert p.scope in ("global", "local") and p.load_model == p.applies_to.load_model
    assert p.quantity.kind in ("increment", "factor", "included")
    if p.included:
        assert p.rule is None and p.valid is None
    else:
        assert p.rule is not None and p.quantity.symbol
        if p.variable.name != "none":
            assert p.valid is not None and p.variable.symbol and p.variable.unit
            assert p.variable.description


def test_shipped_ids_and_statuses_match_the_reference() -> None:
    provs = load_provisions()
    assert set(provs) == set(EXPECTED_STATUS)
    assert {k: p.status for k, p in provs.items()} == EXPECTED_STATUS
    assert len(provs) == len(shipped_files())


def test_interface_default_ids_exist() -> None:
    # interface.md section 1: [check] codes default
    provs = load_provisions()
    for pid in ("aashto-lrfd", "as5100.2", "sia160"):
        assert pid in provs


def test_loader_never_evaluates_text() -> None:
    files = sorted(Path(__file__).parents[1].joinpath("vbicheck", "provisions").glob("*.py"))
    assert len(files) >= 5  # the package: __init__, rules, model, loading, evaluate, ...
    for f in files:
        assert not re.search(r"(?<![.\w])(eval|exec)\(", f.read_text()), f.name


# --------------------------------------------------------------------------------------
# spot values (each with its source)


def daf(pid: str, **kw) -> float:
    return get_provision(pid).daf(**kw)


def test_aashto_lrfd() -> None:
    # ref §2 "For the tool": 1.33 (strength/service, truck only), 1.15 (fatigue), 1.75 (joints)
    assert daf("aashto-lrfd") == pytest.approx(1.33, abs=1e-12)
    assert daf("aashto-lrfd-fatigue") == pytest.approx(1.15, abs=1e-12)
    assert daf("aashto-lrfd-joints") == pytest.approx(1.75, abs=1e-12)
    p = get_provision("aashto-lrfd")
    # brief/citation format: title, edition, article, table
    assert p.citation == ("AASHTO LRFD Bridge Design Specifications, 9th ed. (2020), "
                          "Art. 3.6.2.1, Table 3.6.2.1-1")
    assert p.quantity.unit == "%" and p.value() == 33.0


def test_aashto_standard_at_40_m_in_feet() -> None:
    # ref §3: I = 50/(L + 125) <= 0.30 with L in ft; 40 m = 40/0.3048 ft = 131.23 ft
    L_ft = 40.0 / FT
    assert daf("aashto-standard", span=40.0) == pytest.approx(1 + 50 / (L_ft + 125), rel=1e-12)
    assert daf("aashto-standard", span=40.0) == pytest.approx(1.19513, abs=5e-6)
    # ref §3: the SI form 15.24/(L + 38) agrees to < 0.3 % (20 m -> 0.2623 vs 0.2628)
    assert daf("aashto-standard", span=20.0) - 1 == pytest.approx(0.2623, abs=5e-5)
    assert daf("aashto-standard", span=40.0) - 1 == pytest.approx(15.24 / 78, rel=3e-3)
    # ref §3: the 30 % cap governs for L <= 41.7 ft (12.7 m)
    assert daf("aashto-standard", span=10.0) == pytest.approx(1.30, abs=1e-12)
    assert daf("aashto-standard", span=13.0) < 1.30
    p = get_provision("aashto-standard")
    assert (p.variable.name, p.variable.unit) == ("span", "ft")


def test_as5100_2() -> None:
    # ref §4 "For the tool": 1.40 wheel/axle, 1.30 M1600, 1.35 tri-axle group
    assert daf("as5100.2") == pytest.approx(1.40, abs=1e-12)
    assert daf("as5100.2-m1600") == pytest.approx(1.30, abs=1e-12)
    assert daf("as5100.2-tri-axle") == pytest.approx(1.35, abs=1e-12)


@pytest.mark.parametrize("f, expected", [
    (3.2, 1.8),   # ref §5: 1.8 for 2-4 Hz (issue 3: "SIA 160 at 3.2 Hz is 1.8")
    (2.0, 1.8),   # lower end of the plateau, inside the valid range
    (4.0, 1.8),
    (4.5, 1.6),   # ref §5: "presumably linear 4-5 Hz": midway between 1.8 and 1.4
    (5.0, 1.4),
    (6.0, 1.4),   # ref §5: 1.4 for f0 > 5 Hz (issue 3: "at 6 Hz is 1.4")
    (20.0, 1.4),
])
def test_sia160(f: float, expected: float) -> None:
    assert daf("sia160", frequency=f) == pytest.approx(expected, abs=1e-12)


def test_sia160_below_2_hz_is_not_applicable_not_extrapolated() -> None:
    # ref §5: the branch below 2 Hz was not found (recalled only [R])
    p = get_provision("sia160")
    for f in (1.99, 1.5, 0.5):
        with pytest.raises(NotApplicableError, match="outside the valid range") as exc:
            p.daf(frequency=f)
        assert "not extrapolated" in str(exc.value) and "2 Hz" in str(exc.value)


def test_sia160_status_between_4_and_5_hz_is_unconfirmed() -> None:
    # ref §13: breakpoints between 4 and 5 Hz not confirmed
    p = get_provision("sia160")
    assert p.status_at(4.5) == "unconfirmed"
    assert p.status_at(3.2) == p.status_at(6.0) == "secondary source"


@pytest.mark.parametrize("f, dla", [
    (1.5, 0.267), (2.0, 0.333), (5.0, 0.333),   # ref §6 sample values (3 digits)
    (3.0, 0.40), (0.5, 0.20), (8.0, 0.20),      # ref §6: plateau 2.5-4.5 Hz, 0.20 <= 1 and >= 6 Hz
])
def test_ohbdc_1983(f: float, dla: float) -> None:
    assert daf("ohbdc-1983", frequency=f) == pytest.approx(1 + dla, abs=5e-4)


@pytest.mark.parametrize("n, expected", [(1, 1.40), (2, 1.30), (3, 1.25), (5, 1.25)])
def test_csa_s6_by_number_of_axles(n: int, expected: float) -> None:
    # ref §6: 0.40 one axle; 0.30 two axles; 0.25 three or more
    assert daf("csa-s6", n_axles=n) == pytest.approx(expected, abs=1e-12)


def test_csa_s6_outside_range() -> None:
    p = get_provision("csa-s6")
    with pytest.raises(NotApplicableError):
        p.daf(n_axles=0)
    with pytest.raises(NotApplicableError, match="whole"):
        p.daf(n_axles=1.5)  # type: ignore[arg-type]
    assert daf("csa-s6-joints") == pytest.approx(1.50, abs=1e-12)  # ref §6: 0.50 deck joints


def test_jtg_d60() -> None:
    # ref §8: mu = 0.1767 ln f - 0.0157 for 1.5 <= f <= 14 Hz (issue 3 spot value at 3.2 Hz)
    assert daf("jtg-d60", frequency=3.2) == pytest.approx(1 + 0.1767 * math.log(3.2) - 0.0157,
                                                          rel=1e-12)
    # ref §8 samples (3 digits): 2 -> 0.107, 3 -> 0.178, 4 -> 0.229, 5 -> 0.269, 8 -> 0.352,
    # 10 -> 0.391; 1.5 Hz -> 0.0559; 14 Hz -> 0.4506
    for f, mu in ((2, 0.107), (3, 0.178), (4, 0.229), (5, 0.269), (8, 0.352), (10, 0.391)):
        assert daf("jtg-d60", frequency=f) == pytest.approx(1 + mu, abs=5e-4)
    assert daf("jtg-d60", frequency=1.5) == pytest.approx(1.0559, abs=5e-5)
    assert daf("jtg-d60", frequency=14.0) == pytest.approx(1.4506, abs=5e-5)
    # ref §8: 0.05 below 1.5 Hz, 0.45 above 14 Hz
    assert daf("jtg-d60", frequency=1.0) == pytest.approx(1.05, abs=1e-12)
    assert daf("jtg-d60", frequency=1.4999) == pytest.approx(1.05, abs=1e-12)
    assert daf("jtg-d60", frequency=20.0) == pytest.approx(1.45, abs=1e-12)
    assert daf("jtg-d60-local") == pytest.approx(1.3, abs=1e-12)  # ref §8 item 6


def test_en1991_2_load_models_include_the_amplification() -> None:
    # ref §7: LM1/LM2 "dynamic amplification included"; no factor is invented
    for pid in ("en1991-2-lm1", "en1991-2-lm2"):
        p = get_provision(pid)
        assert p.included
        with pytest.raises(NotApplicableError, match="included"):
            p.daf(frequency=3.2, span=40.0, n_axles=2)


@pytest.mark.parametrize("D, expected", [
    # ref §7: XC FEM unit-test values for D = 0...6 m
    (0, 1.30), (1, 1.25), (2, 1.20), (3, 1.15), (4, 1.10), (5, 1.05), (6, 1.00), (10, 1.00)])
def test_en1991_2_fatigue_joint(D: float, expected: float) -> None:
    assert daf("en1991-2-fatigue-joint", joint_distance=D) == pytest.approx(expected, abs=1e-12)


def test_en1991_2_fatigue_joint_needs_the_distance() -> None:
    with pytest.raises(NotApplicableError, match="expansion joint"):
        get_provision("en1991-2-fatigue-joint").daf(frequency=3.2, span=40.0, n_axles=2)


def test_jra_span_formulas_at_40_m() -> None:
    # ref §9: steel 20/(50+L); RC/PC T-load 20/(50+L); RC L-load 7/(20+L); PC L-load 10/(25+L)
    assert daf("jra-steel", span=40.0) == pytest.approx(1 + 20 / 90, rel=1e-12)
    assert daf("jra-concrete-t-load", span=40.0) == pytest.approx(1 + 20 / 90, rel=1e-12)
    assert daf("jra-rc-l-load", span=40.0) == pytest.approx(1 + 7 / 60, rel=1e-12)
    assert daf("jra-pc-l-load", span=40.0) == pytest.approx(1 + 10 / 65, rel=1e-12)


def test_irc6_span_formulas() -> None:
    # ref §9: RC/composite 4.5/(6+L) <= 0.5; steel 9/(13.5+L) <= 0.545
    assert daf("irc6-rc", span=40.0) == pytest.approx(1 + 4.5 / 46, rel=1e-12)
    assert daf("irc6-steel", span=40.0) == pytest.approx(1 + 9 / 53.5, rel=1e-12)
    assert daf("irc6-rc", span=2.0) == pytest.approx(1.5, abs=1e-12)      # cap (L <= 3 m)
    assert daf("irc6-steel", span=2.0) == pytest.approx(1.545, abs=1e-12)
    with pytest.raises(NotApplicableError):
        get_provision("irc6-rc").daf(span=0.0)


def test_missing_variable_is_not_applicable() -> None:
    with pytest.raises(NotApplicableError, match="frequency"):
        get_provision("sia160").daf(span=40.0)


# --------------------------------------------------------------------------------------
# curve for the report (paper Fig. 17)


def test_allowance_curve_nan_outside_the_valid_range() -> None:
    f = np.array([1.5, 3.2, 4.5, 6.0])
    c = allowance_curve(get_provision("sia160"), f)
    assert np.isnan(c[0])
    np.testing.assert_allclose(c[1:], [1.8, 1.6, 1.4], atol=1e-12)
    np.testing.assert_allclose(allowance_curve(get_provision("aashto-lrfd"), f), 1.33)
    np.testing.assert_allclose(allowance_curve(get_provision("jra-steel"), f, span=40.0),
                               1 + 20 / 90)
    assert np.isnan(allowance_curve(get_provision("jra-steel"), f)).all()  # no span given
    assert np.isnan(allowance_curve(get_provision("en1991-2-lm1"), f)).all()


# --------------------------------------------------------------------------------------
# malformed files, unknown ids, user folders

VALID = """\
format = 1
id = "my-code"

[code]
name = "My Code"
title = "My Bridge Code"
edition = "2024"
clause = "Cl. 1.2"
table = "Table 1"

[applies_to]
load_model = "design truck"
load_effect = "bending moment"
limit_state = "ultimate"

[quantity]
kind = "increment"
symbol = "I"
unit = "-"

[variable]
name = "frequency"
symbol = "f"
unit = "Hz"
description = "fundamental frequency"

[valid]
min = 1.0
max = 10.0

[rule]
form = "table"
points = [[1.0, 0.2], [5.0, 0.4], [10.0, 0.2]]

[source]
transcribed_from = "a test"
status = "unconfirmed"
reference = "tests/test_provisions.py"
"""


def write(folder: Path, text: str, name: str = "my-code") -> Path:
    path = folder / "my" / "2024" / f"{name}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_valid_user_file_loads(tmp_path: Path) -> None:
    p = load_file(write(tmp_path, VALID))
    assert p.daf(frequency=5.0) == pytest.approx(1.4)
    assert p.daf(frequency=3.0) == pytest.approx(1.3)


@pytest.mark.parametrize("old, new, field, hint", [
    ('clause = "Cl. 1.2"\n', "", "code.clause", "required key is missing"),
    ('clause = "Cl. 1.2"', 'clause = ""', "code.clause", "must not be empty"),
    ('kind = "increment"', 'kind = "multiplier"', "quantity.kind", "'factor'"),
    ('form = "table"', 'form = "eval"', "rule.form",
     "'eval': not a rule form; use one of constant, table, reciprocal, logarithmic, "
     "linear-decay, piecewise"),
    ('form = "table"', 'form = "table"\nvalu = 3', "rule.valu", "unknown key"),
    ("[[1.0, 0.2], [5.0, 0.4]", "[[1.0, 0.2], [0.5, 0.4]", "rule.points[1]", "increasing"),
    ("[10.0, 0.2]]", '[10.0, "a"]]', "rule.points[2][1]", "'a': must be a number"),
    ("max = 10.0", "max = 20.0", "rule.points", "span the valid range"),
    ("max = 10.0", "max = 0.5", "valid.max", "above valid.min"),
    ('status = "unconfirmed"', 'status = "C2"', "source.status", "'secondary source'"),
    ('name = "frequency"', 'name = "speed"', "variable.name", "'joint_distance'"),
    ('unit = "Hz"', 'unit = "rad/s"', "variable.unit", "'Hz'"),
    ('id = "my-code"', 'id = "other"', "id", "file name"),
    ("format = 1", "format = 3", "format", "format = 2"),
    ("[valid]\nmin = 1.0\nmax = 10.0\n", "", "valid", "required table is missing"),
    # a percentage typed as a fraction: DAF 41 is no dynamic allowance
    ("[[1.0, 0.2], [5.0, 0.4], [10.0, 0.2]]", "[[1.0, 20], [5.0, 40], [10.0, 20]]",
     "rule", "gives DAF 21"),
    ("min = 1.0", "min = 1.0\nmin_inclusive = 1", "valid.min_inclusive", "true or false"),
    ('transcribed_from = "a test"', "transcribed_from = 3", "source.transcribed_from",
     "3: must be text in quotes"),
])
def test_malformed_file_names_file_and_field(tmp_path: Path, old: str, new: str, field: str,
                                             hint: str) -> None:
    assert old in VALID
    path = write(tmp_path, VALID.replace(old, new, 1))
    with pytest.raises(ProvisionError) as exc:
        load_file(path)
    msg = str(exc.value)
    assert "\n" not in msg
    assert "my-code.toml" in msg
    assert f": {field}: " in msg
    assert hint in msg
    assert isinstance(exc.value, InputError)


def test_invalid_toml(tmp_path: Path) -> None:
    path = write(tmp_path, VALID.replace('name = "My Code"', "name = My Code"))
    with pytest.raises(ProvisionError, match=r"my-code\.toml: not valid TOML"):
        load_file(path)


def test_unknown_id_lists_valid_ids() -> None:
    with pytest.raises(ProvisionError) as exc:
        get_provision("aashto")
    msg = str(exc.value)
    assert "'aashto'" in msg and "valid ids:" in msg
    for pid in EXPECTED_STATUS:
        assert pid in msg


def test_codes_dir_adds_a_users_folder(tmp_path: Path) -> None:
    write(tmp_path, VALID)
    provs = load_provisions([tmp_path])
    assert "my-code" in provs and "sia160" in provs
    assert get_provision("my-code", [tmp_path]).daf(frequency=5.0) == pytest.approx(1.4)
    with pytest.raises(ProvisionError, match="valid ids"):
        get_provision("my-code")  # not without the folder


def test_duplicate_id_names_both_files(tmp_path: Path) -> None:
    text = VALID.replace('id = "my-code"', 'id = "sia160"')
    write(tmp_path, text, name="sia160")
    with pytest.raises(ProvisionError, match=r"sia160\.toml: id: 'sia160' is already defined"):
        load_provisions([tmp_path])


def test_codes_dir_must_be_a_folder(tmp_path: Path) -> None:
    with pytest.raises(ProvisionError, match="not a folder"):
        load_provisions([tmp_path / "missing"])


def test_included_provision_rejects_a_rule(tmp_path: Path) -> None:
    text = VALID.replace('kind = "increment"', 'kind = "included"')
    with pytest.raises(ProvisionError, match=r"my-code\.toml: rule: .*included in the load model"):
        load_file(write(tmp_path, text))


def test_a_provision_stating_no_effects_never_passes_by_an_explicit_effect(tmp_path: Path):
    # a format-1 file names no effects: compared with the deflection as check.effect asks,
    # its cover cannot show that the effects it is for were compared (a reviewer's finding)
    from types import SimpleNamespace

    from vbicheck.compare import governing, incomplete_reasons, overall_verdict, run_checks

    write(tmp_path, VALID)
    assert get_provision("my-code", [tmp_path]).effects == ()
    row = SimpleNamespace(speed=20.0, surface="good", daf=1.1, daf_moment=1.1,
                          error={"daf": 0.0, "daf_moment": 0.0})
    checks = run_checks([row], f1_hz=5.0, span=40.0, n_axles=2, provision_ids=["my-code"],
                        effect="deflection", codes_dirs=[tmp_path])
    assert [c.verdict for c in checks] == ["covered"]
    assert governing(checks)["my-code"].verdict == "incomplete"
    assert overall_verdict(checks, ["my-code"]) == "incomplete"
    assert incomplete_reasons(checks, ["my-code"]) == [
        "my-code: its file states no load effects it covers, so check.effect = 'deflection' "
        "cannot show that they were compared"]
