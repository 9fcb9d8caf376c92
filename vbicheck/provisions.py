"""Design-code dynamic allowances as cited data: load, validate and evaluate.

Every provision is one TOML file under the top-level ``codes/`` folder (shipped
in a wheel as ``vbicheck/_data/codes``), laid out as
``codes/<code>/<edition>/<id>.toml``; ``codes/README.md`` documents the format.
A user adds a folder of their own with ``--codes-dir``.

A provision gives either an *increment* (``DAF = 1 + increment``, the increment
as a fraction or in percent), a *factor* (``DAF = factor``), or states that
the dynamic amplification is *included* in the load model (no separate value).
Its value depends on at most one variable (none, the bridge's fundamental
frequency [Hz], the span [m or ft], the number of axles, or the distance of
the section from an expansion joint [m or ft]) through a rule of a small fixed
set of forms; text is never evaluated. Outside the stated valid range a
provision is *not applicable* (:class:`~vbicheck.errors.NotApplicableError`
with the reason): it is never extrapolated.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .errors import NotApplicableError, ProvisionError
from .resources import codes_dir

FORMAT_VERSION = 1

STATUSES = ("confirmed", "secondary source", "unconfirmed")
"""Confirmation status of a provision (see codes/README.md):

- ``confirmed``: found in two or more independent sources (or checked in the code text);
- ``secondary source``: one source found (named in ``source.transcribed_from``);
- ``unconfirmed``: recalled only, not found in any source: treat as unverified.
"""

QUANTITY_KINDS = ("increment", "factor", "included")
FORMS = ("constant", "table", "reciprocal", "logarithmic", "linear-decay", "piecewise")

# variable name -> (description, allowed units with their size in the SI unit used by daf())
VARIABLES: dict[str, tuple[str, dict[str, float]]] = {
    "none": ("no variable", {"": 1.0, "-": 1.0}),
    "frequency": ("fundamental (first bending) frequency of the bridge", {"Hz": 1.0}),
    "span": ("span (loaded length) of the bridge", {"m": 1.0, "ft": 0.3048}),
    "axles": ("number of axles", {"axles": 1.0}),
    "joint_distance": ("distance of the section from an expansion joint",
                       {"m": 1.0, "ft": 0.3048}),
}

# DAF of a shipped or user provision must lie in this band wherever it is evaluated at load
# time: catches a percentage typed as a fraction (33 -> DAF 34) and similar slips.
DAF_SANITY = (1.0, 3.0)

_ID_RE = re.compile(r"^[a-z0-9][a-z0-9._-]*$")


# --------------------------------------------------------------------------------------
# rules


@dataclass(frozen=True)
class Rule:
    """A rule x -> value (in the provision's own units), with an optional cap and floor."""

    form: str
    cap: float | None = None
    floor: float | None = None

    def _raw(self, x: float) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def evaluate(self, x: float) -> float:
        """Value of the rule at ``x`` (the variable in the provision's unit)."""
        v = self._raw(x)
        if self.cap is not None:
            v = min(v, self.cap)
        if self.floor is not None:
            v = max(v, self.floor)
        return float(v)

    def _bounds_text(self) -> str:
        s = ""
        if self.cap is not None:
            s += f" <= {self.cap:g}"
        if self.floor is not None:
            s += f" >= {self.floor:g}"
        return s

    def describe(self, y: str, x: str) -> str:  # pragma: no cover - abstract
        raise NotImplementedError

    def breakpoints(self) -> tuple[float, ...]:
        """x values where the rule changes shape (for the sanity check and the value table)."""
        return ()


@dataclass(frozen=True)
class Constant(Rule):
    value: float = 0.0

    def _raw(self, x: float) -> float:
        return self.value

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.value:g}{self._bounds_text()}"


@dataclass(frozen=True)
class Table(Rule):
    """Piecewise-linear through ``points``; a last point at x = inf continues the last value."""

    points: tuple[tuple[float, float], ...] = ()

    def _raw(self, x: float) -> float:
        xs = [p[0] for p in self.points]
        ys = [p[1] for p in self.points]
        if math.isinf(xs[-1]) and x >= xs[-2]:
            return ys[-1]
        return float(np.interp(x, xs, ys))

    def describe(self, y: str, x: str) -> str:
        pts = ", ".join(f"({a:g}, {b:g})" for a, b in self.points)
        return f"{y} piecewise linear in {x} through ({x}, {y}) = {pts}{self._bounds_text()}"

    def breakpoints(self) -> tuple[float, ...]:
        return tuple(p[0] for p in self.points if math.isfinite(p[0]))


