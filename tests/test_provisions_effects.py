"""Load-effect names, bridge quantities and the allowance per effect (issues 8 and 10):
which effects a provision covers, its scope, editions and supersession, and the codes'
per-effect rules for continuous bridges.

Sources of the per-effect rules (as the provision files cite them): AASHTO Standard
Specifications 17th ed. Art. 3.8.2.2 (span for positive moment, mean of the two adjacent
spans for negative moment), transcribed from a public moving-load tool's changelog [C1];
JTG D60 commentary to 4.3.2 (f1 for sagging moment and shear, f2 for hogging moment) via
a public JTG design tool [C1], f1 for reactions [C2].
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest

from vbicheck.errors import InputError
from vbicheck.provisions import (
    BridgeQuantities,
    evaluate,
    get_provision,
    load_provisions,
    parse_effect,
)
from vbicheck.quantities import VARIABLES, EffectName
from vbicheck.resources import codes_dir

FT = 0.3048


# --------------------------------------------------------------------------------------
# effect names and quantities


@pytest.mark.parametrize("name, parsed", [
    ("deflection:span-1", EffectName("deflection", "span", index=1)),
    ("moment:support-2", EffectName("moment", "support", index=2)),
    ("shear:support-12", EffectName("shear", "support", index=12)),
    ("reaction:support-1", EffectName("reaction", "support", index=1)),
    ("moment:x=12.5", EffectName("moment", "x", x=12.5)),
    ("deflection:x=0", EffectName("deflection", "x", x=0.0)),
])
def test_parse_effect(name: str, parsed: EffectName) -> None:
    assert parse_effect(name) == parsed
    assert str(parse_effect(name)) == name.replace("x=0", "x=0")
    assert parse_effect(name).hogging is (name == "moment:support-2")


@pytest.mark.parametrize("name, hint", [
    ("moment", "<kind>:<place>"), ("torsion:span-1", "unknown kind"),
    ("moment:span-0", "unknown place"), ("moment:midspan", "unknown place"),
    ("moment:x=abc", "number of metres"), ("moment:x=-1", ">= 0"),
    ("moment:x=inf", "finite"), ("moment:span-1:x", "<kind>:<place>"),
])
def test_parse_effect_refuses_with_what_is_allowed(name: str, hint: str) -> None:
    with pytest.raises(InputError, match=re.escape(hint)) as exc:
        parse_effect(name)
    assert "\n" not in str(exc.value) and repr(name) in str(exc.value)


def test_bridge_quantities() -> None:
    q = BridgeQuantities(frequencies=(2.0, 3.1), spans=(25.0, 35.0, 25.0), n_axles=3)
    assert q.supports == (0.0, 25.0, 60.0, 85.0)
    assert q.frequency(1) == 2.0 and q.frequency(2) == 3.1 and q.frequency(3) is None
    assert q.adjacent_spans(1) == (25.0,) and q.adjacent_spans(2) == (25.0, 35.0)
    assert q.span_at(parse_effect("moment:x=30")) == 2
    assert q.span_at(parse_effect("moment:support-2")) is None
    with pytest.raises(AttributeError):
        q.n_axles = 2  # type: ignore[misc]  # frozen
    for bad in (dict(frequencies=(3.0, 2.0)), dict(frequencies=(0.0,)), dict(spans=(-1.0,)),
                dict(n_axles=0), dict(n_axles=1.5), dict(joint_distance=-1.0),
                dict(spans=(math.nan,)), dict(loaded_lengths={"moment:span-1": 0.0})):
        with pytest.raises(InputError):
            BridgeQuantities(**bad)
    for bad_place in ("moment:span-4", "moment:support-5", "moment:x=86"):
        with pytest.raises(InputError, match="bridge|numbered|span"):
            evaluate(get_provision("aashto-lrfd"), q, bad_place)


def test_variable_registry() -> None:
    # one registry: name, description, SI unit, codes-daf option, Provision.daf keyword
    assert set(VARIABLES) == {"none", "frequency", "span", "axles", "joint_distance"}
    assert VARIABLES["frequency"].si_unit == "Hz" and VARIABLES["span"].si_unit == "m"
    assert {v.option for v in VARIABLES.values()} == {"", "--frequency", "--span", "--axles",
                                                      "--distance"}
    assert VARIABLES["span"].units["ft"] == FT
    for p in load_provisions().values():  # every file's unit is one the registry allows
        assert p.variable.unit in p.variable.spec.units


# --------------------------------------------------------------------------------------
# the simply supported case: evaluate gives the values the provisions always gave


@pytest.mark.parametrize("pid", sorted(load_provisions()))
def test_simple_span_evaluate_equals_daf(pid: str) -> None:
    p = get_provision(pid)
    effects = ("deflection:span-1", "moment:span-1", "shear:support-1", "reaction:support-2")
    # what the analysis gives a 40 m simple span and a two-axle vehicle: every effect's
    # influence line is loaded over the span and holds both axles (tests/test_loaded_parts.py)
    q = BridgeQuantities(frequencies=(3.2, 12.8), spans=(40.0,), n_axles=2,
                         loaded_lengths=dict.fromkeys(effects, 40.0),
                         axles_on_lines=dict.fromkeys(effects, 2))
    for effect in effects:
        a = evaluate(p, q, effect)
        if p.included:
            assert a.value is None and a.verdict == "included"
        elif p.variable.name == "joint_distance":
            assert a.value is None and a.verdict == "not applicable"
            assert "expansion joint" in a.reason
        else:
            assert a.value == p.daf(frequency=3.2, span=40.0, n_axles=2), effect
            assert a.verdict is None and a.status == p.status_at(
                p.variable_value(frequency=3.2, span=40.0, n_axles=2))
        assert a.covers is p.covers(effect)


def test_basis_strings_unchanged_for_a_simple_span() -> None:
    q = BridgeQuantities.simple_span(3.2, 40.0, 2)
    assert evaluate(get_provision("sia160"), q, "deflection:span-1").basis == "f0 = 3.2 Hz"
    assert evaluate(get_provision("aashto-standard"), q, "moment:span-1").basis == (
        "L = 131.2 ft (40 m)")
    assert evaluate(get_provision("csa-s6"), q, "deflection:span-1").basis == "n = 2"
    assert evaluate(get_provision("aashto-lrfd"), q, "moment:span-1").basis == ""


# --------------------------------------------------------------------------------------
# effects covered, scope, load model


def test_covers_and_notes() -> None:
    sia = get_provision("sia160")
    assert sia.effects == ("moment", "shear", "reaction")
    assert sia.covers("moment:span-1") and sia.covers("moment")
    assert not sia.covers("deflection:span-1")
    q = BridgeQuantities.simple_span(3.2, 40.0, 2)
    a = evaluate(sia, q, "deflection:span-1")
    assert a.value == 1.8 and not a.covers  # the paper's comparison still works ...
    assert "not deflection" in a.note        # ... with a note
    assert evaluate(sia, q, "moment:span-1").note == ""
    local = evaluate(get_provision("as5100.2"), q, "moment:span-1")
    assert local.covers and "local effects" in local.note and "W80" in local.note


def test_as5100_global_effect_choice() -> None:
    # issue 8: as5100.2-m1600 (M1600 moving traffic, 0.30) is the global-effect provision,
    # as5100.2 (W80 wheel / A160 axle, 0.4) is local
    m1600 = get_provision("as5100.2-m1600")
    assert m1600.scope == "global" and m1600.covers("moment:span-1")
    assert "M1600 moving traffic" in m1600.load_model and m1600.daf() == pytest.approx(1.30)
    assert get_provision("as5100.2").scope == "local"
    assert get_provision("as5100.2-tri-axle").scope == "local"
    assert get_provision("as5100.2-2017-m1600").scope == "global"


@pytest.mark.parametrize("pid", ["aashto-lrfd-joints", "csa-s6-joints", "jtg-d60-local",
                                 "en1991-2-lm2", "en1991-2-fatigue-joint"])
def test_local_provisions(pid: str) -> None:
    assert get_provision(pid).scope == "local"


# --------------------------------------------------------------------------------------
# editions and supersession


def test_superseded_editions() -> None:
    provs = load_provisions()
    sup = {k: p.superseded_by for k, p in provs.items() if p.superseded_by}
    assert sup["as5100.2"] == "as5100.2-2017"
    assert sup["as5100.2-m1600"] == "as5100.2-2017-m1600"
    assert sup["as5100.2-tri-axle"] == "as5100.2-2017-tri-axle"
    assert sup["sia160"] == "sia261"
    for old, new in sup.items():
        assert new in provs and not provs[new].superseded_by, old  # the chain ends
        assert provs[old].superseded_note
    # the current editions: same values as 2004 but only believed unchanged [R]
    for old in ("as5100.2", "as5100.2-m1600", "as5100.2-tri-axle"):
        new = provs[sup[old]]
        assert new.edition == "2017" and new.status == "unconfirmed"
        assert new.daf() == provs[old].daf()
    sia261 = provs["sia261"]
    assert sia261.included and sia261.status == "unconfirmed"  # "included" is [R]


def test_unknown_superseded_by_is_an_error(tmp_path: Path) -> None:
    src = (codes_dir() / "sia160" / "1989" / "sia160.toml").read_text()
    path = tmp_path / "x" / "1" / "old.toml"
    path.parent.mkdir(parents=True)
    path.write_text(src.replace('id = "sia160"', 'id = "old"')
                    .replace('superseded_by = "sia261"', 'superseded_by = "nothing"'))
    from vbicheck.errors import ProvisionError
    with pytest.raises(ProvisionError, match=r"old\.toml: code\.superseded_by: 'nothing'"):
        load_provisions([tmp_path])


def test_citation_comes_first_and_source_apart() -> None:
    for p in load_provisions().values():
        assert p.citation.startswith(p.title)
        assert p.clause in p.citation and p.edition in p.citation
        assert p.source.transcribed_from not in p.citation


def test_nothing_outside_the_repository_is_named() -> None:
    for f in [*codes_dir().rglob("*.toml"), codes_dir() / "README.md"]:
        text = f.read_text()
        assert "shared/" not in text and "../" not in text and "code-provisions.md" \
            not in text, f.name


def test_readme_table_lists_every_provision() -> None:
    rows = {}
    text = (codes_dir() / "README.md").read_text()
    for line in text[text.index("## Shipped provisions"):].splitlines():
        m = re.match(r"^\| `([^`]+)` \|(.*)\|$", line)
        if m:
            rows[m.group(1)] = [c.strip() for c in m.group(2).split("|")]
    provs = load_provisions()
    assert set(rows) == set(provs)
    for pid, p in provs.items():
        edition, clause, _rule, effects, scope, status, sup = rows[pid]
        assert edition == f"{p.code} {p.edition}"
        assert clause and clause in p.clause
        assert effects.startswith(", ".join(p.effects))
        assert scope == p.scope and status.split(";")[0] == p.status
        assert sup == (f"`{p.superseded_by}`" if p.superseded_by else "-")


# --------------------------------------------------------------------------------------
# per-effect rules on a continuous bridge

CONT = BridgeQuantities(frequencies=(2.0, 3.1, 5.0), spans=(25.0, 35.0, 25.0), n_axles=2)


def std(L_m: float) -> float:
    return 1 + min(0.30, 50 / (L_m / FT + 125))


def test_aashto_standard_loaded_length_per_effect() -> None:
    p = get_provision("aashto-standard")
    sag = evaluate(p, CONT, "moment:span-2")
    assert sag.value == pytest.approx(std(35.0), rel=1e-14)
    assert "span 2" in sag.basis and sag.status == "secondary source"
    hog = evaluate(p, CONT, "moment:support-2")  # mean of 25 and 35 m
    assert hog.value == pytest.approx(std(30.0), rel=1e-14)
    assert "mean of spans 25 and 35 m" in hog.basis and "Art. 3.8.2.2" in hog.reason
    end = evaluate(p, CONT, "shear:support-1")
    assert end.value == pytest.approx(std(25.0), rel=1e-14) and "end span" in end.basis
    for effect in ("reaction:support-2", "shear:support-3", "shear:x=30"):
        a = evaluate(p, CONT, effect)
        assert a.value is None and a.verdict == "not applicable" and a.reason, effect
        # ruled out by an unconfirmed per-effect rule: the check says so (the provision
        # itself is confirmed)
        assert a.status == "unconfirmed" and p.status == "confirmed", effect
    assert "not settled" in evaluate(p, CONT, "reaction:support-2").reason
    # the same rules on a single span give the span and the file's own status
    one = BridgeQuantities.simple_span(3.2, 35.0, 2)
    assert evaluate(p, one, "moment:span-1").status == "confirmed"
    assert evaluate(p, one, "moment:span-1").value == pytest.approx(std(35.0), rel=1e-14)


def test_jtg_d60_frequency_per_effect() -> None:
    p = get_provision("jtg-d60")

    def mu(f: float) -> float:
        return 1 + (-0.0157 + 0.1767 * math.log(f))

    sag = evaluate(p, CONT, "moment:span-2")
    assert sag.value == mu(2.0) and sag.basis == "f = 2 Hz"
    hog = evaluate(p, CONT, "moment:support-2")
    assert hog.value == mu(3.1) and "2nd natural frequency" in hog.basis
    assert hog.status == "secondary source"
    assert evaluate(p, CONT, "shear:support-2").value == mu(2.0)
    reaction = evaluate(p, CONT, "reaction:support-2")
    assert reaction.value == mu(2.0) and reaction.status == "confirmed"  # f1: [C2]
    assert not evaluate(p, CONT, "deflection:span-1").covers  # checked without impact
    only_f1 = BridgeQuantities(frequencies=(2.0,), spans=(25.0, 35.0))
    a = evaluate(p, only_f1, "moment:support-2")
    assert a.value is None and "2nd natural frequency" in a.reason


def test_default_span_at_an_unequal_interior_support_is_not_applicable() -> None:
    # no per-effect rule (IRC 6): the span the section lies in; at an interior support
    # between unequal spans the code does not say which
    p = get_provision("irc6-rc")
    a = evaluate(p, CONT, "moment:support-2")
    assert a.value is None and "does not say which length" in a.reason
    equal = BridgeQuantities(spans=(30.0, 30.0))
    assert evaluate(p, equal, "moment:support-2").value == 1 + 4.5 / 36
    assert evaluate(p, CONT, "moment:x=30").value == 1 + 4.5 / 41  # in span 2


def test_loaded_length_from_the_analysis(tmp_path: Path) -> None:
    src = (codes_dir() / "irc6" / "edition-not-stated" / "irc6-rc.toml").read_text()
    path = tmp_path / "x" / "1" / "ll.toml"
    path.parent.mkdir(parents=True)
    path.write_text(src.replace('id = "irc6-rc"', 'id = "ll"') + """
