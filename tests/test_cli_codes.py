"""``vbicheck codes list | show | daf`` through Typer's CliRunner: output, exit codes, errors."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()


def run(*args: str):
    return runner.invoke(app, ["codes", *args])


def test_daf_sia160_at_3_2_hz_prints_one_number() -> None:
    # issue 3: "vbicheck codes daf sia160 --frequency 3.2 prints 1.8" (ref §5: 2-4 Hz plateau)
    r = run("daf", "sia160", "--frequency", "3.2")
    assert r.exit_code == 0, r.output
    assert r.stdout == "1.8\n"


@pytest.mark.parametrize("args, expected", [
    (("daf", "sia160", "--frequency", "6"), "1.4"),           # ref §5
    (("daf", "sia160", "--frequency", "4.5"), "1.6"),         # ref §5, presumed linear
    (("daf", "aashto-lrfd"), "1.33"),                          # ref §2
    (("daf", "aashto-standard", "--span", "40"), "1.19513"),  # ref §3, 40 m = 131.2 ft
    (("daf", "csa-s6", "--axles", "3"), "1.25"),               # ref §6
    (("daf", "jtg-d60", "--frequency", "3.2"), "1.18983"),     # ref §8
    (("daf", "en1991-2-fatigue-joint", "--distance", "2"), "1.2"),  # ref §7
    (("daf", "jra-steel", "--span", "40"), "1.22222"),         # ref §9, 1 + 20/90
])
def test_daf_values(args: tuple[str, ...], expected: str) -> None:
    r = run(*args)
    assert r.exit_code == 0, r.output
    assert r.stdout.strip() == expected


def test_daf_json() -> None:
    r = run("daf", "sia160", "--frequency", "3.2", "--json")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    assert d["id"] == "sia160" and d["daf"] == pytest.approx(1.8)
    assert d["status"] == "secondary source" and d["quantity"] == "factor"
    assert d["citation"].startswith("SIA 160")
    assert d["variable"] == {"name": "frequency", "symbol": "f0", "unit": "Hz", "value": 3.2}


def test_daf_json_has_the_same_keys_in_every_form() -> None:
    """A pipeline reads one shape: a number with and without --effect, and "included"."""
    forms = [("sia160", "--frequency", "3.2"),
             ("sia160", "--frequency", "3.2", "--effect", "moment:span-1"),
             ("aashto-standard", "--span", "30", "--effect", "shear:support-1"),
             ("aashto-lrfd",), ("en1991-2-lm1",), ("en1991-2-lm1", "--effect", "shear:span-1")]
    docs = [json.loads(run("daf", *f, "--json").stdout) for f in forms]
    assert all(d.keys() == docs[0].keys() for d in docs)
    plain, per_effect, ft, constant, included, included_effect = docs
    assert plain["effect"] is None and plain["covers"] is None
    assert plain["basis"] == per_effect["basis"] == "f0 = 3.2 Hz"
    assert per_effect["effect"] == "moment:span-1" and per_effect["covers"] is True
    # SIA 160's curve is 1.8 from 2 to 4 Hz (the paper, Section 6; codes/sia160/1989)
    assert per_effect["variable"] == plain["variable"] and per_effect["value"] == 1.8
    # the code's own value at the variable as taken: L in ft, the increment 50/(L + 125)
    assert ft["variable"]["unit"] == "ft" and ft["basis"] == "L = 98.43 ft (30 m)"
    assert ft["value"] == pytest.approx(50 / (30 / 0.3048 + 125), rel=1e-12)
    assert ft["daf"] == pytest.approx(1 + ft["value"], rel=1e-12)
    assert constant["variable"] is None and constant["value"] == 33.0
    assert constant["unit"] == "%" and constant["daf"] == 1.33
    for d in (included, included_effect):
        assert d["verdict"] == "included" and d["daf"] is None and d["value"] is None
    assert included_effect["effect"] == "shear:span-1" and included_effect["covers"] is True
    assert included["covers"] is None
    # the effect of an included provision is checked as any other's
    err = one_line_error(run("daf", "en1991-2-lm1", "--effect", "bogus:xx"))
    assert "unknown kind 'bogus'" in err


def test_daf_per_effect_rule_status_without_spans() -> None:
    """Without --span the bridge may be continuous: a per-effect rule's own status applies
    (JTG D60's f2 for the support moment, a secondary source), as on several spans; with
    one span the provision's status does."""
    args = ("daf", "jtg-d60", "--frequency", "4.506", "--frequency", "7.04", "--json")
    d = json.loads(run(*args, "--effect", "moment:support-2").stdout)
    assert d["status"] == "secondary source" and "per-effect rule" in d["reason"]
    d = json.loads(run(*args, "--span", "30", "--effect", "moment:span-1").stdout)
    assert d["status"] == "confirmed"


def test_daf_of_a_section_moment_on_continuous_spans_says_the_sense_is_unknown() -> None:
    """Without an analysis the sense of moment:x=... is not known: the sagging value is
    printed and the hogging one (the negative-moment rule) named, on stderr and in the
    JSON's note; where the sense changes nothing (one span, a constant) nothing is said."""
    spans = ["--span", "25", "--span", "35", "--span", "25"]
    r = run("daf", "aashto-standard", *spans, "--effect", "moment:x=25")
    assert r.exit_code == 0, r.output
    assert r.stdout == f"{1 + 50 / (25 / 0.3048 + 125):.6g}\n"  # span 1, sagging
    hogging = f"{1 + 50 / (30 / 0.3048 + 125):.6g}"  # the mean of the adjacent spans
    assert "sense is not known" in r.stderr and f"it is {hogging}" in r.stderr
    d = json.loads(run("daf", "aashto-standard", *spans, "--effect", "moment:x=25",
                       "--json").stdout)
    assert "as a hogging moment" in d["note"] and hogging in d["note"]
    for args in (("aashto-lrfd", *spans), ("aashto-standard", "--span", "25")):
        r = run("daf", *args, "--effect", "moment:x=12")
        assert r.exit_code == 0 and "sense" not in r.stderr, r.output


def test_daf_included() -> None:
    r = run("daf", "en1991-2-lm1")
    assert r.exit_code == 0 and r.stdout == "included\n"
    # "included" is the code's statement too: an unconfirmed one is flagged as run does
    assert "warning: en1991-2-lm1: the value is secondary source" in r.stderr
    assert "verify against the code text before signing" in run("daf", "sia261").stderr
    d = json.loads(run("daf", "en1991-2-lm2", "--json").stdout)
    assert d["daf"] is None and d["verdict"] == "included"


def one_line_error(r) -> str:
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output
    assert r.exception is None or isinstance(r.exception, SystemExit)  # no crash
    err = r.stderr.strip()
    assert err.startswith("error: ") and "\n" not in err
    return err


def test_unknown_id_exit_2_lists_valid_ids() -> None:
    for cmd in ("daf", "show"):
        err = one_line_error(run(cmd, "sia-160"))
        assert "unknown code provision 'sia-160'" in err
        assert "valid ids:" in err and "sia160" in err and "aashto-lrfd" in err


def test_outside_valid_range_exit_2() -> None:
    err = one_line_error(run("daf", "sia160", "--frequency", "1.5"))
    assert "outside the valid range" in err and "not extrapolated" in err


def test_missing_variable_exit_2() -> None:
    err = one_line_error(run("daf", "sia160"))
    assert "--frequency" in err


def test_list_columns_and_rows() -> None:
    r = run("list")
    assert r.exit_code == 0, r.output
    lines = r.stdout.splitlines()
    assert lines[0].split() == ["id", "code", "edition", "variable", "effects", "scope",
                                "status", "superseded_by"]
    sia = next(line for line in lines if line.startswith("sia160 "))
    assert "SIA 160" in sia and "1989" in sia and "f0 [Hz]" in sia and "secondary source" in sia
    aashto = next(line for line in lines if line.startswith("aashto-standard "))
    assert "L [ft]" in aashto and "confirmed" in aashto
    d = json.loads(run("list", "--json").stdout)
    assert {"aashto-lrfd", "as5100.2", "sia160"} <= {p["id"] for p in d}


def test_show_prints_everything_and_a_table_of_values() -> None:
    r = run("show", "sia160")
    assert r.exit_code == 0, r.output
    out = r.stdout
    for text in ("citation:", "SIA 160 Actions on Structures", "1989", "applies to:",
                 "load model:", "load effect:", "limit state:", "quantity:", "factor Phi",
                 "variable:", "f0 [Hz]", "rule:", "valid range:", "f0 >= 2 Hz", "status:",
                 "secondary source", "unconfirmed", "source:", "Hindawi", "confidence:",
                 "notes:", "sia160.toml"):
        assert text in out, text
    rows = {line.split()[0]: line for line in out.splitlines()
            if line.strip() and line.split()[0].replace(".", "").isdigit()}
    assert "not applicable" in rows["1.5"]
    assert "1.8000" in rows["3"] and "1.6000" in rows["4.5"] and "1.4000" in rows["6"]


def test_show_ft_unit_and_json() -> None:
    out = run("show", "aashto-standard").stdout
    assert "L [ft]" in out and "Eq. (3-1)" in out
    d = json.loads(run("show", "aashto-standard", "--json").stdout)
    assert d["variable"]["unit"] == "ft" and d["status"] == "confirmed"
    assert d["citation"].startswith("AASHTO Standard Specifications for Highway Bridges")
    row40 = next(v for v in d["values"] if v["x"] == 40.0)
    assert row40["daf"] == pytest.approx(1 + 50 / (40 / 0.3048 + 125))


def test_codes_dir_option(tmp_path: Path) -> None:
    src = Path(__file__).parents[1] / "codes" / "sia160" / "1989" / "sia160.toml"
    folder = tmp_path / "mine" / "x" / "1"
    folder.mkdir(parents=True)
    (folder / "my-sia.toml").write_text(src.read_text().replace('id = "sia160"',
                                                                'id = "my-sia"'))
    d = str(tmp_path / "mine")
    assert "my-sia" in run("list", "--codes-dir", d).stdout
    assert run("daf", "my-sia", "--frequency", "3.2", "--codes-dir", d).stdout == "1.8\n"
    assert "my-sia" not in run("list").stdout


def test_malformed_user_file_exit_2_names_file_and_field(tmp_path: Path) -> None:
    src = Path(__file__).parents[1] / "codes" / "sia160" / "1989" / "sia160.toml"
    folder = tmp_path / "x" / "1"
    folder.mkdir(parents=True)
    (folder / "bad.toml").write_text(src.read_text().replace('id = "sia160"', 'id = "bad"')
                                     .replace('kind = "factor"', 'kind = "ratio"'))
    err = one_line_error(run("list", "--codes-dir", str(tmp_path)))
    assert ("bad.toml: quantity.kind: 'ratio': must be one of 'increment', 'factor', "
            "'included'") in err


# --------------------------------------------------------------------------------------
# editions, effects (issues 8 and 10) and the sanity band through the CLI (issue 14)


def test_superseded_editions_warn_on_stderr() -> None:
    r = run("list")
    assert "superseded editions" in r.stderr and "sia160 (by sia261)" in r.stderr
    sia = next(line for line in r.stdout.splitlines() if line.startswith("sia160 "))
    assert sia.split()[-1] == "sia261"
    r = run("show", "sia160")
    assert r.exit_code == 0 and "superseded:   by sia261" in r.stdout
    assert r.stderr.startswith("warning: sia160 (SIA 160, 1989) is superseded by sia261")
    r = run("daf", "sia160", "--frequency", "3.2")
    assert r.stdout == "1.8\n" and "superseded by sia261" in r.stderr
    r = run("show", "aashto-lrfd")  # a current edition: no warning
    assert r.exit_code == 0 and r.stderr == ""
    d = json.loads(run("list", "--json").stdout)
    by_id = {p["id"]: p for p in d}
    assert by_id["as5100.2"]["superseded_by"] == "as5100.2-2017"
    assert by_id["as5100.2-m1600"]["scope"] == "global"
    assert by_id["sia160"]["effects"] == ["moment", "shear", "reaction"]


def test_show_effects_and_per_effect_rules() -> None:
    out = run("show", "jtg-d60").stdout
    assert "effects:      moment, shear, reaction; global effects" in out
    assert "moment:support: take mode-2" in out and "per effect:" in out
    out = run("show", "as5100.2-2017").stdout
    assert "status:       unconfirmed [R]" in out
    assert "verify against the code text before signing" in out


def test_daf_per_effect_on_a_continuous_bridge() -> None:
    spans = ["--span", "25", "--span", "35", "--span", "25"]
    r = run("daf", "aashto-standard", *spans, "--effect", "moment:support-2")
    assert r.exit_code == 0, r.output
    assert r.stdout == f"{1 + 50 / (30 / 0.3048 + 125):.6g}\n"  # L = mean of 25 and 35 m
    r = run("daf", "jtg-d60", "--frequency", "2", "--frequency", "3.1", *spans,
            "--effect", "moment:support-2", "--json")
    d = json.loads(r.stdout)
    assert d["daf"] == pytest.approx(1 + 0.1767 * math.log(3.1) - 0.0157, rel=1e-14)
    assert "2nd natural frequency" in d["basis"] and d["covers"] is True
    err = one_line_error(run("daf", "aashto-standard", *spans, "--effect",
                             "reaction:support-2"))
    assert "not applicable" in err and "not settled" in err
    err = one_line_error(run("daf", "aashto-standard", *spans))
    assert "--effect" in err
    err = one_line_error(run("daf", "aashto-lrfd", "--effect", "moment:middle"))
    assert "unknown place" in err
    r = run("daf", "sia160", "--frequency", "3.2", "--effect", "deflection:span-1")
    assert r.stdout == "1.8\n" and "not deflection" in r.stderr


def test_daf_per_effect_axles_given_stand_for_the_influence_line(tmp_path: Path) -> None:
    # a copy of csa-s6 whose rule takes the axles on the effect's influence line: with
    # --effect the --axles given are those on it (0.40 / 0.30 / 0.25, ref §6 [R])
    src = (Path(__file__).resolve().parents[1] / "codes" / "csa-s6" / "s6-19" / "csa-s6.toml")
    path = tmp_path / "ax" / "1" / "ax.toml"
    path.parent.mkdir(parents=True)
    path.write_text(src.read_text().replace('id = "csa-s6"', 'id = "ax"').partition(
        "[[per_effect]]")[0] + '[[per_effect]]\neffects = ["moment"]\ntake = '
        '"axles-on-influence-line"\nstatus = "unconfirmed"\nsource = "a test"\n')
    d = json.loads(run("daf", "ax", "--axles", "1", "--span", "10", "--effect",
                       "moment:span-1", "--json", "--codes-dir", str(tmp_path)).stdout)
    assert d["daf"] == 1.4 and d["basis"] == "n = 1, axle on the influence line of moment:span-1"
    err = one_line_error(run("daf", "ax", "--span", "10", "--effect", "moment:span-1",
                             "--codes-dir", str(tmp_path)))
    assert "--axles" in err


def test_daf_csa_s6_per_effect_takes_the_axles_given() -> None:
    # csa-s6 takes the axles on the effect's influence line (ref §6 [R]): --axles with --effect
    r = run("daf", "csa-s6", "--axles", "1", "--span", "6", "--effect", "moment:span-1")
    assert r.exit_code == 0 and r.stdout == "1.4\n"
    assert run("daf", "csa-s6", "--axles", "3").stdout == "1.25\n"  # without --effect


def test_daf_refuses_bad_numbers() -> None:
    for args in (("--frequency", "0"), ("--frequency", "nan"), ("--frequency", "-3")):
        err = one_line_error(run("daf", "sia160", *args))
        assert "--frequency" in err and "[Hz]" in err


def test_narrow_segment_refused_through_the_cli(tmp_path: Path) -> None:
    # issue 14 item 6: `codes daf` printed 1000 for a 0.15 mHz wide segment
    src = Path(__file__).parents[1] / "codes" / "sia160" / "1989" / "sia160.toml"
    text = src.read_text().replace('id = "sia160"', 'id = "spike"').replace(
        'superseded_by = "sia261"\n', "")
    text = text.replace('form = "table"\npoints = [[2.0, 1.8], [4.0, 1.8], [5.0, 1.4], '
                        '[inf, 1.4]]',
                        'form = "piecewise"\n[[rule.segments]]\nto = 3.20005\n'
                        'form = "constant"\nvalue = 1.8\n[[rule.segments]]\nto = 3.2002\n'
                        'form = "constant"\nvalue = 1000.0\n[[rule.segments]]\nto = inf\n'
                        'form = "constant"\nvalue = 1.4')
    assert "value = 1000.0" in text
    folder = tmp_path / "x" / "1"
    folder.mkdir(parents=True)
    (folder / "spike.toml").write_text(text)
    err = one_line_error(run("daf", "spike", "--frequency", "3.2001", "--codes-dir",
                             str(tmp_path)))
    assert "spike.toml: rule.segments[1]: gives DAF 1000" in err


@pytest.mark.parametrize("args, message", [
    (["aashto-lrfd", "--axles", "-4"], "error: --axles -4: must be a whole number >= 1"),
    (["aashto-lrfd", "--distance", "-3"], "error: --distance -3: must be a finite number >= 0"),
    (["irc6-rc", "--span", "25000"],
     "error: --span 25000: must be 1 to 5000 [m], as in a case file (is it in mm?)"),
    # a case file refuses a span below 1 m (bridge.span); `codes daf` gave 1.22 at 1 cm
    # the order was refused as "bridge frequencies [5.0, 2.0]", naming no option
    (["jtg-d60", "--frequency", "5", "--frequency", "2"],
     "error: --frequency 5 2: must be given in increasing order, the fundamental first"),
    (["aashto-standard", "--span", "0.01"],
     "error: --span 0.01: must be 1 to 5000 [m], as in a case file (is it in km?)"),
])
def test_every_value_given_is_checked_used_or_not(args, message):
    # an option the provision does not use was taken silently (--axles -4 gave 1.33)
    r = run("daf", *args)
    assert one_line_error(r).startswith(message), r.stderr


def test_a_local_effect_provision_says_so_and_names_the_global_one() -> None:
    # `codes daf as5100.2` printed 1.4 with no word that it is the W80 wheel / A160 axle
    # value (local effects): the M1600 moving load's global effects take 1.3
    # (code-provisions.md section 4)
    r = run("daf", "as5100.2")
    assert r.exit_code == 0 and r.stdout == "1.4\n"
    assert ("note: as5100.2 is for local effects (load model W80 wheel load and A160 axle "
            "load); use as5100.2-m1600 for the global effects") in r.stderr
    d = json.loads(run("daf", "as5100.2", "--json").stdout)
    assert "use as5100.2-m1600 for the global effects" in d["note"]
    r = run("daf", "as5100.2", "--effect", "moment:span-1", "--span", "30")
    assert "moment:span-1 is a global effect of the span; use as5100.2-m1600" in r.stderr
    assert "note:" not in run("daf", "as5100.2-m1600").stderr  # a global one: no note
    # an included one says so too, and names a global model that includes the amplification
    r = run("daf", "en1991-2-lm2")
    assert r.stdout == "included\n" and "use en1991-2-lm1 (its load model includes" in r.stderr
    # the load effect, where the file gives more than the code's generic wording
    assert "(force effects on deck joints; load model HL-93" in run(
        "daf", "aashto-lrfd-joints").stderr


def test_json_keeps_the_warnings_on_stderr():
    # `codes daf sia160 --frequency 4.5 --json` left out the "verify" warning it prints
    # without --json (4-5 Hz is an unconfirmed part of the curve; a tester's finding)
    text, js = run("daf", "sia160", "--frequency", "4.5"), run(
        "daf", "sia160", "--frequency", "4.5", "--json")
    assert "verify against the code text" in text.stderr
    assert js.stderr == text.stderr and json.loads(js.stdout)["status"] == "unconfirmed"


def test_codes_show_says_how_a_run_treats_a_local_provision():
    text = run("show", "aashto-lrfd-joints").stdout
    assert ("`vbicheck run` compares it with no global effect of a span under check.effect = "
            "'auto', and passes none under another effect; use aashto-lrfd for the global "
            "effects") in text
    assert "`vbicheck run` compares it" not in run("show", "aashto-lrfd").stdout

