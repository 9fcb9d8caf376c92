"""``vbicheck review``: an empty folder is one invalid entry, nothing in a folder is
skipped without a word (tests of the cmds fixes)."""

from __future__ import annotations

import csv
import json
import os
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.batch import collect_submissions
from vbicheck.cli import app
from vbicheck.errors import InputError

CASES = Path(__file__).resolve().parent / "cases"
GOOD = CASES / "good" / "bridge-a-very-good-surface.toml"
FAILING = CASES / "failing" / "bridge-d-iso-b.toml"
runner = CliRunner()


def _review(tmp_path, *args):
    out = tmp_path / "out"
    out.mkdir(exist_ok=True)
    res = runner.invoke(app, ["review", *map(str, args), "--json", str(out / "r.json"),
                              "--junit", str(out / "r.xml"), "--summary", str(out / "r.csv"),
                              "-q"])
    data = json.loads((out / "r.json").read_text(encoding="utf-8"))
    cases = ET.parse(out / "r.xml").getroot().iter("testcase")
    with open(out / "r.csv", encoding="utf-8", newline="") as f:
        rows = list(csv.DictReader(f))
    return res, data, list(cases), rows


def test_an_empty_folder_is_one_invalid_entry_and_the_rest_complete(tmp_path):
    (tmp_path / "emptydir").mkdir()
    res, data, cases, rows = _review(tmp_path, GOOD, tmp_path / "emptydir")
    assert res.exit_code == 1, res.output  # an invalid entry: as for a missing file
    verdicts = {s["submission"].rsplit("/", 1)[-1]: s["verdict"] for s in data["submissions"]}
    assert verdicts == {GOOD.name: "pass", "emptydir": "invalid"}
    assert data["invalid"] == 1 and data["passed"] == 1 and data["total"] == 2
    empty = next(s for s in data["submissions"] if s["verdict"] == "invalid")
    assert "no *.toml case files" in empty["message"]
    assert [c.find("error") is not None for c in cases] == [False, True]
    assert [r["verdict"] for r in rows] == ["pass", "invalid"]
    # how many checks: the JSON and the CSV alike, none for what was not reviewed (the JSON
    # said 0 where the CSV's cell was empty: a tester's finding)
    assert [s["checks"] for s in data["submissions"]] == [int(rows[0]["checks"]), None]
    assert rows[1]["checks"] == ""
    assert "emptydir" in res.stdout and "INVALID" in res.stdout
    assert "1 passed, 0 failed, 0 incomplete, 1 invalid" in res.stdout


def test_only_empty_folders_is_still_nothing_to_review(tmp_path):
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
    res = runner.invoke(app, ["review", str(tmp_path / "a"), str(tmp_path / "b")])
    assert res.exit_code == 2 and res.stderr.startswith("error: ")
    assert "no *.toml case files" in res.stderr and res.stdout == ""
    with pytest.raises(InputError, match="nothing to review"):
        collect_submissions([tmp_path / "a"])


@pytest.fixture()
def folder_with_links(tmp_path):
    """A submitted folder: one passing case, a symlink to a folder outside it holding a
    failing case, a symlink back into itself, and (in a test) a hidden case file."""
    outside = tmp_path / "outside-folder"
    outside.mkdir()
    shutil.copy(FAILING, outside / "fails.toml")
    root = tmp_path / "subs"
    (root / "deep").mkdir(parents=True)
    shutil.copy(GOOD, root / "deep" / "ok.toml")
    os.symlink(outside, root / "outside")
    os.symlink(root, root / "deep" / "loop")  # leads back in: its files are found anyway
    return root


def test_a_folder_symlink_leading_out_is_an_invalid_entry_not_skipped(tmp_path,
                                                                      folder_with_links):
    res, data, cases, rows = _review(tmp_path, folder_with_links)
    assert res.exit_code == 1, res.output  # was 0: "1 submission(s): 1 passed"
    by_name = {s["submission"].split("subs/")[-1]: s for s in data["submissions"]}
    assert set(by_name) == {"deep/ok.toml", "outside"}  # the loop back in is no entry
    assert by_name["deep/ok.toml"]["verdict"] == "pass"
    link = by_name["outside"]
    assert link["verdict"] == "invalid"
    assert "symlink to a folder outside the submitted folder" in link["message"]
    assert "--follow-symlinks" in link["message"]
    assert sum(c.find("error") is not None for c in cases) == 1
    assert sorted(r["verdict"] for r in rows) == ["invalid", "pass"]


