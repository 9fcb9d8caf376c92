"""Whole-number options (``--workers``/``-j`` of review and sweep, ``verify --monte-carlo``):
a value out of range or not a whole number is one line naming the option, the value and
the range (exit 2), like ``--seed``."""

from __future__ import annotations

import pytest
from casetext import sprung_mass_case
from typer.testing import CliRunner

from vbicheck.batch.limits import MAX_WORKERS
from vbicheck.cli import app
from vbicheck.cli.params import Count

runner = CliRunner()


@pytest.mark.parametrize("command, option, value, low, high", [
    ("sweep", "--workers", "0", 1, MAX_WORKERS),
    ("sweep", "-j", "1.5", 1, MAX_WORKERS),
    ("review", "--workers", str(MAX_WORKERS + 1), 1, MAX_WORKERS),
    ("verify", "--monte-carlo", "9", 10, 100000),
    ("verify", "--monte-carlo", "100001", 10, 100000),
    ("verify", "--monte-carlo", "ten", 10, 100000),
])
def test_an_out_of_range_count_names_the_option_the_value_and_the_range(
        tmp_path, command, option, value, low, high):
    case = tmp_path / "case.toml"
    case.write_text(sprung_mass_case())
    res = runner.invoke(app, [command, str(case), option, value])
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert option.lstrip("-") in lines[0] and f"'{value}'" in lines[0]
    assert f"must be a whole number from {low} to {high}" in lines[0]
    assert "Input should be" not in lines[0]


def test_count_accepts_the_bounds_and_the_default():
    c = Count(10, 100000)
    assert c("10") == 10 and c(" 100000 ") == 100000 and c(400) == 400
