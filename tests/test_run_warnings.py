"""Warnings a run gives about what its error estimate leaves out."""

from __future__ import annotations

from casetext import sprung_mass_case

from vbicheck.case import parse_case
from vbicheck.workflow import run_case


def test_fixed_modes_say_that_the_estimate_has_no_truncation_part():
    """``bridge.modes`` written out (even at the default number) runs no mode-truncation
    companion: the estimate is smaller (an exploratory tester read 6.0e-4 against 1.15e-3
    for the same DAF), and the run says why."""
    fixed = run_case(parse_case(sprung_mass_case(bridge="modes = 3"), "fixed"))
    free = run_case(parse_case(sprung_mass_case(), "free"))
    said = [w for w in fixed.warnings if w.startswith("bridge.modes = 3 fixes")]
    assert len(said) == 1 and "no mode-truncation part" in said[0]
    assert not any(w.startswith("bridge.modes") for w in free.warnings)
    assert fixed.rows[0].error["modes"]["daf"] == 0.0
    assert free.rows[0].error["modes"]["daf"] > 0.0
