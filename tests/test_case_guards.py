"""Input guards of the case loader (issue 14): files that are not regular files, hard byte
caps, no leak of a file's content, deep nesting, physically absurd cases, resolutions too
coarse for the error estimate, and an undamped vehicle asked for a stationary start."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from vbicheck.case import check_plausible, load_case, parse_case
from vbicheck.case.guards import vehicle_damping_ratios
from vbicheck.cli import app
from vbicheck.core.settings import AnalysisSettings, resolve
from vbicheck.errors import CaseFileError, InputError
from vbicheck.limits import FEWEST_FREQUENCY_POINTS, MAX_FILE_BYTES
from vbicheck.safeio import UnreadableFileError, read_capped

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "example-2-defaults.toml"
BASE = EXAMPLE.read_text(encoding="utf-8")
runner = CliRunner()


def _error(text: str | bytes) -> str:
    with pytest.raises(CaseFileError) as info:
        parse_case(text, "sub.toml")
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("sub.toml: ")
    return msg


def _run(path: Path) -> str:
    """`vbicheck run PATH` in a real process (a hang fails by the timeout): the one line."""
    proc = subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           "run", str(path)], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == "" and proc.stderr.count("\n") == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    return proc.stderr


# ---------------------------------------------------------------------------
# Not a regular file; hard byte cap (issue 14 item 10)
# ---------------------------------------------------------------------------


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs POSIX FIFOs")
def test_fifo_is_refused_without_hanging(tmp_path):
    fifo = tmp_path / "case.toml"
    os.mkfifo(fifo)
    line = _run(fifo)
    assert f"error: {fifo}: is a FIFO (named pipe), not a regular file" in line
    with pytest.raises(UnreadableFileError, match="FIFO"):
        read_capped(fifo, 100, "provision file")


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_device_and_symlink_to_a_device_are_refused(tmp_path):
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    for path in (Path("/dev/zero"), link):
        with pytest.raises(CaseFileError, match="is a character device, not a regular file"):
            load_case(path)
    assert "is a character device" in _run(link)


def test_byte_cap_is_hard_and_ignores_st_size(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    # the message gives the file's size (a tester read "more than 1000000 bytes" for 97 MB)
    with pytest.raises(CaseFileError, match=f": {MAX_FILE_BYTES + 1} bytes, more than "
                                            f"{MAX_FILE_BYTES} bytes: far larger than a case"):
        load_case(big)
    exact = tmp_path / "exact.bin"
    exact.write_bytes(b"x" * 1000)
    assert read_capped(exact, 1000, "file") == b"x" * 1000
    with pytest.raises(UnreadableFileError, match="more than 999 bytes"):
        read_capped(exact, 999, "file")


@pytest.mark.skipif(not Path("/proc/self/maps").exists(), reason="needs Linux /proc")
def test_byte_cap_holds_for_a_file_whose_size_lies():
    """/proc files are regular files that report st_size 0 and hold far more."""
    assert os.stat("/proc/self/maps").st_size == 0
    with pytest.raises(UnreadableFileError, match="more than 16 bytes"):
        read_capped("/proc/self/maps", 16, "case file")


def test_missing_folder_and_dangling_link(tmp_path):
    with pytest.raises(CaseFileError, match="no such file"):
        load_case(tmp_path / "absent.toml")
    with pytest.raises(CaseFileError, match="is a folder, not a case file"):
        load_case(tmp_path)
    dangling = tmp_path / "dangling.toml"
    dangling.symlink_to(tmp_path / "gone.toml")
    with pytest.raises(CaseFileError, match="no such file"):
        load_case(dangling)
    loop = tmp_path / "loop.toml"
    loop.symlink_to(loop)
    with pytest.raises(CaseFileError, match="a loop of symbolic links"):
        load_case(loop)


def test_unreadable_file_is_one_line(tmp_path):
    if os.geteuid() == 0:
        pytest.skip("root reads every file")
    p = tmp_path / "locked.toml"
    p.write_text(BASE)
    p.chmod(0)
    with pytest.raises(CaseFileError, match="permission denied"):
        load_case(p)


def test_unreadable_file_error_is_an_input_error():
    assert issubclass(UnreadableFileError, InputError)


# ---------------------------------------------------------------------------
# No leak of file content (item 11)
# ---------------------------------------------------------------------------

SECRET = "hunter2-4f9c2b7e"


@pytest.mark.parametrize("content", [
    f"root:x:0:0:{SECRET}:/root:/bin/bash\n",  # /etc/passwd-like: not TOML
    f"-----BEGIN KEY-----\n{SECRET}\n",
    f"[bridge]\nspan = 40.0\n{SECRET} {SECRET}\n",  # TOML until the secret line
    f"a = 1\na = \"{SECRET}\"\n",  # a duplicate key
    f"{SECRET} = 1\n{SECRET} = 2\n",  # the duplicate key is itself the secret
    f"x = {{{SECRET}=1}}\n[x.y]\n",
    f"token = \"{SECRET}\"\n",  # valid TOML, not a case: only the unknown key is named
])
def test_messages_never_quote_the_file(tmp_path, content):
    secret = tmp_path / "secrets.txt"
    secret.write_text(content)
    link = tmp_path / "x.toml"
    link.symlink_to(secret)
    result = runner.invoke(app, ["run", str(link)])
    assert result.exit_code == 2
    assert SECRET not in result.stdout + result.stderr
    assert "root:x" not in result.stderr and "BEGIN KEY" not in result.stderr


def test_a_file_that_parsed_as_toml_names_only_the_offending_token():
    msg = _error(BASE.replace("span = 40.0", 'span = "40 m"'))
    assert msg == ("sub.toml: bridge.span: '40 m': must be a number [m], not text (write "
                   "numbers without quotes)")


def test_toml_errors_keep_the_position():
    assert "(at line 2, column 3)" in _error("[t]\n[t]\n")
    assert "a key or table is declared twice" in _error("[t]\n[t]\n")


# ---------------------------------------------------------------------------
# Deep nesting (item 12)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("depth", [300, 2000, 200_000])
def test_deeply_nested_arrays_and_tables_give_one_line(depth):
    deep_array = "title = " + "[" * depth + "1" + "]" * depth + "\n"
    deep_table = "title = " + "{a=" * depth + "1" + "}" * depth + "\n"
    for text in (deep_array, deep_table):
        assert len(text) < 1_000_000
        msg = _error(text + BASE.split("\n", 5)[-1])
        assert len(msg) < 300
        assert "nested hundreds of levels deep" in msg or "title: " in msg


# ---------------------------------------------------------------------------
# Physically absurd (item 3)
# ---------------------------------------------------------------------------


def test_static_deflection_beyond_span_over_50_is_refused():
    # EI for a deflection of just over span/50 under the 40 t vehicle (398 kN on two
    # axles 2 m apart): w = P L^3 / (48 EI) (two loads near mid-span, about P = 392 kN)
    ok = _case_with(flexural_rigidity=392e3 * 40.0**3 / (48 * 40.0 / 60))
    check_plausible(ok)  # span/60 passes
    # EI = 1e8: f1 = 0.09 Hz passes the frequency check, the deflection is 5.2 m
    msg = _error(BASE.replace("flexural_rigidity = 1.275e11", "flexural_rigidity = 1.0e8"))
    assert "bridge.flexural_rigidity: 1e+08: the static mid-span deflection" in msg
    assert "beyond span/50 = 0.8 m" in msg


def test_each_span_of_a_continuous_bridge_is_held_to_its_own_span_over_50():
    # 25 + 35 + 25 m with EI = 1e8: span 1 deflects 0.94 m under the paper's half car, 3.8 %
    # of its own 25 m (the message once compared it with the longest span, 35 m)
    text = BASE.replace("span = 40.0", "spans = [25.0, 35.0, 25.0]").replace(
        "flexural_rigidity = 1.275e11", "flexural_rigidity = 1.0e8")
    assert "spans = [25.0, 35.0, 25.0]" in text
    msg = _error(text)
    assert "the static deflection at mid-span of span 1 (25 m)" in msg
    assert "% of the span), beyond span/50 = 0.5 m" in msg


def _case_with(**bridge):
    case = load_case(EXAMPLE)
    return dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, **bridge))


def test_mass_ratio_far_outside_bridges_is_refused():
    # 40 t vehicle: 500 kg/m on 40 m (ratio 2.0) passes; 400 kg/m (ratio 2.5) does not
    check_plausible(_case_with(mass_per_length=500.0, flexural_rigidity=5e9))
    msg = _error(BASE.replace("mass_per_length = 12000.0", "mass_per_length = 400.0")
                 .replace("flexural_rigidity = 1.275e11", "flexural_rigidity = 5e9"))
    assert "bridge.mass_per_length: 400: the span weighs 16 t and the vehicle 40 t, a mass " \
           "ratio of 2.5" in msg and "at most 2" in msg


# ---------------------------------------------------------------------------
# Resolution too coarse for the error estimate (item 2)
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("points", [8, 16, 32, FEWEST_FREQUENCY_POINTS - 1])
def test_too_few_frequency_points_are_refused(points):
    text = BASE.replace("start = \"stationary\"", f"start = \"stationary\"\n"
                                                  f"frequency_points = {points}")
    msg = _error(text)
    assert f"analysis.frequency_points: {points}: must be >= {FEWEST_FREQUENCY_POINTS}" in msg
    with pytest.raises(InputError):
        AnalysisSettings(frequency_points=points)


def test_companion_is_genuinely_coarser_at_the_fewest_points_and_the_largest_step():
    case = load_case(EXAMPLE)
    settings = dataclasses.replace(case.settings, frequency_points=FEWEST_FREQUENCY_POINTS)
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds), settings)
    coarse = res.coarsened()
    assert coarse.frequency_points <= res.frequency_points // 2
    # the largest step accepted: the companion's step is at least 1.19 times larger
    from vbicheck.core import bridge as bm
    from vbicheck.core.settings import FAST_MODE_PHASE

    cap = FAST_MODE_PHASE / float(bm.natural_frequencies(case.bridge, res.modes)[-1])
    below = f"{cap * (1 - 1e-6):.9g}"
    text = BASE.replace("start = \"stationary\"", f"start = \"stationary\"\ntime_step = {below}")
    at_cap = parse_case(text)
    res_cap = resolve(at_cap.bridge, at_cap.vehicle, at_cap.roughness,
                      np.asarray(at_cap.speeds), at_cap.settings)
    assert res_cap.coarsened().time_step >= 1.19 * res_cap.time_step
    msg = _error(text.replace(f"time_step = {below}", f"time_step = {1.01 * cap:.6g}"))
    assert "analysis.time_step: " in msg and "use at most 0.00497 s" in msg


# ---------------------------------------------------------------------------
# Undamped vehicle with a stationary start (item 1, second part)
# ---------------------------------------------------------------------------

UNDAMPED = (BASE.replace("suspension_damping = [7.2e4, 7.2e4]", "suspension_damping = [0.0, 0.0]")
            .replace("tyre_damping = [7.2e4, 7.2e4]", "tyre_damping = [0.0, 0.0]")
            .replace("damping_ratio = 0.02 ", "damping_ratio = 0.0 "))


def test_undamped_vehicle_with_stationary_start_is_refused_naming_the_fix():
    assert UNDAMPED.count("[0.0, 0.0]") == 2 and "damping_ratio = 0.0 " in UNDAMPED
    msg = _error(UNDAMPED)
    assert "vehicle.suspension_damping: [0, 0]: a vehicle mode is damped 0 % of critical" in msg
    assert 'set [analysis] start = "rest"' in msg
    # from rest it loads (the paper's start)
    assert parse_case(UNDAMPED.replace('start = "stationary"', 'start = "rest"'))


def test_sprung_mass_names_its_damper():
    text = """
