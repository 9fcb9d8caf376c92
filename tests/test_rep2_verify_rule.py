"""One rule for "verify against the code text before signing": the report (page 1, the
check table, the audit trail) and the console (run warnings, ``codes show``) flag exactly
the values that are not ``confirmed`` (codes/README.md, "Status and confidence marks":
"Every value that is not confirmed must be verified against the code text before a
report is signed"), for every shipped provision."""

from __future__ import annotations

import pytest

from vbicheck.cli.codes import _show_text
from vbicheck.compare import provision_warnings
from vbicheck.provisions import VERIFY_TEXT, load_provisions, needs_verification
from vbicheck.report import _provision_info
from vbicheck.report.verdict_context import provision_rows, verify_reason

SHIPPED = load_provisions()


@pytest.mark.parametrize("status, verify", [
    ("confirmed", False), ("code text", False), (" Confirmed ", False),
    ("secondary source", True), ("unconfirmed", True), ("", True), (None, True)])
def test_the_rule(status, verify):
    assert needs_verification(status) is verify


@pytest.mark.parametrize("pid", sorted(SHIPPED))
def test_report_and_console_agree(pid):
    p = SHIPPED[pid]
    expected = p.status != "confirmed"
    info = _provision_info(pid, p)
    report = bool(verify_reason(info))
    audit = bool(provision_rows([pid], [info])[0]["verify"])
    console = any(VERIFY_TEXT in w for w in provision_warnings([pid]))
    show = VERIFY_TEXT in _show_text(p)
    assert (report, audit, console, show) == (expected,) * 4, p.status


def test_aashto_lrfd_confirmed_is_not_flagged_in_the_report(example2_result):
    from vbicheck.report import build_report_context
    from vbicheck.report.render import render_html

    ctx = build_report_context(example2_result, date="2024-05-31", figures=[])
    gov = {g["code"]: g for g in ctx["governing"]}
    assert SHIPPED["aashto-lrfd"].status == "confirmed"
    assert not gov["aashto-lrfd"]["verify"]
    assert gov["as5100.2"]["verify"]  # secondary source: flagged
    audit = {r["id"]: r for r in ctx["audit"]["provisions"]}
    assert audit["aashto-lrfd"]["verify"] == "" and audit["as5100.2"]["verify"]
    html = render_html(ctx)
    row = html.split('data-code="aashto-lrfd"', 2)[1].split("</tr>", 1)[0]
    assert VERIFY_TEXT not in row