@dataclass(frozen=True)
class Reciprocal(Rule):
    """``a / (b + x)``."""

    a: float = 0.0
    b: float = 0.0

    def _raw(self, x: float) -> float:
        return self.a / (self.b + x)

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.a:g}/({x} + {self.b:g}){self._bounds_text()}"


@dataclass(frozen=True)
class Logarithmic(Rule):
    """``c0 + c1 * ln(x)``."""

    c0: float = 0.0
    c1: float = 0.0

    def _raw(self, x: float) -> float:
        return self.c0 + self.c1 * math.log(x)

    def describe(self, y: str, x: str) -> str:
        sign = "-" if self.c0 < 0 else "+"
        return f"{y} = {self.c1:g} ln({x}) {sign} {abs(self.c0):g}{self._bounds_text()}"


@dataclass(frozen=True)
class LinearDecay(Rule):
    """``a * (1 - x / b)``."""

    a: float = 0.0
    b: float = 1.0

    def _raw(self, x: float) -> float:
        return self.a * (1.0 - x / self.b)

    def describe(self, y: str, x: str) -> str:
        return f"{y} = {self.a:g}(1 - {x}/{self.b:g}){self._bounds_text()}"


@dataclass(frozen=True)
class Segment:
    """One piece of a piecewise rule: applies up to ``to`` (inclusive if ``include_to``)."""

    to: float
    include_to: bool
    rule: Rule


@dataclass(frozen=True)
class Piecewise(Rule):
    """Segments in increasing order; the first whose upper end covers x applies."""

    segments: tuple[Segment, ...] = ()

    def _segment(self, x: float) -> Segment:
        for s in self.segments:
            if x < s.to or (s.include_to and x == s.to):
                return s
        return self.segments[-1]

    def _raw(self, x: float) -> float:
        return self._segment(x).rule.evaluate(x)

    def describe(self, y: str, x: str) -> str:
        parts = []
        for s in self.segments:
            text = s.rule.describe(y, x)
            if math.isinf(s.to):
                parts.append(f"{text} above")
            else:
                parts.append(f"{text} for {x} {'<=' if s.include_to else '<'} {s.to:g}")
        return "; ".join(parts)

    def breakpoints(self) -> tuple[float, ...]:
        out: list[float] = []
        for s in self.segments:
            out.extend(s.rule.breakpoints())
            if math.isfinite(s.to):
                out.append(s.to)
        return tuple(out)


# --------------------------------------------------------------------------------------
# the provision


@dataclass(frozen=True)
class AppliesTo:
    load_model: str
    load_effect: str
    limit_state: str


@dataclass(frozen=True)
class Quantity:
    """What the code gives: ``kind`` increment | factor | included, its symbol and unit."""

    kind: str
    symbol: str
    unit: str  # "-" (a fraction or a factor) or "%" (an increment in percent)

    def to_daf(self, value: float) -> float:
        if self.kind == "factor":
            return value
        return 1.0 + (value / 100.0 if self.unit == "%" else value)

    def describe(self) -> str:
        if self.kind == "included":
            return "dynamic amplification included in the load model (no separate value)"
        if self.kind == "factor":
            return f"factor {self.symbol} (DAF = {self.symbol})"
        if self.unit == "%":
            return f"increment {self.symbol} in percent (DAF = 1 + {self.symbol}/100)"
        return f"increment {self.symbol} (DAF = 1 + {self.symbol})"


@dataclass(frozen=True)
class Variable:
    name: str  # one of VARIABLES
    symbol: str
    unit: str
    description: str

    @property
    def si_scale(self) -> float:
        """Size of one ``unit`` in the SI unit ``daf()`` takes (m, Hz, axles)."""
        return VARIABLES[self.name][1][self.unit]

    def label(self) -> str:
        if self.name == "none":
            return "none"
        return f"{self.symbol} [{self.unit}]"


@dataclass(frozen=True)
class ValidRange:
    """Valid range of the variable, in the provision's unit."""

    min: float = -math.inf
    max: float = math.inf
    min_inclusive: bool = True
    max_inclusive: bool = True
    reason: str = ""

    def contains(self, x: float) -> bool:
        lo = x > self.min or (self.min_inclusive and x == self.min)
        hi = x < self.max or (self.max_inclusive and x == self.max)
        return lo and hi

    def describe(self, x: str, unit: str) -> str:
        """E.g. ``f0 >= 2 Hz``, ``L > 0 ft``, ``1 <= n <= 4 axles``."""
        lo_op = ">=" if self.min_inclusive else ">"
        hi_op = "<=" if self.max_inclusive else "<"
        u = f" {unit}" if unit not in ("", "-") else ""
        if math.isfinite(self.min) and math.isfinite(self.max):
            return f"{self.min:g} {'<=' if self.min_inclusive else '<'} {x} {hi_op} {self.max:g}{u}"
        if math.isfinite(self.min):
            return f"{x} {lo_op} {self.min:g}{u}"
        if math.isfinite(self.max):
            return f"{x} {hi_op} {self.max:g}{u}"
        return f"any {x}"


