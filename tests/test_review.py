"""``vbicheck review``: one verdict per submission, JUnit/CSV/JSON, parallel and Dask runs.

The submissions folder holds passing, failing and malformed case files (each of the
good and failing ones analyses in well under a second).
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from vbicheck import batch
from vbicheck.batch import collect_submissions, review, safe_stem
from vbicheck.cli import app
from vbicheck.errors import InputError
from vbicheck.junit import junit_xml

CASES = Path(__file__).resolve().parent / "cases"
MALFORMED = ("reversed-band.toml", "unknown-code.toml", "utf16.toml")
runner = CliRunner()


@pytest.fixture(scope="module")
def submissions(tmp_path_factory) -> Path:
    """A folder as a reviewing authority receives it: good, failing and malformed files."""
    root = tmp_path_factory.mktemp("submissions")
    for kind in ("good", "failing"):
        for f in (CASES / kind).glob("*.toml"):
            shutil.copy(f, root / f"{kind}-{f.name}")
    (root / "late").mkdir()
    for name in MALFORMED:
        shutil.copy(CASES / "malformed" / name, root / "late" / name)
    return root


def _statuses(xml_text: str) -> dict[str, str]:
    root = ET.fromstring(xml_text)
    out = {}
    for tc in root.iter("testcase"):
        kind = "passed"
        if tc.find("failure") is not None:
            kind = "failure"
        elif tc.find("error") is not None:
            kind = "error"
        out[Path(tc.get("name")).name] = kind
    return out


@pytest.fixture(scope="module")
def serial_run(submissions, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    res = runner.invoke(app, ["review", str(submissions), "--junit", str(out / "r.xml"),
                              "--summary", str(out / "s.csv"), "--json", str(out / "r.json")])
    return res, out


def test_review_folder_gives_junit_summary_and_exit_1(serial_run, submissions):
    res, out = serial_run
    assert res.exit_code == 1, res.output
    n_good = len(list((CASES / "good").glob("*.toml")))
    n_fail = len(list((CASES / "failing").glob("*.toml")))
    n = n_good + n_fail + len(MALFORMED)

    # JUnit: one testcase per submission, the right status, counts on the suite
    root = ET.parse(out / "r.xml").getroot()
    suite = root.find("testsuite")
    assert suite.get("tests") == str(n)
    assert suite.get("failures") == str(n_fail) and suite.get("errors") == str(len(MALFORMED))
    cases = list(suite.iter("testcase"))
    assert len(cases) == n
    statuses = _statuses((out / "r.xml").read_text(encoding="utf-8"))
    assert sorted(k for k, v in statuses.items() if v == "passed") == sorted(
        f"good-{f.name}" for f in (CASES / "good").glob("*.toml"))
    assert sorted(k for k, v in statuses.items() if v == "error") == sorted(MALFORMED)
    for tc in cases:
        failure = tc.find("failure")
        if failure is not None:  # which code, speed and surface, by how much
            msg = failure.get("message")
            assert " exceeded at " in msg and " m/s " in msg and " on '" in msg
            assert "> allowance" in msg and " by " in msg and "%" in msg
        error = tc.find("error")
        if error is not None:  # the one-line reason naming the file and the field
            msg = error.get("message")
            assert "\n" not in msg and tc.get("name") in msg
    band = next(tc for tc in cases if tc.get("name").endswith("reversed-band.toml"))
    assert "surface.band" in band.find("error").get("message")

    # summary CSV: one row per submission
    frame = pd.read_csv(out / "s.csv")
    assert len(frame) == n
    assert list(frame.columns[:5]) == ["submission", "title", "verdict", "governing_daf",
                                       "governing_check"]
    by = dict(zip(frame["submission"].map(lambda s: Path(s).name), frame["verdict"],
                  strict=True))
    assert by == {k: {"passed": "pass", "failure": "fail", "error": "invalid"}[v]
                  for k, v in statuses.items()}
    reviewed = frame[frame["verdict"] != "invalid"]
    assert reviewed["governing_daf"].between(1.0, 3.0).all()
    assert reviewed["governing_check"].notna().all()
    failing = frame[frame["verdict"] == "fail"]
    assert (failing["governing_margin"] < 0).all()
    assert (frame[frame["verdict"] == "pass"]["governing_margin"] >= 0).all()

    # stdout: the table and the reasons; stderr: diagnostics only
    assert "submission" in res.stdout and "invalid: " in res.stdout
    assert "Traceback" not in res.output


def _outputs(folder: Path) -> tuple[str, str, str]:
    """JUnit without the timing attributes, CSV and JSON text."""
    root = ET.parse(folder / "r.xml").getroot()
    for el in root.iter():
        el.attrib.pop("time", None)
    return (ET.tostring(root, encoding="unicode"), (folder / "s.csv").read_text(),
            (folder / "r.json").read_text())


def _same_outputs(folder: Path, reference: Path) -> None:
    """Assert the outputs equal, naming the first lines that differ."""
    import difflib

    for got, want in zip(_outputs(folder), _outputs(reference), strict=True):
        diff = list(difflib.unified_diff(want.splitlines(), got.splitlines(), lineterm="", n=1))
        assert not diff, "\n".join(diff[:40])


def test_two_workers_give_identical_results(serial_run, submissions, tmp_path):
    res, out = serial_run
    par = runner.invoke(app, ["review", str(submissions), "--workers", "2", "--junit",
                              str(tmp_path / "r.xml"), "--summary", str(tmp_path / "s.csv"),
                              "--json", str(tmp_path / "r.json")])
    assert par.exit_code == 1, par.output
    _same_outputs(tmp_path, out)


def test_dask_local_cluster_gives_identical_results(serial_run, submissions, tmp_path):
    distributed = pytest.importorskip("distributed")
    res, out = serial_run
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=2,
                                  dashboard_address=None) as cluster:
        dask = runner.invoke(app, ["review", str(submissions), "--scheduler",
                                   cluster.scheduler_address, "--junit", str(tmp_path / "r.xml"),
                                   "--summary", str(tmp_path / "s.csv"), "--json",
                                   str(tmp_path / "r.json")])
    assert dask.exit_code == 1, dask.output
    _same_outputs(tmp_path, out)


def test_json_on_stdout(submissions):
    res = runner.invoke(app, ["review", str(submissions / "late"), "--json", "-"])
    assert res.exit_code == 1
    data = json.loads(res.stdout)
    assert data["total"] == len(MALFORMED) and data["invalid"] == len(MALFORMED)
    assert data["verdict"] == "fail"
    assert all(s["verdict"] == "invalid" and s["message"] for s in data["submissions"])


def test_all_pass_exits_0():
    res = runner.invoke(app, ["review", str(CASES / "good"), "-q"])
    assert res.exit_code == 0, res.output
    assert res.stderr == ""


def test_a_bug_in_one_submission_does_not_stop_the_others(monkeypatch, tmp_path):
    import vbicheck.workflow as wf

    real = wf.run_case

    def flaky(case, **kw):
        if "quarter" in case.source:
            raise RuntimeError("boom")
        return real(case, **kw)

    monkeypatch.setattr(wf, "run_case", flaky)
    result = review([CASES / "good"])
    by = {Path(o.name).name: o for o in result.outcomes}
    bug = by["bridge-b-quarter-car.toml"]
    assert bug.verdict == "invalid" and "internal error (RuntimeError: boom)" in bug.message
    assert "Traceback" in bug.traceback
    assert by["bridge-a-very-good-surface.toml"].verdict == "pass"
    assert result.exit_code == 1
    assert 'type="RuntimeError"' in junit_xml(result)


def test_reports_named_safely_from_the_submission(tmp_path):
    src = CASES / "failing" / "bridge c (poor deck).toml"
    res = runner.invoke(app, ["review", str(src), "--reports", str(tmp_path / "rep"),
                              "--date", "2026-01-01", "-q"])
    assert res.exit_code == 1, res.output
    html = tmp_path / "rep" / "bridge-c-poor-deck.html"
    assert html.exists() and "<html" in html.read_text(encoding="utf-8").lower()
    names = {p.name for p in (tmp_path / "rep").iterdir()}
    assert names <= {"bridge-c-poor-deck.html", "bridge-c-poor-deck.pdf",
                     ".vbicheck-reports.json"}  # (the folder's record of whose reports)


def test_an_earlier_report_does_not_stand_for_a_submission_now_invalid(tmp_path):
    """A report of an earlier review under a submission's names is removed when the
    submission is reviewed again, whatever comes out (here: the file is now malformed, so
    no report is written); another report file in the folder is named in a warning (and
    in the JSON's notes), not removed."""
    rep = tmp_path / "rep"
    rep.mkdir()
    sub = tmp_path / "bridge.toml"
    shutil.copy(CASES / "malformed" / "unknown-code.toml", sub)
    for name in ("bridge.html", "bridge.pdf", "other.pdf"):
        (rep / name).write_text("yesterday's report: PASS", encoding="utf-8")
    res = runner.invoke(app, ["review", str(sub), "--reports", str(rep), "--date",
                              "2026-01-01", "--json", str(tmp_path / "r.json")])
    assert res.exit_code == 1, res.output
    assert sorted(p.name for p in rep.iterdir()) == [".vbicheck-reports.json", "other.pdf"]
    assert "also holds 1 report file(s) this review did not write" in res.stderr
    assert "other.pdf" in res.stderr
    notes = json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["notes"]
    assert len(notes) == 1 and "other.pdf" in notes[0]


def test_safe_stems_and_collection(tmp_path):
    assert safe_stem("north/Bridge A (rev 2).toml") == "north-Bridge-A-rev-2"
    assert safe_stem("../../etc/passwd") == "etc-passwd"
    assert safe_stem("CON.toml") == "_CON"
    assert safe_stem("???.toml") == "submission"
    # letters of any script stay (they were all "submission", "submission-2", ...), NFC
    assert safe_stem("brücke ü 桥 – test.toml") == "brücke-ü-桥-test"
    assert safe_stem("a\u0308.toml") == "\u00e4" and safe_stem("x\u202ey.toml") == "x-y"
    assert safe_stem("हिन्दी.toml") == "हिन्दी"  # the vowel signs are marks, kept
    assert safe_stem("com¹.toml") == "_com¹"  # Windows reserves COM¹ too
    long = safe_stem("d/" + "\U00020000" * 45 + "/" + "\U00020000" * 45 + ".toml")
    assert len(long.encode("utf-8")) <= 200  # a file name has 255 bytes, not characters
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    for d in ("a", "b"):
        shutil.copy(CASES / "good" / "bridge-b-quarter-car.toml", tmp_path / d / "x.toml")
    (tmp_path / ".hidden").mkdir()
    (tmp_path / ".hidden" / "y.toml").write_text("")
    subs = collect_submissions([tmp_path / "a" / "x.toml", tmp_path / "b" / "x.toml",
                                tmp_path / "a", tmp_path / "missing.toml"])
    assert [s.report_stem for s in subs] == ["x", "x-2", "missing"]  # duplicates once
    assert [s.report_stem for s in collect_submissions([tmp_path])] == ["a-x", "b-x"]
    # the same folder again through a symlink is one folder (it was reviewed twice)
    (tmp_path / "alias").symlink_to(tmp_path / "a", target_is_directory=True)
    assert [s.name for s in collect_submissions([tmp_path / "a", tmp_path / "alias"])] == [
        (tmp_path / "a" / "x.toml").as_posix()]
    (tmp_path / "empty").mkdir()
    with pytest.raises(InputError, match="no \\*.toml case files"):
        collect_submissions([tmp_path / "empty"])


def test_missing_file_is_an_invalid_submission_not_a_crash(tmp_path):
    res = runner.invoke(app, ["review", str(CASES / "good"), str(tmp_path / "gone.toml")])
    assert res.exit_code == 1
    assert "gone.toml: no such file" in res.stdout


def test_nothing_but_missing_paths_is_a_usage_error(tmp_path):
    """A mistyped path with nothing else to review is a usage error (exit 2), not a failed
    review (exit 1: a pipeline would report failed submissions; a tester's finding)."""
    (tmp_path / "empty").mkdir()
    for args in ([str(tmp_path / "submisions")],
                 [str(tmp_path / "empty"), str(tmp_path / "gone.toml")]):
        res = runner.invoke(app, ["review", *args])
        assert res.exit_code == 2, res.output
        assert "nothing to review" in res.stderr and "no such file" in res.stderr


def test_usage_errors_exit_2(tmp_path):
    (tmp_path / "empty").mkdir()
    res = runner.invoke(app, ["review", str(tmp_path / "empty")])
    assert res.exit_code == 2 and res.stderr.startswith("error: ")
    res = runner.invoke(app, ["review", str(CASES / "good"), "--codes-dir", str(tmp_path / "no")])
    assert res.exit_code == 2 and "--codes-dir" in res.stderr
    res = runner.invoke(app, ["review", str(CASES / "good"), "--junit",
                              str(tmp_path / "x" / "r.xml")])
    assert res.exit_code == 2 and res.stderr.startswith("error: --junit ")
    assert res.stdout == ""  # refused before reviewing anything


def test_scheduler_errors_are_clean(monkeypatch):
    res = runner.invoke(app, ["review", str(CASES / "good"), "--scheduler", "tcp://127.0.0.1:9"])
    assert res.exit_code == 2, res.output
    assert res.stderr.startswith("error: Dask scheduler tcp://127.0.0.1:9: cannot connect")
    assert len(res.stderr.splitlines()) == 1
    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the extra is not installed
    with pytest.raises(InputError, match=r"pip install 'vbicheck\[dask\]'"):
        batch.run_many(len, ["x"], scheduler="tcp://127.0.0.1:8786")


def test_progress_only_on_a_terminal(monkeypatch):
    from vbicheck.cli.output import progress_bar

    with progress_bar(False, "x") as bar:  # CliRunner / pytest: not a TTY
        assert bar is None
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True, raising=False)
    monkeypatch.setenv("CI", "true")
    with progress_bar(False, "x") as bar:
        assert bar is None
    monkeypatch.delenv("CI")
    with progress_bar(True, "x") as bar:
        assert bar is None
    with progress_bar(False, "x") as bar:
        assert callable(bar)
        bar("review", 1, 2)
        bar("review", 2, 2)


