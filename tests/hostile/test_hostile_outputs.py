"""Issue 14, items 7-9: never clobber an input, never truncate, one line on a write error."""

from __future__ import annotations

import json
import os
import resource
import shutil
from pathlib import Path

import pytest
from hostile_helpers import FAILING, GOOD, one_error_line, vbicheck

from vbicheck.errors import InputError
from vbicheck.safeio import check_distinct, staged, write_atomic


@pytest.fixture()
def case(tmp_path) -> Path:
    p = tmp_path / "in.toml"
    shutil.copy(GOOD, p)
    return p


@pytest.mark.parametrize("option", ["--json", "--csv", "--html", "--report"])
def test_run_refuses_to_write_over_its_case_file(case, option):
    before = case.read_bytes()
    line = one_error_line(vbicheck("run", case, option, case))
    assert "same file as the case file" in line and option in line
    assert case.read_bytes() == before


def test_run_refuses_an_output_through_a_symlink_or_hard_link_to_the_input(case, tmp_path):
    (tmp_path / "link.json").symlink_to(case)
    os.link(case, tmp_path / "hard.csv")
    before = case.read_bytes()
    assert "same file" in one_error_line(vbicheck("run", case, "--json", tmp_path / "link.json"))
    assert "same file" in one_error_line(vbicheck("run", case, "--csv", tmp_path / "hard.csv"))
    assert case.read_bytes() == before


def test_two_outputs_on_one_file_are_refused(case, tmp_path):
    out = tmp_path / "x.out"
    line = one_error_line(vbicheck("run", case, "--json", out, "--csv", out))
    assert "another output" in line and not out.exists()
    folder = tmp_path / "subs"
    folder.mkdir()
    shutil.copy(GOOD, folder / "a.toml")
    line = one_error_line(vbicheck("review", folder, "--junit", out, "--summary", out))
    assert "--summary" in line and "--junit" in line and not out.exists()


def test_review_and_sweep_refuse_to_write_over_a_submission(case, tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    sub = folder / "a.toml"
    shutil.copy(GOOD, sub)
    before = sub.read_bytes()
    for opt in ("--summary", "--junit", "--json"):
        assert "a submission" in one_error_line(vbicheck("review", folder, opt, sub))
    assert "case file" in one_error_line(vbicheck("sweep", sub, "--speeds", "20", "--csv", sub))
    assert sub.read_bytes() == before


def test_a_review_report_cannot_land_on_another_output(tmp_path):
    folder = tmp_path / "subs"
    folder.mkdir()
    shutil.copy(GOOD, folder / "a.toml")
    line = one_error_line(vbicheck("review", folder, "--reports", tmp_path,
                                   "--junit", tmp_path / "a.html"))
    assert "--reports" in line and "a.html" in line


def test_schema_and_init_never_replace_a_file_without_force(case):
    before = case.read_bytes()
    for cmd in ("schema", "init"):
        assert "--force" in one_error_line(vbicheck(cmd, "-o", case))
    assert case.read_bytes() == before
    res = vbicheck("schema", "-o", case, "--force")
    assert res.returncode == 0 and json.loads(case.read_text())["title"]


def _limit_file_size(limit: int):
    def apply():  # in the child, before exec: what `ulimit -f` does
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def test_a_full_disk_keeps_the_previous_output_and_leaves_no_partial_file(tmp_path):
    """``ulimit -f`` in the child: the write fails half-way (EFBIG); the previous good
    file stays as it was, no temporary file is left, one line and exit status 2."""
    good = tmp_path / "out.json"
    good.write_text('{"previous": "good"}\n')
    line = one_error_line(vbicheck("run", FAILING, "--json", good,
                                   preexec=_limit_file_size(2000)))
    assert "--json" in line and "cannot write" in line
    assert good.read_text() == '{"previous": "good"}\n'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_a_failed_writer_leaves_the_target_untouched(tmp_path):
    target = tmp_path / "report.pdf"
    target.write_bytes(b"%PDF previous good report")
    with pytest.raises(RuntimeError), staged(target, "--report") as tmp:
        tmp.write_bytes(b"%PDF half")
        raise RuntimeError("renderer died")
    assert target.read_bytes() == b"%PDF previous good report"
    assert [p.name for p in tmp_path.iterdir()] == ["report.pdf"]
    write_atomic(target, b"new", "--report")
    assert target.read_bytes() == b"new" and oct(target.stat().st_mode & 0o777) != "0o600"


def test_devices_are_written_as_they_are_not_replaced():
    """/dev/null is an output a user may give; it is written, never renamed over."""
    write_atomic("/dev/null", "x", "--json")
    assert Path("/dev/null").is_char_device()
    check_distinct({"--json": "/dev/null", "--csv": "/dev/null"})  # harmless twice


def _unwritable_folder(tmp_path: Path) -> Path:
    if os.geteuid() == 0:  # root writes anywhere a mode allows: use a read-only file system
        return Path("/proc")
    d = tmp_path / "ro"
    d.mkdir()
    d.chmod(0o555)
    return d


def test_write_errors_are_one_line_with_exit_2(tmp_path):
    line = one_error_line(vbicheck("run", GOOD, "--json", "/dev/full"))
    assert line.startswith("error: --json /dev/full: cannot write the file")
    ro = _unwritable_folder(tmp_path)
    assert "--csv" in one_error_line(vbicheck("run", GOOD, "--csv", ro / "x.csv"))
    folder = tmp_path / "subs"
    folder.mkdir()
    shutil.copy(GOOD, folder / "a.toml")
    assert "--json" in one_error_line(vbicheck("review", folder, "--json", "/dev/full"))
    res = vbicheck("review", folder, "--json", ro / "r.json")
    assert "--json" in one_error_line(res) and res.stdout == ""  # refused before reviewing
    res = vbicheck("review", folder, "--reports", ro / "reports")
    assert "--reports" in one_error_line(res) and res.stdout == ""  # before reviewing


def test_check_distinct_names_both_files(tmp_path):
    a = tmp_path / "a"
    a.write_text("x")
    with pytest.raises(InputError, match="--json .* same file as the case file .*an input"):
        check_distinct({"--json": a}, {"the case file": [a]})
