"""Vehicle plausibility, second round (a tester's findings on a 40 m bridge of 12 t/m and
EI 1.275e11 N m^2): a pitch inertia in t m^2 or a body mass in t (radius of gyration), a
sprung mass on an absurd spring (static deflection), axles centimetres apart, the key
blamed for a nearly unloaded axle (cg_position) and the centre of gravity's range, the
rigid-truck template's walking-beam suggestion, the undamped library sprung mass."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from casetext import VEHICLE_TAIL, refusal, set_key, vehicle_case

from vbicheck.case import parse_case, read_case
from vbicheck.case.vehicle_guards import (
    GYRATION_RANGE,
    MIN_AXLE_GAP,
    SPRUNG_DEFLECTION_RANGE,
    body_length,
    parts,
)
from vbicheck.core import vehicle as vm
from vbicheck.errors import CaseFileError
from vbicheck.vehicles import registry

ROOT = Path(__file__).resolve().parents[1]
EX2 = (ROOT / "examples" / "example-2-defaults.toml").read_text(encoding="utf-8")


def _ok(text: str):
    return parse_case(text, "ok.toml", codes_dirs=None)






def _shipped() -> dict:
    """Every template, library vehicle and example, loaded."""
    out = {m: _ok(vehicle_case(registry.template(m))) for m in registry.VEHICLE_MODELS}
    out |= {p.stem: _ok(vehicle_case(f'[vehicle]\npreset = "{p.stem}"\n'))
            for p in sorted((ROOT / "vehicles").glob("*.toml"))}
    out |= {p.name: read_case(p) for p in sorted((ROOT / "examples").rglob("*.toml"))}
    return out


# ---------------------------------------------------------------------------
# Item 1: radius of gyration
# ---------------------------------------------------------------------------


def test_shipped_radii_of_gyration_are_those_the_limits_were_set_on():
    """The band's comment quotes the shipped extremes: 0.0709 (cantero-2a3's trailer,
    sqrt(16302 / 31450) = 0.720 m over 10.15 m) and 1.0 (the paper's half car, 2 m over
    2 m); both inside 0.04..2."""
    ratios = []
    for name, case in _shipped().items():
        for part in parts(case):
            length = body_length(part)
            if length is not None:
                p = part.params
                ratios.append((np.sqrt(p["pitch_inertia"] / p["body_mass"]) / length, name))
    lo, hi = min(ratios), max(ratios)
    assert lo[0] == pytest.approx(np.sqrt(16302.0 / 31450.0) / 10.15, rel=1e-12)
    assert hi[0] == pytest.approx(1.0, rel=1e-12)
    assert GYRATION_RANGE[0] < lo[0] and hi[0] < GYRATION_RANGE[1]


def test_paper_half_car_inertia_in_t_m2_is_refused_not_passed(tmp_path):
    """The tester's case: pitch mode 57 Hz, inside the frequency band; it passed."""
    text = set_key(set_key(set_key(EX2, "pitch_inertia", "144.0"), "speeds", "[15.0]"),
                "classes", '["smooth", "very-good"]')
    msg = refusal(text)
    # sqrt(144 / 36000) = 0.0632 m over axle_spacing 2 m: 0.0316 < 0.04
    assert msg.startswith("vehicle.pitch_inertia: 144: with body_mass 36000 kg"), msg
    assert "0.0316 times the body's length of 2 m" in msg and "not t m^2" in msg
    case = tmp_path / "tm2.toml"
    case.write_text(text, encoding="utf-8")
    proc = subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           "run", str(case)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stdout
    assert proc.stderr.count("\n") == 1 and "vehicle.pitch_inertia: 144" in proc.stderr
    assert "Traceback" not in proc.stderr and "pass" not in proc.stdout


def test_rigid_truck_inertia_in_t_m2_or_body_in_t_is_refused():
    truck = vehicle_case(registry.template("rigid-truck"))
    msg = refusal(set_key(truck, "pitch_inertia", "80.0"))
    assert msg.startswith("vehicle.pitch_inertia: 80: "), msg  # 0.0632 m over 5.5 m
    # 20 (t) with 80 000 kg m^2: 63 m, 11.5 times 5.5 m; the body lighter than its axles
    msg = refusal(set_key(truck, "body_mass", "20.0"))
    assert msg.startswith("vehicle.body_mass: 20: lighter than its axles (2900 kg)"), msg
    assert "63.2 m, 11.5 times" in msg and "not t" in msg
    # the paper's half car with its body in t (gross 4036 kg passes the gross-mass check)
    msg = refusal(set_key(EX2, "body_mass", "36.0"))
    assert msg.startswith("vehicle.body_mass: 36: lighter than its axles"), msg