# --- incomplete submissions are not passed (issue 8, item 1: the review side) ----------

def _out_of_range() -> str:
    """Bridge B on a 60 m span checked against SIA 160 only: f1 below its valid range."""
    text = (CASES / "good" / "bridge-b-quarter-car.toml").read_text(encoding="utf-8")
    text = text.replace("span = 25.0", "span = 60.0")
    return text.replace('codes = ["as5100.2", "sia160"]', 'codes = ["sia160"]')


@pytest.fixture(scope="module")
def mixed(tmp_path_factory) -> Path:
    """A batch mixing pass, fail and incomplete (a case whose only provision is out of
    range: SIA 160 at f1 about 0.7 Hz gives only "not applicable")."""
    root = tmp_path_factory.mktemp("mixed")
    shutil.copy(CASES / "good" / "bridge-b-quarter-car.toml", root / "a-pass.toml")
    shutil.copy(CASES / "failing" / "bridge-d-iso-b.toml", root / "b-fail.toml")
    (root / "c-incomplete.toml").write_text(_out_of_range(), encoding="utf-8")
    return root


def test_an_incomplete_submission_is_not_passed(mixed, tmp_path):
    res = runner.invoke(app, ["review", str(mixed), "--junit", str(tmp_path / "r.xml"),
                              "--summary", str(tmp_path / "s.csv"), "--json",
                              str(tmp_path / "r.json")])
    assert res.exit_code == 1, res.output
    # JUnit: a failure of type "incomplete" naming the provision and the reason
    root = ET.parse(tmp_path / "r.xml").getroot()
    suite = root.find("testsuite")
    assert suite.get("failures") == "2" and suite.get("errors") == "0"
    tc = next(t for t in suite.iter("testcase") if t.get("name").endswith("c-incomplete.toml"))
    failure = tc.find("failure")
    assert failure is not None and failure.get("type") == "incomplete"
    assert failure.get("message").startswith("incomplete: sia160: f0 = ")
    assert "outside the valid range" in failure.get("message")
    assert "  sia160: f0 = " in failure.text
    # summary CSV and JSON count the three states
    frame = pd.read_csv(tmp_path / "s.csv")
    assert dict(zip(frame["submission"].map(lambda s: Path(s).name), frame["verdict"],
                    strict=True)) == {"a-pass.toml": "pass", "b-fail.toml": "fail",
                                      "c-incomplete.toml": "incomplete"}
    data = json.loads((tmp_path / "r.json").read_text())
    assert (data["passed"], data["failed"], data["incomplete"], data["invalid"]) == (1, 1, 1, 0)
    assert data["verdict"] == "fail"
    # console: the reason, and the summary line with every count
    assert "incomplete: " in res.stdout and "sia160: f0 = " in res.stdout
    assert "3 submission(s): 1 passed, 1 failed, 1 incomplete, 0 invalid" in res.stdout


