"""A validated case: the core objects a case file describes, and where it came from."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..core.bridge import ModalBridge as Bridge
from ..core.settings import AnalysisSettings
from ..core.surface import Roughness, Tabulated
from ..core.vehicle import Vehicle
from ..profiles.surfaces import SurfaceFile

#: Speeds analysed when a case gives none [m/s].
DEFAULT_SPEEDS = (15.0, 25.0, 35.0)


@dataclass(frozen=True, eq=False)
class SurfaceCase:
    """One surface condition: a label and its roughness coefficient ``Sd(Omega0)`` [m^3];
    ``spectrum`` a tabulated shape of its own (a measured or given PSD) or None for the
    case's power law."""

    label: str
    coefficient: float
    spectrum: Tabulated | None = None


@dataclass(frozen=True)
class CheckSpec:
    """Which provisions to check against and which DAF they compare; the defaults are a
    case file's without a ``[check]`` table (the schema takes them from here)."""

    codes: tuple[str, ...] = ("aashto-lrfd", "as5100.2-2017-m1600", "sia160")
    effect: str = "auto"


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
    speeds_in_kmh : bool
        True when the case gave ``speeds_kmh``: outputs show km/h beside m/s.
    surface_files : tuple of SurfaceFile
        Profile and PSD files the case refers to (name, role, SHA-256); ``sha256``
        then covers them too.
    profiles : tuple of dict
        The classification record of each ``[surface] profiles`` file.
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
    speeds_in_kmh: bool = False
    surface_files: tuple[SurfaceFile, ...] = ()
    profiles: tuple[dict, ...] = ()

    def spectrum_shapes(self) -> list[Tabulated | None]:
        """The distinct spectrum shapes of the surfaces, in order (None: the power law).
        The random part runs once per shape: ``sigma ~ sqrt(Sd)`` holds only within one."""
        out: list[Tabulated | None] = []
        for s in self.surfaces:
            if s.spectrum not in out:
                out.append(s.spectrum)
        return out or [None]


def provenance(case: Case) -> dict[str, Any]:
    """What every JSON of a case starts with: the vbicheck version, the SHA-256 of the
    case (and of the files it names) and its title."""
    from .. import __version__

    return {"vbicheck_version": __version__, "case_sha256": case.sha256, "title": case.title}