def test_every_body_with_a_pitch_inertia_is_checked():
    ts = vehicle_case(registry.template("tractor-semitrailer"))
    head, tail = ts.split("[vehicle.trailer]")
    msg = refusal(head + "[vehicle.trailer]" + set_key(tail, "pitch_inertia", "16.302"))
    assert msg.startswith("vehicle.trailer.pitch_inertia: 16.3"), msg
    assert "(kingpin to last axle)" in msg
    msg = refusal(set_key(head, "pitch_inertia", "4.604") + "[vehicle.trailer]" + tail)
    assert msg.startswith("vehicle.tractor.pitch_inertia: 4.604: "), msg
    convoy = ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\npreset = "cantero-2a3"\n'
              'gap = 12.0\n[[vehicles]]\npreset = "paper-half-car"\ngap = 10.0\n'
              "pitch_inertia = 144.0\n")
    assert refusal(vehicle_case(convoy)).startswith("vehicles[2].pitch_inertia: 144: ")
    # a pitch inertia far too large for its body (r = 20 m over 2 m) blames the inertia
    assert refusal(set_key(EX2, "pitch_inertia", "1.44e7")).startswith(
        "vehicle.pitch_inertia: 1.44e+07: ")


# ---------------------------------------------------------------------------
# Item 2: the sprung mass's spring
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(("mass", "stiffness", "shown"), [
    (40000.0, 2.0e4, "19.6 m"),    # 0.11 Hz: passed before
    (40000.0, 5.0e5, "0.785 m"),   # 0.56 Hz: passed before
    (5750.0, 1.0e9, "0.0564 mm"),  # 66 Hz: accepted before
])
def test_sprung_mass_on_an_absurd_spring_is_refused(mass, stiffness, shown):
    text = vehicle_case(f'[vehicle]\nmodel = "sprung-mass"\nmass = {mass}\n'
                        f"stiffness = {stiffness}\ndamping = 4.8e4\n")
    msg = refusal(text)
    assert msg.startswith(f"vehicle.stiffness: {stiffness:g}: under the mass of"), msg
    assert f"deflects {shown}" in msg


def test_shipped_sprung_masses_pass_the_deflection_band():
    """The template (40 t on 1.42e7 N/m: 27.6 mm) and the library's (5750 kg on
    1.595e6 N/m: 35.4 mm) inside 1 mm..0.5 m."""
    lo, hi = SPRUNG_DEFLECTION_RANGE
    for text in (vehicle_case(registry.template("sprung-mass")),
                 vehicle_case('[vehicle]\npreset = "vbi2d-sprung-mass-5750"\n')):
        p = _ok(text).vehicle.parameters
        assert lo < p["mass"] * vm.GRAVITY / p["stiffness"] < hi


# ---------------------------------------------------------------------------
# Item 3: axles centimetres apart
# ---------------------------------------------------------------------------


def test_axles_a_centimetre_apart_are_refused():
    """The tester's 4-axle 32 t truck with axles 1 cm apart got a verdict (fail, exit 1)."""
    truck = vehicle_case(registry.template("rigid-truck"))
    for key, value in [("body_mass", "28000.0"), ("pitch_inertia", "1.0"),
                       ("cg_distance", "0.015"),
                       ("axle_positions", "[0.0, 0.01, 0.02, 0.03]"),
                       ("axle_masses", "[1000.0, 1000.0, 1000.0, 1000.0]"),
                       ("suspension_stiffness", "[1e6, 1e6, 1e6, 1e6]"),
                       ("suspension_damping", "[2e4, 2e4, 2e4, 2e4]"),
                       ("tyre_stiffness", "[3.5e6, 3.5e6, 3.5e6, 3.5e6]"),
                       ("tyre_damping", "[0.0, 0.0, 0.0, 0.0]")]:
        truck = set_key(truck, key, value)
    msg = refusal(truck)
    assert msg.startswith("vehicle.axle_positions[1]: 0.01: 10 mm behind"), msg
    assert f"at least {MIN_AXLE_GAP:g} m apart" in msg
    # a spacing just above the minimum is not refused for its spacing
    ok = set_key(vehicle_case(registry.template("rigid-truck")), "axle_positions",
                 "[0.0, 4.2, 4.31]")
    try:
        _ok(ok)
    except CaseFileError as exc:
        assert "axle_positions" not in str(exc)


# ---------------------------------------------------------------------------
# Item 4: the centre of gravity blamed, and its range
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("cg", ["1.0", "0.97", "0.0", "0.03"])
def test_half_car_cg_near_an_axle_blames_cg_position(cg):
    msg = refusal(vehicle_case(f'[vehicle]\npreset = "paper-half-car"\ncg_position = {cg}\n'))
    assert msg.startswith(f"vehicle.cg_position: {float(cg):g}: "), msg
    assert "0 and 1" in msg or "0..1" in msg
    assert "(fractions of axle_spacing behind the front axle)" in msg


