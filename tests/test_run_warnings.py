"""Warnings a run gives about what its error estimate leaves out."""

from __future__ import annotations

from casetext import sprung_mass_case

from vbicheck.case import parse_case
from vbicheck.workflow import run_case


def test_fixed_modes_say_that_the_estimate_has_no_truncation_part():
    """``bridge.modes`` written out (even at the default number) runs no mode-truncation
    companion: the estimate is smaller (an exploratory tester read 6.0e-4 against 1.15e-3
    for the same DAF), and the run says why."""
    fixed = run_case(parse_case(sprung_mass_case(bridge="modes = 3"), "fixed"))
    free = run_case(parse_case(sprung_mass_case(), "free"))
    said = [w for w in fixed.warnings if w.startswith("bridge.modes = 3 fixes")]
    assert len(said) == 1 and "no mode-truncation part" in said[0]
    assert not any(w.startswith("bridge.modes") for w in free.warnings)
    assert fixed.rows[0].error["modes"]["daf"] == 0.0
    assert free.rows[0].error["modes"]["daf"] > 0.0


def test_speeds_that_look_given_in_the_other_unit_are_warned():
    """m/s values given as km/h ran at walking pace with no word (a tester's finding), as
    km/h values given as m/s are warned; plausible speeds in either unit are not."""
    from pathlib import Path

    from vbicheck.workflow import speed_warnings

    text = (Path(__file__).resolve().parent / "cases" / "good"
            / "bridge-a-very-good-surface.toml").read_text(encoding="utf-8")
    assert "speeds_kmh = [60.0, 90.0]" in text

    def warned(line: str) -> list[str]:
        return speed_warnings(parse_case(text.replace("speeds_kmh = [60.0, 90.0]", line), "c"))

    (w,) = warned("speeds_kmh = [16.7, 22.2, 27.8]")
    assert w.startswith("analysis.speeds_kmh: every speed is below 40 km/h") and "m/s?" in w
    (w,) = warned("speeds = [60.0, 90.0]")
    # every implausible speed is named (only the fastest was; a tester's finding)
    assert w.startswith("analysis.speeds: 60, 90 m/s (216, 324 km/h) are above") and "km/h?" in w
    (w,) = warned("speeds = [20.0, 90.0]")
    assert w.startswith("analysis.speeds: 90 m/s (324 km/h) is above")
    assert warned("speeds_kmh = [60.0, 90.0]") == warned("speeds = [16.7, 25.0]") == []
    # many: the first eight named, the rest counted (a sweep named 49 on one line)
    (w,) = warned("speeds = [" + ", ".join(str(41.0 + k) for k in range(12)) + "]")
    assert w.startswith("analysis.speeds: 41, 42, 43, 44, 45, 46, 47, 48 m/s (148, 151, 155, "
                        "158, 162, 166, 169, 173 km/h) and 4 more up to 52 m/s (187 km/h) "
                        "are above 40")


def test_an_approach_length_a_stationary_start_does_not_use_is_warned():
    # a tester's finding: approach_length = 40 with start = "stationary" ran without a word
    from pathlib import Path

    from vbicheck.workflow import setting_warnings

    text = (Path(__file__).resolve().parent / "cases" / "good"
            / "bridge-a-very-good-surface.toml").read_text(encoding="utf-8")
    assert "[analysis]\n" in text and "start" not in text.split("[analysis]")[1].split("[")[0]

    def warned(lines: str) -> list[str]:
        return setting_warnings(parse_case(text.replace("[analysis]\n", f"[analysis]\n{lines}\n"),
                                           "c"))

    (w,) = warned('start = "stationary"\napproach_length = 25.0')
    assert w.startswith("analysis.approach_length = 25.0 is not used")
    assert warned('start = "rest"\napproach_length = 25.0') == []
    assert warned('start = "stationary"') == [] and warned("") == []


