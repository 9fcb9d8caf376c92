"""vbicheck verify: --seed and --speed as usage errors, the cost guard of the ensemble,
the console's band header (tests of the cmds fixes)."""

from __future__ import annotations

import json

import pytest
from casetext import sprung_mass_case
from typer.testing import CliRunner

from vbicheck.cli import app
from vbicheck.cli.params import SEED_MAX, SEED_MIN

runner = CliRunner()

#: a simply supported span and a sprung mass at one speed: a 10-sample verify takes ~1 s
SMALL = sprung_mass_case(title="small", surface='classes = ["very-good"]',
                         codes='["sia160"]')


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
    # a comparison was made (10 samples: too few to decide an agreement, exit 3, unless a
    # point lies outside even that band, exit 1)
    assert res.exit_code in (1, 3), res.output
    data = json.loads(res.stdout)
    assert data["seed"] == seed and data["points"]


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


def test_an_ensemble_that_would_run_too_long_is_refused_before_it_runs(examples_dir):
    # three spans, a half car: 15779 RK4 steps of 24 states per sample; 100000 samples are
    # estimated above the 30 min of a case (measured ~10 ms a sample, estimated ~20 ms)
    case = examples_dir / "continuous" / "three-span-half-car.toml"
    res = runner.invoke(app, ["verify", str(case), "--monte-carlo", "100000"])
    line = _one_error_line(res, "--monte-carlo 100000")
    assert "min of computing" in line and "at most 30 min" in line
    largest = int(line.split("at most ")[-1].split(" samples")[0])
    assert 10 <= largest < 100000


def test_a_default_ensemble_too_long_is_refused_naming_the_default(examples_dir, monkeypatch):
    # without --monte-carlo the ensemble is the smallest that resolves 10 %; refused, the
    # line names it as the default (it named --monte-carlo, which the user had not given)
    import vbicheck.verification as verification

    monkeypatch.setattr(verification, "samples_to_resolve", lambda n_points: 100000)
    case = examples_dir / "continuous" / "three-span-half-car.toml"
    line = _one_error_line(runner.invoke(app, ["verify", str(case)]), "--monte-carlo 100000")
    assert line.startswith("error: the default ensemble (the smallest that resolves 10 %), "
                           "--monte-carlo 100000: about")


def test_the_largest_ensemble_named_is_the_last_one_allowed(examples_dir):
    from vbicheck.case import load_case
    from vbicheck.case.cost import check_ensemble_cost, ensemble_cost
    from vbicheck.errors import InputError
    from vbicheck.limits import MAX_ESTIMATED_SECONDS

    case = load_case(examples_dir / "continuous" / "three-span-half-car.toml")
    cost = ensemble_cost(case)
    largest = cost.largest_ensemble()
    assert cost.seconds(largest) <= MAX_ESTIMATED_SECONDS < cost.seconds(largest + 1)
    check_ensemble_cost(case, largest)
    with pytest.raises(InputError, match=f"at most {largest} samples"):
        check_ensemble_cost(case, largest + 1)


def test_the_ensemble_count_follows_the_core(small):
    # the estimate counts the steps of the grid the core integrates (its reported step h
    # divides the run-in and the span into exactly that many steps)
    from vbicheck.case import load_case
    from vbicheck.case.cost import ensemble_cost
    from vbicheck.core.montecarlo import RUN_IN_DECAY, slowest_vehicle_decay
    from vbicheck.verification import verify_case

    case = load_case(small)
    cost = ensemble_cost(case)
    report = verify_case(case, n_samples=10, seed=1)
    v, h = report["speed"], report["rk4_time_step"]
    run_in = RUN_IN_DECAY / slowest_vehicle_decay(case.vehicle) * v
    assert cost.steps == round((case.bridge.length + run_in) / v / h)
    assert cost.states == 8 and cost.axles == 1 and cost.frequency_points > 0


def test_the_band_header_names_the_standard_errors_of_the_json(small):
    res = runner.invoke(app, ["verify", str(small), "--monte-carlo", "10", "--seed", "3",
                              "--json", str(small.with_name("v.json"))])
    data = json.loads(small.with_name("v.json").read_text(encoding="utf-8"))
    z = data["standard_errors"]
    assert z > 3.0  # many points: the Bonferroni quantile, not 3
    header = next(ln for ln in res.stdout.splitlines() if ln.startswith("quantity"))
    assert f"band ({z:.2f} SE)" in header and "3 SE" not in header
    band = data["points"][0]["band"]
    assert band == pytest.approx(z * data["relative_standard_error"])
    assert f"±{band:.4f}" in res.stdout
