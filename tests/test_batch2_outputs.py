"""Output folders and messages of ``review`` and ``sweep``: ``-`` is never a folder (no
directory named ``-``), an existing file given as a folder is refused naming the option,
both before anything is computed; every file written is named; a grid span whose bridge
frequency is out of range names ``--spans``."""

from __future__ import annotations

import pytest
from casetext import sprung_mass_case
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()


@pytest.fixture()
def case_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    p = tmp_path / "case.toml"
    p.write_text(sprung_mass_case(codes="[]"))
    return p


def _refused(res, start: str) -> None:
    assert res.exit_code == 2, res.output
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {start}"), res.stderr
    assert "Traceback" not in res.output


@pytest.mark.parametrize("command, option", [("sweep", "--figures"), ("review", "--reports")])
def test_a_dash_folder_is_refused_before_computing(case_file, tmp_path, command, option,
                                                   monkeypatch):
    import vbicheck.workflow as wf

    def boom(*a, **k):  # nothing may be computed
        raise AssertionError("computed")

    monkeypatch.setattr(wf, "run_case", boom)
    res = runner.invoke(app, [command, str(case_file), option, "-"])
    _refused(res, f"{option} -: this option names a folder")
    assert not (tmp_path / "-").exists()


@pytest.mark.parametrize("command, option", [("sweep", "--figures"), ("review", "--reports")])
def test_an_existing_file_as_the_folder_is_refused_naming_the_option(case_file, tmp_path,
                                                                     command, option):
    (tmp_path / "sw.csv").write_text("x\n")
    res = runner.invoke(app, [command, str(case_file), option, "sw.csv", "-q"])
    _refused(res, f"{option} sw.csv: is a file, not a folder")
    assert (tmp_path / "sw.csv").read_text() == "x\n"


def test_sweep_names_every_file_it_writes(case_file, tmp_path):
    res = runner.invoke(app, ["sweep", str(case_file), "--csv", "a.csv", "--json", "b.json",
                              "--figures", "figs"])
    assert res.exit_code == 0, res.output
    wrote = [ln for ln in res.stderr.splitlines() if ln.startswith("wrote ")]
    assert wrote[:2] == ["wrote a.csv", "wrote b.json"]
    assert {ln.removeprefix("wrote ") for ln in wrote[2:]} == {
        f"figs/{p.name}" for p in (tmp_path / "figs").iterdir()}


@pytest.mark.parametrize("spans, shown", [("1.5", "1.5"), ("30,2000", "2000")])
def test_a_span_out_of_the_frequency_range_names_spans(case_file, spans, shown):
    res = runner.invoke(app, ["sweep", str(case_file), "--spans", spans])
    _refused(res, f"--spans {shown}: the grid point's bridge")
    assert "flexural_rigidity" not in res.stderr and "Hz, outside 0.05..500 Hz" in res.stderr
