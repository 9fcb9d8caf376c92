"""Rule forms of a provision: x -> value, as a msgspec tagged union on ``form``.

Each form knows its value at x, its text, its breakpoints and, analytically, the
range of values it takes over an interval of x (:meth:`value_range`), which the loader
uses for the DAF sanity band: no sampling, so a segment of any width is checked.

The parts of a provision file are frozen :class:`msgspec.Struct` types (msgspec imports
in a few milliseconds where pydantic takes a tenth of a second, and the ``vbicheck
codes ...`` commands read nothing else); :func:`parse` validates strictly (a number in
quotes, ``1`` for ``true`` or an unknown key are errors).
"""

from __future__ import annotations

import functools
import math
import typing
from bisect import bisect_right
from typing import Annotated, Any

import msgspec
from msgspec import Meta

FORMS = ("constant", "table", "reciprocal", "logarithmic", "linear-decay", "piecewise")

# scalars are strict (no "1.5" for a number, no 1 for true: :func:`parse` converts with
# strict=True); lists are read from TOML arrays
Num = float
"""A number that may be inf (nan is refused by the loader's checks)."""
Finite = Annotated[float, Meta(extra={"finite": True})]
"""A finite number (TOML nan and inf are refused, by :class:`Part`: the marker in ``extra``)."""
Flag = bool
Text = str


class Part(msgspec.Struct, frozen=True, forbid_unknown_fields=True, kw_only=True):
    """A part of a provision file: frozen, unknown keys refused, and its
    :data:`Finite` fields checked (inf and nan refused) however it is made."""

    def __post_init__(self) -> None:
        for name in _finite_fields(type(self)):
            values = getattr(self, name)
            for v in values if isinstance(values, tuple | list) else (values,):
                if isinstance(v, float) and not math.isfinite(v):
                    from .messages import show
                    raise ValueError(f"{name}: {show(v)}: must be a finite number, not inf "
                                     "or nan")


@functools.cache
def _finite_fields(cls: type) -> tuple[str, ...]:
    """The fields of a part annotated :data:`Finite` (also inside ``| None`` or a tuple),
    found from its resolved type hints on its first use (cached)."""
    hints = typing.get_type_hints(cls, include_extras=True)
    return tuple(n for n in cls.__struct_fields__ if _is_finite(hints.get(n)))


def _is_finite(ann: Any) -> bool:
    """True when the annotation holds :data:`Finite` (its ``Meta`` marker)."""
    if any(isinstance(m, Meta) and (m.extra or {}).get("finite")
           for m in getattr(ann, "__metadata__", ())):
        return True
    return any(_is_finite(a) for a in typing.get_args(ann))


def parse(data: Any, kind: Any) -> Any:
    """``data`` (as read from TOML) validated strictly as ``kind`` (a part, a rule union);
    raises :class:`msgspec.ValidationError`."""
    return msgspec.convert(data, kind, strict=True)


class Interval(msgspec.Struct, frozen=True, kw_only=True):
    """An interval of x with open or closed ends (the ends may be infinite)."""

    lo: float
    hi: float
    lo_closed: bool = True
    hi_closed: bool = True

    def contains(self, x: float) -> bool:
        """True when ``x`` lies in the interval."""
        return ((x > self.lo or (self.lo_closed and x == self.lo))
                and (x < self.hi or (self.hi_closed and x == self.hi)))


class _Rule(Part, tag_field="form", kw_only=True):
    """Common part: an optional ``cap`` (upper bound) and ``floor`` (lower bound)."""

    cap: Finite | None = None
    floor: Finite | None = None

    @property
    def form(self) -> str:
        """The rule form (the tag of the union: ``constant``, ``table``, ...)."""
        return self.__struct_config__.tag

    def _raw(self, x: float) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def _raw_range(self, iv: Interval) -> tuple[float, float]:  # pragma: no cover
        raise NotImplementedError

    def _clip(self, v: float) -> float:
        if self.cap is not None:
            v = min(v, self.cap)
        if self.floor is not None:
            v = max(v, self.floor)
        return v

    def evaluate(self, x: float) -> float:
        """Value of the rule at ``x`` (the variable in the provision's unit)."""
        return float(self._clip(self._raw(x)))

    def value_range(self, iv: Interval) -> tuple[float, float]:
        """Infimum and supremum of the value over ``iv`` (may be +-inf), analytically."""
        lo, hi = self._raw_range(iv)
        return self._clip(lo), self._clip(hi)

    def _bounds_text(self) -> str:
        s = f" <= {self.cap:g}" if self.cap is not None else ""
        return s + (f" >= {self.floor:g}" if self.floor is not None else "")

    def describe(self, y: str, x: str) -> str:  # pragma: no cover - abstract
        raise NotImplementedError

    def breakpoints(self) -> tuple[float, ...]:
        """x values where the rule changes shape (for tables of values)."""
        return ()


