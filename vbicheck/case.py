"""Case files: the TOML schema (pydantic, unknown keys rejected) and loading into core objects.

The format is the public contract of ``shared/spec/interface.md`` section 1.
Every problem becomes one :class:`~vbicheck.errors.CaseFileError` line naming
the file, the field, the value and what is allowed.
"""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .core import vehicle as vm
from .core.bridge import Bridge
from .core.settings import AnalysisSettings
from .core.surface import Roughness, class_coefficient, known_classes
from .core.vehicle import Vehicle
from .errors import CaseFileError, VbiCheckError

#: Limits that keep one case from running for hours (checked before computing).
MAX_MODES = 60
MAX_SPEEDS = 200
MAX_SURFACES = 50
MAX_FREQUENCY_POINTS = 20000

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False)


class BridgeModel(_Strict):
    span: PositiveFloat = Field(description="Span length [m]")
    mass_per_length: PositiveFloat = Field(description="Mass per unit length [kg/m]")
    flexural_rigidity: PositiveFloat = Field(description="EI [N m^2]")
    damping_ratio: Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)] | list[
        Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)]] = Field(
        0.02, description="Modal damping ratio, one value or one per mode [-]")
    modes: Annotated[int, Field(ge=1, le=MAX_MODES)] | None = Field(
        None, description="Number of bending modes (default from the frequencies in play)")

    @model_validator(mode="after")
    def _ratios_match_modes(self) -> BridgeModel:
        if isinstance(self.damping_ratio, list):
            if not self.damping_ratio:
                raise ValueError("damping_ratio: an empty list; give one ratio or one per mode")
            if self.modes is not None and len(self.damping_ratio) != self.modes:
                raise ValueError(f"damping_ratio: {len(self.damping_ratio)} values for "
                                 f"modes = {self.modes}; give one ratio per mode")
            if len(self.damping_ratio) > MAX_MODES:
                raise ValueError(f"damping_ratio: {len(self.damping_ratio)} values; at most {MAX_MODES} modes")
        return self


Pair = Annotated[list[PositiveFloat], Field(min_length=2, max_length=2)]
PairNonNeg = Annotated[list[NonNegativeFloat], Field(min_length=2, max_length=2)]


class SprungMassModel(_Strict):
    model: Literal["sprung-mass"]
    mass: PositiveFloat = Field(description="[kg]")
    stiffness: PositiveFloat = Field(description="[N/m]")
    damping: NonNegativeFloat = Field(description="[N s/m]")


class QuarterCarModel(_Strict):
    model: Literal["quarter-car"]
    body_mass: PositiveFloat = Field(description="[kg]")
    axle_mass: PositiveFloat = Field(description="[kg]")
    suspension_stiffness: PositiveFloat = Field(description="[N/m]")
    suspension_damping: NonNegativeFloat = Field(description="[N s/m]")
    tyre_stiffness: PositiveFloat = Field(description="[N/m]")
    tyre_damping: NonNegativeFloat = Field(description="[N s/m]")


class HalfCarModel(_Strict):
    model: Literal["half-car"]
    body_mass: PositiveFloat = Field(description="[kg]")
    pitch_inertia: PositiveFloat = Field(description="[kg m^2]")
    axle_spacing: PositiveFloat = Field(description="[m]")
    cg_position: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        0.5, description="a1 = distance of the centre of mass behind the front axle / axle_spacing")
    axle_masses: Pair = Field(description="[kg], front then rear")
    suspension_stiffness: Pair = Field(description="[N/m]")
    suspension_damping: PairNonNeg = Field(description="[N s/m]")
    tyre_stiffness: Pair = Field(description="[N/m]")
    tyre_damping: PairNonNeg = Field(description="[N s/m]")


VehicleModel = Annotated[SprungMassModel | QuarterCarModel | HalfCarModel,
                         Field(discriminator="model")]
VEHICLE_MODELS = ("sprung-mass", "quarter-car", "half-car")