def test_two_axle_cg_range_is_cut_to_the_axles():
    """vbi2d-e01-2axle: its loads stay positive from -0.4286 to 5.429 m (the axle masses'
    own weight, 900 kg x 5 m / 10 500 kg = 0.4286 m), but a body centre of gravity beyond
    an axle hangs on the far suspension in tension: the range printed is 0..5 m."""
    base = '[vehicle]\npreset = "vbi2d-e01-2axle"\n'
    for x in ("5.2", "-0.2", "6.0", "5.0"):
        msg = refusal(vehicle_case(base + f"cg_distance = {x}\n"))
        assert msg.startswith(f"vehicle.cg_distance: {float(x):g}: "), msg
        assert "strictly between 0 and 5 m behind the front axle" in msg
    v = _ok(vehicle_case(base + "cg_distance = 4.0\n")).vehicle
    assert np.all(vm.static_axle_loads(v) > 0)


# ---------------------------------------------------------------------------
# Item 5: the walking-beam suggestion and the undamped library sprung mass
# ---------------------------------------------------------------------------


def test_rigid_truck_template_walking_beam_suggestion_runs_as_its_comment_says():
    template = registry.template("rigid-truck")
    said = re.search(r"also set (tyre_damping = \[[^\]]+\])", template)
    assert said, "the comment names the tyre damping to set"
    text = template.replace("# groups =", "groups =").replace(
        "# group_inertia =", "group_inertia =")
    text = re.sub(r"(?m)^tyre_damping\s*=\s*[^#\n]*", said.group(1) + " ", text)
    # the default start: stationary
    case = _ok(vehicle_case(text, VEHICLE_TAIL.replace('start = "rest"', "")))
    assert case.settings.start == "stationary"
    assert case.vehicle.parameters["groups"] == [1, 2]


def test_undamped_library_sprung_mass_says_start_rest(tmp_path):
    text = vehicle_case('[vehicle]\npreset = "vbi2d-sprung-mass-5750"\n',
                 VEHICLE_TAIL.replace('start = "rest"', ""))
    msg = refusal(text)
    assert msg.startswith("vehicle.damping: 0: ") and 'start = "rest"' in msg
    assert _ok(vehicle_case('[vehicle]\npreset = "vbi2d-sprung-mass-5750"\n'))  # with rest
    proc = subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           "vehicles", "show", "vbi2d-sprung-mass-5750"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0
    assert 'start = "rest"' in " ".join(proc.stdout.split())
    readme = (ROOT / "vehicles" / "README.md").read_text(encoding="utf-8")
    assert "vbi2d-sprung-mass-5750" in readme and 'start = "rest"' in readme


def test_walking_beam_inertia_in_t_m2_is_refused_naming_group_inertia():
    """A walking beam's pitch inertia 1000 times too small gave a 612 Hz beam pitch,
    blamed on the tyre stiffness; the shipped groups have 0.11-0.22 of sum m e^2."""
    truck = registry.template("rigid-truck").replace("# groups =", "groups =").replace(
        "# group_inertia = [200.0]", "group_inertia = [0.2]")
    msg = refusal(vehicle_case(truck))
    assert msg.startswith("vehicle.group_inertia[0]: 0.2: 0.000215 times"), msg
    tri = '[vehicle]\npreset = "cantero-2a3-g113"\n[vehicle.trailer]\ngroup_inertia = [0.2]\n'
    assert refusal(vehicle_case(tri)).startswith("vehicle.trailer.group_inertia[0]: 0.2: ")
    for preset in ("cantero-2a3-g113", "veqmon2d-3a3"):
        _ok(vehicle_case(f'[vehicle]\npreset = "{preset}"\n'))


def test_a_convoy_can_lead_with_a_repeated_member():
    # the lead member with repeat > 1 could not be written: without gap "required key is
    # missing", with it "the lead vehicle has no vehicle ahead" (found by a review)
    lead = '[[vehicles]]\npreset = "vbi2d-e01-2axle"\nrepeat = 2\n'
    assert "vehicles[0].gap: required key is missing" in refusal(vehicle_case(lead))
    case = _ok(vehicle_case(lead + "gap = 15.0\n"))
    assert case.vehicle.n_axles == 4
    positions = case.vehicle.axle_offsets
    one = _ok(vehicle_case('[vehicle]\npreset = "vbi2d-e01-2axle"\n')).vehicle
    # the second copy's front axle 15 m behind the first copy's rear axle
    assert positions[2] - positions[1] == pytest.approx(15.0)
    assert positions[1] - positions[0] == pytest.approx(one.axle_offsets[1] - one.axle_offsets[0])
    # a gap on a lead member that is not repeated is still refused
    assert "the lead vehicle has no vehicle ahead" in refusal(
        vehicle_case('[[vehicles]]\npreset = "vbi2d-e01-2axle"\ngap = 15.0\n'))
