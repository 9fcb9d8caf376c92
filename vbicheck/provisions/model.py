"""A provision and its parts: the schema of a provision file and :class:`Provision`.

The parts are frozen :class:`msgspec.Struct` types (:class:`.rules.Part`), validated
strictly by :func:`.rules.parse` (a number in quotes, ``1`` for ``true`` or an unknown key
are errors); the loader (:mod:`.loading`) adds the checks that need several fields and
turns every error into one line naming file and field.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Any, Literal

import msgspec
from msgspec import Meta

from ..errors import NotApplicableError
from ..quantities import EFFECT_KINDS, VARIABLES
from .rules import Constant, Finite, Flag, Interval, Num, Part, Rule, Text

FORMAT_VERSION = 2
FORMATS = (1, 2)  # format 1: no effects / scope / per-effect rules (read with defaults)

STATUSES = ("confirmed", "secondary source", "unconfirmed")
"""Confirmation status of a provision (see codes/README.md):

- ``confirmed``: found in two or more independent sources (or checked in the code text);
- ``secondary source``: one source found (named in ``source.transcribed_from``);
- ``unconfirmed``: recalled only, not found in any source: treat as unverified.
"""

QUANTITY_KINDS = ("increment", "factor", "included")
SCOPES = ("global", "local")

Status = Literal["confirmed", "secondary source", "unconfirmed"]


#: Statuses whose value a reader need not verify against the code text before signing.
SIGNABLE_STATUSES = frozenset({"confirmed", "code text", "confirmed in the code text"})

#: What a reader must do with a value that is not confirmed.
VERIFY_TEXT = "verify against the code text before signing"


def needs_verification(status: str | None) -> bool:
    """True when a value of this status must be verified against the code text before a
    report is signed: every value that is not ``confirmed`` (codes/README.md, "Status and
    confidence marks"). The one rule of the console warnings and of the report."""
    return (status or "").strip().lower() not in SIGNABLE_STATUSES


def weakest(*statuses: str) -> str:
    """The weakest of the statuses (unconfirmed < secondary source < confirmed)."""
    return max(statuses, key=STATUSES.index)


class CodeTable(Part, kw_only=True):
    name: Text
    title: Text
    edition: Text
    clause: Text
    table: Text
    superseded_by: Text = ""
    superseded_note: Text = ""


class AppliesTo(Part, kw_only=True):
    """What the value is meant for: load model, effect (text), limit state, and in machine
    form the effect kinds it covers, global or local scope, and how sure that is."""

    load_model: Text
    load_effect: Text
    limit_state: Text
    effects: tuple[Literal["deflection", "moment", "shear", "reaction"], ...] = ()
    scope: Literal["global", "local"] = "global"
    effects_status: Status = "unconfirmed"
    effects_source: Text = ""


class Quantity(Part, kw_only=True):
    """What the code gives: ``kind`` increment | factor | included, its symbol and unit."""

    kind: Literal["increment", "factor", "included"]
    symbol: Text = "-"
    unit: Literal["-", "%"] = "-"

    def to_daf(self, value: float) -> float:
        """DAF from the code's value: the factor, or 1 + increment (in % or a fraction)."""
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


class Variable(Part, kw_only=True):
    name: Literal["none", "frequency", "span", "axles", "joint_distance"]
    symbol: Text = ""
    unit: Text = "-"
    description: Text = ""

    @property
    def spec(self):
        """The registry entry (:data:`vbicheck.quantities.VARIABLES`)."""
        return VARIABLES[self.name]

    @property
    def si_scale(self) -> float:
        """Size of one ``unit`` in the SI unit ``daf()`` takes (m, Hz, axles)."""
        return self.spec.units[self.unit]

    def label(self) -> str:
        if self.name == "none":
            return "none"
        return f"{self.symbol} [{self.unit}]"


class ValidRange(Part, kw_only=True):
    """Valid range of the variable, in the provision's unit."""

    min: Finite
    max: Num
    min_inclusive: Flag = True
    max_inclusive: Flag = True
    reason: Text = ""

    @property
    def interval(self) -> Interval:
        return Interval(lo=self.min, hi=self.max, lo_closed=self.min_inclusive,
                        hi_closed=self.max_inclusive)

    def contains(self, x: float) -> bool:
        return self.interval.contains(x)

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


class StatusRange(Part, kw_only=True):
    """A part of the valid range whose confirmation status differs (open: min < x < max)."""

    min: Finite
    max: Num
    status: Status
    note: Text

    def contains(self, x: float) -> bool:
        return self.min < x < self.max


TAKES = {
    "none": ("value",),
    "frequency": ("mode-1", "mode-2", "mode-3", "mode-4", "mode-5", "none"),
    "span": ("span", "mean-adjacent-spans", "loaded-length", "none"),
    "axles": ("vehicle", "axles-on-influence-line", "none"),
    "joint_distance": ("given", "none"),
}
"""How a per-effect rule may take each variable (``none``: not applicable, with reason)."""

PLACE_SELECTORS = ("span", "support", "end-support", "interior-support", "x")


class PerEffect(Part, kw_only=True):
    """How the code takes the variable for some effects (``[[per_effect]]``).

    ``effects`` are selectors ``kind`` or ``kind:place`` with place one of
    :data:`PLACE_SELECTORS`; ``take`` one of :data:`TAKES` for the variable; ``status``
    says how sure the rule is for a bridge of more than one span (a single span uses the
    provision's own status); ``source`` cites the clause and where it was read.
    """

    effects: Annotated[tuple[Text, ...], Meta(min_length=1)]
    take: Text
    status: Status
    source: Text
    reason: Text = ""

    def matches(self, kind: str, place: str, end_support: bool) -> bool:
        for sel in self.effects:
            k, _, p = sel.partition(":")
            if k != kind:
                continue
            if (not p or p == place
                    or (place == "support" and p == ("end-support" if end_support
                                                     else "interior-support"))):
                return True
        return False


class Source(Part, kw_only=True):
    transcribed_from: Text
    status: Status
    reference: Text = ""
    mark: Literal["C2", "C1", "R", "code text"] | None = None
    confidence: Text = ""
    notes: Text = ""


MARKS = {"confirmed": ("C2", "code text"), "secondary source": ("C1",),
         "unconfirmed": ("R",)}
"""Confidence mark allowed with each status: nothing is confirmed that is not."""


class ProvisionFile(Part, kw_only=True):
    """The whole file, as written (see codes/README.md)."""

    format: int
    id: Text
    code: CodeTable
    applies_to: AppliesTo
    quantity: Quantity
    variable: Variable
    valid: ValidRange | None = None
    rule: Rule | None = None
    source: Source
    status_range: tuple[StatusRange, ...] = ()
    per_effect: tuple[PerEffect, ...] = ()


@dataclass(frozen=True)
class Provision:
    """One design-code provision for the dynamic allowance, with its provenance.

    Attributes
    ----------
    id : str
        Key used in case files (``[check] codes``) and on the command line.
    path : str
        The file it was read from.
    code, title, edition, clause, table : str
        Short name of the code ("AASHTO LRFD"), full title, edition, clause and table
        (or figure, expression).
    applies_to : AppliesTo
        Load model, effects covered (text and machine-readable), scope, limit state.
    quantity : Quantity
        increment | factor | included, its symbol and unit.
    variable : Variable
        What the value depends on, with its unit.
    rule : Rule or None
        The rule (None when the amplification is included in the load model).
    valid : ValidRange or None
        Valid range of the variable (in ``variable.unit``); None without a variable.
    source : Source
        Where it was transcribed from, confirmation status and mark, notes.
    status_ranges : tuple of StatusRange
        Parts of the range with a different (weaker) status.
    per_effect : tuple of PerEffect
        How the code takes the variable per effect, in order (first match applies).
    superseded_by : str
        Id of the provision of the edition that replaced this one ("" when current).
    superseded_note : str
        Where the supersession is stated.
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
    rule: Any
    valid: ValidRange | None
    source: Source
    status_ranges: tuple[StatusRange, ...] = ()
    per_effect: tuple[PerEffect, ...] = ()
    superseded_by: str = ""
    superseded_note: str = ""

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

    @property
    def effects(self) -> tuple[str, ...]:
        """Load-effect kinds the provision covers (of deflection, moment, shear, reaction)."""
        return self.applies_to.effects

    @property
    def scope(self) -> str:
        """``global`` (effects of the whole span) or ``local`` (deck, joints, one wheel)."""
        return self.applies_to.scope

    @property
    def load_model(self) -> str:
        """The load model the value is meant for."""
        return self.applies_to.load_model

    @property
    def local_effects(self) -> str:
        """What a local-effect provision is for, in a note: its load effect (left out where
        the file gives only the code's generic "action under consideration") and its load
        model, e.g. "force effects on deck joints; load model HL-93 design truck or design
        tandem"."""
        effect = self.applies_to.load_effect
        model = f"load model {self.load_model}"
        return model if not effect or effect.startswith("action under") else f"{effect}; {model}"

    def covers(self, effect_name: str) -> bool:
        """True when the provision covers the effect ``<kind>:<place>`` (or a bare kind)."""
        from ..quantities import parse_effect

        kind = effect_name if effect_name in EFFECT_KINDS else parse_effect(effect_name).kind
        return kind in self.effects

    def status_at(self, x: float | None) -> str:
        """Status of the value at ``x`` (variable in the provision's unit)."""
        if x is not None:
            for r in self.status_ranges:
                if r.contains(x):
                    return r.status
        return self.status

    # -- evaluation at a given variable -----------------------------------------------
    def variable_value(self, frequency: float | None = None, span: float | None = None,
                       n_axles: int | None = None, joint_distance: float | None = None
                       ) -> float | None:
        """The provision's variable in its own unit, from SI inputs (Hz, m, axles, m).

        Raises :class:`NotApplicableError` when the variable it needs is not given.
        """
        name = self.variable.name
        if name == "none":
            return None
        given = {"frequency": frequency, "span": span, "n_axles": n_axles,
                 "joint_distance": joint_distance}[self.variable.spec.keyword]
        if given is None:
            raise NotApplicableError(
                f"{self.id}: needs the {self.variable.spec.description} "
                f"{self.variable.symbol} [{self.variable.unit}], which is not given")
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
        """The code's DAF (1 + increment, or the factor) at the given variable.

        Parameters
        ----------
        frequency : float, optional
            Bridge frequency the provision uses [Hz].
        span : float, optional
            Span or loaded length [m].
        n_axles : int, optional
            Number of axles [-].
        joint_distance : float, optional
            Distance of the section from an expansion joint [m].

        Raises :class:`NotApplicableError` (with the reason) when the variable is missing,
        outside the valid range, or the amplification is included in the load model.
        For a whole bridge and a named load effect use :func:`vbicheck.provisions.evaluate`.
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
        return {
            "id": self.id, "path": self.path, "citation": self.citation,
            "code": {"name": self.code, "title": self.title, "edition": self.edition,
                     "clause": self.clause, "table": self.table,
                     "superseded_by": self.superseded_by,
                     "superseded_note": self.superseded_note},
            "applies_to": _dump(self.applies_to),
            "quantity": _dump(self.quantity),
            "variable": _dump(self.variable),
            "rule": self.describe_rule(),
            "valid": None if self.valid is None else _dump(self.valid),
            "source": _dump(self.source),
            "status": self.status,
            "status_ranges": [_dump(r) for r in self.status_ranges],
            "per_effect": [_dump(r) for r in self.per_effect],
            "superseded_by": self.superseded_by or None,
        }


def _dump(part: Part) -> dict[str, Any]:
    """A part as plain data, its fields in order (tuples as lists, as JSON has them)."""
    return {k: list(v) if isinstance(v, tuple) else v
            for k, v in msgspec.structs.asdict(part).items()}