def interp(x: float, xs: list[float], ys: list[float]) -> float:
    """Piecewise-linear interpolation through ``(xs, ys)``, ``xs`` increasing, held at the
    end values outside; the same arithmetic as ``numpy.interp`` (so the same bits) without
    importing numpy, which the light commands (``vbicheck codes ...``) do not pay for."""
    if math.isnan(x):
        return math.nan
    if x <= xs[0]:
        return float(ys[0])
    if x >= xs[-1]:
        return float(ys[-1])
    j = bisect_right(xs, x) - 1  # xs[j] <= x < xs[j + 1]
    if xs[j] == x:
        return float(ys[j])
    slope = (ys[j + 1] - ys[j]) / (xs[j + 1] - xs[j])
    v = slope * (x - xs[j]) + ys[j]
    if math.isnan(v):  # as numpy: from the right end, then a flat segment's value
        v = slope * (x - xs[j + 1]) + ys[j + 1]
        if math.isnan(v) and ys[j] == ys[j + 1]:
            v = ys[j]
    return float(v)


def _monotone(f, iv: Interval) -> tuple[float, float]:
    """Range of a function monotone over ``iv`` (ends evaluated as limits)."""
    a, b = f(iv.lo), f(iv.hi)
    return (min(a, b), max(a, b))


class Constant(_Rule, tag="constant", kw_only=True):
    value: Finite

    def _raw(self, x: float) -> float:
        return self.value

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        return self.value, self.value

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.value:g}{self._bounds_text()}"


class Table(_Rule, tag="table", kw_only=True):
    """Piecewise linear through ``points``; a last point at x = inf continues the last value."""

    points: Annotated[list[Annotated[list[Num], Meta(min_length=2, max_length=2)]],
                      Meta(min_length=2)]

    def _raw(self, x: float) -> float:
        xs = [p[0] for p in self.points]
        ys = [p[1] for p in self.points]
        if math.isinf(xs[-1]) and x >= xs[-2]:
            return ys[-1]
        return interp(x, xs, ys)

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        # linear between points: the extremes are at the ends or at points inside
        xs = [x for x in (iv.lo, iv.hi) if math.isfinite(x)]
        xs += [p[0] for p in self.points if iv.lo < p[0] < iv.hi and math.isfinite(p[0])]
        ys = [self._raw(x) for x in xs]
        if math.isinf(iv.hi) or math.isinf(iv.lo):
            ys.append(self.points[-1][1] if math.isinf(iv.hi) else self.points[0][1])
        return min(ys), max(ys)

    def describe(self, y: str, x: str) -> str:
        pts = ", ".join(f"({a:g}, {b:g})" for a, b in self.points)
        return f"{y} piecewise linear in {x} through ({x}, {y}) = {pts}{self._bounds_text()}"

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(p[0] for p in self.points if math.isfinite(p[0]))


class Reciprocal(_Rule, tag="reciprocal", kw_only=True):
    """``a / (b + x)``."""

    a: Finite
    b: Finite

    def _raw(self, x: float) -> float:
        return self.a / (self.b + x)

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        # monotone where b + x > 0 (the loader checks that over the valid range)
        def f(x: float) -> float:
            d = self.b + x
            if math.isinf(d):
                return 0.0
            return math.copysign(math.inf, self.a) if d == 0 else self.a / d
        return _monotone(f, iv)

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.a:g}/({x} + {self.b:g}){self._bounds_text()}"


class Logarithmic(_Rule, tag="logarithmic", kw_only=True):
    """``c0 + c1 * ln(x)``."""

    c0: Finite
    c1: Finite

    def _raw(self, x: float) -> float:
        return self.c0 + self.c1 * math.log(x)

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        def f(x: float) -> float:
            if self.c1 == 0:
                return self.c0
            if x <= 0:
                return -math.copysign(math.inf, self.c1)
            return self.c0 + self.c1 * math.log(x)
        return _monotone(f, iv)

    def describe(self, y: str, x: str) -> str:
        sign = "-" if self.c0 < 0 else "+"
        return f"{y} = {self.c1:g} ln({x}) {sign} {abs(self.c0):g}{self._bounds_text()}"