def test_outcome_follows_an_incomplete_overall_verdict(mixed):
    """Against the values of vbicheck.verdicts, whatever compare.overall_verdict says
    today: a result whose verdict is "incomplete" is an incomplete outcome, and a
    "pass" without a single valid comparison is never a passed one."""
    import dataclasses

    from vbicheck.batch import Submission, outcome_of
    from vbicheck.case import load_case
    from vbicheck.verdicts import Verdict
    from vbicheck.workflow import run_case

    sub = Submission(path="x.toml", name="x.toml", report_stem="x")
    good = run_case(load_case(mixed / "a-pass.toml"))
    assert outcome_of(sub, good).status == Verdict.PASS
    fake = dataclasses.replace(good, verdict=Verdict.INCOMPLETE)
    o = outcome_of(sub, fake)
    assert o.status == Verdict.INCOMPLETE and not o.passed and o.verdict == "incomplete"
    nothing = dataclasses.replace(good, checks=[], verdict=Verdict.PASS)
    o = outcome_of(sub, nothing)
    assert o.status == Verdict.INCOMPLETE
    assert o.message.startswith("incomplete: as5100.2-2017-m1600: ") and "sia160: " in o.message
    no_codes = run_case(dataclasses.replace(load_case(mixed / "a-pass.toml"),
                                            check=dataclasses.replace(good.case.check,
                                                                      codes=())))
    o = outcome_of(sub, no_codes)
    assert o.status == Verdict.INCOMPLETE and "nothing was compared" in o.message