@dataclass(frozen=True)
class StatusRange:
    """A part of the valid range whose confirmation status differs from the provision's."""

    min: float
    max: float
    status: str
    note: str

    def contains(self, x: float) -> bool:
        return self.min < x < self.max


@dataclass(frozen=True)
class Source:
    transcribed_from: str
    status: str
    reference: str
    notes: str = ""


@dataclass(frozen=True)
class Provision:
    """One design-code provision for the dynamic allowance, with its provenance.

    Attributes
    ----------
    id: key used in case files (``[check] codes``) and on the command line
    path: the file it was read from
    code: short name of the code ("AASHTO LRFD"); title: full title; edition
    clause: article/clause; table: table, figure or expression number
    applies_to: load model, load effect and limit state the value is meant for
    quantity: increment | factor | included, its symbol and unit
    variable: what the value depends on, with its unit
    rule: the rule (None when the amplification is included in the load model)
    valid: valid range of the variable (in ``variable.unit``); None without a variable
    source: where it was transcribed from, confirmation status, reference, notes
    status_ranges: parts of the range with a different (weaker) status
    """

    id: str
    path: str
    code: str
    title: str
    edition: str
    clause: str
    table: str
    applies_to: AppliesTo
    quantity: Quantity
    variable: Variable
    rule: Rule | None
    valid: ValidRange | None
    source: Source
    status_ranges: tuple[StatusRange, ...] = ()

    # -- metadata -------------------------------------------------------------------
    @property
    def status(self) -> str:
        """Confirmation status: confirmed | secondary source | unconfirmed."""
        return self.source.status

    @property
    def notes(self) -> str:
        """Notes of the source (what a reader must know besides the value)."""
        return self.source.notes

    @property
    def citation(self) -> str:
        """Title, edition, clause and table, e.g. for the report beside the value."""
        return ", ".join(p for p in (self.title, self.edition, self.clause, self.table) if p)

    @property
    def included(self) -> bool:
        """True when the code includes the amplification in its load model (no value)."""
        return self.quantity.kind == "included"

    def status_at(self, x: float | None) -> str:
        """Status of the value at ``x`` (variable in the provision's unit)."""
        if x is not None:
            for r in self.status_ranges:
                if r.contains(x):
                    return r.status
        return self.status

    # -- evaluation -----------------------------------------------------------------
    def variable_value(self, frequency: float | None = None, span: float | None = None,
                       n_axles: int | None = None, joint_distance: float | None = None
                       ) -> float | None:
        """The provision's variable in its own unit, from SI inputs.

        Raises :class:`NotApplicableError` when the variable it needs is not given.
        """
        name = self.variable.name
        if name == "none":
            return None
        given = {"frequency": frequency, "span": span, "axles": n_axles,
                 "joint_distance": joint_distance}[name]
        if given is None:
            raise NotApplicableError(
                f"{self.id}: needs the {VARIABLES[name][0]} {self.variable.symbol} "
                f"[{self.variable.unit}], which is not given")
        return float(given) / self.variable.si_scale

    def value(self, x: float | None = None) -> float:
        """The code's quantity (increment or factor, in its unit) at ``x`` in the variable's unit.

        Raises :class:`NotApplicableError` outside the valid range or for a load model
        that includes the amplification.
        """
        if self.rule is None:
            raise NotApplicableError(
                f"{self.id}: dynamic amplification is included in the load model "
                f"({self.applies_to.load_model}); there is no separate factor to compare")
        if self.variable.name == "none":
            return self.rule.evaluate(0.0)
        if x is None or not math.isfinite(x):
            raise NotApplicableError(f"{self.id}: needs a finite {self.variable.symbol}")
        assert self.valid is not None
        if self.variable.name == "axles" and x != int(x):
            raise NotApplicableError(f"{self.id}: the number of axles must be whole, got {x:g}")
        if not self.valid.contains(x):
            why = f" ({self.valid.reason})" if self.valid.reason else ""
            raise NotApplicableError(
                f"{self.id}: {self.variable.symbol} = {x:g} {self.variable.unit} is outside the "
                f"valid range {self.valid.describe(self.variable.symbol, self.variable.unit)}"
                f"{why}; not extrapolated")
        return self.rule.evaluate(x)

    def daf(self, frequency: float | None = None, span: float | None = None,
            n_axles: int | None = None, joint_distance: float | None = None) -> float:
        """The code's DAF (1 + increment, or the factor) for a bridge.

        Parameters
        ----------
        frequency: fundamental frequency [Hz]; span: [m]; n_axles: [-];
        joint_distance: distance of the section from an expansion joint [m]

        Raises :class:`NotApplicableError` (with the reason) when the variable is missing,
        outside the valid range, or the amplification is included in the load model.
        """
        if self.rule is None:
            return self.value(None)
        x = self.variable_value(frequency, span, n_axles, joint_distance)
        return self.quantity.to_daf(self.value(x))

    # -- presentation ---------------------------------------------------------------
    def describe_rule(self) -> str:
        if self.rule is None:
            return "none (included in the load model)"
        x = self.variable.symbol if self.variable.name != "none" else "x"
        text = self.rule.describe(self.quantity.symbol, x)
        if self.quantity.unit == "%":
            text += " %" if isinstance(self.rule, Constant) else " (in %)"
        return text

    def to_dict(self) -> dict[str, Any]:
        """Everything in the file, plus the citation (for ``codes show --json``)."""
        d: dict[str, Any] = {
            "id": self.id, "path": self.path, "citation": self.citation,
            "code": {"name": self.code, "title": self.title, "edition": self.edition,
                     "clause": self.clause, "table": self.table},
            "applies_to": vars(self.applies_to).copy(),
            "quantity": vars(self.quantity).copy(),
            "variable": vars(self.variable).copy(),
            "rule": self.describe_rule(),
            "valid": None if self.valid is None else {
                "min": self.valid.min, "max": self.valid.max,
                "min_inclusive": self.valid.min_inclusive,
                "max_inclusive": self.valid.max_inclusive, "reason": self.valid.reason},
            "source": vars(self.source).copy(),
            "status": self.status,
            "status_ranges": [vars(r).copy() for r in self.status_ranges],
        }
        return d


