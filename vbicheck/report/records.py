"""What the report contexts are given besides the result: provision metadata, figures, date."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from ..provisions.model import SIGNABLE_STATUSES, needs_verification

#: Statuses a reader need not verify before signing (the provisions' one rule).
CODE_TEXT_STATUSES = SIGNABLE_STATUSES


@dataclass(frozen=True)
class ProvisionInfo:
    """What the report says about one provision (from :mod:`vbicheck.provisions`).

    Attributes
    ----------
    id, code, edition, clause, table : str
        The citation, most specific last (``code`` is the code's name).
    status : str
        How well the value is confirmed.
    source : str
        Where the value was transcribed from.
    citation : str
        One line (title, edition, clause, table).
    effects : tuple of str
        The load effects the provision covers ("moment", "shear", "deflection",
        "reaction"); empty when the provision file does not say.
    scope : str
        "global" | "local" | "" (not stated).
    load_model : str
        The load model the value is meant for.
    load_effect : str
        The file's own words on the load effect.
    superseded_by : str
        The edition (or provision) that replaced this one, "" when current.
    checked_in_code_text : bool
        True only when the value was checked against the code text.
    """

    id: str
    code: str = ""
    edition: str = ""
    clause: str = ""
    status: str = ""
    source: str = ""
    citation: str = ""
    table: str = ""
    effects: tuple[str, ...] = ()
    scope: str = ""
    load_model: str = ""
    load_effect: str = ""
    superseded_by: str = ""
    checked_in_code_text: bool = False

    @property
    def name(self) -> str:
        """Code and edition as a reader names them: ``AASHTO LRFD 9th ed. (2020)``,
        ``AS 5100.2 (2004)``, ``IRC 6 (edition not stated in the sources)``; the id when the
        code is not known."""
        if not self.code:
            return self.id
        if not self.edition:
            return self.code
        # a year, or a note standing for one ("edition not stated in the sources"), in
        # parentheses: "IRC 6 edition not stated ..." read as one phrase in a banner
        if self.edition.replace(" ", "").isdigit() or self.edition.startswith("edition "):
            return f"{self.code} ({self.edition})"
        return f"{self.code} {self.edition}"

    @property
    def code_citation(self) -> str:
        """Code, edition, clause and table: ``AASHTO LRFD 9th ed. (2020), Art. 3.6.2.1,
        Table 3.6.2.1-1`` (the citation a checker looks up)."""
        parts = [p for p in (self.name if self.code else "", self.clause, self.table) if p]
        return ", ".join(parts) if parts else (self.citation or self.id)

    @property
    def needs_verification(self) -> bool:
        """True when the value must be verified against the code text before signing:
        :func:`vbicheck.provisions.needs_verification` of its status (every value not
        ``confirmed``), unless it was checked in the code text itself."""
        return not self.checked_in_code_text and needs_verification(self.status)

    @property
    def short_citation(self) -> str:
        """Code, edition and clause, e.g. ``AASHTO LRFD, 9th ed. (2020), Art. 3.6.2.1``."""
        parts = [p for p in (self.code, self.edition, self.clause) if p]
        return ", ".join(parts) if parts else (self.citation or self.id)


@dataclass(frozen=True)
class FigureInput:
    """One rendered figure handed to the context: its key and its SVG text."""

    key: str
    svg: str


@dataclass(frozen=True)
class ReportEnvironment:
    """Facts about the run that are not in the result: date printed and library versions."""

    date: str
    versions: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class ProvisionCurve:
    """A provision's allowance against the bridge fundamental frequency, for the figures.

    Attributes
    ----------
    code : str
        Provision id.
    label : str
        Its name, :attr:`ProvisionInfo.name`.
    frequencies : array_like
        Bridge fundamental frequencies. [Hz]
    values : array_like
        The allowance, NaN outside the valid range. [-]
    """

    code: str
    label: str
    frequencies: Any
    values: Any


def speeds_in_kmh(case: Any) -> bool:
    """True when the case file gave its speeds in km/h (``analysis.speeds_kmh``): the report
    then shows km/h beside m/s in its tables and figures."""
    doc = getattr(case, "document", None)
    analysis = doc.get("analysis") if isinstance(doc, Mapping) else None
    return isinstance(analysis, Mapping) and analysis.get("speeds_kmh") is not None


def roughest_valid_surface(result: Any) -> str | None:
    """The label of the roughest surface class without lift-off at any speed (else the
    roughest; None without surfaces): the class the figure of every effect's DAF draws and
    its caption names."""
    order = sorted(result.case.surfaces, key=lambda s: -s.coefficient)
    lifted = {r.surface for r in result.rows if getattr(r, "lift_off", False)}
    return next((s.label for s in order if s.label not in lifted),
                order[0].label if order else None)


__all__ = ["CODE_TEXT_STATUSES", "FigureInput", "ProvisionCurve", "ProvisionInfo",
           "ReportEnvironment", "roughest_valid_surface", "speeds_in_kmh"]
