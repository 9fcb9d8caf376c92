"""Number formatting of the reports: pure functions, a value in, text out.

Every number the reports print passes through here: a fixed number of
decimals, scientific notation with a Unicode power of ten, a few significant
digits, the numerical-error estimate, a speed with its km/h value. A value
that does not exist (None, NaN, infinite) prints as the dash :data:`NA`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ..compare import TOLERANCE

NA = "–"  # shown where a value does not exist (en dash)

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")


def is_finite(x: Any) -> bool:
    """True for a number that is neither None, NaN nor infinite."""
    try:
        return x is not None and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def fixed(x: Any, decimals: int = 3, *, scale: float = 1.0, sign: bool = False) -> str:
    """``x * scale`` with a fixed number of decimals; the dash for None/NaN.

    Rounding is half-to-even on the binary value (Python's format), and a
    negative zero prints as zero. With ``sign`` (a margin) a value that rounds to zero but
    lies beyond :data:`SIGN_TOLERANCE` keeps its sign, with the decimals that show its first
    digit (-0.0003, not +0.000: the sign says covered or exceeded).
    """
    if not is_finite(x):
        return NA
    v = float(x) * scale
    text = f"{v:+.{decimals}f}" if sign else f"{v:.{decimals}f}"
    if float(text) == 0.0:
        if sign and abs(v) > SIGN_TOLERANCE:
            return next(t for t in (f"{v:+.{d}f}" for d in range(decimals + 1, 10))
                        if float(t) != 0.0)
        text = f"{0.0:+.{decimals}f}" if sign else f"{0.0:.{decimals}f}"  # no "-0.000"
    return text


#: a margin within this of zero is a cover and prints +0.000 (the comparison's tolerance)
SIGN_TOLERANCE = TOLERANCE


def sci(x: Any, digits: int = 2) -> str:
    """Scientific notation with a Unicode power of ten: ``2.0 × 10⁻⁶``; ``0`` stays ``0``."""
    if not is_finite(x):
        return NA
    v = float(x)
    if v == 0.0:
        return "0"
    mantissa, exponent = f"{v:.{digits - 1}e}".split("e")
    exp = int(exponent)
    if exp == 0:
        return mantissa
    return f"{mantissa} × 10{str(exp).translate(_SUPERSCRIPT)}"


def general(x: Any, digits: int = 4) -> str:
    """A plain number with up to ``digits`` significant digits, no exponent below 1e6."""
    if not is_finite(x):
        return NA
    v = float(x)
    if v != 0.0 and (abs(v) >= 1e6 or abs(v) < 1e-3):
        return sci(v, digits)
    text = f"{v:.{digits}g}"
    if "e" in text:  # e.g. 12345 with 4 digits
        text = f"{v:.0f}"
    return text


def error_text(e: Any) -> str:
    """A numerical-error estimate of a factor, to the 4th decimal: ``±0.0021``, ``<0.0001``
    when smaller, or the dash."""
    if not is_finite(e):
        return NA
    v = abs(float(e))
    if v < 0.00005:
        return "<0.0001"
    return "±" + fixed(v, 4)


def speed_label(v: float, kmh: bool = False) -> str:
    """A speed [m/s] as a legend or table label: ``15 m/s``, with ``kmh`` ``15 m/s (54 km/h)``."""
    text = f"{general(v, 4)}\u00a0m/s"  # no break between a number and its unit
    return f"{text} ({fixed(float(v) * 3.6, 0)}\u00a0km/h)" if kmh else text


def join_list(values: Sequence[str]) -> str:
    """The values separated by commas."""
    return ", ".join(values)


def signed(x: Any, digits: int = 3) -> str:
    """A deviation with its sign and ``digits`` significant digits: ``+0.012``, ``-3.1``, ``0``."""
    if not is_finite(x):
        return NA
    v = float(x)
    if v == 0.0:
        return "0"
    return ("-" if v < 0 else "+") + general(abs(v), digits)


_FROM_SUPERSCRIPT = str.maketrans("⁻⁰¹²³⁴⁵⁶⁷⁸⁹", "-0123456789")


def plain(text: str) -> str:
    """ASCII form of a formatted number for terminals: ``2.0 × 10⁻⁶`` -> ``2.0e-6``."""
    if " × 10" not in text:
        return text
    head, _, tail = text.partition(" × 10")
    exp = ""
    rest = tail
    while rest and rest[0] in "⁻⁰¹²³⁴⁵⁶⁷⁸⁹":
        exp += rest[0]
        rest = rest[1:]
    return f"{head}e{exp.translate(_FROM_SUPERSCRIPT)}{rest}"



__all__ = ["NA", "error_text", "fixed", "general", "is_finite", "join_list", "plain", "sci",
           "signed", "speed_label"]