# --------------------------------------------------------------------------------------
# curve for the report (Fig. 17: allowance against fundamental frequency)


def allowance_curve(provision: Provision, frequencies_hz: Sequence[float] | np.ndarray, *,
                    span: float | None = None, n_axles: int | None = None,
                    joint_distance: float | None = None) -> np.ndarray:
    """The provision's DAF at each fundamental frequency [Hz]; NaN where not applicable.

    Span [m], axles and joint distance [m] are held fixed; a provision that needs one of
    them and does not get it, or includes the amplification in its load model, is NaN
    everywhere.
    """
    f = np.asarray(frequencies_hz, dtype=float)
    out = np.full(f.shape, np.nan)
    for i, fi in np.ndenumerate(f):
        try:
            out[i] = provision.daf(frequency=float(fi), span=span, n_axles=n_axles,
                                   joint_distance=joint_distance)
        except NotApplicableError:
            pass
    return out


# --------------------------------------------------------------------------------------
# loading and validation


def _display(path: Path) -> str:
    """The path relative to the working folder when it lies below it, else absolute."""
    try:
        rel = os.path.relpath(path)
    except ValueError:  # another drive on Windows
        return str(path)
    return str(path) if rel.startswith("..") else rel


class _Reader:
    """Typed access to a parsed TOML table, with messages naming file and field."""

    def __init__(self, where: str) -> None:
        self.where = where

    def fail(self, fld: str, msg: str) -> ProvisionError:
        return ProvisionError(f"{self.where}: {fld}: {msg}")

    def table(self, doc: Mapping[str, Any], key: str, prefix: str, allowed: Iterable[str],
              required: bool = True) -> dict[str, Any] | None:
        fld = f"{prefix}{key}"
        if key not in doc:
            if required:
                raise self.fail(fld, "required table is missing")
            return None
        t = doc[key]
        if not isinstance(t, dict):
            raise self.fail(fld, f"must be a table, got {_show(t)}")
        self.no_extra(t, fld + ".", allowed)
        return t

    def no_extra(self, t: Mapping[str, Any], prefix: str, allowed: Iterable[str]) -> None:
        allowed = list(allowed)
        for k in t:
            if k not in allowed:
                raise self.fail(f"{prefix}{k}",
                                f"unknown key (allowed here: {', '.join(allowed)})")

    def text(self, t: Mapping[str, Any], key: str, prefix: str, required: bool = True,
             default: str = "") -> str:
        fld = f"{prefix}{key}"
        if key not in t:
            if required:
                raise self.fail(fld, "required key is missing (a non-empty string)")
            return default
        v = t[key]
        if not isinstance(v, str):
            raise self.fail(fld, f"must be a string, got {_show(v)}")
        if required and not v.strip():
            raise self.fail(fld, "must not be empty (write what the source says, or "
                                 "'not stated in the sources')")
        return v.strip()

    def number(self, t: Mapping[str, Any], key: str, prefix: str, required: bool = True,
               default: float | None = None, allow_inf: bool = False) -> float | None:
        fld = f"{prefix}{key}"
        if key not in t:
            if required:
                raise self.fail(fld, "required key is missing (a number)")
            return default
        v = t[key]
        if isinstance(v, bool) or not isinstance(v, int | float):
            raise self.fail(fld, f"must be a number, got {_show(v)}")
        v = float(v)
        if math.isnan(v) or (math.isinf(v) and not allow_inf):
            raise self.fail(fld, f"must be a finite number, got {v}")
        return v

    def flag(self, t: Mapping[str, Any], key: str, prefix: str, default: bool) -> bool:
        if key not in t:
            return default
        v = t[key]
        if not isinstance(v, bool):
            raise self.fail(f"{prefix}{key}", f"must be true or false, got {_show(v)}")
        return v

    def choice(self, t: Mapping[str, Any], key: str, prefix: str, options: Sequence[str]) -> str:
        fld = f"{prefix}{key}"
        if key not in t:
            raise self.fail(fld, f"required key is missing (one of {_options(options)})")
        v = t[key]
        if v not in options:
            raise self.fail(fld, f"{_show(v)} is not allowed; use one of {_options(options)}")
        return v


