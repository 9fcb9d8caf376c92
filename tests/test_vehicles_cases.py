"""Trucks, presets and convoys in case files, and every command that takes a vehicle."""

from __future__ import annotations

import json

import numpy as np
import pytest
from casetext import VEHICLE_HEAD
from typer.testing import CliRunner

from vbicheck.batch import sweep_grid
from vbicheck.case import parse_case
from vbicheck.cli import app
from vbicheck.core import vehicle as vm
from vbicheck.errors import InputError
from vbicheck.vehicles import registry
from vbicheck.workflow import run_case

runner = CliRunner()
HEAD = VEHICLE_HEAD + "modes = 3\n"  # the shared bridge with its modes fixed
TAIL = """
[surface]
classes = ["good", "poor"]
[analysis]
speeds = [25.0]
frequency_points = 64
error_estimate = false
[check]
codes = []
"""
HALF = """
[vehicle]
model = "half-car"
body_mass = 36000.0
pitch_inertia = 144000.0
axle_spacing = 2.0
cg_position = 0.4
axle_masses = [2000.0, 2500.0]
suspension_stiffness = [9.0e6, 8.0e6]
suspension_damping = [7.2e4, 6.0e4]
tyre_stiffness = [3.6e7, 3.2e7]
tyre_damping = [7.2e4, 5.0e4]
"""
RIGID2 = """
[vehicle]
model = "rigid-truck"
body_mass = 36000.0
pitch_inertia = 144000.0
cg_distance = 0.8
axle_positions = [0.0, 2.0]
axle_masses = [2000.0, 2500.0]
suspension_stiffness = [9.0e6, 8.0e6]
suspension_damping = [7.2e4, 6.0e4]
tyre_stiffness = [3.6e7, 3.2e7]
tyre_damping = [7.2e4, 5.0e4]
"""


def case(vehicle: str, tail: str = TAIL):
    return parse_case(HEAD + vehicle + tail, "test.toml")


def _numbers(obj, path=""):
    """Every number of a JSON result, by its path."""
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _numbers(v, f"{path}.{k}")
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _numbers(v, f"{path}[{i}]")
    elif isinstance(obj, float | int) and not isinstance(obj, bool):
        yield path, float(obj)


def test_two_axle_rigid_truck_case_equals_the_half_car_case():
    a = run_case(case(HALF)).to_json_dict()
    b = run_case(case(RIGID2)).to_json_dict()
    na, nb = dict(_numbers(a)), dict(_numbers(b))
    skip = ("timings", "vbicheck_version", "case_sha256")
    keys = [k for k in na if not any(s in k for s in skip)]
    assert len(keys) > 40 and set(keys) <= set(nb)
    for k in keys:  # DAF, DLC per axle, maxima, statics, frequencies: round-off apart
        assert nb[k] == pytest.approx(na[k], rel=1e-9, abs=1e-12 * max(1.0, abs(na[k]))), k
    assert a["vehicle"]["axle_labels"] == b["vehicle"]["axle_labels"] == ["front", "rear"]


def test_preset_with_an_override_in_a_case():
    c = case('[vehicle]\npreset = "cantero-2a3"\n[vehicle.trailer]\nbody_mass = 25000.0\n')
    assert c.vehicle.model == "tractor-semitrailer"
    assert c.vehicle.parameters["trailer"]["body_mass"] == 25000.0
    assert c.vehicle.parameters["tractor"]["fifth_wheel"] == 2.65
    assert c.document["vehicle"]["preset"] == "cantero-2a3"  # the expanded table
    assert c.document["vehicle"]["model"] == "tractor-semitrailer"
    total = (4500 + 25000 + 700 + 1100 + 3 * 750) * vm.GRAVITY
    assert vm.static_axle_loads(c.vehicle).sum() == pytest.approx(total, rel=1e-13)


def test_convoy_with_gap_and_repeat():
    c = case('[[vehicles]]\npreset = "vbi2d-e01-2axle"\n[[vehicles]]\npreset = "cantero-2a3"\n'
             "gap = 12.0\nrepeat = 2\n")
    v = c.vehicle
    assert v.model == "convoy" and v.n_axles == 2 + 5 + 5
    # 5 m truck, 12 m clear, 12.8 m articulated truck, 12 m clear, the next one
    assert v.axle_offsets[:3] == pytest.approx((0.0, 5.0, 17.0))
    assert v.axle_offsets[7] == pytest.approx(17.0 + 12.8 + 12.0)
    assert v.labels[:4] == ("1: front", "1: rear", "2: steer", "2: drive")
    assert v.labels[7] == "3: steer"
    sk = registry.sketch(v)
    assert [b["name"] for b in sk["bodies"]] == ["1: body", "2: tractor", "2: trailer",
                                                 "3: tractor", "3: trailer"]
    assert sum(a["static_load"] for a in sk["axles"]) == pytest.approx(
        vm.static_axle_loads(v).sum())


