"""What the report contexts are given besides the result: provision metadata, figures, date."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field


@dataclass(frozen=True)
class ProvisionInfo:
    """What the report says about one provision (from :mod:`vbicheck.provisions`).

    Attributes: id, code (name), edition, clause, status (how well the value is
    confirmed), source (where it was transcribed from), citation (one line:
    title, edition, clause, table).
    """

    id: str
    code: str = ""
    edition: str = ""
    clause: str = ""
    status: str = ""
    source: str = ""
    citation: str = ""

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


__all__ = ["FigureInput", "ProvisionInfo", "ReportEnvironment"]