def _show(v: Any) -> str:
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def _options(options: Sequence[str]) -> str:
    return ", ".join(repr(o) for o in options)


_RULE_KEYS = {
    "constant": ("value",),
    "table": ("points",),
    "reciprocal": ("a", "b"),
    "logarithmic": ("c0", "c1"),
    "linear-decay": ("a", "b"),
    "piecewise": ("segments",),
}


def _read_rule(r: _Reader, t: Mapping[str, Any], prefix: str, nested: bool) -> Rule:
    forms = [f for f in FORMS if not (nested and f == "piecewise")]
    if "form" not in t:
        raise r.fail(f"{prefix}form", f"required key is missing (one of {_options(forms)})")
    form = t["form"]
    if form not in forms:
        extra = " (piecewise segments cannot nest)" if form == "piecewise" else ""
        raise r.fail(f"{prefix}form", f"{_show(form)} is not a rule form; use one of "
                                      f"{_options(forms)}{extra}")
    extra_keys = ("to", "include_to") if nested else ()
    bounds = () if form == "piecewise" else ("cap", "floor")
    r.no_extra(t, prefix, ("form", *_RULE_KEYS[form], *bounds, *extra_keys))
    cap = r.number(t, "cap", prefix, required=False)
    floor = r.number(t, "floor", prefix, required=False)
    if cap is not None and floor is not None and floor > cap:
        raise r.fail(f"{prefix}floor", f"{floor:g} is above cap {cap:g}")
    kw: dict[str, Any] = {"form": form, "cap": cap, "floor": floor}
    if form == "constant":
        return Constant(value=r.number(t, "value", prefix), **kw)
    if form == "reciprocal":
        return Reciprocal(a=r.number(t, "a", prefix), b=r.number(t, "b", prefix), **kw)
    if form == "logarithmic":
        return Logarithmic(c0=r.number(t, "c0", prefix), c1=r.number(t, "c1", prefix), **kw)
    if form == "linear-decay":
        b = r.number(t, "b", prefix)
        if b == 0:
            raise r.fail(f"{prefix}b", "must not be 0 (value = a*(1 - x/b))")
        return LinearDecay(a=r.number(t, "a", prefix), b=b, **kw)
    if form == "table":
        return Table(points=_read_points(r, t, prefix), **kw)
    # piecewise
    segs = t.get("segments")
    fld = f"{prefix}segments"
    if segs is None:
        raise r.fail(fld, "required: a list of [[rule.segments]] tables with 'to' and a form")
    if not isinstance(segs, list) or not segs or not all(isinstance(s, dict) for s in segs):
        raise r.fail(fld, f"must be a non-empty list of tables, got {_show(segs)}")
    out: list[Segment] = []
    last = -math.inf
    for i, s in enumerate(segs):
        p = f"{fld}[{i}]."
        to = r.number(s, "to", p, allow_inf=True)
        assert to is not None
        if to <= last:
            raise r.fail(f"{p}to", f"{to:g} must be above the previous segment's end {last:g}")
        last = to
        out.append(Segment(to=to, include_to=r.flag(s, "include_to", p, True),
                           rule=_read_rule(r, s, p, nested=True)))
    return Piecewise(segments=tuple(out), **kw)


