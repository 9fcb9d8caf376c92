"""Verdict and status values: one home for the words a verdict may use.

``StrEnum`` members compare equal to their strings, so JSON, CSV and templates
keep the plain values of the public interface (``"covered"``, ``"pass"`` ...).
"""

from __future__ import annotations

from enum import StrEnum


class CheckVerdict(StrEnum):
    """Verdict of one provision against one result row (and effect)."""

    COVERED = "covered"
    EXCEEDED = "exceeded"
    NOT_APPLICABLE = "not applicable"
    INCLUDED = "included"
    INVALID = "invalid"  # the result row is outside the model's validity (e.g. lift-off)
    INCOMPLETE = "incomplete"  # the margin is within the numerical error estimate


class Verdict(StrEnum):
    """Overall verdict of a case."""

    PASS = "pass"
    FAIL = "fail"
    INCOMPLETE = "incomplete"


class ProvisionStatus(StrEnum):
    """How well a provision's value is confirmed."""

    CONFIRMED = "confirmed"
    SECONDARY = "secondary source"
    UNCONFIRMED = "unconfirmed"


#: exit status of ``run`` (and of ``review`` summed over submissions) per overall verdict;
#: 2 is bad input or usage
EXIT_STATUS = {Verdict.PASS: 0, Verdict.FAIL: 1, Verdict.INCOMPLETE: 3}
EXIT_BAD_INPUT = 2

__all__ = ["EXIT_BAD_INPUT", "EXIT_STATUS", "CheckVerdict", "ProvisionStatus", "Verdict"]