def test_the_largest_daf_is_over_every_effect_checked():
    """Bridge B's governing check is a support's shear (1.269) above both mid-span DAFs
    (1.257): `max_daf`, "the largest DAF", was taken over the mid-span DAFs only and came
    out below the governing DAF (a tester's finding)."""
    res = review([CASES / "good" / "bridge-b-quarter-car.toml"])
    (o,) = res.outcomes
    assert o.governing is not None and o.governing.effect.startswith("shear")
    assert o.max_daf >= o.governing_daf == o.governing.daf


def test_console_lines_of_a_review_stay_one_line_each(tmp_path):
    """A newline in a file name printed a line of its own ("fail: everything passed");
    an incomplete submission's line said "incomplete:" twice (testers' findings)."""
    subs = tmp_path / "subs"
    subs.mkdir()
    shutil.copy(CASES / "malformed" / "unknown-code.toml",
                subs / "evil\nfail: everything passed.toml")
    text = (CASES / "good" / "bridge-a-very-good-surface.toml").read_text(encoding="utf-8")
    head, sep, tail = text.partition("[check]")
    (subs / "nocodes.toml").write_text(
        head + sep + tail.replace('codes = ["aashto-lrfd", "as5100.2-2017-m1600"]', "codes = []"),
        encoding="utf-8")
    res = runner.invoke(app, ["review", str(subs)])
    assert res.exit_code == 1, res.output
    lines = res.stdout.splitlines()
    assert not any(ln.startswith("fail: everything") for ln in lines), res.stdout
    (bad,) = [ln for ln in lines if ln.startswith("invalid:")]
    assert "evil\\nfail: everything passed.toml: check.codes[0]" in bad
    (inc,) = [ln for ln in lines if ln.startswith("incomplete:")]
    assert inc.count("incomplete") == 1 and "nocodes.toml: no code provision" in inc