class SurfaceModel(_Strict):
    classes: list[str] | None = Field(None, description="Named classes (paper Table 1, ISO 8608)")
    roughness_coefficients: list[NonNegativeFloat] | None = Field(
        None, description="Explicit Sd(Omega0) values [m^3]")
    class_value: Literal["upper", "mean", "lower"] = "upper"
    band: Annotated[list[PositiveFloat], Field(min_length=2, max_length=2)] = [0.06, 18.0]
    waviness: Annotated[float, Field(gt=0, lt=10, allow_inf_nan=False)] = 2.0

    @field_validator("classes")
    @classmethod
    def _known(cls, v: list[str] | None) -> list[str] | None:
        if v is None:
            return v
        known = known_classes()
        for i, name in enumerate(v):
            if name not in known:
                raise ValueError(f"[{i}] = {name!r} is not a known class; use one of {', '.join(known)}")
        if len(v) > MAX_SURFACES:
            raise ValueError(f"{len(v)} classes; at most {MAX_SURFACES}")
        return v

    @model_validator(mode="after")
    def _one_source(self) -> SurfaceModel:
        if self.classes is None and self.roughness_coefficients is None:
            raise ValueError("give classes or roughness_coefficients")
        if self.classes is not None and not self.classes:
            raise ValueError("classes: an empty list; name at least one class")
        if self.roughness_coefficients is not None:
            if not self.roughness_coefficients:
                raise ValueError("roughness_coefficients: an empty list")
            if len(self.roughness_coefficients) > MAX_SURFACES:
                raise ValueError(f"roughness_coefficients: at most {MAX_SURFACES} values")
            if max(self.roughness_coefficients) > 1e-2:
                raise ValueError(f"roughness_coefficients: {max(self.roughness_coefficients)!r} m^3 "
                                 "is far beyond any road (ISO class H is below 1e-3)")
        lo, hi = self.band
        if not lo < hi:
            raise ValueError(f"band: {self.band!r} must be [low, high] with low < high (rad/m)")
        return self


class AnalysisModel(_Strict):
    speeds: Annotated[list[PositiveFloat], Field(min_length=1, max_length=MAX_SPEEDS)] | None = None
    speeds_kmh: Annotated[list[PositiveFloat], Field(min_length=1, max_length=MAX_SPEEDS)] | None = None
    peak_factor: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 1.0
    axle_roughness: Literal["same-track", "independent"] = "same-track"
    start: Literal["stationary", "rest"] = "stationary"
    approach_length: Annotated[float, Field(ge=0, le=10000, allow_inf_nan=False)] = 40.0
    time_step: Annotated[float, Field(ge=1e-5, le=0.1, allow_inf_nan=False)] | None = None
    frequency_points: Annotated[int, Field(ge=8, le=MAX_FREQUENCY_POINTS)] | None = None
    error_estimate: bool = True

    @model_validator(mode="after")
    def _one_speed_list(self) -> AnalysisModel:
        if self.speeds is not None and self.speeds_kmh is not None:
            raise ValueError("give speeds (m/s) or speeds_kmh, not both")
        for v in (self.speeds or []) + [s / 3.6 for s in (self.speeds_kmh or [])]:
            if v > 150:
                raise ValueError(f"speed {v!r} m/s is beyond road traffic (at most 150 m/s)")
        return self


class CheckModel(_Strict):
    codes: list[str] = ["aashto-lrfd", "as5100.2", "sia160"]
    effect: Literal["deflection", "moment", "both"] = "deflection"


class CaseModel(_Strict):
    title: str = ""
    bridge: BridgeModel
    vehicle: VehicleModel
    surface: SurfaceModel
    analysis: AnalysisModel = AnalysisModel()
    check: CheckModel = CheckModel()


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


@dataclass(frozen=True, eq=False)
class Case:
    """A validated case: core objects plus where it came from."""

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