def _read_points(r: _Reader, t: Mapping[str, Any], prefix: str) -> tuple[tuple[float, float], ...]:
    fld = f"{prefix}points"
    pts = t.get("points")
    if pts is None:
        raise r.fail(fld, "required key is missing (a list of [x, y] pairs)")
    if not isinstance(pts, list) or len(pts) < 2:
        raise r.fail(fld, f"must be a list of at least two [x, y] pairs, got {_show(pts)}")
    out: list[tuple[float, float]] = []
    for i, p in enumerate(pts):
        if (not isinstance(p, list) or len(p) != 2
                or any(isinstance(c, bool) or not isinstance(c, int | float) for c in p)):
            raise r.fail(f"{fld}[{i}]", f"must be a pair of numbers [x, y], got {_show(p)}")
        x, y = float(p[0]), float(p[1])
        if math.isnan(x) or math.isnan(y) or math.isinf(y) or x == -math.inf:
            raise r.fail(f"{fld}[{i}]", f"must be finite (x may be inf in the last point), "
                                        f"got {_show(p)}")
        if out and x <= out[-1][0]:
            raise r.fail(f"{fld}[{i}]", f"x = {x:g} must be above the previous x = "
                                        f"{out[-1][0]:g} (points in increasing x)")
        out.append((x, y))
    for i, (x, _) in enumerate(out[:-1]):
        if math.isinf(x):
            raise r.fail(f"{fld}[{i}]", "x = inf is allowed only in the last point")
    if math.isinf(out[-1][0]) and out[-1][1] != out[-2][1]:
        raise r.fail(f"{fld}[{len(out) - 1}]",
                     f"a last point at x = inf continues a constant: its y must equal the "
                     f"previous y = {out[-2][1]:g}, got {out[-1][1]:g}")
    return tuple(out)


def _check_domain(r: _Reader, rule: Rule, valid: ValidRange, prefix: str) -> None:
    """The rule must be defined over the whole valid range; a table must cover it."""
    lo, hi = valid.min, valid.max
    if isinstance(rule, Table):
        x0, x1 = rule.points[0][0], rule.points[-1][0]
        if x0 > lo or x1 < hi:
            raise r.fail(f"{prefix}points",
                         f"cover {x0:g}..{x1:g} but the valid range is {lo:g}..{hi:g}; the "
                         "table must span the valid range (add a last point [inf, y] for a "
                         "constant tail, or narrow [valid])")
    elif isinstance(rule, Logarithmic):
        if lo < 0 or (lo == 0 and valid.min_inclusive):
            raise r.fail("valid.min", f"{lo:g}: the logarithmic form needs x > 0 over the "
                                      "whole valid range")
    elif isinstance(rule, Reciprocal):
        if rule.b + lo < 0 or (rule.b + lo == 0 and valid.min_inclusive):
            raise r.fail(f"{prefix}b", f"{rule.b:g}: a/(b + x) must stay finite over the "
                                       f"valid range (b + x > 0 from x = {lo:g})")
    elif isinstance(rule, Piecewise):
        if rule.segments[-1].to < hi:
            raise r.fail(f"{prefix}segments[{len(rule.segments) - 1}].to",
                         f"{rule.segments[-1].to:g}: the segments must reach the end of the "
                         f"valid range {hi:g} (use to = inf)")
        start = lo
        for i, s in enumerate(rule.segments):
            seg_valid = ValidRange(min=start, max=s.to,
                                   min_inclusive=valid.min_inclusive if i == 0 else False)
            _check_domain(r, s.rule, seg_valid, f"{prefix}segments[{i}].")
            start = s.to


def _sample_points(rule: Rule, valid: ValidRange | None) -> list[float]:
    if valid is None:
        return [0.0]
    lo, hi = valid.min, valid.max
    xs = [x for x in rule.breakpoints() if valid.contains(x)]
    for x in (lo, hi):
        if math.isfinite(x) and valid.contains(x):
            xs.append(x)
    a = lo if math.isfinite(lo) else min([0.0, *xs])
    b = hi if math.isfinite(hi) else max([a + 100.0, *[2 * x for x in xs]])
    xs.extend(np.linspace(a, b, 41)[1:-1].tolist())
    return sorted(x for x in set(xs) if valid.contains(x))