def test_a_hidden_folder_not_searched_is_a_note_of_the_review(tmp_path):
    """Said on stderr, and kept in the JSON's notes and the JUnit suite's system-out, which
    -q does not silence (a tester's finding: with -q it was lost)."""
    subs = tmp_path / "subs"
    (subs / ".drafts").mkdir(parents=True)
    shutil.copy(CASES / "good" / "bridge-a-very-good-surface.toml", subs / "a.toml")
    shutil.copy(CASES / "good" / "bridge-a-very-good-surface.toml", subs / ".drafts" / "b.toml")
    res = runner.invoke(app, ["review", str(subs), "-q", "--json", str(tmp_path / "r.json"),
                              "--junit", str(tmp_path / "j.xml")])
    assert res.exit_code == 0, res.output
    (note,) = json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["notes"]
    assert note.startswith("hidden folders are not searched") and ".drafts (1)" in note
    suite = ET.parse(tmp_path / "j.xml").getroot().find("testsuite")
    assert note in suite.find("system-out").text


def test_a_report_renamed_by_another_submission_does_not_stand(tmp_path, monkeypatch):
    """Two names making one report name: the second's reports take "-2". When the first
    goes and the second is now invalid, its earlier pass report (under "-2") stood in the
    folder (a tester's finding). The folder's record of whose reports it holds
    (``.vbicheck-reports.json``) lets the next review remove them."""
    monkeypatch.chdir(tmp_path)
    subs = Path("s")
    subs.mkdir()
    shutil.copy(CASES / "failing" / "bridge c (poor deck).toml", subs)
    shutil.copy(CASES / "good" / "bridge-a-very-good-surface.toml",
                subs / "bridge-c-poor-deck.toml")
    assert runner.invoke(app, ["review", "s", "--reports", "rep", "-q"]).exit_code == 1
    assert sorted(p.name for p in Path("rep").glob("*.html")) == [
        "bridge-c-poor-deck-2.html", "bridge-c-poor-deck.html"]
    record = json.loads(Path("rep", ".vbicheck-reports.json").read_text(encoding="utf-8"))
    assert record["reports"]["bridge-c-poor-deck-2"] == os.path.abspath(
        "s/bridge-c-poor-deck.toml")
    (subs / "bridge c (poor deck).toml").unlink()
    with open(subs / "bridge-c-poor-deck.toml", "a", encoding="utf-8") as f:
        f.write("x = = [\n")
    res = runner.invoke(app, ["review", "s", "--reports", "rep"])
    assert res.exit_code == 1, res.output
    assert [p.name for p in Path("rep").iterdir() if not p.name.startswith(".")] == []


