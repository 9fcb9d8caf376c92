"""``vbicheck surface generate``: a size limit before anything is allocated, the --seed
range, no existing file replaced without --force; and what a profile a case names is when
it is not a file."""

from __future__ import annotations

import os
import shutil

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app, surface

runner = CliRunner()

GEN = ["surface", "generate", "--class", "iso-C"]


def _one_line(res, *words: str) -> str:
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


@pytest.mark.parametrize("length, spacing, samples", [
    ("100000", "0.01", "10000001"),          # the 24 GB OOM kill
    ("1e9", "0.001", "1000000000001"),       # numpy's _ArrayMemoryError traceback
    ("10000", "0.05", "200001"),             # one sample above the limit
    ("1e300", "1e-300", "about 1e+308"),     # a count that is no longer a float
])
def test_generate_refuses_a_profile_too_large_before_allocating(tmp_path, length, spacing,
                                                                 samples):
    out = tmp_path / "g.csv"
    res = runner.invoke(app, [*GEN, "--length", length, "--spacing", spacing, "-o", str(out)])
    _one_line(res, "--length", "--spacing", f": {samples} samples; at most "
              f"{surface.MAX_GENERATE_SAMPLES}")
    assert not out.exists()


def test_generate_refuses_a_short_profile_at_a_very_fine_spacing(tmp_path):
    """200 000 samples or fewer, but the inverse FFT spans at least 1000 m: 1 m at 5 um is
    2e8 points (some 14 GB); refused by the FFT's size, before anything is allocated."""
    out = tmp_path / "g.csv"
    res = runner.invoke(app, [*GEN, "--length", "0.999", "--spacing", "0.000005",
                              "-o", str(out)])
    _one_line(res, "--length 0.999 m at --spacing 5e-06 m", "200000000 points; at most "
              f"{surface.MAX_GENERATE_FFT}", "use --spacing >= 7.81e-05 m")
    assert not out.exists()


def test_generate_limit_is_inclusive(tmp_path, monkeypatch):
    """At most MAX_GENERATE_SAMPLES samples: exactly that many is written (the limit made
    small here: the real one is about 1 GB of memory)."""
    monkeypatch.setattr(surface, "MAX_GENERATE_SAMPLES", 1001)
    ok = runner.invoke(app, [*GEN, "--length", "50", "--spacing", "0.05",
                             "-o", str(tmp_path / "a.csv")])
    assert ok.exit_code == 0, ok.output
    assert len((tmp_path / "a.csv").read_text().splitlines()) == 1 + 1001
    over = runner.invoke(app, [*GEN, "--length", "50.05", "--spacing", "0.05",
                               "-o", str(tmp_path / "b.csv")])
    _one_line(over, "1002 samples; at most 1001")


def test_generate_limit_is_in_the_help():
    res = runner.invoke(app, ["surface", "generate", "--help"])
    assert f"at most {surface.MAX_GENERATE_SAMPLES} samples" in " ".join(res.stdout.split())


@pytest.mark.parametrize("seed", ["-1", str(2**32), "-9223372036854775808"])
def test_generate_refuses_a_seed_out_of_range(tmp_path, seed):
    out = tmp_path / "p.csv"
    res = runner.invoke(app, [*GEN, "--seed", seed, "-o", str(out)])
    _one_line(res, "--seed", seed, "from 0 to 4294967295")
    assert "Traceback" not in res.output and not out.exists()


@pytest.mark.parametrize("seed", ["0", str(2**32 - 1)])
def test_generate_takes_the_ends_of_the_seed_range(tmp_path, seed):
    res = runner.invoke(app, [*GEN, "--length", "20", "--seed", seed,
                              "-o", str(tmp_path / "p.csv")])
    assert res.exit_code == 0, res.output
    assert f"seed {seed}" in res.stderr


def test_generate_never_replaces_a_file_without_force(tmp_path):
    out = tmp_path / "p.csv"
    out.write_text("mine\n")
    res = runner.invoke(app, [*GEN, "--length", "20", "-o", str(out)])
    _one_line(res, f"--output {out}: the file exists", "--force")
    assert out.read_text() == "mine\n"
    forced = runner.invoke(app, [*GEN, "--length", "20", "-o", str(out), "--force"])
    assert forced.exit_code == 0, forced.output
    assert out.read_text().startswith("distance [m],elevation [mm]\n")


def test_generate_output_is_a_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _one_line(runner.invoke(app, [*GEN, "-o", "-"]), "--output -", "give a file name")
    assert not (tmp_path / "-").exists()
    _one_line(runner.invoke(app, [*GEN, "-o", "no/p.csv"]), "--output no/p.csv",
              "does not exist")


@pytest.fixture
def case_naming(tmp_path, examples_dir):
    """The measured-profile example with its profile replaced by another name."""
    folder = tmp_path / "mp"
    shutil.copytree(examples_dir / "measured-profile", folder)
    text = (folder / "measured-profile.toml").read_text(encoding="utf-8")

    def make(name: str):
        case = folder / "c.toml"
        case.write_text(text.replace('profiles = ["deck.csv"]', f"profiles = [{name!r}]"),
                        encoding="utf-8")
        return case
    return make


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_a_case_names_is_called_a_fifo(case_naming, tmp_path):
    os.mkfifo(tmp_path / "mp" / "pipe.csv")
    res = runner.invoke(app, ["info", str(case_naming("pipe.csv"))])
    line = _one_line(res, "surface.profiles[0]: 'pipe.csv': is a FIFO (named pipe), not a "
                          "regular file")
    assert "no such file" not in line


def test_a_folder_a_case_names_is_called_a_folder(case_naming, tmp_path):
    (tmp_path / "mp" / "prof").mkdir()
    _one_line(runner.invoke(app, ["info", str(case_naming("prof"))]),
              "surface.profiles[0]: 'prof': is a folder, not a regular file")


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_a_case_names_is_called_a_device(case_naming):
    _one_line(runner.invoke(app, ["info", str(case_naming("/dev/zero"))]),
              "surface.profiles[0]: '/dev/zero': is a character device, not a regular file")


def test_a_missing_profile_is_still_no_such_file(case_naming):
    _one_line(runner.invoke(app, ["info", str(case_naming("gone.csv"))]),
              "surface.profiles[0]: 'gone.csv': no such file")