def _format_error(err: dict) -> str:
    loc = [str(p) for p in err.get("loc", ())]
    # drop the discriminator tag pydantic inserts for unions
    parts: list[str] = []
    for p in loc:
        if p in VEHICLE_MODELS:
            continue
        if p.isdigit() and parts:
            parts[-1] += f"[{p}]"
        else:
            parts.append(p)
    where = ".".join(parts) or "(document)"
    kind = err.get("type", "")
    msg = err.get("msg", "invalid")
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind == "extra_forbidden":
        return f"{where}: unknown key (check the spelling; `vbicheck schema` lists the keys)"
    if kind == "missing":
        return f"{where}: required key is missing"
    if kind == "union_tag_invalid" or kind == "union_tag_not_found":
        tag = err.get("input", {}).get("model") if isinstance(err.get("input"), dict) else None
        return (f"{where}.model: {tag!r} is not a vehicle model; use one of "
                f"{', '.join(VEHICLE_MODELS)}")
    value = err.get("input")
    shown = repr(value)
    if len(shown) > 60:
        shown = shown[:57] + "..."
    if isinstance(value, dict):
        return f"{where}: {msg}"
    return f"{where}: {shown}: {msg}"


def validate_document(doc: Any, source: str = "<string>") -> CaseModel:
    """Validate a parsed TOML document against the case schema."""
    if not isinstance(doc, dict):
        raise CaseFileError(source, "a case file is a TOML table")
    try:
        return CaseModel.model_validate(doc)
    except ValidationError as exc:
        raise CaseFileError(source, _format_error(exc.errors()[0])) from None


def parse_case(data: bytes | str, source: str = "<string>") -> Case:
    """Parse and validate a case from TOML text or bytes."""
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    if not raw.strip():
        raise CaseFileError(source, "the file is empty; `vbicheck init` writes a template case")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaseFileError(source, f"not UTF-8 text (byte {exc.start}); save the case as UTF-8") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(source, f"not valid TOML: {exc}") from None
    model = validate_document(doc, source)
    try:
        return _to_case(model, doc, source, hashlib.sha256(raw).hexdigest())
    except CaseFileError:
        raise
    except VbiCheckError as exc:
        raise CaseFileError(source, str(exc)) from None


def load_case(path: str | Path) -> Case:
    """Read and validate a case file (TOML)."""
    p = Path(path)
    try:
        raw = p.read_bytes()
    except FileNotFoundError:
        raise CaseFileError(str(path), "no such file") from None
    except IsADirectoryError:
        raise CaseFileError(str(path), "is a folder, not a case file") from None
    except OSError as exc:
        raise CaseFileError(str(path), f"cannot be read ({exc.strerror})") from None
    return parse_case(raw, str(path))


def _to_case(model: CaseModel, doc: dict, source: str, sha: str) -> Case:
    b = model.bridge
    bridge = Bridge(span=b.span, mass_per_length=b.mass_per_length,
                    flexural_rigidity=b.flexural_rigidity,
                    damping_ratio=tuple(b.damping_ratio) if isinstance(b.damping_ratio, list)
                    else b.damping_ratio, modes=b.modes)
    vehicle = build_vehicle(model.vehicle)
    s = model.surface
    surfaces: list[SurfaceCase] = []
    for name in s.classes or []:
        surfaces.append(SurfaceCase(name, class_coefficient(name, s.class_value, s.waviness)))
    for sd in s.roughness_coefficients or []:
        surfaces.append(SurfaceCase(f"Sd={sd:.3g}", float(sd)))
    roughness = Roughness(band=(s.band[0], s.band[1]), waviness=s.waviness)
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
                                error_estimate=a.error_estimate)
    check = CheckSpec(codes=tuple(model.check.codes), effect=model.check.effect)
    return Case(title=model.title, bridge=bridge, vehicle=vehicle, surfaces=tuple(surfaces),
                roughness=roughness, speeds=speeds, settings=settings, check=check,
                class_value=s.class_value, source=source, sha256=sha, document=doc)


def build_vehicle(v: SprungMassModel | QuarterCarModel | HalfCarModel) -> Vehicle:
    """Core vehicle from its validated case-file table."""
    params = v.model_dump(exclude={"model"})
    factory = {"sprung-mass": vm.sprung_mass, "quarter-car": vm.quarter_car,
               "half-car": vm.half_car}[v.model]
    return factory(**params)


def json_schema() -> dict:
    """JSON Schema of case files (for submitters to validate before submitting)."""
    schema = CaseModel.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "vbicheck case file"
    return schema


def _finite(x: float) -> bool:
    return math.isfinite(x)
