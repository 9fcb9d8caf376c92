"""Provisions from a user's --codes-dir reach the report's allowance figure."""

from __future__ import annotations

import shutil

from vbicheck.case import load_case
from vbicheck.report import _provisions
from vbicheck.resources import codes_dir
from vbicheck.workflow import run_case


def test_user_provision_gets_a_curve(tmp_path, examples_dir):
    src = next(codes_dir().glob("sia160/*/sia160.toml"))
    mine = tmp_path / "mine" / "my-sia" / "2026"
    mine.mkdir(parents=True)
    (mine / "my-sia.toml").write_text(src.read_text().replace('id = "sia160"', 'id = "my-sia"'))
    case_text = (examples_dir / "example-1-defaults.toml").read_text()
    case_text = case_text.replace('codes = ["aashto-lrfd", "as5100.2-2017-m1600", "sia160"]',
                                  'codes = ["my-sia"]')
    case_text = case_text.replace("speeds = [15.0, 25.0, 35.0]", "speeds = [35.0]")
    path = tmp_path / "case.toml"
    path.write_text(case_text)
    dirs = (tmp_path / "mine",)
    result = run_case(load_case(path, codes_dirs=dirs), codes_dirs=dirs)
    assert {c.code for c in result.checks} == {"my-sia"}
    infos, curves = _provisions(result)
    assert [i.id for i in infos] == ["my-sia"] and len(curves) == 1
    shutil.rmtree(tmp_path / "mine")