def _parse(doc: Mapping[str, Any], path: Path) -> Provision:
    r = _Reader(_display(path))
    r.no_extra(doc, "", ("id", "format", "code", "applies_to", "quantity", "variable", "valid",
                         "rule", "source", "status_range"))
    fmt = doc.get("format")
    if fmt != FORMAT_VERSION:
        raise r.fail("format", f"{_show(fmt)} is not supported; this vbicheck reads "
                               f"format = {FORMAT_VERSION}")
    pid = r.text(doc, "id", "")
    if not _ID_RE.match(pid):
        raise r.fail("id", f"{pid!r}: use lower-case letters, digits, '.', '-' and '_'")
    if pid != path.stem:
        raise r.fail("id", f"{pid!r} must equal the file name {path.stem!r} (one file per "
                           f"provision: rename the file to {pid}.toml)")

    code = r.table(doc, "code", "", ("name", "title", "edition", "clause", "table"))
    assert code is not None
    names = {k: r.text(code, k, "code.") for k in ("name", "title", "edition", "clause", "table")}

    at = r.table(doc, "applies_to", "", ("load_model", "load_effect", "limit_state"))
    assert at is not None
    applies = AppliesTo(*(r.text(at, k, "applies_to.")
                          for k in ("load_model", "load_effect", "limit_state")))

    q = r.table(doc, "quantity", "", ("kind", "symbol", "unit"))
    assert q is not None
    kind = r.choice(q, "kind", "quantity.", QUANTITY_KINDS)
    if kind == "included":
        qsym = r.text(q, "symbol", "quantity.", required=False, default="-") or "-"
        qunit = r.text(q, "unit", "quantity.", required=False, default="-") or "-"
    else:
        qsym = r.text(q, "symbol", "quantity.")
        qunit = r.choice(q, "unit", "quantity.", ("-", "%") if kind == "increment" else ("-",))
    quantity = Quantity(kind=kind, symbol=qsym, unit=qunit)

    v = r.table(doc, "variable", "", ("name", "symbol", "unit", "description"))
    assert v is not None
    vname = r.choice(v, "name", "variable.", tuple(VARIABLES))
    if vname == "none":
        variable = Variable("none", r.text(v, "symbol", "variable.", required=False),
                            r.text(v, "unit", "variable.", required=False) or "-",
                            r.text(v, "description", "variable.", required=False)
                            or VARIABLES["none"][0])
        if variable.unit not in VARIABLES["none"][1]:
            raise r.fail("variable.unit", f"{variable.unit!r}: a provision without a variable "
                                          "has no unit (leave it out)")
    else:
        units = tuple(VARIABLES[vname][1])
        variable = Variable(vname, r.text(v, "symbol", "variable."),
                            r.choice(v, "unit", "variable.", units),
                            r.text(v, "description", "variable."))

    # rule and valid range
    rule: Rule | None = None
    valid: ValidRange | None = None
    rt = doc.get("rule")
    vt = doc.get("valid")
    if kind == "included":
        for key, t in (("rule", rt), ("valid", vt)):
            if t is not None:
                raise r.fail(key, "a provision whose dynamic amplification is included in "
                                  "the load model has no rule or valid range (remove it)")
        if vname != "none":
            raise r.fail("variable.name", f"{vname!r}: an included provision has no variable "
                                          "(use 'none')")
    else:
        if rt is None:
            raise r.fail("rule", "required table is missing (form = one of "
                                 f"{_options(FORMS)})")
        if not isinstance(rt, dict):
            raise r.fail("rule", f"must be a table, got {_show(rt)}")
        rule = _read_rule(r, rt, "rule.", nested=False)
        if vname == "none":
            if vt is not None:
                raise r.fail("valid", "a provision without a variable has no valid range")
            if not isinstance(rule, Constant):
                raise r.fail("rule.form", f"{rule.form!r}: a provision without a variable "
                                          "must be 'constant'")
        else:
            if vt is None:
                raise r.fail("valid", "required table is missing (min, max of "
                                      f"{variable.symbol} in {variable.unit}); outside it the "
                                      "provision is not applicable")
            if not isinstance(vt, dict):
                raise r.fail("valid", f"must be a table, got {_show(vt)}")
            r.no_extra(vt, "valid.", ("min", "max", "min_inclusive", "max_inclusive", "reason"))
            lo = r.number(vt, "min", "valid.")
            hi = r.number(vt, "max", "valid.", allow_inf=True)
            assert lo is not None and hi is not None
            if hi <= lo:
                raise r.fail("valid.max", f"{hi:g} must be above valid.min = {lo:g}")
            if vname in ("frequency", "span", "joint_distance", "axles") and lo < 0:
                raise r.fail("valid.min", f"{lo:g}: the {VARIABLES[vname][0]} cannot be negative")
            valid = ValidRange(lo, hi, r.flag(vt, "min_inclusive", "valid.", True),
                               r.flag(vt, "max_inclusive", "valid.", True),
                               r.text(vt, "reason", "valid.", required=False))
            _check_domain(r, rule, valid, "rule.")

    s = r.table(doc, "source", "", ("transcribed_from", "status", "reference", "notes"))
    assert s is not None
    source = Source(transcribed_from=r.text(s, "transcribed_from", "source."),
                    status=r.choice(s, "status", "source.", STATUSES),
                    reference=r.text(s, "reference", "source."),
                    notes=r.text(s, "notes", "source.", required=False))

    ranges: list[StatusRange] = []
    srs = doc.get("status_range", [])
    if not isinstance(srs, list) or not all(isinstance(x, dict) for x in srs):
        raise r.fail("status_range", "must be a list of [[status_range]] tables")
    for i, t in enumerate(srs):
        p = f"status_range[{i}]."
        r.no_extra(t, p, ("min", "max", "status", "note"))
        if valid is None:
            raise r.fail(f"status_range[{i}]", "needs a variable with a valid range")
        lo = r.number(t, "min", p)
        hi = r.number(t, "max", p, allow_inf=True)
        assert lo is not None and hi is not None
        if hi <= lo:
            raise r.fail(f"{p}max", f"{hi:g} must be above min = {lo:g}")
        ranges.append(StatusRange(lo, hi, r.choice(t, "status", p, STATUSES),
                                  r.text(t, "note", p)))

    prov = Provision(id=pid, path=str(path), code=names["name"], title=names["title"],
                     edition=names["edition"], clause=names["clause"], table=names["table"],
                     applies_to=applies, quantity=quantity, variable=variable, rule=rule,
                     valid=valid, source=source, status_ranges=tuple(ranges))
    if rule is not None:
        lo_daf, hi_daf = DAF_SANITY
        for x in _sample_points(rule, valid):
            d = quantity.to_daf(rule.evaluate(x))
            if not (lo_daf <= d <= hi_daf):
                at_x = f" at {variable.symbol} = {x:g} {variable.unit}" if valid else ""
                raise r.fail("rule", f"gives DAF {d:g}{at_x}; a dynamic allowance lies in "
                                     f"{lo_daf:g}..{hi_daf:g} (is quantity.kind/unit right? "
                                     f"kind = {kind!r}, unit = {qunit!r})")
    return prov


