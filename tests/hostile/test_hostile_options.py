"""Issue 14, items 20-21: options and environment validated before anything is computed."""

from __future__ import annotations

import csv
import io
import time

from hostile_helpers import EXAMPLE2, GOOD, one_error_line, vbicheck


def test_a_bad_source_date_epoch_is_named_not_blamed_on_the_vehicle(tmp_path):
    # refused where it would date a report (without one it is ignored: tests/test_cmds_*)
    res = vbicheck("run", GOOD, "--html", tmp_path / "r.html", SOURCE_DATE_EPOCH="abc")
    line = one_error_line(res)
    assert line.startswith("error: SOURCE_DATE_EPOCH: 'abc'") and "vehicle" not in line


def test_a_bad_date_is_refused_before_the_analysis_and_before_any_file(tmp_path):
    out = tmp_path / "r.json"
    t0 = time.monotonic()
    line = one_error_line(vbicheck("run", EXAMPLE2, "--json", out, "--html",
                                   tmp_path / "r.html", "--date", "2024-13-45"))
    assert "--date" in line and "2024-13-45" in line
    assert not out.exists() and list(tmp_path.iterdir()) == []
    assert "analysis" not in line and time.monotonic() - t0 < 30


def test_sweep_axle_spacing_below_the_schema_minimum_is_refused():
    line = one_error_line(vbicheck("sweep", EXAMPLE2, "--speeds", "20", "--axle-spacings",
                                   "1e-9"))
    assert "--axle-spacings" in line and ">= 0.1" in line


def test_verify_speed_is_capped_before_computing():
    t0 = time.monotonic()
    line = one_error_line(vbicheck("verify", GOOD, "--speed", "1000"))
    assert "--speed" in line and time.monotonic() - t0 < 20


def test_verify_monte_carlo_has_a_cost_guard():
    """N = 100000 on Example 2 is estimated above the 30 min of a case (measured ~19 min on
    a quiet core, estimated 33): refused before any sample, naming the largest N."""
    t0 = time.monotonic()
    line = one_error_line(vbicheck("verify", EXAMPLE2, "--monte-carlo", "100000",
                                   timeout=300))
    assert "--monte-carlo 100000" in line and "samples fit in 30 min" in line
    assert time.monotonic() - t0 < 60


def test_csv_dash_means_standard_output(tmp_path):
    res = vbicheck("run", GOOD, "--csv", "-")
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader(io.StringIO(res.stdout)))
    assert rows and float(rows[0]["daf"]) > 1
    assert "verdict" not in res.stdout  # machine output only
    line = one_error_line(vbicheck("run", GOOD, "--csv", "-", "--json", "-"))
    assert "only one output" in line


def test_an_option_the_case_file_sets_names_its_key_not_a_far_guess():
    # `run --speed 20` was answered "(Possible options: --prepared-by)", click's close match
    line = one_error_line(vbicheck("run", GOOD, "--speed", "20"))
    assert "analysis.speeds" in line and "vbicheck sweep" in line
    assert "--prepared-by" not in line and line.endswith(" run --help`)")
    assert "check.codes" in one_error_line(vbicheck("run", GOOD, "--codes", "x"))
    # a command that has the option under a close name keeps click's guess
    line = one_error_line(vbicheck("sweep", GOOD, "--speed", "20"))
    assert "Possible options: --speeds" in line and "analysis.speeds" not in line