def test_a_case_in_km_h_gets_its_warnings_in_km_h_too():
    """speeds_kmh = [120]: the tables showed '33.3333 (120 km/h)' and the lift-off warning
    'at 33.3333 m/s' only (a tester's finding)."""
    from vbicheck.units import speed_text

    assert speed_text(120 / 3.6, True) == "33.33 m/s (120 km/h)"
    assert speed_text(25.0, False) == "25 m/s"
    assert speed_text(120 / 3.6, True, unit=False) == "33.33 (120 km/h)"
    assert speed_text(25.0, False, unit=False) == "25"
    text = sprung_mass_case(surface='classes = ["good", "poor"]').replace("speeds = [25.0]",
                                                                   "speeds_kmh = [120.0]")
    result = run_case(parse_case(text, "kmh"))
    lifted = [w for w in result.warnings if w.startswith("lift-off")]
    assert lifted and lifted[0].startswith("lift-off: at 33.33 m/s (120 km/h) on 'poor'")
    # and the verdict's reasons (they read 'at 33.3333 m/s')
    from vbicheck.compare import incomplete_reasons

    said = incomplete_reasons(result.checks, ["aashto-lrfd"], kmh=True)
    assert said and "at 33.33 m/s (120 km/h) on 'poor'" in said[0]


def test_a_case_in_km_h_heads_both_console_tables_in_km_h():
    """The governing table's speed column read 'speed m/s' over '33.33 (120 km/h)' cells
    while the summary table's read 'speed m/s (km/h)' (found on a km/h run)."""
    from vbicheck.cli.analysis import _governing_table, _summary_table

    text = sprung_mass_case(surface='classes = ["good"]')
    for line, head in (("speeds_kmh = [120.0]", "speed m/s (km/h)"),
                       ("speeds = [25.0]", "speed m/s")):
        result = run_case(parse_case(text.replace("speeds = [25.0]", line), "kmh"))
        for table in (_summary_table(result), _governing_table(result)):
            heads = [h.strip() for h in table.splitlines()[0].split("  ") if h.strip()]
            assert head in heads, table.splitlines()[0]
            assert ("km/h)" in table.splitlines()[2]) == ("kmh" in line)


def test_a_chosen_check_effect_keeps_its_unchecked_warning_among_the_analysis_warnings():
    """CaseResult.provision_notes holds the provisions' own warnings only: the effects a
    chosen check.effect leaves unchecked are about the analysis, so the report's section 3
    keeps them (a reviewer's finding: no workflow-level test said so)."""
    text = sprung_mass_case(codes='["sia160"]\neffect = "deflection"')
    result = run_case(parse_case(text, "effect"))
    unchecked = [w for w in result.warnings if "unchecked" in w]
    assert unchecked and not set(unchecked) & set(result.provision_notes)
    assert any("superseded" in w for w in result.provision_notes)
    assert set(result.provision_notes) <= set(result.warnings)


def test_the_lift_off_warning_names_the_axle_whose_contact_force_drops_lowest():
    from vbicheck.workflow import lift_off_warning

    text = lift_off_warning((-5e3, 2e4, -3.03e4), ("front", "drive", "rear"), "25 m/s",
                            "poor", 1.0)
    assert text == ("lift-off: at 25 m/s on 'poor' the contact force of axle 'rear' minus 1 "
                    "sigma drops to -30.3 kN (axle 'front' below zero too); a wheel would "
                    "leave the surface and the linear model no longer holds")
    one = lift_off_warning((-1e3,), ("axle",), "90 km/h", "C", 2.0)
    assert "on 'C' the contact force minus 2 sigma drops to -1.0 kN;" in one
    two = lift_off_warning((-1e3, -2e3, -3e3), ("a", "b", "c"), "1 m/s", "x", 1.0)
    assert "of axle 'c'" in two and "(axles 'b', 'a' below zero too)" in two


def test_the_governing_table_shows_the_error_estimate_the_margin_is_decided_against():
    """A tester's finding: the console's only error column was the mid-span deflection's,
    while a governing check was incomplete on its own effect's estimate."""
    from vbicheck.cli.analysis import _governing_table
    from vbicheck.compare import governing

    result = run_case(parse_case(sprung_mass_case(surface='classes = ["good"]'), "err"))
    table = _governing_table(result).splitlines()
    heads = [h.strip() for h in table[0].split("  ") if h.strip()]
    assert heads[5:8] == ["DAF", "DAF error", "margin"], heads
    (g,) = governing(result.checks).values()
    assert f"{g.check.error:.1e}" in table[2]
