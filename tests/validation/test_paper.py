"""The paper's published numbers, with the paper's settings.

Source of every reference value: the section named in the test id (4.1, 4.2, 5.1,
5.2) of the paper *Evaluation of dynamic vehicle axle loads on bridges with
different surface conditions*, the method vbicheck implements.

Tolerance: 3 % of the value, or half a unit in the last printed digit, whichever
is larger. The paper prints two decimals (three for 1.035), so rounding alone
leaves +-0.005 (+-0.0005); several values were read off its own figures, which
the 3 % covers. Relative, not a fixed +-0.02 floor: on the
small ratios (RMS values 0.12 ... 0.57) a fixed +-0.02 is 4-17 % and leaves the
rows insensitive to the random part.

Rows that do not reproduce are pinned twice: to vbicheck's own value (within
2e-3, twice the 0.1 % accuracy target, so that a change in the physics shows)
and as outside the band (so a deviation that closes is noticed and the entry
removed). The reasons are in ``tests/validation/README.md``.
"""

from __future__ import annotations

import pytest

from vbicheck.validation import PAPER_DEVIATIONS, paper_rows, paper_tolerance

ROWS = paper_rows()
RELATIVE = 0.03
PIN = 2e-3

DEVIATIONS = PAPER_DEVIATIONS


def row_id(r) -> str:
    return f"{r.section}: {r.quantity}"


tolerance = paper_tolerance  # one rule for the tests and `vbicheck validate`


@pytest.mark.parametrize("row", ROWS, ids=row_id)
def test_paper_row(row):
    value = row.compute()
    tol = tolerance(row.reference)
    if row_id(row) in DEVIATIONS:
        ours, why = DEVIATIONS[row_id(row)]
        assert value == pytest.approx(ours, rel=PIN), f"{value:.4f}: vbicheck's value moved"
        assert abs(value - row.reference) > tol, f"{value:.4f} now reproduces {row.reference}"
        return
    assert abs(value - row.reference) <= tol, f"{value:.4f} vs paper {row.reference}"


def test_every_consistent_row_is_present():
    sections = {r.section for r in ROWS}
    assert sections == {"4.1.1", "4.1.2", "4.2.1", "4.2.2", "5.1", "5.2"}
    assert len(ROWS) == 34
    ids = {row_id(r) for r in ROWS}
    assert set(DEVIATIONS) <= ids
    # the rows vbicheck validate reports as documented deviations are among them
    assert {row_id(r) for r in ROWS if r.documented} <= set(DEVIATIONS)


def test_the_band_is_relative_on_small_values():
    assert tolerance(0.12) == pytest.approx(0.005)  # printed rounding, not a 17 % floor
    assert tolerance(0.57) == pytest.approx(0.0171)
    assert tolerance(1.035) == pytest.approx(0.03105)
    assert tolerance(2.56) == pytest.approx(0.0768)
