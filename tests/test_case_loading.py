"""Case files: the malformed corpus, message format, the cost guard and provision ids.

Every file in tests/cases/malformed/ is a realistic mistake; ``vbicheck run`` on it
must exit 2 with exactly one ``error:`` line naming the file and the field (or the
TOML line), and never a traceback.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from vbicheck.case import (
    MAX_ESTIMATED_SECONDS,
    _step_count,
    check_cost,
    json_schema,
    load_case,
    parse_case,
)
from vbicheck.cli import app
from vbicheck.core.crossing import time_grid
from vbicheck.core.settings import frequency_grid, quadrature_size
from vbicheck.errors import CaseFileError, InputError

ROOT = Path(__file__).resolve().parents[1]
CASES = Path(__file__).resolve().parent / "cases"
MALFORMED = CASES / "malformed"

#: file -> what the one-line message must name (the field, or the TOML line)
EXPECTED = {
    "array-of-tables.toml": "bridge: ",
    "axle-positions-as-spacings.toml": "vehicle.axle_positions[2]: 1.3: must be greater than",
    "convoy-without-gap.toml": "vehicles[1].gap: required key is missing",
    "fifth-wheel-outside-tractor.toml": "vehicle.tractor.fifth_wheel: 6.15: outside the tractor",
    "rigid-truck-list-lengths.toml": "vehicle.axle_masses: 2 values but axle_positions has 3",
    "unknown-preset.toml": "vehicle.preset: 'daf-xf-105': not a library vehicle",
    "bad-axle-roughness.toml": "analysis.axle_roughness: 'random'",
    "bad-effect.toml": "check.effect: 'stress'",
    "band-from-zero.toml": "surface.band[0]: 0:",
    "binary-image.toml": "not UTF-8",
    "both-speed-lists.toml": "analysis.speeds_kmh:",
    "capitalised-surface-class.toml": "surface.classes[0]: 'Good'",
    "cg-in-percent.toml": "vehicle.cg_position: 50:",
    "code-as-string.toml": "check.codes: 'aashto-lrfd'",
    "crawl-out-of-memory.toml": "analysis.speeds: 0.01 m/s",
    "crawling-speed.toml": "analysis.speeds[0]: 0.001: too slow",
    "damping-in-percent.toml": "bridge.damping_ratio: 2:",
    "damping-list-wrong-length.toml": "bridge.damping_ratio: 3 values",
    "deeply-nested-array.toml": "not a case file: arrays or tables nested hundreds of levels",
    "ei-in-mn-m2.toml": "bridge.flexural_rigidity: 127500:",
    "empty-speeds.toml": "analysis.speeds: []",
    "eight-frequency-points.toml": "analysis.frequency_points: 8: must be >= 64 (fewer leave "
                                   "the error estimate nothing coarser",
    "empty.toml": "empty",
    "inf-body-mass.toml": "vehicle.body_mass: inf:",
    "json-not-toml.toml": "not valid TOML",
    "latin1-title.toml": "not UTF-8",
    "light-deck-heavy-truck.toml": "bridge.flexural_rigidity: 550000: the static mid-span "
                                   "deflection under the vehicle is 528 m",
    "mass-in-tonnes-per-metre.toml": "bridge.mass_per_length: 12: the span weighs 0.48 t and "
                                     "the vehicle 40 t, a mass ratio of 83.3",
    "missing-bridge.toml": "bridge: required key is missing",
    "missing-vehicle-model.toml": "vehicle.model: required key is missing",
    "misspelt-key.toml": "bridge.flexural_rigidty: unknown key",
    "modes-boolean.toml": "bridge.modes: true:",
    "modes-with-decimal.toml": "bridge.modes: 5:",
    "nan-tyre-stiffness.toml": "vehicle.tyre_stiffness[0]: nan:",
    "negative-peak-factor.toml": "analysis.peak_factor: -1:",
    "negative-span.toml": "bridge.span: -40:",
    "negative-speed.toml": "analysis.speeds[1]: -10:",
    "negative-tyre-damping.toml": "vehicle.tyre_damping[1]: -72000:",
    "no-surfaces.toml": "surface.classes: an empty list",
    "one-axle-mass.toml": "vehicle.axle_masses: [2000]:",
    "quarter-car-with-list.toml": "vehicle.tyre_stiffness: [7.2e+07, 7.2e+07]:",
    "quarter-car-with-pitch.toml": "vehicle.pitch_inertia: unknown key",
    "quoted-number.toml": "bridge.mass_per_length: '12000':",
    "reversed-band.toml": "surface.band: reversed",
    "roughness-not-in-m3.toml": "surface.roughness_coefficients[0]: 2:",
    "scalar-for-pair.toml": "vehicle.suspension_stiffness: 9e+06:",
    "sixty-modes-many-speeds.toml": "bridge.modes: 60:",
    "span-in-mm.toml": "bridge.span: 40000:",
    "speeds-in-kmh.toml": "analysis.speeds[2]: 180:",
    "sprung-mass-missing-stiffness.toml": "vehicle.stiffness: required key is missing",
    "stiffness-in-kn-per-m.toml": "vehicle.suspension_stiffness: [9000, 9000]: gives a vehicle",
    "step-beyond-stability.toml": "analysis.time_step: 0.02: above 0.00497 s, the largest "
                                  "step for bridge mode 5",
    "surface-class-twice.toml": "surface.classes[2]: 'good': appears twice",
    "surface-without-classes.toml": "surface.classes: required key is missing",
    "thousands-of-modes.toml": "bridge.modes: 5000:",
    "three-tyre-stiffnesses.toml": "vehicle.tyre_stiffness: [3.6e+07, 3.6e+07, 3.6e+07]:",
    "tiny-time-step.toml": "analysis.time_step: 1e-05:",
    "title-number.toml": "title: 40:",
    "toml-duplicate-key.toml": "(at line 6",
    "toml-missing-equals.toml": "(at line 5",
    "toml-unclosed-list.toml": "not valid TOML",
    "too-many-frequency-points.toml": "analysis.frequency_points: 1000000:",
    "too-many-speeds.toml": "analysis.speeds: [5, 5.1",
    "undamped-stationary.toml": "vehicle.suspension_damping: [0, 0]: a vehicle mode is damped "
                                "0 % of critical",
    "unknown-code.toml": "check.codes[0]: 'aashto': not a provision id",
    "unknown-surface-class.toml": "surface.classes[1]: 'excellent'",
    "unknown-table.toml": "analyses: unknown key (did you mean 'analysis'?)",
    "unknown-vehicle-model.toml": "vehicle.model: 'full-car'",
    "utf16.toml": "not UTF-8",
    "whitespace-only.toml": "empty",
    "zero-axle-mass.toml": "vehicle.axle_masses[0]: 0:",
}

runner = CliRunner()


def test_corpus_is_complete():
    files = sorted(p.name for p in MALFORMED.glob("*.toml"))
    assert len(files) >= 30
    assert files == sorted(EXPECTED), "every malformed file has its expected message"


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_malformed_case_gives_one_error_line(name):
    path = MALFORMED / name
    result = runner.invoke(app, ["run", str(path)])
    assert result.exit_code == 2, result.output
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    line = lines[0]
    assert line.startswith(f"error: {path}: "), line
    assert EXPECTED[name] in line, line
    assert "Traceback" not in result.stderr + result.stdout
    assert result.stdout == ""
    assert len(line) < 600


def test_malformed_through_the_console_script():
    """The installed entry point, in a real process: no traceback, exit 2."""
    for name in ("reversed-band.toml", "utf16.toml", "crawl-out-of-memory.toml"):
        proc = subprocess.run(
            [
                sys.executable,
                "-c",
                "from vbicheck.cli import main; main()",
                "run",
                str(MALFORMED / name),
            ],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.count("\n") == 1 and proc.stderr.startswith("error: ")
        assert "Traceback" not in proc.stderr


@pytest.mark.parametrize(
    "path",
    sorted((ROOT / "examples").glob("*.toml"))
    + sorted((CASES / "good").glob("*.toml"))
    + sorted((CASES / "failing").glob("*.toml")),
    ids=lambda p: p.name,
)
def test_valid_cases_load(path):
    case = load_case(path)
    assert case.surfaces and case.speeds
    assert len(case.sha256) == 64


BASE = (ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8")


def _error(text: str | bytes) -> str:
    with pytest.raises(CaseFileError) as info:
        parse_case(text, "sub.toml")
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith("sub.toml: ")
    return msg


def test_messages_name_field_value_and_allowed_with_unit():
    msg = _error(BASE.replace("tyre_stiffness = [3.6e7, 3.6e7]", "tyre_stiffness = [3.6e7, -1.0]"))
    assert msg == "sub.toml: vehicle.tyre_stiffness[1]: -1: must be >= 1 [N/m]"
    msg = _error(BASE.replace("span = 40.0", "span = 0.0"))
    assert msg == "sub.toml: bridge.span: 0: must be >= 1 [m]"


def test_union_field_reports_the_branch_typed():
    msg = _error(
        BASE.replace("damping_ratio = 0.02", "damping_ratio = [0.02, 0.02, 0.02, 0.02, 1.5]")
    )
    assert "bridge.damping_ratio[4]: 1.5: must be < 1" in msg
    assert "list[" not in msg and "constrained" not in msg


def test_spelling_hint_and_allowed_keys():
    assert "did you mean 'waviness'" in _error(BASE.replace("waviness =", "wavyness ="))
    msg = _error(BASE.replace("[check]", "[check]\ncolour = 'red'"))
    assert "check.colour: unknown key; allowed here: codes, effect" in msg


def test_text_input_edge_cases():
    # a byte-order mark is accepted; a lone surrogate in a str is a clean error
    assert parse_case("\ufeff" + BASE, "bom.toml").title.startswith("Paper Example 2")
    assert "surrogate" in _error(BASE + "\n# \udcff\n")
    assert "bytes" in _error(b"#" * 2_000_000)


def test_load_case_file_errors(tmp_path):
    with pytest.raises(CaseFileError, match="no such file"):
        load_case(tmp_path / "absent.toml")
    with pytest.raises(CaseFileError, match="is a folder"):
        load_case(tmp_path)


def test_codes_checked_against_provisions_and_extra_folders(tmp_path):
    text = BASE.replace('codes = ["aashto-lrfd", "as5100.2", "sia160"]', 'codes = ["my-code"]')
    assert "check.codes[0]: 'my-code': not a provision id" in _error(text)
    # skipping the check (codes_dirs=None) leaves it to the comparison
    assert parse_case(text, "sub.toml", codes_dirs=None).check.codes == ("my-code",)
    with pytest.raises(InputError):  # an extra folder that is not there
        parse_case(text, "sub.toml", codes_dirs=[tmp_path / "nowhere"])


def test_step_and_node_counts_match_the_core():
    case = load_case(ROOT / "examples" / "paper-example-2.toml")
    for v in (1.0, 15.0, 35.0):
        for dt in (0.005, 0.0013):
            assert (
                _step_count(case.bridge, case.vehicle, v, dt)
                == time_grid(case.bridge, case.vehicle, v, dt).size - 1
            )
    dense = ((0.2, 0.7, 3.0), (0.5, 2.5, 1.6), (7.0, 18.0, 1.56))
    for pts, off in ((183, 0.0), (183, 2.0), (1000, 6.0), (96, 0.0)):
        for bands in ((), dense):
            assert (
                quadrature_size((0.06, 18.0), pts, off, dense=bands)
                == frequency_grid((0.06, 18.0), pts, off, dense=bands)[0].size
            )


def test_cost_guard_names_the_setting_and_the_fix():
    case = load_case(ROOT / "examples" / "example-2-defaults.toml")
    slow = dataclasses.replace(case, speeds=tuple(np.linspace(0.02, 0.2, 50)))
    with pytest.raises(CaseFileError, match=r"analysis\.speeds: 0\.02 m/s: .* would take about"):
        check_cost(slow)
    assert check_cost(case).seconds < MAX_ESTIMATED_SECONDS


def test_json_schema_describes_the_case_file():
    schema = json_schema()
    assert schema["$schema"].endswith("2020-12/schema")
    assert set(schema["required"]) == {"bridge", "surface"}
    # one vehicle or a convoy
    assert schema["oneOf"] == [{"required": ["vehicle"]}, {"required": ["vehicles"]}]
    assert schema["additionalProperties"] is False


def test_the_roughest_iso_class_typed_by_hand_is_accepted_and_beyond_it_refused():
    from casetext import sprung_mass_case

    from vbicheck.case import parse_case
    from vbicheck.case.schema import ISO_H_UPPER
    from vbicheck.errors import CaseFileError

    assert 0.03 < ISO_H_UPPER < 0.04  # iso-H's upper Sd(Omega0) at waviness 2
    by_class = parse_case(sprung_mass_case(surface='classes = ["iso-H"]'), "H")
    by_hand = parse_case(sprung_mass_case(
        surface=f"roughness_coefficients = [{by_class.surfaces[0].coefficient!r}]"), "H")
    assert by_hand.surfaces[0].coefficient == by_class.surfaces[0].coefficient
    with pytest.raises(CaseFileError) as info:
        parse_case(sprung_mass_case(surface="roughness_coefficients = [0.2]"), "too rough")
    text = str(info.value)
    assert "surface.roughness_coefficients[0]: 0.2: above 0.1 m^3" in text, text
    assert "iso-H, reaches 0.0329 m^3" in text, text


@pytest.mark.parametrize("typed, meant", [
    ("iso-c", "iso-C"), ("ISO C", "iso-C"), ("Good", "good"), ("goood", "good"),
    ("verygood", "very-good"), ("iso-Z", None), ("xyz", None),
])
def test_a_mistyped_surface_class_is_named_with_the_class_meant(typed, meant):
    from casetext import sprung_mass_case

    from vbicheck.case import parse_case
    from vbicheck.errors import CaseFileError

    with pytest.raises(CaseFileError) as info:
        parse_case(sprung_mass_case(surface=f'classes = ["{typed}"]'), "class")
    text = str(info.value)
    assert f"surface.classes[0]: {typed!r}: not a surface class" in text
    assert ("did you mean" in text) == (meant is not None), text
    if meant:
        assert f"(did you mean {meant!r}?)" in text
