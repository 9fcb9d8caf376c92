"""A validated case: the core objects a case file describes, and where it came from."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..core.bridge import Bridge
from ..core.settings import AnalysisSettings
from ..core.surface import Roughness
from ..core.vehicle import Vehicle

#: Speeds analysed when a case gives none [m/s].
DEFAULT_SPEEDS = (15.0, 25.0, 35.0)


@dataclass(frozen=True, eq=False)
class SurfaceCase:
    """One surface condition: a label and its roughness coefficient ``Sd(Omega0)`` [m^3]."""

    label: str
    coefficient: float


@dataclass(frozen=True)
class CheckSpec:
    """Which provisions to check against and which DAF they compare."""

    codes: tuple[str, ...] = ("aashto-lrfd", "as5100.2", "sia160")
    effect: str = "deflection"


@dataclass(frozen=True)
class ProjectInfo:
    """The case's ``[project]`` table: every field free text, empty when not given.

    Attributes
    ----------
    date : str
        ISO date ``YYYY-MM-DD`` (validated), or empty.
    """

    project: str = ""
    structure: str = ""
    client: str = ""
    document_number: str = ""
    revision: str = ""
    prepared_by: str = ""
    checked_by: str = ""
    approved_by: str = ""
    date: str = ""


@dataclass(frozen=True, eq=False)
class Case:
    """A validated case: core objects plus where it came from.

    Attributes
    ----------
    speeds : tuple of float
        Vehicle speeds. [m/s]
    source : str
        The file (or ``"<string>"``) the case was read from.
    sha256 : str
        SHA-256 of the file's bytes.
    document : dict
        The parsed TOML document, as written.
    project : ProjectInfo
        The ``[project]`` table (empty fields when absent).
    """

    title: str
    bridge: Bridge
    vehicle: Vehicle
    surfaces: tuple[SurfaceCase, ...]
    roughness: Roughness
    speeds: tuple[float, ...]
    settings: AnalysisSettings
    check: CheckSpec
    class_value: str
    source: str
    sha256: str
    document: dict[str, Any]
    project: ProjectInfo = ProjectInfo()
