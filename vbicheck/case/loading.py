"""Reading and parsing case files into validated :class:`~vbicheck.case.objects.Case` objects.

As pvlib splits its readers, :func:`read_case` reads a path and
:func:`parse_case` parses text or bytes already in memory;
:func:`load_case` is the name the rest of vbicheck (and its users) know.
A case is validated completely before anything is computed: the schema, the
plausibility of bridge and vehicle, the cost guard and the provision ids.
"""

from __future__ import annotations

import hashlib
import tomllib
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from ..core.bridge import make_bridge
from ..core.settings import AnalysisSettings
from ..core.surface import Roughness, class_coefficient
from ..errors import CaseFileError, ProvisionError, VbiCheckError
from ..limits import MAX_FILE_BYTES
from ..profiles.surfaces import case_hash, file_surfaces
from ..safeio import UnreadableFileError, read_capped
from .cost import check_cost
from .guards import check_codes, check_plausible
from .messages import one_line, one_line_error, toml_error
from .objects import DEFAULT_SPEEDS, Case, CheckSpec, ProjectInfo, SurfaceCase
from .schema import CASE_VOCABULARY, CaseModel
from .vehicle_schema import build_convoy, build_vehicle, expand_document


def expand_presets(doc: Any, source: str = "<string>") -> Any:
    """The document with every vehicle ``preset`` filled in from the library (keys given
    beside it override the preset's); an unknown preset is one :class:`CaseFileError`."""
    try:
        return expand_document(doc)
    except VbiCheckError as exc:
        raise CaseFileError(source, one_line(str(exc))) from None


def validate_document(doc: Any, source: str = "<string>") -> CaseModel:
    """Validate a parsed TOML document against the case schema (presets filled in)."""
    if not isinstance(doc, dict):
        raise CaseFileError(source, "a case file is a TOML table")
    try:
        return CaseModel.model_validate(expand_presets(doc, source))
    except ValidationError as exc:
        raise CaseFileError(source, one_line_error(exc.errors(), "", CASE_VOCABULARY)) from None


def _text_of(data: bytes | str, source: str) -> tuple[str, bytes]:
    """The TOML text of a case and the bytes it was read from (for its SHA-256)."""
    if isinstance(data, str):
        try:
            raw = data.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise CaseFileError(source, f"text with an unpaired surrogate (character "
                                        f"{exc.start}); save the case as UTF-8") from None
    else:
        raw = bytes(data)
    if len(raw) > MAX_FILE_BYTES:
        raise CaseFileError(source, f"{len(raw)} bytes: far larger than a case file (at "
                                    f"most {MAX_FILE_BYTES} bytes); is this the right file?")
    if not raw.strip():
        raise CaseFileError(source, "the file is empty; `vbicheck init` writes a template case")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaseFileError(source, f"not UTF-8 text (byte {exc.start} is not UTF-8); save "
                                    "the case as UTF-8") from None
    if text.startswith("\ufeff"):
        text = text[1:]  # a byte-order mark some editors write
    if "\x00" in text:
        raise CaseFileError(source, "contains NUL bytes: not a text file; save the case as "
                                    "UTF-8 text")
    return text, raw


def parse_case(data: bytes | str, source: str = "<string>", *,
               codes_dirs: Iterable[str | Path] | None = ()) -> Case:
    """Parse and validate a case from TOML text or bytes.

    ``codes_dirs``: extra provision folders whose ids ``[check].codes`` may
    name besides the shipped ones; ``None`` skips the id check.
    """
    text, raw = _text_of(data, source)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(source, toml_error(exc)) from None
    except RecursionError:  # tomllib parses nested arrays and inline tables recursively
        raise CaseFileError(source, "not a case file: arrays or tables nested hundreds of "
                                    "levels deep (a case nests three at most)") from None
    if isinstance(doc, dict):
        doc = expand_presets(doc, source)
    model = validate_document(doc, source)
    try:
        case = to_case(model, doc, source, hashlib.sha256(raw).hexdigest())
        check_plausible(case)
        check_cost(case)
        if codes_dirs is not None:
            check_codes(case, codes_dirs)
    except (CaseFileError, ProvisionError):
        raise
    except VbiCheckError as exc:
        raise CaseFileError(source, one_line(str(exc))) from None
    return case