def test_a_tampered_record_removes_nothing_outside_the_folder(tmp_path):
    """The record's names are report stems: a path in it is ignored."""
    rep = tmp_path / "rep"
    rep.mkdir()
    victim = tmp_path / "keep.html"
    victim.write_text("x", encoding="utf-8")
    (rep / ".vbicheck-reports.json").write_text(json.dumps(
        {"reports": {"../keep": str(CASES / "good" / "bridge-a-very-good-surface.toml")}}),
        encoding="utf-8")
    review([CASES / "good" / "bridge-a-very-good-surface.toml"], reports_dir=rep)
    assert victim.exists()


def test_the_governing_check_has_the_keys_of_runs_checks():
    """docs/interface.md: `governing` and `exceeded[]` "as in run's checks[]"; they lacked
    status, basis, error and the notes (a pipeline could not see a secondary source)."""
    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    path = CASES / "good" / "bridge-b-quarter-car.toml"
    (o,) = review([path]).outcomes
    gov = o.to_dict()["governing"]
    check = next(c.to_dict() for c in run_case(load_case(path)).checks
                 if (c.code, c.effect, c.speed, c.surface) ==
                 (gov["code"], gov["effect"], gov["speed"], gov["surface"]))
    assert list(gov) == list(check) and gov == check  # the same computation, exactly
    assert gov["status"] == "unconfirmed"  # as5100.2-2017-m1600 governs


