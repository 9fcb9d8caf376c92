"""The validation item, its tolerance rule and the constants the cases share."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

G = 9.81
#: the paper's Table 1 "good" upper limit, used in Sections 4.1.2 and 4.2.2 [m^3]
GOOD = 2.0e-6
PAPER_CLASSES = {
    "smooth": 0.0,
    "very-good": 0.5e-6,
    "good": 2.0e-6,
    "average": 8.0e-6,
    "poor": 32.0e-6,
}
#: method-notes Section 3: the paper prints two or three digits and read several values
#: off its own figures: +-3 %, or half a unit of the last printed digit when larger
#: (:func:`paper_tolerance`).
PAPER_RELATIVE = 0.03
#: the earlier absolute floor of the paper band (kept for callers; no longer used)
PAPER_ABSOLUTE = 0.02


@dataclass(frozen=True)
class ValidationItem:
    """One validation comparison.

    ``status`` is "pass", "fail", or "documented deviation" (a published number
    that this implementation does not reproduce, with the reason in ``note``).
    """

    group: str
    name: str
    source: str
    reference: float
    value: float
    deviation: float
    tolerance: float
    tolerance_kind: str
    passed: bool
    unit: str = ""
    note: str = ""
    status: str = ""

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _item(
    group,
    name,
    source,
    reference,
    value,
    tolerance,
    kind="relative",
    unit="",
    note="",
    documented: str | None = None,
) -> ValidationItem:
    if kind == "relative":
        dev = (value - reference) / reference if reference else value
    else:
        dev = value - reference
    ok = bool(abs(dev) <= tolerance)
    status = "pass" if ok else ("documented deviation" if documented else "fail")
    return ValidationItem(
        group=group,
        name=name,
        source=source,
        reference=float(reference),
        value=float(value),
        deviation=float(dev),
        tolerance=float(tolerance),
        tolerance_kind=kind,
        passed=ok,
        unit=unit,
        note=documented or note,
        status=status,
    )


def paper_tolerance(reference: float) -> float:
    """The band of a published number: 3 % of it, or half a unit in its last printed digit
    (two decimals, three for 1.035), whichever is larger. The paper prints two or three
    digits (rounding alone leaves +-0.005) and reads several values off its figures (the
    3 %); a fixed +-0.02 would be 4-17 % on the small RMS ratios and blind to the random
    part."""
    decimals = max(2, len(repr(float(reference)).split(".")[1]))
    return max(PAPER_RELATIVE * abs(reference), 0.5 * 10.0**-decimals)


def _paper_item(name, source, reference, value, unit="", documented=None) -> ValidationItem:
    tol = paper_tolerance(reference)
    return _item(
        "paper",
        name,
        source,
        reference,
        value,
        tol,
        "absolute",
        unit,
        note=f"+-{tol:.3g} (3 % or half a unit of the last printed digit, whichever is "
             "larger)",
        documented=documented,
    )