def test_following_symlinks_reviews_the_folder_behind_the_link(tmp_path, folder_with_links):
    res = runner.invoke(app, ["review", str(folder_with_links), "--follow-symlinks", "-q"])
    assert res.exit_code == 1, res.output
    assert "outside/fails.toml  FAIL" in res.stdout and "INVALID" not in res.stdout
    assert "2 submission(s): 1 passed, 1 failed" in res.stdout


def test_a_hidden_case_file_is_reviewed_like_the_others(tmp_path, folder_with_links):
    shutil.copy(FAILING, folder_with_links / ".hidden.toml")
    subs = collect_submissions([folder_with_links], follow_symlinks=True)
    assert [s.name.split("subs/")[-1] for s in subs] == [".hidden.toml", "deep/ok.toml",
                                                         "outside/fails.toml"]
    res = runner.invoke(app, ["review", str(folder_with_links / "deep"),
                              str(folder_with_links / ".hidden.toml"), "-q"])
    assert res.exit_code == 1 and ".hidden.toml  FAIL" in res.stdout
    (folder_with_links / "outside").unlink()
    res = runner.invoke(app, ["review", str(folder_with_links), "-q"])
    assert res.exit_code == 1, res.output  # a failing hidden case never leaves exit 0
    assert "subs/.hidden.toml  FAIL" in res.stdout


def test_a_hidden_folder_with_case_files_is_named_not_passed_over(tmp_path):
    # hidden folders are not searched (documented: .git, .venv), but one holding case
    # files was passed over without a word (found by a user test)
    good = Path(__file__).resolve().parent / "cases" / "good" / "bridge-b-quarter-car.toml"
    (tmp_path / "subs" / ".drafts").mkdir(parents=True)
    (tmp_path / "subs" / ".git").mkdir()
    shutil.copy(good, tmp_path / "subs" / "a.toml")
    shutil.copy(good, tmp_path / "subs" / ".drafts" / "b.toml")
    (tmp_path / "subs" / ".git" / "config").write_text("x", encoding="utf-8")
    res = CliRunner().invoke(app, ["review", str(tmp_path / "subs")])
    assert res.exit_code == 0, res.output
    assert "1 submission(s): 1 passed" in res.stdout
    warned = [ln for ln in res.stderr.splitlines() if "hidden folders" in ln]
    assert len(warned) == 1 and ".drafts (1)" in warned[0] and ".git" not in warned[0]
    # named, the hidden folder is reviewed
    res = CliRunner().invoke(app, ["review", str(tmp_path / "subs" / ".drafts")])
    assert "1 submission(s): 1 passed" in res.stdout


def test_hidden_case_files_deeper_down_are_counted_and_an_inside_link_is_no_entry(tmp_path):
    # a review of this commit's first version: .old/deep/b.toml counted 0 (only a hidden
    # folder's top was listed), and a symlink named link.toml to a folder inside the
    # submitted folder was an invalid entry "leading outside"
    good = Path(__file__).resolve().parent / "cases" / "good" / "bridge-b-quarter-car.toml"
    (tmp_path / "s" / ".old" / "deep").mkdir(parents=True)
    (tmp_path / "s" / "real").mkdir()
    shutil.copy(good, tmp_path / "s" / "real" / "a.toml")
    shutil.copy(good, tmp_path / "s" / ".old" / "deep" / "b.toml")
    os.symlink(tmp_path / "s" / "real", tmp_path / "s" / "link.toml")
    hidden: list = []
    subs = collect_submissions([tmp_path / "s"], hidden=hidden)
    assert [(s.name.rsplit("/", 2)[-2:], s.problem) for s in subs] == [(["real", "a.toml"], "")]
    assert [(name.rsplit("/", 1)[-1], n) for name, n in hidden] == [(".old", 1)]


