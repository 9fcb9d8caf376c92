"""The paper's published numbers (method notes Section 3), with the paper's settings.

Source of every reference value: the paper's section named in the test id
(``shared/reference/paper-dynamic-axle-loads.md``); tolerance ±3 % or ±0.02,
whichever is larger (method notes Section 3: two or three printed digits,
values read off figures).
"""

from __future__ import annotations

import pytest

from vbicheck.validation import PAPER_ABSOLUTE, PAPER_RELATIVE, paper_rows

ROWS = paper_rows()


@pytest.mark.parametrize(
    "row",
    [
        pytest.param(
            r,
            id=f"{r.section}: {r.quantity}",
            marks=[pytest.mark.xfail(strict=True, reason=r.documented)] if r.documented else [],
        )
        for r in ROWS
    ],
)
def test_paper_row(row):
    value = row.compute()
    tol = max(PAPER_RELATIVE * abs(row.reference), PAPER_ABSOLUTE)
    assert abs(value - row.reference) <= tol, f"{value:.4f} vs paper {row.reference}"


def test_every_consistent_row_is_present():
    sections = {r.section for r in ROWS}
    assert sections == {"4.1.1", "4.1.2", "4.2.1", "4.2.2", "5.1", "5.2"}
    assert len(ROWS) == 34
