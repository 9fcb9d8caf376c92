"""An invalid ``SOURCE_DATE_EPOCH`` is refused only where it would date a report (tests
of the cmds fixes). Child processes: the value broke a library import (numpy's f2py,
when scipy loads) that the test process has done long before."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GOOD = ROOT / "tests" / "cases" / "good" / "bridge-b-quarter-car.toml"  # passes, < 1 s


def vbicheck(*args, epoch="abc"):
    env = dict(os.environ, PYTHONPATH=str(ROOT), CI="true", SOURCE_DATE_EPOCH=epoch)
    return subprocess.run([sys.executable, "-c", "from vbicheck.cli import main; main()",
                           *map(str, args)], capture_output=True, text=True, timeout=300,
                          env=env, cwd=ROOT, errors="backslashreplace")


def test_work_without_a_report_ignores_an_invalid_epoch(tmp_path):
    res = vbicheck("run", GOOD, "--json", tmp_path / "r.json", "-q")
    assert res.returncode == 0, res.stderr[-2000:]
    assert "Traceback" not in res.stderr and "SOURCE_DATE_EPOCH" not in res.stderr
    assert json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["verdict"] == "pass"
    res = vbicheck("review", GOOD, "-q")
    assert res.returncode == 0, res.stderr[-2000:]
    assert "1 passed" in res.stdout


def test_the_same_result_with_and_without_the_invalid_epoch(tmp_path):
    a, b = (vbicheck("run", GOOD, "--json", "-", epoch=e) for e in ("abc", ""))
    assert a.returncode == b.returncode == 0
    assert a.stdout == b.stdout


@pytest.mark.parametrize("how", [("run", "--html", "r.html"), ("run", "--report", "r.pdf"),
                                 ("review", "--reports", "rep")])
def test_a_report_dated_by_an_invalid_epoch_is_refused(tmp_path, how):
    command, option, name = how
    res = vbicheck(command, GOOD, option, tmp_path / name)
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == 2 and len(lines) == 1, res.stderr[-2000:]
    assert lines[0].startswith("error: SOURCE_DATE_EPOCH: 'abc'") and "--date" in lines[0]
    assert not [p for p in tmp_path.rglob("*") if p.is_file()]  # refused before writing


def test_a_report_with_its_own_date_does_not_need_the_epoch(tmp_path):
    res = vbicheck("run", GOOD, "--html", tmp_path / "r.html", "--date", "2024-05-31", "-q")
    assert res.returncode == 0, res.stderr[-2000:]
    assert "2024-05-31" in (tmp_path / "r.html").read_text(encoding="utf-8")