def test_a_file_symlink_inside_the_folder_is_an_entry_of_its_own_name(tmp_path):
    """alice/bridge.toml -> ../bob/bridge.toml: both names are reviewed (dropping one by
    the resolved path dropped bob's file from every output, an exploratory tester's case);
    the same file given twice (its folder and itself) is still one submission."""
    good = Path(__file__).resolve().parent / "cases" / "good" / "bridge-b-quarter-car.toml"
    (tmp_path / "s" / "alice").mkdir(parents=True)
    (tmp_path / "s" / "bob").mkdir()
    shutil.copy(good, tmp_path / "s" / "bob" / "bridge.toml")
    os.symlink("../bob/bridge.toml", tmp_path / "s" / "alice" / "bridge.toml")
    subs = collect_submissions([tmp_path / "s", tmp_path / "s" / "bob" / "bridge.toml"])
    assert [s.name.rsplit("/s/", 1)[-1] for s in subs] == ["alice/bridge.toml",
                                                            "bob/bridge.toml"]
    assert [s.problem for s in subs] == ["", ""]
    assert len({s.report_stem for s in subs}) == 2


def test_every_file_written_is_named_and_an_incomplete_junit_body_says_what_is_missing(
        tmp_path):
    import xml.etree.ElementTree as ET

    case = tmp_path / "noerr.toml"
    case.write_text(Path(GOOD).read_text(encoding="utf-8").replace(
        "[analysis]\n", "[analysis]\nerror_estimate = false\n"), encoding="utf-8")
    res = runner.invoke(app, ["review", str(case), "--json", str(tmp_path / "r.json"),
                              "--junit", str(tmp_path / "r.xml")])
    assert res.exit_code == 1, res.output
    for name in ("r.json", "r.xml"):  # the JSON was written without a word
        assert f"wrote {tmp_path / name}" in res.stderr
    (failure,) = ET.parse(tmp_path / "r.xml").getroot().iter("failure")
    assert failure.get("type") == "incomplete"
    # the checks were covered, only their error estimate is missing: not "no valid comparison"
    assert failure.text.startswith("not passed: not every requested comparison with a code "
                                   "allowance was made and decided:\n  ")
    assert "without a numerical-error estimate" in failure.text


def test_a_stopped_review_leaves_no_half_written_report(tmp_path, monkeypatch):
    """SIGTERM to the process group killed workers inside a report: their temporary
    ``.<name>.<random>.part`` files stayed in --reports (an exploratory tester's case). The
    review removes them when it is stopped; other files in the folder stay."""
    import vbicheck.batch.reviewing as rv

    (tmp_path / "s").mkdir()
    shutil.copy(GOOD, tmp_path / "s" / "a.toml")
    out = tmp_path / "reports"
    out.mkdir()
    keep = [out / "a.html", out / "other.pdf", out / ".other.pdf.x1.part"]

    def stopped(*args, **kwargs):
        for p in (out / ".a.html.k3j2.part", out / ".a.pdf.9x8y.part", *keep):
            p.write_text("")
        raise KeyboardInterrupt

    monkeypatch.setattr(rv, "run_many", stopped)
    with pytest.raises(KeyboardInterrupt):
        rv.review([tmp_path / "s"], reports_dir=out)
    assert sorted(p.name for p in out.iterdir()) == sorted(p.name for p in keep)


def test_a_warning_many_submissions_share_is_said_once_with_their_count():
    # a tester's finding: 40 alike submissions printed sia160's "superseded" and "verify"
    # warnings 40 times each on stderr (about 90 lines)
    from types import SimpleNamespace

    from vbicheck.cli.batch import submission_warnings

    outs = [SimpleNamespace(name=f"c{k}.toml", warnings=("sia160 is superseded",))
            for k in range(5)]
    outs.append(SimpleNamespace(name="d.toml", warnings=("lift-off at 35 m/s",
                                                         "sia160 is superseded")))
    assert submission_warnings(outs) == [
        "warning: 6 submissions (c0.toml, c1.toml, c2.toml and 3 more): sia160 is superseded",
        "warning: d.toml: lift-off at 35 m/s"]