@lru_cache(maxsize=512)
def _load_file(path: str, mtime_ns: int, size: int) -> Provision:
    p = Path(path)
    where = _display(p)
    try:
        text = p.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProvisionError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ProvisionError(f"{where}: cannot be read ({exc.strerror})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProvisionError(f"{where}: not valid TOML: {exc}") from None
    return _parse(doc, p)


def load_file(path: str | Path) -> Provision:
    """Read and validate one provision file."""
    p = Path(path).resolve()
    try:
        st = p.stat()
    except OSError:
        raise ProvisionError(f"{_display(p)}: no such provision file") from None
    return _load_file(str(p), st.st_mtime_ns, st.st_size)


def _folders(codes_dirs: Iterable[str | Path]) -> list[Path]:
    out = [codes_dir()]
    for d in codes_dirs:
        p = Path(d)
        if not p.is_dir():
            raise ProvisionError(f"--codes-dir {d}: not a folder of provision files "
                                 "(<code>/<edition>/<id>.toml, see codes/README.md)")
        if p.resolve() not in [q.resolve() for q in out]:
            out.append(p)
    return out


def load_provisions(codes_dirs: Iterable[str | Path] = ()) -> dict[str, Provision]:
    """All provisions: the shipped ones plus those in ``codes_dirs``, sorted by id.

    Every ``*.toml`` below each folder is a provision file. An id defined twice is an error
    naming both files.
    """
    found: dict[str, Provision] = {}
    for folder in _folders(codes_dirs):
        for f in sorted(folder.rglob("*.toml")):
            prov = load_file(f)
            if prov.id in found:
                raise ProvisionError(
                    f"{_display(Path(prov.path))}: id: {prov.id!r} is already defined in "
                    f"{_display(Path(found[prov.id].path))}; give the provision a new id "
                    "(and file name)")
            found[prov.id] = prov
    return dict(sorted(found.items()))


def unknown_id_message(pid: str, valid: Iterable[str], what: str = "code provision") -> str:
    return f"unknown {what} {pid!r}; valid ids: {', '.join(valid)}"


def get_provision(pid: str, codes_dirs: Iterable[str | Path] = ()) -> Provision:
    """One provision by id; an unknown id raises :class:`ProvisionError` listing the valid ids."""
    provs = load_provisions(codes_dirs)
    try:
        return provs[pid]
    except KeyError:
        raise ProvisionError(unknown_id_message(pid, provs)) from None


__all__ = [
    "DAF_SANITY", "FORMS", "QUANTITY_KINDS", "STATUSES", "VARIABLES", "AppliesTo",
    "Provision", "Quantity", "Rule", "Source", "StatusRange", "ValidRange", "Variable",
    "allowance_curve", "get_provision", "load_file", "load_provisions", "unknown_id_message",
]
