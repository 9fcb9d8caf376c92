"""docs/interface.md names every option of ``codes daf``, ``verify`` and ``validate`` and
the exit statuses their help gives; README's refinement sentence is true (tests of the
cmds fixes)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()


def _row(command: str) -> str:
    text = (ROOT / "docs" / "interface.md").read_text(encoding="utf-8")
    return next(ln for ln in text.splitlines() if ln.startswith("| ") and command in ln)


def _options(args: list[str]) -> set[str]:
    out = runner.invoke(app, [*args, "--help"], terminal_width=200).stdout
    return set(re.findall(r"^\s+(--[a-z][a-z-]+)", out, re.M)) - {"--help", "--quiet"}


@pytest.mark.parametrize(("args", "marker"), [(["codes", "daf"], "codes daf ID"),
                                              (["verify"], "vbicheck verify CASE"),
                                              (["validate"], "vbicheck validate")])
def test_the_interface_row_names_every_option(args, marker):
    row = _row(marker).split(" | ")[0]
    missing = sorted(o for o in _options(args) if o not in row)
    assert not missing, f"{marker}: {missing} not in docs/interface.md"


def test_validate_exit_status_2_is_documented():
    assert "2 on bad usage" in runner.invoke(app, ["validate", "--help"]).stdout
    assert "2 bad usage" in _row("vbicheck validate")


def test_the_refinement_sentence_matches_the_examples():
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert "Example 2 and the three-span example are no longer refined" not in readme
    assert "(`examples/paper-example-2.toml`, the README's first command) still is, once" in readme