@pytest.mark.parametrize("text, words", [
    ('[vehicle]\npreset = "paper-half-car"\n[[vehicles]]\npreset = "paper-half-car"\n',
     "vehicles: given together with [vehicle]"),
    ('[[vehicles]]\npreset = "paper-half-car"\ngap = 5.0\n', "vehicles[0].gap: 5: the lead"),
    ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\npreset = "nope"\ngap = 5.0\n',
     "vehicles[1].preset: 'nope': not a library vehicle"),
    ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\nmodel = "rigid-truck"\ngap = 5.0\n',
     "vehicles[1].body_mass: required key is missing"),
    ('[vehicle]\npreset = "cantero-2a3"\n[vehicle.trailer]\naxle_positions = [7.95, 9.05]\n',
     "vehicle.trailer.axle_masses: 3 values but axle_positions has 2"),
    ('[vehicle]\npreset = "cantero-2a3"\n[vehicle.trailer]\nfifth_wheel = 8.0\n',
     "vehicle.trailer.fifth_wheel: 8: outside the trailer"),
])
def test_bad_vehicle_tables_are_one_line(tmp_path, text, words):
    path = tmp_path / "bad.toml"
    path.write_text(HEAD + text + TAIL, encoding="utf-8")
    res = runner.invoke(app, ["info", str(path)])
    assert res.exit_code == 2, res.output
    assert len(res.stderr.splitlines()) == 1 and words in res.stderr, res.stderr


@pytest.mark.parametrize("preset", ["vbi2d-e01-2axle", "cantero-2a3", "cantero-2a3-g113",
                                    "paper-half-car"])
def test_sweep_axle_spacing_keeps_frequencies_and_loads(preset):
    c = case(f'[vehicle]\npreset = "{preset}"\n')
    s0 = c.vehicle.length
    points = sweep_grid(c, [25.0], axle_spacings=[0.8 * s0, 1.3 * s0])
    for p in points:
        v = p.case.vehicle
        assert v.model == c.vehicle.model
        assert v.length == pytest.approx(p.axle_spacing, rel=1e-12)
        np.testing.assert_allclose(np.asarray(v.axle_offsets) / v.length,
                                   np.asarray(c.vehicle.axle_offsets) / s0, rtol=1e-12)
        np.testing.assert_allclose(vm.natural_frequencies(v), vm.natural_frequencies(c.vehicle),
                                   rtol=1e-10)
        np.testing.assert_allclose(vm.static_axle_loads(v), vm.static_axle_loads(c.vehicle),
                                   rtol=1e-10)


def test_sweep_axle_spacing_refuses_one_axle_and_convoys():
    with pytest.raises(InputError, match="quarter-car with one axle"):
        sweep_grid(case('[vehicle]\npreset = "paper-quarter-car"\n'), [25.0], axle_spacings=[3.0])
    convoy = case('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\n'
                  'preset = "paper-half-car"\ngap = 5.0\n')
    with pytest.raises(InputError, match="the case has a convoy"):
        sweep_grid(convoy, [25.0], axle_spacings=[3.0])


def test_info_and_verify_take_a_truck(tmp_path):
    path = tmp_path / "truck.toml"
    path.write_text(HEAD + '[vehicle]\npreset = "vbi2d-e01-2a3"\n' + TAIL.replace(
        "[analysis]", '[analysis]\nstart = "rest"\napproach_length = 10.0'), encoding="utf-8")
    info = runner.invoke(app, ["info", str(path)])
    assert info.exit_code == 0, info.output
    assert "trailer 3" in info.stdout and "39.09" in info.stdout
    out = tmp_path / "verify.json"
    res = runner.invoke(app, ["verify", str(path), "--monte-carlo", "12", "--seed", "3",
                              "--json", str(out), "-q"])
    # (12 samples: compared, but too few to decide an agreement, exit 3; 1 a disagreement)
    assert res.exit_code in (1, 3), res.output
    rep = json.loads(out.read_text(encoding="utf-8"))
    assert {p["quantity"] for p in rep["points"]} >= {"axle 5 force", "mid-span deflection"}
