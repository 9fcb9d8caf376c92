"""Files a case refers to and cross-field messages (inputs items 5-7): a PSD table with
values <= 0 is one line (no numpy warning); ``surface.profiles`` / ``surface.psd`` messages
name the key and never repeat the file's text; no stray ``(document):`` prefix; the slope
error says the case-file way to give the unit."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest
from casetext import sprung_mass_case

from vbicheck.case import parse_case
from vbicheck.errors import CaseFileError, InputError
from vbicheck.profiles.io import read_csv

SECRET = "root:*:20228:0:99999:7:::"


def _write_case(tmp_path, surface: str, analysis: str = ""):
    case = tmp_path / "case.toml"
    case.write_text(sprung_mass_case(surface=surface, analysis=analysis), encoding="utf-8")
    return case


def _error(path) -> str:
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a numpy RuntimeWarning fails the test
        with pytest.raises(CaseFileError) as info:
            parse_case(path.read_bytes(), str(path), codes_dirs=None)
    msg = str(info.value)
    assert "\n" not in msg
    return msg.removeprefix(f"{path}: ")


# ---------------------------------------------------------------------------
# Item 5: PSD values <= 0
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("values", [(-1e-5, 1e-6, 1e-8), (0.0, 0.0, 0.0)])
def test_psd_values_not_positive_are_one_line_without_a_warning(tmp_path, values):
    rows = "".join(f"{f},{v}\n" for f, v in zip((0.05, 0.1, 1.0), values, strict=True))
    (tmp_path / "psd.csv").write_text("frequency [cycles/m],psd [m^3]\n" + rows)
    msg = _error(_write_case(tmp_path, 'psd = "psd.csv"'))
    assert msg.startswith("surface.psd: psd.csv: PSD values must be > 0")


def test_psd_table_cli_stderr_is_one_line(tmp_path):
    (tmp_path / "psd.csv").write_text("frequency [cycles/m],psd [m^3]\n0.05,-1e-5\n0.1,1e-6\n")
    case = _write_case(tmp_path, 'psd = "psd.csv"')
    proc = subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           "info", str(case)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1, proc.stderr
    assert "RuntimeWarning" not in proc.stderr and "surface.psd: " in proc.stderr


# ---------------------------------------------------------------------------
# Item 6: no file content in messages, the key named
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "expected"), [
    (SECRET + "\n" + SECRET + "\n", "(found 1 column(s), 0 named distance, 0 elevation)"),
    ("distance [m],elevation [mm]\n0,1\n0.25," + SECRET + "\n", "row 3, column 2 is not a "
                                                                "number"),
    ("distance [m],elevation [" + SECRET + "]\n0,1\n0.25,2\n", "column 2 states a unit"),
    ("ERDFILEV2.00\n" + SECRET + "\n", "line 2 must be a comma list"),
])
def test_profile_messages_name_the_key_and_never_the_content(tmp_path, text, expected):
    (tmp_path / "p.csv").write_text(text)
    msg = _error(_write_case(tmp_path, 'profiles = ["p.csv"]'))
    assert msg.startswith("surface.profiles[0]: p.csv: "), msg
    assert expected in msg, msg
    assert "root" not in msg and "20228" not in msg


def test_psd_unit_is_not_echoed(tmp_path):
    (tmp_path / "psd.csv").write_text(f"frequency [cycles/m],psd [{SECRET}]\n0.1,1\n1,2\n")
    msg = _error(_write_case(tmp_path, 'psd = "psd.csv"'))
    assert msg.startswith("surface.psd: psd.csv: psd unit not understood") and "root" not in msg


def test_surface_classify_still_quotes_the_users_own_file(tmp_path):
    """Outside a case (``vbicheck surface classify FILE``) the reader still shows the cell."""
    p = tmp_path / "p.csv"
    p.write_text("distance [m],elevation [mm]\n0,1\n0.25,one\n")
    with pytest.raises(InputError, match="column 'elevation \\[mm\\]' is 'one', not a number"):
        read_csv(p)


# ---------------------------------------------------------------------------
# Item 7: no "(document):" prefix; the unit hint of a case file
# ---------------------------------------------------------------------------


def test_cross_field_error_has_no_document_prefix(tmp_path):
    msg = _error(_write_case(tmp_path, 'classes = ["good"]', "sections = [50.0]"))
    assert msg.startswith("analysis.sections[0]: 50: beyond the bridge"), msg
    assert "(document)" not in msg


def test_profile_slope_error_says_the_case_file_way(tmp_path):
    x = np.arange(0.0, 200.0, 0.25)
    z = np.random.default_rng(1).normal(0.0, 5.0, x.size)  # mm read as m: a cliff
    rows = "".join(f"{a},{b}\n" for a, b in zip(x, z, strict=True))
    (tmp_path / "p.csv").write_text("distance [m],elevation\n" + rows)
    msg = _error(_write_case(tmp_path, 'profiles = ["p.csv"]'))
    assert msg.startswith("surface.profiles[0]: p.csv: elevation column 1 has an RMS slope")
    assert "unit option" not in msg.replace("has no unit option", "")
    assert "'elevation [mm]'" in msg


@pytest.mark.parametrize("key", ["profiles", "psd"])
def test_a_file_over_the_size_cap_is_refused_before_it_is_hashed(tmp_path, monkeypatch, key):
    # the file's SHA-256 (reported with the result) was taken with read_bytes() before
    # the capped reader ran: a huge file was read whole into memory first
    from vbicheck.profiles import io, surfaces

    monkeypatch.setattr(io, "MAX_FILE_BYTES", 16)

    def never(path):
        raise AssertionError(f"hashed {path} before reading it")

    monkeypatch.setattr(surfaces, "_sha", never)
    (tmp_path / "big.csv").write_text("distance [m],elevation [mm]\n" + "0,0\n" * 50,
                                      encoding="utf-8")
    value = '["big.csv"]' if key == "profiles" else '"big.csv"'
    msg = _error(_write_case(tmp_path, f"{key} = {value}"))
    assert "big.csv" in msg and "16" in msg, msg


@pytest.mark.parametrize("spans, sections, index, says", [
    ([40.0], [40.0], 0, "40.0: the right end support 2, where the deflection and the moment are "
                        "zero; its shear and reaction are shear:support-2 and "
                        "reaction:support-2 already"),
    ([40.0], [1e-9], 0, "1e-09: the left end support 1"),
    ([25.0, 35.0, 25.0], [10.0, 60.0], 1, "60.0: support 3, where the deflection is zero; its "
                                          "moment is moment:support-3"),
    ([40.0], [12.5, 12.50004], 1, "12.50004: its name x=12.5 is that of sections[0] (12.5)"),
    ([200.0], [100.123456, 100.1234], 1, "100.1234: its name x=100.123 is that of sections[0]"),
    ([40.0], [50.0], 0, "50.0: beyond the bridge; give a position between 0 and 40 m"),
])
def test_a_section_at_a_support_or_named_as_another_is_refused_saying_which(
        spans, sections, index, says):
    # a tester's findings: x = 40 on a 40 m span was "beyond the bridge", a support's message
    # printed "moment:support-K" literally, and two sections named alike kept one (the
    # other's effects silently dropped)
    from vbicheck.case import parse_case
    from vbicheck.core.bridge.effects import section_faults
    from vbicheck.errors import InputError

    (i, why), *_ = section_faults(sections, spans)
    assert i == index and f"{sections[i]}: {why}".startswith(says)
    bridge = (f"span = {spans[0]!r}" if len(spans) == 1 else f"spans = {spans!r}")
    text = (f'title = "t"\n[bridge]\n{bridge}\nmass_per_length = 12000.0\n'
            "flexural_rigidity = 1.275e11\n[vehicle]\npreset = \"paper-half-car\"\n"
            '[surface]\nclasses = ["good"]\n[analysis]\nspeeds = [25.0]\n'
            f"sections = {sections!r}\n")
    with pytest.raises(InputError, match=rf"analysis\.sections\[{index}\]: "):
        parse_case(text, "c")
    assert section_faults([10.0, 30.0], [40.0]) == []