def read_case(path: str | Path, *, codes_dirs: Iterable[str | Path] | None = ()) -> Case:
    """Read and validate a case file (TOML).

    Only a regular file is read (a FIFO, device or folder is refused with one
    line before it is opened), and never more than
    :data:`~vbicheck.limits.MAX_FILE_BYTES` + 1 bytes
    (:func:`~vbicheck.safeio.read_capped`).

    ``codes_dirs``: extra provision folders whose ids ``[check].codes`` may
    name (pass the same folders as to :func:`vbicheck.workflow.run_case`).
    """
    try:
        raw = read_capped(path, MAX_FILE_BYTES, "case file")
    except UnreadableFileError as exc:
        raise CaseFileError(exc.path, exc.detail) from None
    return parse_case(raw, str(path), codes_dirs=codes_dirs)


#: The name vbicheck has always used for :func:`read_case`.
load_case = read_case


def _folder(source: str) -> Path:
    """The folder relative file names of a case refer to: the case file's, or the
    working directory for a case given as text."""
    p = Path(source)
    return p.parent if p.is_file() else Path.cwd()


def _damping_and_modes(ratio: float | list[float],
                       modes: int | None) -> tuple[float | tuple[float, ...], int | None]:
    """The bridge's damping ratio(s) and number of modes from ``[bridge] damping_ratio``
    and ``modes``: a list of one value is that value for every mode, like the scalar
    (the modes still chosen from the physics unless given); a list of n >= 2, one ratio
    per mode, comes with ``modes = n`` (the schema refuses it otherwise), so the mode
    truncation is part of the model, said in the case file and not estimated."""
    if not isinstance(ratio, list):
        return ratio, modes
    if len(ratio) == 1:
        return float(ratio[0]), modes
    return tuple(ratio), modes


def to_case(model: CaseModel, doc: dict, source: str, sha: str) -> Case:
    """Core objects of a validated case document (``sha``: SHA-256 of its bytes; with
    referenced files the case hash covers them too)."""
    b = model.bridge
    ratio, modes = _damping_and_modes(b.damping_ratio, b.modes)
    bridge = make_bridge([b.span] if b.spans is None else b.spans, b.mass_per_length,
                         b.flexural_rigidity, damping_ratio=ratio, modes=modes)
    vehicle = (build_vehicle(model.vehicle) if model.vehicle is not None
               else build_convoy(list(model.vehicles or [])))
    s = model.surface
    surfaces: list[SurfaceCase] = []
    for name in s.classes or []:
        surfaces.append(SurfaceCase(name, class_coefficient(name, s.class_value, s.waviness)))
    for sd in s.roughness_coefficients or []:
        surfaces.append(SurfaceCase(f"Sd={sd:.3g}", float(sd)))
    roughness = Roughness(band=(s.band[0], s.band[1]), waviness=s.waviness)
    files = file_surfaces(s.profiles, s.psd, _folder(source), roughness.band, s.waviness,
                          tuple(s.profile_band) if s.profile_band else None)
    surfaces += [SurfaceCase(label, sd, spec) for label, sd, spec in files.surfaces]
    sha = case_hash(sha, files.files)
    labels = [x.label for x in surfaces]
    if len(set(labels)) != len(labels):
        dup = next(lab for lab in labels if labels.count(lab) > 1)
        raise CaseFileError(source, f"surface.roughness_coefficients: two surfaces are both "
                                    f"labelled {dup!r}; give distinct values")
    a = model.analysis
    if a.speeds is not None:
        speeds = tuple(float(v) for v in a.speeds)
    elif a.speeds_kmh is not None:
        speeds = tuple(float(v) / 3.6 for v in a.speeds_kmh)
    else:
        speeds = DEFAULT_SPEEDS
    settings = AnalysisSettings(peak_factor=a.peak_factor, axle_roughness=a.axle_roughness,
                                start=a.start, approach_length=a.approach_length,
                                time_step=a.time_step, frequency_points=a.frequency_points,
                                error_estimate=a.error_estimate,
                                sections=tuple(a.sections))
    check = CheckSpec(codes=tuple(model.check.codes), effect=model.check.effect)
    return Case(title=model.title, bridge=bridge, vehicle=vehicle, surfaces=tuple(surfaces),
                roughness=roughness, speeds=speeds, settings=settings, check=check,
                class_value=s.class_value, source=source, sha256=sha, document=doc,
                project=ProjectInfo(**model.project.model_dump()),
                speeds_in_kmh=a.speeds is None and a.speeds_kmh is not None,
                surface_files=files.files, profiles=files.profiles)
