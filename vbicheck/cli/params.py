"""Parameter types of the command line: the ``A:B:STEP`` grid grammar.

``--speeds 15:35:5`` (B included when on the grid) or ``--spans 20,30,40``: a
Typer parameter type (a ``parser``) turns the text into a tuple of floats before the command
runs, so a bad value is a usage error naming the option (exit status 2) and the
library only ever sees numbers.
"""

from __future__ import annotations

import math


def parse_grid(text: str, *, unit: str, lower: float = 0.0, upper: float = math.inf,
               limit: int = 200, lower_inclusive: bool = False) -> tuple[float, ...]:
    """Values of a grid: ``A:B:STEP`` (B included when on the grid) or ``v1,v2,...``.

    Every value must be finite and in ``(lower, upper]`` (``[lower, upper]`` with
    ``lower_inclusive``) [``unit``]; at most ``limit`` values. Raises ``ValueError``
    with the reason (without the option's name).
    """
    raw = str(text).strip()
    if not raw:
        raise ValueError(f"empty; give A:B:STEP or v1,v2,... [{unit}]")
    if ":" in raw:
        parts = raw.split(":")
        if len(parts) != 3:
            raise ValueError(f"{raw!r}: give A:B:STEP, e.g. 15:35:5 [{unit}]")
        try:
            a, b, step = (float(p) for p in parts)
        except ValueError:
            raise ValueError(f"{raw!r}: A, B and STEP must be numbers, e.g. 15:35:5 [{unit}]"
                             ) from None
        if not all(math.isfinite(x) for x in (a, b, step)):
            raise ValueError(f"{raw!r}: A, B and STEP must be finite numbers")
        if step <= 0:
            raise ValueError(f"{raw!r}: STEP {step:g} must be > 0")
        if b < a:
            raise ValueError(f"{raw!r}: B {b:g} is below A {a:g}; give A <= B")
        count = math.floor((b - a) / step * (1 + 1e-12) + 1e-9) + 1
        if count > limit:
            raise ValueError(f"{raw!r}: {count} values; at most {limit} (use a larger STEP)")
        import numpy as np

        values = tuple(float(np.round(a + k * step, 10)) for k in range(count))
    else:
        try:
            values = tuple(float(p) for p in raw.split(",") if p.strip())
        except ValueError:
            raise ValueError(f"{raw!r}: give numbers separated by commas, e.g. 20,30,40 "
                             f"[{unit}]") from None
        if not values:
            raise ValueError(f"{raw!r}: give at least one value [{unit}]")
        if len(values) > limit:
            raise ValueError(f"{len(values)} values; at most {limit}")
        if len(set(values)) != len(values):
            dup = next(v for v in values if values.count(v) > 1)
            raise ValueError(f"{dup:g} is given twice; give each value once")
    for v in values:
        above = v >= lower if lower_inclusive else v > lower
        if not (math.isfinite(v) and above and v <= upper):
            bound = f">= {lower:g}" if lower_inclusive else f"> {lower:g}"
            raise ValueError(f"{v:g}: must be {bound} and <= {upper:g} [{unit}]")
    return values


class Grid:
    """A Typer parameter type (``typer.Option(parser=Grid(...), metavar=Grid.METAVAR)``):
    ``A:B:STEP`` or ``v1,v2,...`` as a tuple of floats (see :func:`parse_grid`); a bad
    value is a usage error naming the option."""

    METAVAR = "A:B:STEP|V1,V2,..."

    def __init__(self, unit: str, *, lower: float = 0.0, upper: float = math.inf,
                 limit: int = 200, lower_inclusive: bool = False) -> None:
        self.unit, self.lower, self.upper, self.limit = unit, lower, upper, limit
        self.lower_inclusive = lower_inclusive

    def __call__(self, value: str | tuple[float, ...]) -> tuple[float, ...]:
        if isinstance(value, tuple):
            return value
        try:
            return parse_grid(value, unit=self.unit, lower=self.lower,
                              upper=self.upper, limit=self.limit,
                              lower_inclusive=self.lower_inclusive)
        except ValueError as exc:
            import typer

            raise typer.BadParameter(str(exc)) from None


#: Seeds every ``--seed`` option accepts: numpy's generators take any whole number >= 0;
#: the top is 2**32 - 1 so that the seed reported in JSON stays exact for every reader.
SEED_MIN = 0
SEED_MAX = 2**32 - 1


def seed_option(help_text: str):
    """A ``--seed`` option: a whole number from :data:`SEED_MIN` to :data:`SEED_MAX`; any
    other value is a usage error naming ``--seed`` and the range (exit status 2)."""
    import typer

    return typer.Option("--seed", parser=_seed, metavar="INTEGER",
                        help=f"{help_text} A whole number from {SEED_MIN} to {SEED_MAX}.")


def _seed(value: str | int) -> int:
    import typer

    try:
        number = int(str(value).strip())
    except ValueError:
        number = None
    if number is None or not SEED_MIN <= number <= SEED_MAX:
        raise typer.BadParameter(
            f"{str(value)[:40]!r}: must be a whole number from {SEED_MIN} to {SEED_MAX}")
    return number


class Finite:
    """A Typer parameter type: one finite number in ``[lower, upper]`` [``unit``].

    A non-finite value (``nan``, ``inf``) is refused as such (a range check alone says
    ``nan`` is too large)."""

    def __init__(self, unit: str, lower: float, upper: float) -> None:
        self.unit, self.lower, self.upper = unit, lower, upper
        self.__name__ = "float"  # Typer names the type after the parser

    def __call__(self, value: str | float) -> float:
        import typer

        try:
            number = float(value)
        except (TypeError, ValueError):
            raise typer.BadParameter(
                f"{value!r} is not a number; give a finite number from {self.lower:g} to "
                f"{self.upper:g} [{self.unit}]") from None
        if not math.isfinite(number):
            raise typer.BadParameter(
                f"{value!r}: must be a finite number from {self.lower:g} to "
                f"{self.upper:g} [{self.unit}]")
        if not self.lower <= number <= self.upper:
            raise typer.BadParameter(
                f"{number:g}: must be from {self.lower:g} to {self.upper:g} [{self.unit}]")
        return number


class Count:
    """A Typer parameter type (``typer.Option(parser=Count(1, 64), metavar="INTEGER")``):
    one whole number in ``[lower, upper]``; any other value is a usage error naming the
    option, the value and the range (exit status 2), as :func:`seed_option`'s."""

    def __init__(self, lower: int, upper: int) -> None:
        self.lower, self.upper = int(lower), int(upper)
        self.__name__ = "integer"  # Typer names the type after the parser

    def __call__(self, value: str | int) -> int:
        import typer

        if isinstance(value, int) and not isinstance(value, bool):
            number: int | None = value
        else:
            try:
                number = int(str(value).strip())
            except ValueError:
                number = None
        if number is None or not self.lower <= number <= self.upper:
            raise typer.BadParameter(f"{str(value)[:40]!r}: must be a whole number from "
                                     f"{self.lower} to {self.upper}")
        return number