class LinearDecay(_Rule, tag="linear-decay", kw_only=True):
    """``a * (1 - x / b)``."""

    a: Finite
    b: Finite

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.b == 0:
            raise ValueError("b: 0: must not be 0 (value = a*(1 - x/b))")

    def _raw(self, x: float) -> float:
        return self.a * (1.0 - x / self.b)

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        def f(x: float) -> float:
            if math.isinf(x):
                return 0.0 * x if self.a == 0 else -math.copysign(math.inf, x * self.a / self.b)
            return self._raw(x)
        return _monotone(f, iv)

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.a:g}(1 - {x}/{self.b:g}){self._bounds_text()}"


def _segment(cls: type[_Rule]) -> type[_Rule]:
    """The form ``cls`` as one segment of a piecewise rule: plus ``to`` and ``include_to``
    (its tag, the form, inherited)."""
    return msgspec.defstruct(f"{cls.__name__}Segment", [("to", Num), ("include_to", Flag, True)],
                             bases=(cls,), kw_only=True, module=__name__)


ConstantSegment = _segment(Constant)
TableSegment = _segment(Table)
ReciprocalSegment = _segment(Reciprocal)
LogarithmicSegment = _segment(Logarithmic)
LinearDecaySegment = _segment(LinearDecay)

Segment = (ConstantSegment | TableSegment | ReciprocalSegment | LogarithmicSegment
           | LinearDecaySegment)


class Piecewise(_Rule, tag="piecewise", kw_only=True):
    """Segments in increasing ``to``; the first whose upper end covers x applies."""

    segments: Annotated[list[Segment], Meta(min_length=1)]
    cap: None = None
    floor: None = None

    def segment_intervals(self, iv: Interval) -> list[tuple[int, Interval]]:
        """Each segment's part of ``iv`` (index, interval); empty parts left out."""
        out: list[tuple[int, Interval]] = []
        lo, lo_closed = iv.lo, iv.lo_closed
        for i, s in enumerate(self.segments):
            last = i == len(self.segments) - 1
            # the segment reaches the end of iv (a segment that excludes its end at a
            # closed end of iv leaves that end to the next segment)
            reaches = s.to > iv.hi or (s.to == iv.hi and (s.include_to or not iv.hi_closed))
            hi, hi_closed = (iv.hi, iv.hi_closed) if last or reaches else (
                s.to, s.include_to)
            if hi > lo or (hi == lo and lo_closed and hi_closed):
                out.append((i, Interval(lo=lo, hi=hi, lo_closed=lo_closed,
                                        hi_closed=hi_closed)))
            if reaches:
                break
            if s.to > lo or (s.to == lo and lo_closed and s.include_to):
                lo, lo_closed = s.to, not s.include_to
        return out

    def _segment(self, x: float):
        for s in self.segments:
            if x < s.to or (s.include_to and x == s.to):
                return s
        return self.segments[-1]

    def _raw(self, x: float) -> float:
        return self._segment(x).evaluate(x)

    def _raw_range(self, iv: Interval) -> tuple[float, float]:
        ranges = [self.segments[i].value_range(part) for i, part in self.segment_intervals(iv)]
        return min(r[0] for r in ranges), max(r[1] for r in ranges)

    def describe(self, y: str, x: str) -> str:
        parts = []
        for s in self.segments:
            text = s.describe(y, x)
            if math.isinf(s.to):
                parts.append(f"{text} above")
            else:
                parts.append(f"{text} for {x} {'<=' if s.include_to else '<'} {s.to:g}")
        return "; ".join(parts)

    def breakpoints(self) -> tuple[float, ...]:
        out: list[float] = []
        for s in self.segments:
            out.extend(s.breakpoints())
            if math.isfinite(s.to):
                out.append(s.to)
        return tuple(out)


Rule = Constant | Table | Reciprocal | Logarithmic | LinearDecay | Piecewise
"""A rule of any form (the tagged union on ``form``)."""

RuleBase = _Rule

__all__ = ["FORMS", "Constant", "Finite", "Flag", "Interval", "LinearDecay", "Logarithmic",
           "Num", "Part", "Piecewise", "Reciprocal", "Rule", "RuleBase", "Table", "Text",
           "parse"]