[[per_effect]]
effects = ["moment"]
take = "loaded-length"
status = "unconfirmed"
source = "a test"
""")
    p = get_provision("ll", [tmp_path])
    q = BridgeQuantities(spans=(25.0, 35.0), loaded_lengths={"moment:support-2": 20.0})
    assert evaluate(p, q, "moment:support-2").value == 1 + 4.5 / 26
    assert evaluate(p, q, "moment:support-2").status == "unconfirmed"
    assert "loaded length" in evaluate(p, q, "moment:span-1").reason


def _with_rule(tmp_path: Path, base: Path, old_id: str, new_id: str, rule: str) -> Path:
    """A copy of a shipped provision file under a new id with ``rule`` as its only
    per-effect rule."""
    src = base.read_text().replace(f'id = "{old_id}"', f'id = "{new_id}"')
    path = tmp_path / new_id / "1" / f"{new_id}.toml"
    path.parent.mkdir(parents=True)
    path.write_text(src.partition("[[per_effect]]")[0] + rule)
    return path


AXLES_RULE = """
[[per_effect]]
effects = ["moment", "shear"]
take = "axles-on-influence-line"
status = "unconfirmed"
source = "a test"
"""


def test_axles_on_the_influence_line(tmp_path: Path) -> None:
    _with_rule(tmp_path, codes_dir() / "csa-s6" / "s6-19" / "csa-s6.toml", "csa-s6", "ax",
               AXLES_RULE)
    p = get_provision("ax", [tmp_path])
    q = BridgeQuantities(spans=(6.0, 30.0), n_axles=3,
                         loaded_lengths={"moment:span-1": 6.0, "moment:support-2": 36.0},
                         axles_on_lines={"moment:span-1": 1, "moment:support-2": 2,
                                         "shear:support-1": 1})
    a = evaluate(p, q, "moment:span-1")
    assert a.value == 1.40 and a.basis == (  # one axle (the file's rule, ref §6 [R])
        "n = 1, axle on the influence line of moment:span-1 (6 m)")
    a = evaluate(p, q, "moment:support-2")
    assert a.value == 1.30 and a.basis == (
        "n = 2, axles on the influence line of moment:support-2 (36 m)")
    # without its loaded length the basis names the count alone
    assert evaluate(p, q, "shear:support-1").basis == (
        "n = 1, axle on the influence line of shear:support-1")
    # a kind the rule does not select keeps the vehicle's number of axles
    assert evaluate(p, q, "reaction:support-1").basis == "n = 3"
    assert evaluate(p, q, "reaction:support-1").value == 1.25
    # not given: not applicable, never the vehicle's total in its place
    a = evaluate(p, q, "moment:span-2")
    assert a.value is None and a.verdict == "not applicable"
    assert "axles n on the influence line of moment:span-2" in a.reason


def test_a_rule_read_from_the_analysis_carries_its_status_on_one_span(tmp_path: Path) -> None:
    # a span or frequency rule on one span gives the provision's own case; a rule read from
    # the influence line does not, so its status applies there too
    src = codes_dir() / "irc6" / "edition-not-stated" / "irc6-rc.toml"
    _with_rule(tmp_path, src, "irc6-rc", "ll1", AXLES_RULE.replace(
        '"axles-on-influence-line"', '"loaded-length"'))
    p = get_provision("ll1", [tmp_path])
    assert p.status != "unconfirmed"
    q = BridgeQuantities(spans=(40.0,), loaded_lengths={"moment:span-1": 40.0})
    a = evaluate(p, q, "moment:span-1")
    assert a.value == 1 + 4.5 / 46 and a.status == "unconfirmed"
    assert a.basis == "L = 40 m, loaded length of moment:span-1"
    assert "per-effect rule unconfirmed: a test" in a.reason


@pytest.mark.parametrize("counts", [{"moment:span-1": 0}, {"moment:span-1": 1.5},
                                    {"moment:span-1": math.nan}, {"moment:span-1": True}])
def test_bad_axle_counts_are_refused(counts) -> None:
    with pytest.raises(InputError, match="axles on the influence line of moment:span-1"):
        BridgeQuantities(spans=(40.0,), axles_on_lines=counts)


def test_axles_on_the_influence_line_is_for_an_axle_count_only(tmp_path: Path) -> None:
    src = codes_dir() / "irc6" / "edition-not-stated" / "irc6-rc.toml"
    _with_rule(tmp_path, src, "irc6-rc", "bad", AXLES_RULE)
    with pytest.raises(Exception, match="take.*'axles-on-influence-line' is not allowed for "
                                        "variable 'span'"):
        get_provision("bad", [tmp_path])


def test_csa_s6_takes_the_axles_on_the_influence_line_unconfirmed() -> None:
    # Cl. 3.8.4.5.3 as recalled (ref §6, [R]): the DLA by the number of CL-W axles used for
    # the effect; encoded as unconfirmed, with its [R] mark in the rule's source
    p = get_provision("csa-s6")
    (rule,) = p.per_effect
    assert rule.take == "axles-on-influence-line" and rule.effects == (
        "moment", "shear", "reaction")
    assert rule.status == "unconfirmed" and rule.source.endswith("[R]")
    q = BridgeQuantities(spans=(6.0, 30.0), n_axles=3,
                         loaded_lengths={"moment:span-1": 6.0},
                         axles_on_lines={"moment:span-1": 1, "reaction:support-3": 2})
    a = evaluate(p, q, "moment:span-1")
    assert a.value == 1.40 and a.status == "unconfirmed"
    assert a.basis == "n = 1, axle on the influence line of moment:span-1 (6 m)"
    assert evaluate(p, q, "reaction:support-3").value == 1.30
    # the paper's deflection, which csa-s6 does not cover: the vehicle's axles as before
    assert evaluate(p, q, "deflection:span-1").value == 1.25
    assert evaluate(p, q, "moment:span-2").verdict == "not applicable"


def test_a_hogging_section_moment_takes_the_negative_moment_rule():
    """A section moment computed hogging (its larger static extreme, 1 cm from support 2
    of 25 + 35 + 25 m) is a negative moment: AASHTO Standard takes the mean of the adjacent
    spans (30 m), as for the moment over support 2, not span 2's 35 m of a positive moment;
    JTG D60 takes f2, not f1. An exploratory tester's case: the section failed where the
    support moment, with the same DAF, did not. A sagging section keeps its span's rule."""
    spans = (25.0, 35.0, 25.0)
    q = BridgeQuantities(frequencies=(4.0, 9.9, 12.0), spans=spans, n_axles=2,
                         hogging_sections=frozenset({"moment:x=25.01"}))
    std, jtg = get_provision("aashto-standard"), get_provision("jtg-d60")
    at_support = evaluate(std, q, "moment:support-2")
    hog = evaluate(std, q, "moment:x=25.01")
    assert hog.value == at_support.value == pytest.approx(1 + 50 / (30 / FT + 125))
    assert "hogging, as the moment over support 2" in hog.basis
    sag = evaluate(std, q, "moment:x=42.5")
    assert sag.value == pytest.approx(1 + 50 / (35 / FT + 125))
    assert evaluate(jtg, q, "moment:x=25.01").value == evaluate(jtg, q, "moment:support-2").value
    assert evaluate(jtg, q, "moment:x=42.5").value == evaluate(jtg, q, "moment:span-2").value
    # the same section taken sagging (not in hogging_sections) is span 2's positive moment
    q_sag = BridgeQuantities(frequencies=(4.0, 9.9, 12.0), spans=spans, n_axles=2)
    assert evaluate(std, q_sag, "moment:x=25.01").value == pytest.approx(sag.value)


