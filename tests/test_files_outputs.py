"""No output of a command is one of its inputs (the case file, the profiles and PSD table
the case names, the profile classify reads, the submissions of a review) or another of its
outputs; ``-`` is standard output only where that makes sense. Each refusal is one line,
exit status 2, before anything is computed, and the input is left as it was."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()


@pytest.fixture
def deck(tmp_path, examples_dir):
    """A copy of examples/measured-profile (case file + deck.csv) and a case naming a PSD
    table (psd.csv, a valid table: the refusal, not a bad table, must stop the run)."""
    folder = tmp_path / "mp"
    shutil.copytree(examples_dir / "measured-profile", folder)
    case = (folder / "measured-profile.toml").read_text(encoding="utf-8")
    (folder / "m2.toml").write_text(
        case.replace('profiles = ["deck.csv"]', 'psd = "psd.csv"'), encoding="utf-8")
    n = np.geomspace(0.01, 3.0, 40)  # cycles/m; ISO class A mean, w = 2
    rows = "\n".join(f"{a:.6g},{16e-6 * (a / 0.1) ** -2:.6g}" for a in n)
    (folder / "psd.csv").write_text("frequency [cycles/m],psd [m^3]\n" + rows + "\n",
                                    encoding="utf-8")
    return folder


def _refused(res, option: str, what: str) -> None:
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith(f"error: {option}"), lines[0]
    assert "same file as" in lines[0] and what in lines[0], lines[0]
    assert "Traceback" not in res.output


@pytest.mark.parametrize("args, option", [
    (["run", "measured-profile.toml", "--csv", "deck.csv"], "--csv"),
    (["run", "measured-profile.toml", "--json", "./deck.csv"], "--json"),
    (["run", "measured-profile.toml", "--report", "deck.csv"], "--report"),
    (["run", "measured-profile.toml", "--html", "deck.csv"], "--html"),
    (["info", "measured-profile.toml", "--json", "deck.csv"], "--json"),
    (["verify", "measured-profile.toml", "--json", "deck.csv"], "--json"),
    (["sweep", "measured-profile.toml", "--speeds", "20", "--csv", "deck.csv"], "--csv"),
    (["sweep", "measured-profile.toml", "--speeds", "20", "--json", "deck.csv"], "--json"),
])
def test_a_profile_the_case_names_is_never_an_output(deck, monkeypatch, args, option):
    monkeypatch.chdir(deck)
    before = (deck / "deck.csv").read_bytes()
    res = runner.invoke(app, args)
    _refused(res, option, "surface.profiles deck.csv (an input")
    assert (deck / "deck.csv").read_bytes() == before


def test_the_psd_table_the_case_names_is_never_an_output(deck, monkeypatch):
    monkeypatch.chdir(deck)
    before = (deck / "psd.csv").read_bytes()
    res = runner.invoke(app, ["run", "m2.toml", "--json", "psd.csv"])
    _refused(res, "--json", "surface.psd psd.csv")
    assert (deck / "psd.csv").read_bytes() == before


def test_a_symlink_to_a_profile_is_the_profile(deck, monkeypatch):
    monkeypatch.chdir(deck)
    (deck / "link.csv").symlink_to("deck.csv")
    before = (deck / "deck.csv").read_bytes()
    res = runner.invoke(app, ["run", "measured-profile.toml", "--json", "link.csv"])
    _refused(res, "--json link.csv", "surface.profiles deck.csv")
    assert (deck / "deck.csv").read_bytes() == before and (deck / "link.csv").is_symlink()


def test_a_profile_named_from_another_folder_is_caught(deck, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    before = (deck / "deck.csv").read_bytes()
    res = runner.invoke(app, ["info", "mp/measured-profile.toml", "--json", "mp/deck.csv"])
    _refused(res, "--json mp/deck.csv", "mp/deck.csv (an input")
    assert (deck / "deck.csv").read_bytes() == before


def test_review_never_writes_over_a_profile_a_submission_names(deck, monkeypatch):
    monkeypatch.chdir(deck.parent)
    (deck / "m2.toml").unlink()
    before = (deck / "deck.csv").read_bytes()
    res = runner.invoke(app, ["review", "mp", "--summary", "mp/deck.csv"])
    _refused(res, "--summary mp/deck.csv", "surface.profiles mp/deck.csv")
    assert (deck / "deck.csv").read_bytes() == before


@pytest.mark.parametrize("entry", ["link-out", "dangling", "fifo", "link-to-device"])
def test_review_never_writes_through_an_entry_it_refuses_to_read(deck, tmp_path, monkeypatch,
                                                                 entry):
    """A symlink leading out of the folder, a dangling one and a FIFO are invalid entries
    (never read): an output named as one of them would replace a file outside the folder
    through the link, or hang on the FIFO (an exploratory tester's case)."""
    import os

    monkeypatch.chdir(deck.parent)
    (deck / "m2.toml").unlink()
    outside = tmp_path / "outside.toml"
    outside.write_text("title = 'someone else's case'\n", encoding="utf-8")
    name = deck / "b.toml"
    if entry == "link-out":
        name.symlink_to(outside)
    elif entry == "dangling":
        name.symlink_to(tmp_path / "nowhere.toml")
    elif entry == "link-to-device":  # a device is written as it is, but not through this
        name.symlink_to("/dev/null")
    else:
        os.mkfifo(name)
    res = runner.invoke(app, ["review", "mp", "--summary", "mp/b.toml"])
    _refused(res, "--summary mp/b.toml", "a submission mp/b.toml")
    assert outside.read_text(encoding="utf-8") == "title = 'someone else's case'\n"
    assert not (tmp_path / "nowhere.toml").exists()


def test_an_output_file_that_is_the_reports_folder_is_refused_before_anything(deck,
                                                                               monkeypatch):
    """--json r/x with --reports r/x: refused (one line, exit 2) before the folder is made
    or anything computed; it failed only when the JSON was written, after the review."""
    monkeypatch.chdir(deck.parent)
    (deck / "m2.toml").unlink()
    res = runner.invoke(app, ["review", "mp", "--reports", "out", "--json", "out"])
    assert res.exit_code == 2, res.output
    assert res.stderr.strip() == ("error: --json out: is the folder --reports writes into; "
                                  "give a file name")
    assert not (deck.parent / "out").exists()


def test_classify_never_writes_over_its_profile(deck, monkeypatch):
    monkeypatch.chdir(deck)
    before = (deck / "deck.csv").read_bytes()
    res = runner.invoke(app, ["surface", "classify", "deck.csv", "--json", "deck.csv"])
    _refused(res, "--json deck.csv", "the profile deck.csv")
    assert (deck / "deck.csv").read_bytes() == before


def test_classify_refuses_one_file_for_two_outputs(deck, monkeypatch):
    monkeypatch.chdir(deck)
    res = runner.invoke(app, ["surface", "classify", "deck.csv", "--json", "o.svg",
                              "--plot", "./o.svg"])
    _refused(res, "--plot o.svg", "--json o.svg (another output")
    assert not (deck / "o.svg").exists()


@pytest.mark.parametrize("args, option, what", [
    (["run", "measured-profile.toml", "--report", "-"], "--report", "a PDF report"),
    (["run", "measured-profile.toml", "--html", "-"], "--html", "an HTML report"),
    (["surface", "classify", "deck.csv", "--plot", "-"], "--plot", "a figure"),
    # with another output on "-" too, the reason is still this one (it was "only one")
    (["run", "measured-profile.toml", "--json", "-", "--report", "-"], "--report",
     "a PDF report"),
])
def test_a_report_or_figure_is_not_written_to_a_file_named_dash(deck, monkeypatch, args,
                                                                  option, what):
    monkeypatch.chdir(deck)
    res = runner.invoke(app, args)
    assert res.exit_code == 2, res.output
    assert res.stderr.strip() == (f"error: {option} -: {what} is not written to standard "
                                  "output; give a file name")
    assert not (deck / "-").exists()


def test_review_junit_to_standard_output(deck, monkeypatch):
    monkeypatch.chdir(deck.parent)
    (deck / "m2.toml").unlink()
    res = runner.invoke(app, ["review", "mp", "--junit", "-", "-q"])
    assert res.exit_code in (0, 1), res.output
    assert res.stdout.startswith("<?xml") and "<testsuites" in res.stdout
    assert res.stdout.rstrip().endswith("</testsuites>")  # no table mixed into the XML
    assert not (deck.parent / "-").exists()
    two = runner.invoke(app, ["review", "mp", "--junit", "-", "--json", "-"])
    assert two.exit_code == 2
    assert "only one output can go to standard output" in two.stderr