[bridge]
span = 20.0
mass_per_length = 8000.0
flexural_rigidity = 2e10
[vehicle]
model = "sprung-mass"
mass = 20000.0
stiffness = 4e6
damping = 0.0
[surface]
classes = ["good"]
"""
    assert "vehicle.damping: 0: a vehicle mode is damped 0 %" in _error(text)


def test_vehicle_damping_ratios_match_the_closed_form():
    # sprung mass: zeta = c / (2 sqrt(k m)) exactly
    from vbicheck.core.vehicle import sprung_mass

    m, k, c = 20000.0, 4e6, 2.0e4
    zeta = vehicle_damping_ratios(sprung_mass(m, k, c))
    assert zeta == pytest.approx([c / (2 * np.sqrt(k * m))] * 2, rel=1e-12)


@pytest.mark.parametrize("members, key", [
    ('[[vehicles]]\npreset = "paper-half-car"\n[[vehicles]]\n'
     'preset = "vbi2d-sprung-mass-5750"\ngap = 5.0\n', "vehicles[1].damping: 0: "),
    ('[[vehicles]]\npreset = "vbi2d-sprung-mass-5750"\n', "vehicles[0].damping: 0: "),
])
def test_an_undamped_convoy_member_is_named_by_its_index_and_key(members, key):
    # a tester's finding: "vehicles[].tyre_damping: a vehicle mode is damped 3.3e-16 % of
    # critical" (no index, a key the sprung mass has not, no value, round-off as a ratio)
    text = ('title = "c"\n[bridge]\nspan = 40.0\nmass_per_length = 12000.0\n'
            "flexural_rigidity = 1.275e11\n" + members
            + '[surface]\nclasses = ["good"]\n[analysis]\nspeeds = [25.0]\n')
    msg = _error(text)
    assert key + "a vehicle mode is damped 0 % of critical" in msg, msg
