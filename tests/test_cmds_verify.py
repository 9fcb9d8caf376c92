"""vbicheck verify: --seed and --speed as usage errors, the cost guard of the ensemble,
the console's band header (tests of the cmds fixes)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app
from vbicheck.cli.params import SEED_MAX, SEED_MIN

runner = CliRunner()

#: a simply supported span and a sprung mass at one speed: a 10-sample verify takes ~1 s
SMALL = """title = "small"
[bridge]
span = 40.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
[vehicle]
model = "sprung-mass"
mass = 40000.0
stiffness = 1.42e7
damping = 4.8e4
[surface]
classes = ["very-good"]
[analysis]
speeds = [25.0]
[check]
codes = ["sia160"]
"""


@pytest.fixture()
def small(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL, encoding="utf-8")
    return path


def _one_error_line(res, option):
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "Traceback" not in res.output, res.output
    assert option in lines[0]
    return lines[0]


@pytest.mark.parametrize("seed", [str(SEED_MIN - 1), str(SEED_MAX + 1), "abc", "1.5"])
def test_a_seed_out_of_range_is_one_line_naming_the_range(small, seed):
    res = runner.invoke(app, ["verify", str(small), "--monte-carlo", "10", "--seed", seed])
    line = _one_error_line(res, "--seed")
    assert f"from {SEED_MIN} to {SEED_MAX}" in line


@pytest.mark.parametrize("seed", [SEED_MIN, SEED_MAX])
def test_both_ends_of_the_seed_range_run_and_are_reported(small, seed):
    res = runner.invoke(app, ["verify", str(small), "--monte-carlo", "10", "--seed",
                              str(seed), "--json", "-"])
    assert res.exit_code in (0, 1), res.output  # a comparison was made
    assert json.loads(res.stdout)["seed"] == seed


@pytest.mark.parametrize(("option", "value"), [("--speed", "nan"), ("--speed", "inf"),
                                               ("--speed", "-inf"), ("--speed-kmh", "nan")])
def test_a_non_finite_speed_is_refused_as_such(small, option, value):
    res = runner.invoke(app, ["verify", str(small), "--monte-carlo", "10", option, value])
    line = _one_error_line(res, option)
    assert "finite number" in line and "less than" not in line


def test_a_speed_out_of_range_names_the_range(small):
    line = _one_error_line(runner.invoke(app, ["verify", str(small), "--speed", "151"]),
                           "--speed")
    assert "0.01 to 150 [m/s]" in line