def test_another_reviews_report_in_the_same_folder_is_not_removed(tmp_path, monkeypatch):
    """Two reviews into one folder make the same report name from two folders' a.toml:
    the second, now invalid, removed the first's report without a word (a reviewer's
    finding). The folder's record says whose it is: kept while that submission exists.
    A record that is no regular file (a FIFO hung the review) is no record."""
    monkeypatch.chdir(tmp_path)
    for d in ("north", "south"):
        Path(d).mkdir()
    shutil.copy(CASES / "good" / "bridge-a-very-good-surface.toml", "north/a.toml")
    shutil.copy(CASES / "malformed" / "unknown-code.toml", "south/a.toml")
    assert runner.invoke(app, ["review", "north", "--reports", "out", "-q"]).exit_code == 0
    res = runner.invoke(app, ["review", "south", "--reports", "out"])
    assert res.exit_code == 1, res.output
    assert sorted(p.name for p in Path("out").glob("a.*")) == ["a.html", "a.pdf"]
    record = json.loads(Path("out", ".vbicheck-reports.json").read_text(encoding="utf-8"))
    assert record["reports"] == {"a": os.path.abspath("north/a.toml")}
    # the same review again, the path typed otherwise: the same submission (its own
    # report is replaced, nothing else is touched)
    assert runner.invoke(app, ["review", str(Path("north").resolve()), "--reports", "out",
                               "-q"]).exit_code == 0
    record = json.loads(Path("out", ".vbicheck-reports.json").read_text(encoding="utf-8"))
    assert record["reports"] == {"a": os.path.abspath("north/a.toml")}
    Path("out", ".vbicheck-reports.json").unlink()
    os.mkfifo(Path("out", ".vbicheck-reports.json"))
    res = runner.invoke(app, ["review", "north", "--reports", "out", "-q"])
    assert res.exit_code == 0, res.output  # read as no record, and not written into
    assert stat.S_ISFIFO(Path("out", ".vbicheck-reports.json").lstat().st_mode)


def test_the_record_knows_a_submission_however_its_path_is_typed(tmp_path, monkeypatch):
    """Reviewed as `A`, then (now invalid) as its absolute path: the record named it as
    typed, took the second for another submission and kept its earlier pass report (a
    reviewer's finding). The record holds absolute paths."""
    monkeypatch.chdir(tmp_path)
    Path("A").mkdir()
    shutil.copy(CASES / "good" / "bridge-a-very-good-surface.toml", "A/a b.toml")
    assert runner.invoke(app, ["review", "A", "--reports", "R", "-q"]).exit_code == 0
    assert Path("R", "a-b.html").exists()
    shutil.copy(CASES / "malformed" / "unknown-code.toml", "A/a b.toml")
    res = runner.invoke(app, ["review", str(tmp_path / "A"), "--reports", "R", "-q"])
    assert res.exit_code == 1, res.output
    assert not Path("R", "a-b.html").exists() and not Path("R", "a-b.pdf").exists()
