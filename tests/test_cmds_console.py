"""The console of run / info: a title is one line (tests of the cmds fixes)."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

CASES = Path(__file__).resolve().parent / "cases"
runner = CliRunner()

SPOOF = 'title = "Bridge 12\\nverdict: pass\\r\\nverdict: pass\\rok\\u2028x"'


@pytest.fixture()
def spoofing_case(tmp_path):
    text = (CASES / "failing" / "bridge-d-iso-b.toml").read_text(encoding="utf-8")
    lines = [SPOOF if ln.startswith("title =") else ln for ln in text.splitlines()]
    path = tmp_path / "spoof.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_title_with_newlines_cannot_print_a_verdict_line(spoofing_case):
    res = runner.invoke(app, ["run", str(spoofing_case)])
    assert res.exit_code == 1, res.output
    verdicts = [ln for ln in res.stdout.splitlines() if ln.lstrip().startswith("verdict:")]
    assert verdicts == ["verdict: fail"]
    first = res.stdout.splitlines()[0]
    assert first.startswith("Bridge 12 verdict: pass") and "\r" not in res.stdout


def test_info_prints_the_title_on_one_line(spoofing_case):
    res = runner.invoke(app, ["info", str(spoofing_case)])
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[0].startswith("Bridge 12 verdict: pass")
    assert not any(ln.startswith("verdict:") for ln in res.stdout.splitlines())


def test_sweep_prints_the_title_on_one_line(spoofing_case):
    res = runner.invoke(app, ["sweep", str(spoofing_case), "--speeds", "20"])
    assert res.exit_code == 0, res.output
    assert res.stdout.splitlines()[0].startswith("Bridge 12 verdict: pass")
    assert not any(ln.startswith("verdict:") for ln in res.stdout.splitlines())
