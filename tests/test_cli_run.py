"""vbicheck run / info / verify through the CLI: exit codes, JSON contract, stderr."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def run_json(examples_dir):
    res = runner.invoke(app, ["run", str(examples_dir / "paper-example-2.toml"), "--json", "-"])
    return res


def test_run_json_follows_the_interface(run_json):
    assert run_json.exit_code == 1  # Section 6: AASHTO's 1.33 is exceeded
    data = json.loads(run_json.stdout)
    for key in (
        "vbicheck_version",
        "case_sha256",
        "bridge",
        "vehicle",
        "results",
        "checks",
        "verdict",
    ):
        assert key in data
    assert data["bridge"]["frequencies_hz"][0] == pytest.approx(3.2, abs=0.01)
    assert data["bridge"]["static_midspan_deflection"] == pytest.approx(4.088e-3, rel=1e-3)
    assert data["vehicle"]["static_axle_loads"] == pytest.approx([196200.0, 196200.0])
    r = data["results"][0]
    for key in (
        "speed",
        "surface",
        "roughness_coefficient",
        "daf",
        "daf_moment",
        "dlc",
        "max_deterministic_deflection",
        "max_rms_deflection",
        "max_rms_axle_force",
    ):
        assert key in r
    assert len(data["results"]) == 15
    c = data["checks"][0]
    for key in ("code", "citation", "allowance", "speed", "surface", "daf", "verdict"):
        assert key in c
    assert data["verdict"] == "fail"
    # the settings used and an error estimate come with every result
    assert data["settings"]["modes"] == 5 and data["settings"]["time_step"] > 0
    assert all("daf" in row["error"] for row in data["results"])


def test_same_case_same_json(examples_dir, run_json):
    again = runner.invoke(app, ["run", str(examples_dir / "paper-example-2.toml"), "--json", "-"])
    assert again.stdout == run_json.stdout


def test_run_prints_a_summary_table(examples_dir, tmp_path):
    csv = tmp_path / "summary.csv"
    res = runner.invoke(
        app, ["run", str(examples_dir / "example-1-defaults.toml"), "--csv", str(csv)]
    )
    # example 1 (quarter car, vbicheck defaults): the good surface already exceeds AASHTO
    # LRFD's 1.33 at 15 m/s (DAF 1.345), so the verdict is fail and the exit status exactly 1
    assert res.exit_code == 1, res.output
    assert "DAF" in res.stdout and "verdict: fail" in res.stdout
    # the error column is the deflection DAF's (a tester read it as every effect's, where a
    # support shear's was ten times larger): its head says so
    head = res.stdout.splitlines()[1].split("  ")
    assert "DAF defl. error" in [h.strip() for h in head if h.strip()]
    import pandas as pd

    frame = pd.read_csv(csv)
    assert list(frame.columns[:5]) == [
        "speed",
        "surface",
        "roughness_coefficient",
        "daf",
        "daf_moment",
    ]
    assert len(frame) == 15


def test_missing_file_is_one_line_exit_2(tmp_path):
    res = runner.invoke(app, ["run", str(tmp_path / "nope.toml")])
    assert res.exit_code == 2
    assert res.stderr.strip().count("\n") == 0 and res.stderr.startswith("error:")
    assert "Traceback" not in res.stderr


def test_info(examples_dir):
    res = runner.invoke(app, ["info", str(examples_dir / "paper-example-2.toml"), "--json", "-"])
    assert res.exit_code == 0
    data = json.loads(res.stdout)
    assert data["bridge"]["frequencies_hz"][0] == pytest.approx(3.2, abs=0.01)
    assert data["vehicle"]["static_axle_loads"] == pytest.approx([196200.0, 196200.0])
    # pitch, bounce, wheel hop: 10, 20, 150 rad/s
    assert [round(f * 6.2832) for f in data["vehicle"]["frequencies_hz"]] == [10, 20, 150, 150]
    text = runner.invoke(app, ["info", str(examples_dir / "paper-example-2.toml")])
    assert "static deflection 4.088 mm" in text.stdout and "(mid-span)" in text.stdout
    # the effects' table gives the line's values as the line does (it printed 3728 below
    # "moment 3727.8 kN m": a tester's finding), forces and moments to 0.1 kN (m)
    rows = {ln.split()[0]: ln.split()[1] for ln in text.stdout.splitlines()
            if ln.startswith(("deflection:", "moment:", "shear:", "reaction:"))}
    assert "moment 3727.8 kN m" in text.stdout
    assert (rows["deflection:span-1"], rows["moment:span-1"]) == ("4.088", "3727.8")
    assert rows["shear:support-1"] == f"{data['bridge']['effects']['shear:support-1'] / 1e3:.1f}"
    _starts_with_the_provenance(data, examples_dir / "paper-example-2.toml")


def _starts_with_the_provenance(data, case_path):
    # every JSON of a case starts as run's does: version, the case's SHA-256, its title
    # (info and verify had none of them: found by a user test)
    import hashlib
    import tomllib

    from vbicheck import __version__

    raw = case_path.read_bytes()
    assert list(data)[:3] == ["vbicheck_version", "case_sha256", "title"]
    assert data["vbicheck_version"] == __version__
    assert data["case_sha256"] == hashlib.sha256(raw).hexdigest()
    assert data["title"] == tomllib.loads(raw.decode())["title"]


def test_verify_exit_0_and_reports_the_seed(examples_dir):
    # without --monte-carlo the ensemble is the smallest that resolves 10 % over the points
    # it may compare (28 here: N = 638, band 3.57 / sqrt(1276) = 10.0 %); at N = 100 the
    # band is 25 % and single points stray to 1.22-1.29 with some seeds (observed for seeds
    # 5 and 6, the same seeds within 1.07 at N = 400)
    from vbicheck.verification import WEAK_BAND, samples_to_resolve

    res = runner.invoke(
        app,
        ["verify", str(examples_dir / "example-1-defaults.toml"), "--seed", "5", "--json", "-"],
    )
    assert res.exit_code == 0, res.stdout
    data = json.loads(res.stdout)
    assert data["seed"] == 5 and data["agree"] and data["decided"]
    assert data["n_samples"] == samples_to_resolve(len(data["points"])) == 638
    assert data["resolving_power"] <= WEAK_BAND and data["note"] == ""
    # agreement over a non-empty comparison: 4 positions x every output, each with a
    # positive spectral sigma (all([]) would be True too)
    outputs = {p["output"] for p in data["points"]}
    assert {"deflection:span-1", "force:axle-1", "acceleration:body"} <= outputs
    # (a support's shear and reaction are not compared where the axle stands on the far
    # support, where they jump: tests/test_pinning.py)
    jumpy = {o for o in outputs if o.startswith(("shear:", "reaction:"))}
    assert len(data["points"]) == 4 * len(outputs) - len(jumpy)
    assert all(p["spectral"] > 0 and p["agree"] for p in data["points"])
    _starts_with_the_provenance(data, examples_dir / "example-1-defaults.toml")


def test_verify_with_too_few_samples_to_decide_is_exit_3(examples_dir):
    # two testers' finding: N = 50 or 60 said "agree: yes", exit 0, beside a note that its
    # band (33-36 %) "says little"; an agreement within a band wider than 10 % now decides
    # nothing (exit 3, decided false), as the note says
    res = runner.invoke(app, ["verify", str(examples_dir / "example-1-defaults.toml"),
                              "--monte-carlo", "60", "--seed", "1", "--json", "-"])
    assert res.exit_code == 3, res.output
    data = json.loads(res.stdout)
    assert data["agree"] and not data["decided"] and data["resolving_power"] > 0.3
    assert "too few samples to decide agreement" in data["note"] and "638" in data["note"]
    text = runner.invoke(app, ["verify", str(examples_dir / "example-1-defaults.toml"),
                               "--monte-carlo", "60", "--seed", "1", "-q"])
    assert text.exit_code == 3 and "agree: not decided" in text.stdout


def test_samples_to_resolve_gives_the_band_it_promises():
    from vbicheck.verification import WEAK_BAND, band_standard_errors, samples_to_resolve

    for n in (1, 8, 28, 57, 400):
        big = samples_to_resolve(n)
        assert band_standard_errors(n) / (2 * big) ** 0.5 <= WEAK_BAND
        assert band_standard_errors(n) / (2 * (big - 1)) ** 0.5 > WEAK_BAND  # the smallest


def test_python_api_dataframes(example2_result):
    frame = example2_result.summary_frame()
    assert len(frame) == 15 and {"daf", "daf_moment", "dlc_1", "dlc_2"} <= set(frame.columns)
    hist = example2_result.history_frame(35.0, "good")
    assert {"time", "front_position", "deflection", "rms_deflection", "axle_force_1"} <= set(
        hist.columns
    )
    assert hist["rms_deflection"].max() == pytest.approx(
        example2_result.row(35.0, "good").max_rms_deflection, rel=1e-3
    )


@pytest.mark.parametrize(
    "args",
    [
        ["run"],
        ["bogus"],
        ["review", "--workers", "x", "."],
        ["codes", "daf", "sia160", "--frequency", "abc"],
    ],
)
def test_usage_errors_are_one_line_exit_2(args):
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-c", "from vbicheck.cli import main; main()", *args],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2
    assert out.stderr.startswith("error:") and out.stderr.count("\n") == 1, out.stderr
    assert "Traceback" not in out.stderr


def test_run_checks_output_folders_before_computing(examples_dir, tmp_path):
    res = runner.invoke(
        app,
        [
            "run",
            str(examples_dir / "paper-example-2.toml"),
            "--report",
            str(tmp_path / "missing" / "r.pdf"),
        ],
    )
    assert res.exit_code == 2 and "does not exist" in res.stderr


def test_frequency_ratio_uses_the_body_bounce_mode(examples_dir):
    # paper Section 5.2: bounce 3.18 Hz; ratio 1.0 at L = 40 m and 0.25 at L = 20 m
    import dataclasses

    from vbicheck.case import load_case
    from vbicheck.properties import case_properties

    case = load_case(examples_dir / "paper-example-2.toml")
    assert case_properties(case)["bounce_frequency_hz"] == pytest.approx(3.18, abs=0.01)
    short = dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, span=20.0))
    assert case_properties(short)["frequency_ratio"] == pytest.approx(0.25, abs=0.01)
    # the mode it takes is named by index (it was found again from the frequencies rounded
    # for print), and each mode's dominant DOF is the one with most of its kinetic energy
    v = case_properties(case)["vehicle"]
    k = v["body_mode"]
    assert v["frequencies_hz"][k - 1] == pytest.approx(3.18, abs=0.01)
    assert v["dominant_parts"][k - 1].startswith("body")


def test_the_dominant_part_of_a_mode_is_a_body_or_an_axle_by_kinetic_energy():
    # a mode's amplitudes mix metres (heave) and radians (pitch), and a light axle moves
    # far for little energy; per DOF the energy is not defined where a body's DOFs are
    # mass-coupled (the paper's half car split its bounce 0.4994 / 0.4994 between "body
    # front" and "body rear", a reviewer's finding). Per body or axle, phi_b' M_bb phi_b
    # is: no mass term couples two of them, so the parts add up to the mode's energy
    import numpy as np

    from vbicheck.case import parse_case
    from vbicheck.core import vehicle as vm
    from vbicheck.properties import mass_blocks, vehicle_modes

    text = ('[bridge]\nspan = 30.0\nmass_per_length = 12000.0\nflexural_rigidity = 1e11\n'
            '[vehicle]\npreset = "cantero-2a3"\n[surface]\nclasses = ["good"]\n')
    truck = parse_case(text, "truck").vehicle
    blocks = mass_blocks(truck)
    assert blocks == [[0, 1, 2], [3], [4], [5], [6], [7]]  # the articulated bodies, 5 axles
    w, shapes = vm.mode_shapes(truck)
    m = np.asarray(truck.mass)
    parts = np.array([np.einsum("ik,ij,jk->k", shapes[b], m[np.ix_(b, b)], shapes[b])
                      for b in blocks])
    np.testing.assert_allclose(parts.sum(axis=0), np.einsum("ik,ij,jk->k", shapes, m, shapes),
                               rtol=1e-12)
    assert np.all(parts >= -1e-12)  # each part an energy
    d = vehicle_modes(truck)
    names = d["dominant_parts"]
    assert names[:3] == ["tractor and trailer"] * 3
    # the bounce: tractor and trailer heaving together at 1.4 Hz (79 % of the mass in a
    # heave of the vehicle), not the tractor pitch at 5.2 Hz (mode 3) that was taken before
    assert d["body_mode"] == 1 and d["frequencies_hz"][0] == pytest.approx(1.41, abs=0.01)
    # the axle-hop modes of distinct frequency, each with most (> 0.5) of its energy in
    # its axle; modes 6 and 7 lie within 1e-4 of each other (identical trailer axles,
    # coupled only through the trailer body), so which of those axles each names is not
    # checked
    f = np.asarray(d["frequencies_hz"])
    assert f[6] - f[5] < 1e-3 * f[5] and min(np.diff(f)[[2, 3, 4, 6]]) > 0.1
    share = parts / parts.sum(axis=0)
    for k, axle in ((3, "tractor axle 1"), (4, "tractor axle 2"), (7, "trailer axle 3")):
        assert names[k] == axle and share[blocks.index([truck.dof_names.index(axle)]), k] > 0.5
    assert set(names[5:7]) <= {"trailer axle 1", "trailer axle 2"}
    half = parse_case(text.replace('preset = "cantero-2a3"', 'preset = "paper-half-car"'),
                      "half").vehicle
    assert vehicle_modes(half)["dominant_parts"][:2] == ["body", "body"]


def test_console_shows_an_undecided_checks_reason_whole(examples_dir):
    # Example 2 with the defaults has checks whose margin lies within the error estimate;
    # the console line names the estimate's parts and every setting to refine, in whole
    # (it was cut at 200 characters, in the middle of the parts).
    res = runner.invoke(app, ["run", str(examples_dir / "example-2-defaults.toml")])
    lines = [ln for ln in res.stdout.splitlines() if "check(s) incomplete" in ln]
    assert lines, res.stdout
    assert lines[0].rstrip().endswith(
        "refine the analysis (bridge.modes, analysis.time_step, analysis.frequency_points))")
    assert "…" not in lines[0]


def test_a_bad_date_is_refused_without_a_report_too(examples_dir):
    """--date given is input like any other: 2024-02-30 is refused (exit 2, one line)
    before computing, not accepted because no report would print it."""
    r = runner.invoke(app, ["run", str(examples_dir / "example-2-defaults.toml"),
                            "--date", "2024-02-30", "--json", "-"])
    assert r.exit_code == 2, r.output
    assert r.stderr.strip() == ("error: --date: '2024-02-30' is not a date; use YYYY-MM-DD, "
                                "for example 2024-05-31")
    assert r.stdout == ""


def test_a_crossing_of_a_speed_or_surface_not_run_is_a_key_error(example2_result):
    """history_frame / crossing_for took the nearest speed (60 meant as km/h gave the 35 m/s
    crossing) and a misspelt surface raised a bare StopIteration (a tester's finding)."""
    r = example2_result
    with pytest.raises(KeyError, match=r"no crossing at 60\.0 m/s; the case's speeds are 15, "
                                        r"25, 35 m/s"):
        r.history_frame(60.0, "good")
    with pytest.raises(KeyError, match=r"no surface 'Good'; the case's are smooth"):
        r.history_frame(35.0, "Good")
    assert r.crossing_for(35.0, "good") is r.crossings[35.0]


def test_check_defaults_in_code_are_the_case_files():
    from vbicheck.case import parse_case
    from vbicheck.case.objects import CheckSpec

    text = (Path(__file__).resolve().parents[1] / "tests" / "cases" / "good"
            / "bridge-b-quarter-car.toml").read_text(encoding="utf-8")
    head, _, _ = text.partition("[check]")
    assert CheckSpec() == parse_case(head, "no-check.toml").check
    assert CheckSpec().codes == ("aashto-lrfd", "as5100.2-2017-m1600", "sia160")


_TWO_THREADS = """
import json, threading, time
from threadpoolctl import threadpool_info
import numpy
from vbicheck.case import load_case
from vbicheck.workflow import run_case
count = lambda: [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]
before = count()
case = load_case({case!r})
after = []
for delay in (0.0, 0.05, 0.1, 0.02):  # the second starts inside the first's analysis
    threads = [threading.Thread(target=run_case, args=(case,)) for _ in range(2)]
    threads[0].start()
    time.sleep(delay)
    threads[1].start()
    for t in threads:
        t.join()
    after.append(count())
print(json.dumps([before, after]))
"""


def test_analyses_in_two_threads_leave_the_blas_as_they_found_it():
    """Each thread's process-wide BLAS limit, restored in an interleaved order, left OpenBLAS
    at one thread for the whole process (a tester's finding): only the main thread limits.
    In a fresh interpreter that does not import the CLI (which asks for one BLAS thread)."""
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")}
    env["VBICHECK_ANALYSIS_FORK"] = "0"
    case = str(Path(__file__).resolve().parents[1] / "examples" / "example-1-defaults.toml")
    out = subprocess.run([sys.executable, "-c", _TWO_THREADS.format(case=case)], env=env,
                         capture_output=True, text=True, timeout=300, check=True).stdout
    before, after = json.loads(out)
    if not before or max(before) < 2:
        pytest.skip(f"one BLAS thread here to begin with ({out.strip()})")
    assert after == [before] * 4, out  # (before the fix: stuck at 1 from the second on)


@pytest.mark.parametrize("effect, left", [("auto", None), ("moment", "shear, reaction"),
                                          ("deflection", "moment, shear, reaction")])
def test_an_effect_that_leaves_a_provisions_effects_uncompared_never_passes(
        examples_dir, tmp_path, effect, left):
    # a tester's finding: on the three-span bridge jtg-d60 failed on a reaction under
    # 'auto' but passed, exit 0, under 'deflection' or 'moment', which leave the reactions
    # it covers uncompared. Example 2 at 15 m/s on 'good' passes aashto-lrfd under 'auto'
    # (every moment, shear and reaction below 1.33); compared on fewer of them it cannot
    text = (examples_dir / "example-2-defaults.toml").read_text()
    for old, new in [('speeds = [15.0, 25.0, 35.0]', 'speeds = [15.0]'),
                     ('classes = ["smooth", "very-good", "good", "average", "poor"]',
                      'classes = ["good"]'),
                     ('codes = ["aashto-lrfd", "as5100.2-2017-m1600", "sia160"]',
                      'codes = ["aashto-lrfd"]'),
                     ('effect = "auto"', f'effect = "{effect}"')]:
        assert old in text
        text = text.replace(old, new)
    case = tmp_path / "case.toml"
    case.write_text(text)
    res = runner.invoke(app, ["run", str(case), "--json", "-"])
    data = json.loads(res.stdout)
    assert all(c["verdict"] == "covered" for c in data["checks"])
    if left is None:
        assert (res.exit_code, data["verdict"], data["verdict_reasons"]) == (0, "pass", [])
        return
    assert (res.exit_code, data["verdict"]) == (3, "incomplete")
    assert data["verdict_reasons"] == [
        f"aashto-lrfd: its {left} were not compared: check.effect = '{effect}' compares "
        f"{effect} only, and the provision covers moment, shear, reaction (effect = 'auto' "
        "compares every effect a provision covers)"]
    assert [g["verdict"] for g in data["governing"]] == ["incomplete"]
    # and the provision's own line says why (its margin is positive, nothing excluded): the
    # JSON's governing entry, the console's note, the report's page 1 (a reviewer's finding)
    why = data["verdict_reasons"][0].removeprefix("aashto-lrfd: ")
    assert data["governing"][0]["unchecked"] == why
    text = runner.invoke(app, ["run", str(case), "--html", str(tmp_path / "r.html")])
    row = next(ln for ln in text.stdout.splitlines() if ln.startswith("aashto-lrfd "))
    assert f"its {left} were not compared" in row
    import html

    page = html.unescape((tmp_path / "r.html").read_text(encoding="utf-8"))
    verdicts = page.split('<h2')[1]  # section 1, the verdict per provision
    assert why in verdicts


def test_a_convoys_dlcs_are_printed_vehicle_by_vehicle(tmp_path):
    # a tester's finding: a convoy of a two-axle truck and two five-axle trucks printed 12
    # DLCs in a row, without saying whose they were
    case = tmp_path / "convoy.toml"
    case.write_text('title = "convoy"\n[bridge]\nspan = 40.0\nmass_per_length = 12000.0\n'
                    "flexural_rigidity = 1.275e11\n"
                    '[[vehicles]]\npreset = "vbi2d-e01-2axle"\n'
                    '[[vehicles]]\npreset = "cantero-2a3"\ngap = 12.0\nrepeat = 2\n'
                    '[surface]\nclasses = ["good"]\n[analysis]\nspeeds = [25.0]\n'
                    '[check]\ncodes = ["aashto-lrfd"]\n', encoding="utf-8")
    res = runner.invoke(app, ["run", str(case), "--json", str(tmp_path / "r.json")])
    head, row = res.stdout.splitlines()[1], res.stdout.splitlines()[3]
    assert "DLC per axle (| between vehicles)" in head
    dlc = [f"{d:.3f}" for d in json.loads((tmp_path / "r.json").read_text())["results"][0]["dlc"]]
    assert len(dlc) == 12
    assert " | ".join([" ".join(dlc[:2]), " ".join(dlc[2:7]), " ".join(dlc[7:])]) in row


def test_info_names_the_bounce_mode_and_a_mode_as_close(tmp_path):
    # a rigid truck with heavy axles: bounce and pitch share the heave about equally
    # (36 % each, a tester's case), so both are named; the paper's half car names one
    from vbicheck.case import parse_case
    from vbicheck.properties import BOUNCE_TIE, bounce_text, vehicle_modes

    text = ('[bridge]\nspan = 40.0\nmass_per_length = 12000.0\nflexural_rigidity = 1.275e11\n'
            '[vehicle]\nmodel = "rigid-truck"\nbody_mass = 8000.0\npitch_inertia = 30000.0\n'
            'cg_distance = 3.6\naxle_positions = [0.0, 4.2, 5.5]\n'
            'axle_masses = [3000.0, 5000.0, 5000.0]\n'
            'suspension_stiffness = [4.0e5, 1.0e6, 1.0e6]\n'
            'suspension_damping = [1.0e4, 2.0e4, 2.0e4]\n'
            'tyre_stiffness = [1.75e6, 3.5e6, 3.5e6]\ntyre_damping = [0.0, 0.0, 0.0]\n'
            '[surface]\nclasses = ["good"]\n[analysis]\nspeeds = [25.0]\n')
    d = vehicle_modes(parse_case(text, "truck").vehicle)
    assert sum(d["heave_shares"]) == pytest.approx(1.0, rel=1e-9)
    k = d["body_mode"]
    shares = d["heave_shares"]
    assert d["also_bounce"] and all(shares[j - 1] >= BOUNCE_TIE * shares[k - 1]
                                    for j in d["also_bounce"])
    said = bounce_text(d)
    assert said.startswith(f"mode {k}, ") and said.endswith(": bounce and pitch mixed"), said
    case = tmp_path / "truck.toml"
    case.write_text(text)
    res = runner.invoke(app, ["info", str(case)])
    assert res.exit_code == 0, res.output
    assert f"(body bounce: {said})" in res.output
    half = vehicle_modes(parse_case(text.replace(
        text[text.index("[vehicle]"):text.index("[surface]")],
        '[vehicle]\npreset = "paper-half-car"\n'), "half").vehicle)
    assert half["also_bounce"] == []
    assert bounce_text(half) == "mode 2, 3.176 Hz (body), 94 % of a heave"