def test_aashto_standard_takes_no_length_for_a_shear_inside_a_span():
    """Art. 3.8.2.2: for shear, L runs from the section to the far reaction (code-effects
    notes, [C1]); a shear at mid-span or at a section is not evaluated (the file's own rule
    for sections), not taken with the whole span (1.2238 at 30 m, where L would be 15 m)."""
    q = BridgeQuantities(frequencies=(3.0,), spans=(30.0,), n_axles=2)
    std = get_provision("aashto-standard")
    for name in ("shear:span-1", "shear:x=15"):
        a = evaluate(std, q, name)
        assert a.value is None and a.verdict == "not applicable", name
    assert evaluate(std, q, "shear:support-1").value == pytest.approx(1 + 50 / (30 / FT + 125))


@pytest.mark.parametrize("spans, name", [((30.0,), "moment:support-2"),
                                         ((30.0,), "moment:support-1"),
                                         ((30.0, 40.0), "moment:support-3")])
def test_a_moment_over_a_support_must_be_over_an_interior_one(spans, name):
    # codes daf jtg-d60 --span 30 --effect moment:support-2 answered 1.272 for a simple span
    q = BridgeQuantities(frequencies=(3.2, 5.1), spans=spans, n_axles=2)
    with pytest.raises(InputError, match="a moment over a support is over an interior one"):
        evaluate(get_provision("jtg-d60"), q, name)
