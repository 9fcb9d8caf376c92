"""Vehicle plausibility beyond the frequency band (inputs items 1-3): tyre stiffness in
kN/m, a whole vehicle in t / kN/m, the blamed key, negative static axle loads; every model
(sprung mass, quarter car, half car, rigid truck, tractor-semitrailer, convoy, preset)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from casetext import refusal, set_key, vehicle_case

from vbicheck.case import parse_case
from vbicheck.case.vehicle_guards import (
    MIN_GROSS_MASS,
    TYRE_DEFLECTION_RANGE,
    allowed_cg,
    cg_range,
    parts,
)
from vbicheck.core import vehicle as vm
from vbicheck.vehicles import registry

ROOT = Path(__file__).resolve().parents[1]
PAPER2 = (ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8")






def _template(model: str) -> str:
    return registry.template(model)


# ---------------------------------------------------------------------------
# Item 1: tyres in kN/m, the whole vehicle in t
# ---------------------------------------------------------------------------


def test_paper_half_car_with_tyres_in_kn_per_m_is_refused_naming_the_tyre():
    text = set_key(PAPER2, "tyre_stiffness", "[3.6e4, 3.6e4]")
    msg = refusal(text)
    # static load 196.2 kN over 3.6e4 N/m: 5.45 m, beyond the 0.5 m limit
    assert msg.startswith("vehicle.tyre_stiffness[0]: 36000: ")
    assert "5.45 m" in msg and "kN/m" in msg


def test_paper_half_car_entirely_in_tonnes_and_kn_is_refused_by_its_mass():
    text = PAPER2
    for key, value in [("body_mass", "36.0"), ("pitch_inertia", "144.0"),
                       ("axle_masses", "[2.0, 2.0]"), ("suspension_stiffness", "[9e3, 9e3]"),
                       ("suspension_damping", "[72.0, 72.0]"),
                       ("tyre_stiffness", "[3.6e4, 3.6e4]"), ("tyre_damping", "[72.0, 72.0]")]:
        text = set_key(text, key, value)
    msg = refusal(text)
    assert msg.startswith("vehicle.body_mass: 36: the vehicle weighs 40 kg")
    assert f"at least {MIN_GROSS_MASS:g} kg" in msg


def test_the_paper_vehicles_and_every_shipped_vehicle_pass():
    """The limits hold every template and library vehicle (lightest: 5750 kg sprung mass;
    tyre deflections 5.45..50.5 mm)."""
    head, tail = PAPER2.split("[vehicle]")[0], "[surface]" + PAPER2.split("[surface]")[1]
    tables = [_template(m) for m in registry.VEHICLE_MODELS]
    tables += [f'[vehicle]\npreset = "{p.stem}"\n' for p in (ROOT / "vehicles").glob("*.toml")]
    assert len(tables) >= 10
    lo, hi = TYRE_DEFLECTION_RANGE
    for t in tables:
        c = parse_case(head + t + "\n" + tail, "ok.toml", codes_dirs=None)
        loads = vm.static_axle_loads(c.vehicle)
        assert np.all(loads > 0)
        assert loads.sum() / vm.GRAVITY >= 5000.0
        if c.vehicle.model != "sprung-mass":
            d = loads / np.asarray(c.vehicle.tyre_stiffness)
            assert np.all((d >= lo) & (d <= hi))


@pytest.mark.parametrize(("model", "key", "value", "start"), [
    # quarter car: one tyre of 7.2e4 N/m under 392 kN: 5.45 m
    ("quarter-car", "tyre_stiffness", "7.2e4", "vehicle.tyre_stiffness: 72000: "),
    # sprung mass typed in t: 40 kg
    ("sprung-mass", "mass", "40.0", "vehicle.mass: 40: "),
    # rigid truck: tyres 1e3 times too soft (kN/m): below the 1e4 N/m key range
    ("rigid-truck", "tyre_stiffness", "[1.75e3, 3.5e3, 3.5e3]",
     "vehicle.tyre_stiffness[0]: 1750: below 10000 N/m"),
    # rigid truck: tyres 100 times too soft: passes the key range, the deflection catches it
    ("rigid-truck", "tyre_stiffness", "[1.75e4, 3.5e4, 3.5e4]",
     "vehicle.tyre_stiffness[0]: 17500: under its static axle load"),
    # tractor-semitrailer: the trailer's tyres (the second tyre_stiffness of the file)
    ("tractor-semitrailer", "axle_masses", "[0.7, 1.1]", "vehicle.tractor.axle_masses[0]: 0.7"),
])
def test_every_model_goes_through_the_check(model, key, value, start):
    text = set_key(vehicle_case(_template(model)), key, value)
    assert refusal(text).startswith(start)


def test_trailer_tyres_in_kn_name_the_trailer():
    text = vehicle_case(_template("tractor-semitrailer"))
    head, tail = text.split("[vehicle.trailer]")
    tail = set_key(tail, "tyre_stiffness", "[3.5e4, 3.5e4, 3.5e4]")
    msg = refusal(head + "[vehicle.trailer]" + tail)
    assert msg.startswith("vehicle.trailer.tyre_stiffness[0]: 35000: under its static axle")


def test_convoy_member_and_preset_go_through_the_check():
    convoy = ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\npreset = "cantero-2a3"\n'
              'gap = 12.0\n[[vehicles]]\npreset = "paper-half-car"\ngap = 10.0\n'
              "tyre_stiffness = [3.6e4, 3.6e4]\n")
    assert refusal(vehicle_case(convoy)).startswith("vehicles[2].tyre_stiffness[0]: 36000: ")
    repeated = ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\npreset = "cantero-2a3"\n'
                'repeat = 2\ngap = 10.0\n[[vehicles]]\npreset = "cantero-2a3"\ngap = 10.0\n'
                '[vehicles.trailer]\ncg_distance = 30.0\n')
    # members 1, 2 are table 1 repeated; member 3 is table 2
    assert refusal(vehicle_case(repeated)).startswith("vehicles[2].trailer.cg_distance: 30: ")
    preset = '[vehicle]\npreset = "paper-quarter-car"\ntyre_stiffness = 7.2e4\n'
    assert refusal(vehicle_case(preset)).startswith("vehicle.tyre_stiffness: 72000: ")


def test_convoy_gap_in_the_wrong_unit_is_refused_and_a_close_one_kept():
    def convoy(gap):
        return vehicle_case('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\n'
                            f'preset = "cantero-2a3"\ngap = {gap}\n')

    # 1 cm: a gap typed in the wrong unit (two vehicles' axles are further apart than one's)
    assert refusal(convoy(0.01)).startswith("vehicles[1].gap: 0.01: 10 mm from the rear axle")
    assert refusal(convoy(0.099)).startswith("vehicles[1].gap: 0.099: ")
    parse_case(convoy(0.1), "gap")  # MIN_AXLE_GAP itself is accepted
    # the lead table's gap with repeat is between its own copies
    lead = vehicle_case('[[vehicles]]\npreset = "paper-half-car"\nrepeat = 2\ngap = 0.02\n')
    assert refusal(lead).startswith("vehicles[0].gap: 0.02: 20 mm from the rear axle of the "
                                    "copy ahead")


# ---------------------------------------------------------------------------
# Item 2: the key blamed is the one most likely wrong
# ---------------------------------------------------------------------------


def test_tyres_in_kn_per_m_blame_the_tyres_not_the_suspension():
    msg = refusal(set_key(PAPER2, "tyre_stiffness", "[3.6e3, 3.6e3]"))
    assert msg.startswith("vehicle.tyre_stiffness[0]: 3600: below 10000 N/m"), msg


def test_axle_masses_in_tonnes_blame_the_axle_masses_not_the_tyres():
    msg = refusal(set_key(PAPER2, "axle_masses", "[2.0, 2.0]"))
    assert msg.startswith("vehicle.axle_masses[0]: 2: lighter than any road vehicle's axle")


def test_walking_beam_with_undamped_tyres_blames_the_tyre_damping():
    truck = _template("rigid-truck").replace("# groups =", "groups =").replace(
        "# group_inertia =", "group_inertia =")
    text = vehicle_case(truck).replace('start = "rest"', 'start = "stationary"')
    msg = refusal(text)
    assert msg.startswith("vehicle.tyre_damping: [0, 0, 0]: a vehicle mode is damped"), msg
    # with damped tyres but no suspension dampers the suspension is blamed
    text = set_key(set_key(text, "tyre_damping", "[1e3, 1e3, 1e3]"), "suspension_damping",
                "[0.0, 0.0, 0.0]")
    assert refusal(text).startswith("vehicle.suspension_damping: [0, 0, 0]: ")


# ---------------------------------------------------------------------------
# Item 3: negative static axle loads
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(("cg", "axle", "load"), [(20.0, "front", "-545.2"),
                                                   (-1.0, "axle 3", "-71.08")])
def test_rigid_truck_cg_outside_its_axles_is_refused_with_the_range(cg, axle, load):
    msg = refusal(set_key(vehicle_case(_template("rigid-truck")), "cg_distance", str(cg)))
    assert msg.startswith(f"vehicle.cg_distance: {cg:g}: axle '{axle}' carries {load} kN")
    assert "strictly between 1.186 and 5.124 m behind the front axle" in msg


def _with_cg(model: str, prefix: str, x: float) -> str:
    text = vehicle_case(_template(model))
    if prefix == "vehicle.trailer":
        head, tail = text.split("[vehicle.trailer]")
        return head + "[vehicle.trailer]" + set_key(tail, "cg_distance", repr(float(x)))
    return set_key(text, "cg_distance", repr(float(x)))


@pytest.mark.parametrize(("model", "prefix"), [("rigid-truck", "vehicle"),
                                               ("tractor-semitrailer", "vehicle.trailer"),
                                               ("tractor-semitrailer", "vehicle.tractor")])
def test_the_printed_cg_range_is_where_the_loads_change_sign(model, prefix):
    """The loads are linear in the centre of gravity: just inside the printed range every
    axle load is positive, just outside it one is negative (1 mm either side)."""
    c = parse_case(vehicle_case(_template(model)), "ok.toml", codes_dirs=None)
    part = next(p for p in parts(c) if p.where == prefix)
    lo, hi = cg_range(c, part)
    assert lo < float(part.params["cg_distance"]) < hi
    for x in (lo + 1e-3, hi - 1e-3, lo - 1e-3, hi + 1e-3):
        # just inside: every load positive but one nearly zero, which is blamed on the
        # centre of gravity too (not on the tyre); a tractor's and its trailer's centres
        # of gravity load the same axles, so at an end of one's range the other is at an
        # end of its own too and either may be named
        msg = refusal(_with_cg(model, prefix, x))
        assert re.match(r"vehicle(\.tractor|\.trailer)?\.cg_distance: ", msg), msg
        if model == "rigid-truck":
            assert msg.startswith("vehicle.cg_distance: ")
    # inside the range the body's centre of gravity may take (the loads' range cut to the
    # body's end supports, allowed_cg: a tractor's loads stay positive far ahead of its
    # steer axle, carried by the trailer's kingpin load) every load is positive
    lo, hi = allowed_cg(c, part)
    for x in (0.9 * lo + 0.1 * hi, 0.1 * lo + 0.9 * hi):
        v = parse_case(_with_cg(model, prefix, x), "ok.toml", codes_dirs=None).vehicle
        assert np.all(vm.static_axle_loads(v) > 0)


def test_tractor_semitrailer_cg_blames_the_body_whose_cg_is_out():
    text = vehicle_case(_template("tractor-semitrailer"))
    head, tail = text.split("[vehicle.trailer]")
    msg = refusal(head + "[vehicle.trailer]" + set_key(tail, "cg_distance", "30.0"))
    assert msg.startswith("vehicle.trailer.cg_distance: 30: axle 'drive' carries -592.7 kN")
    assert "behind its front end" in msg
    msg = refusal(set_key(head, "cg_distance", "10.0") + "[vehicle.trailer]" + tail)
    assert msg.startswith("vehicle.tractor.cg_distance: 10: axle 'steer' carries -84.86 kN")


def test_cli_exit_2_one_line(tmp_path):
    case = tmp_path / "tyres.toml"
    case.write_text(set_key(PAPER2, "tyre_stiffness", "[3.6e4, 3.6e4]"), encoding="utf-8")
    proc = subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           "run", str(case)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "vehicle.tyre_stiffness[0]" in proc.stderr
    assert "Traceback" not in proc.stderr and "pass" not in proc.stdout
