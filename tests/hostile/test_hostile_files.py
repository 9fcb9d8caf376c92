"""Issue 14, items 10-12: FIFOs, devices, symlinks out of the folder, odd names, nesting."""

from __future__ import annotations

import json
import os
import shutil
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from hostile_helpers import GOOD, one_error_line, vbicheck

SECRET = "TOP-SECRET-TOKEN-7f3a"


@pytest.fixture()
def folder(tmp_path) -> Path:
    """A submissions folder holding one good case and every kind of trap."""
    d = tmp_path / "subs"
    d.mkdir()
    shutil.copy(GOOD, d / "good.toml")
    os.mkfifo(d / "fifo.toml")
    (d / "dangling.toml").symlink_to(tmp_path / "nowhere.toml")
    (d / "zero.toml").symlink_to("/dev/zero")
    secret = tmp_path / "secrets.toml"  # outside the submitted folder
    secret.write_text(f'password = "{SECRET}"\n')
    (d / "leak.toml").symlink_to(secret)
    return d


def _review(folder: Path, tmp_path: Path, *extra: str):
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    res = vbicheck("review", folder, "--junit", out / "r.xml", "--summary", out / "s.csv",
                   "--json", out / "r.json", *extra, timeout=120)
    return res, out


def test_traps_in_a_folder_are_reported_never_dropped_never_read(folder, tmp_path):
    res, out = _review(folder, tmp_path)
    assert res.returncode == 1, res.stderr  # a trap is an invalid submission, not a pass
    data = json.loads((out / "r.json").read_text())
    by = {Path(s["submission"]).name: s for s in data["submissions"]}
    assert set(by) == {"good.toml", "fifo.toml", "dangling.toml", "zero.toml", "leak.toml"}
    assert by["good.toml"]["verdict"] == "pass"
    assert "FIFO" in by["fifo.toml"]["message"]
    assert "dangling symlink" in by["dangling.toml"]["message"]
    assert "device" in by["zero.toml"]["message"]
    assert "outside the submitted folder" in by["leak.toml"]["message"]
    assert "--follow-symlinks" in by["leak.toml"]["message"]
    for name in ("fifo.toml", "dangling.toml", "zero.toml", "leak.toml"):
        assert by[name]["verdict"] == "invalid"
    everything = res.stdout + res.stderr + "".join(p.read_text() for p in out.iterdir())
    assert SECRET not in everything  # the secret's content is never read, never echoed
    ET.parse(out / "r.xml")


def test_follow_symlinks_reads_a_link_out_of_the_folder_when_asked(tmp_path):
    d = tmp_path / "subs"
    d.mkdir()
    shutil.copy(GOOD, tmp_path / "shared.toml")
    (d / "linked.toml").symlink_to(tmp_path / "shared.toml")
    res, out = _review(d, tmp_path)
    assert json.loads((out / "r.json").read_text())["invalid"] == 1
    res, out = _review(d, tmp_path, "--follow-symlinks")
    assert res.returncode == 0, res.stdout + res.stderr


@pytest.mark.parametrize("command", ["run", "info", "verify"])
def test_a_fifo_or_device_as_the_case_file_is_refused_at_once(tmp_path, command):
    fifo = tmp_path / "case.toml"
    os.mkfifo(fifo)
    assert "FIFO" in one_error_line(vbicheck(command, fifo, timeout=60))
    zero = tmp_path / "zero.toml"
    zero.symlink_to("/dev/zero")
    assert "device" in one_error_line(vbicheck(command, zero, timeout=60))


def test_a_fifo_in_a_codes_dir_is_refused_at_once(tmp_path):
    codes = tmp_path / "codes"
    codes.mkdir()
    os.mkfifo(codes / "mine.toml")
    line = one_error_line(vbicheck("run", GOOD, "--codes-dir", codes, timeout=60))
    assert "mine.toml" in line and "not a regular file" in line


@pytest.mark.skipif(sys.platform != "linux", reason="needs a file system that takes any bytes")
def test_non_utf8_file_names_do_not_crash_review_or_html(tmp_path):
    d = tmp_path / "subs"
    d.mkdir()
    raw = os.fsencode(d) + b"/caf\xe9-\xff.toml"
    with open(raw, "wb") as fh:
        fh.write(GOOD.read_bytes())
    res, out = _review(d, tmp_path)
    assert res.returncode == 0, res.stderr
    root = ET.parse(out / "r.xml").getroot()
    assert [tc.get("name").rsplit("/", 1)[-1] for tc in root.iter("testcase")] == \
        ["caf\\xe9-\\xff.toml"]
    assert json.loads((out / "r.json").read_text())["passed"] == 1
    assert "caf\\xe9-\\xff.toml" in (out / "s.csv").read_text()
    html = tmp_path / "r.html"
    res = vbicheck("run", os.fsdecode(raw), "--html", html)
    assert res.returncode == 0, res.stderr
    assert html.stat().st_size > 1000


def test_deeply_nested_toml_is_one_line_in_review(tmp_path):
    d = tmp_path / "subs"
    d.mkdir()
    (d / "deep.toml").write_text("a = " + "[" * 20000 + "]" * 20000 + "\n")
    res, out = _review(d, tmp_path)
    assert res.returncode == 1 and "Traceback" not in res.stdout + res.stderr
    sub = json.loads((out / "r.json").read_text())["submissions"][0]
    assert sub["verdict"] == "invalid" and "\n" not in sub["message"]
    assert len((out / "r.xml").read_text()) < 5000


@pytest.mark.parametrize("command", ["run", "info", "verify"])
def test_deeply_nested_toml_is_one_line_for_a_case_file(tmp_path, command):
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 20000 + "]" * 20000 + "\n")
    assert "nested" in one_error_line(vbicheck(command, deep))


def test_an_oversized_provision_file_is_refused(tmp_path):
    codes = tmp_path / "codes"
    codes.mkdir()
    (codes / "huge.toml").write_text("# " + "x" * 1_100_000 + "\n")
    line = one_error_line(vbicheck("run", GOOD, "--codes-dir", codes))
    assert "huge.toml" in line and "more than" in line
