"""``vbicheck codes daf``: the text output warns when the value is not confirmed in the
code text (tests of the cmds fixes); stdout stays the bare number."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()
VERIFY = "verify against the code text before signing"


@pytest.mark.parametrize(("args", "value"), [
    (["sia160", "--frequency", "4.5"], "1.6"),
    (["as5100.2-2017", "--span", "20"], "1.4"),
])
def test_an_unconfirmed_value_is_warned_on_stderr(args, value):
    r = runner.invoke(app, ["codes", "daf", *args])
    assert r.exit_code == 0, r.output
    assert r.stdout == f"{value}\n"  # the documented contract: one bare number
    status = json.loads(runner.invoke(app, ["codes", "daf", *args, "--json"]).stdout)["status"]
    assert status != "confirmed"
    warned = [ln for ln in r.stderr.splitlines() if VERIFY in ln]
    assert warned == [f"warning: {args[0]}: the value is {status}, not confirmed in the code "
                      f"text: {VERIFY}"]


def test_an_unconfirmed_effect_value_is_warned_too():
    r = runner.invoke(app, ["codes", "daf", "sia160", "--frequency", "4.5", "--effect",
                            "moment:span-1"])
    assert r.exit_code == 0, r.output
    assert r.stdout == "1.6\n" and VERIFY in r.stderr


def test_a_confirmed_value_has_no_such_warning():
    args = ["codes", "daf", "aashto-standard", "--span", "20"]
    assert json.loads(runner.invoke(app, [*args, "--json"]).stdout)["status"] == "confirmed"
    r = runner.invoke(app, args)
    assert r.exit_code == 0 and VERIFY not in r.stderr
