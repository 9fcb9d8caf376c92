"""Case files: the TOML schema (pydantic, unknown keys rejected) and loading into core objects.

The format is the public contract of ``shared/spec/interface.md`` section 1.
Every problem becomes one :class:`~vbicheck.errors.CaseFileError` line naming
the file, the field, the value and what is allowed::

    cases/a.toml: vehicle.tyre_stiffness[1]: -3.6e+07: must be > 0 [N/m]

A case is validated completely before anything is computed: the schema
(types, signs, finiteness, list lengths, known names), the cross-field rules
(a band low < high, one damping ratio per mode, ...), plausibility of the
bridge (its fundamental frequency, which catches EI typed in MN m^2), the
provision ids of ``[check].codes`` and a cost guard (:func:`estimate_cost`)
that refuses an analysis that would run for hours or exhaust the memory.
"""

from __future__ import annotations

import difflib
import hashlib
import math
import re
import tomllib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from .core import bridge as bm
from .core import vehicle as vm
from .core.bridge import Bridge
from .core.crossing import time_grid
from .core.settings import AnalysisSettings, quadrature_size, resolve
from .core.surface import Roughness, class_coefficient, known_classes
from .core.vehicle import Vehicle
from .errors import CaseFileError, ProvisionError, VbiCheckError

#: Limits that keep one case from running for hours (checked before computing).
MAX_MODES = 60
MAX_SPEEDS = 200
MAX_SURFACES = 50
MAX_CODES = 50
MAX_FREQUENCY_POINTS = 20000
#: A case file is a page of text; anything larger is not a case file.
MAX_FILE_BYTES = 1_000_000
#: Plausible geometry (catches lengths typed in mm) [m].
MAX_SPAN = 5000.0
MAX_AXLE_SPACING = 100.0
#: Plausible fundamental frequency of a bridge (catches EI in MN m^2 or kN m^2) [Hz].
BRIDGE_FREQUENCY_RANGE = (0.05, 500.0)
#: Band limits of a road-roughness PSD [rad/m] (ISO 8608 covers 0.07-17.8 rad/m).
BAND_RANGE = (1e-4, 200.0)
#: Largest estimated run time (on a typical 2020s core) and memory of one case.
MAX_ESTIMATED_SECONDS = 1800.0
MAX_ESTIMATED_BYTES = 8e9

PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
# Physical values within bounds no road vehicle or bridge leaves (they keep the numerics
# finite; a unit slip inside them is caught by the frequency checks of check_plausible)
Mass = Annotated[float, Field(ge=1.0, le=1e6, allow_inf_nan=False)]  # kg
AxleMass = Annotated[float, Field(ge=1.0, le=1e5, allow_inf_nan=False)]  # kg
Inertia = Annotated[float, Field(ge=1.0, le=1e8, allow_inf_nan=False)]  # kg m^2
Stiffness = Annotated[float, Field(ge=1.0, le=1e10, allow_inf_nan=False)]  # N/m
Damping = Annotated[float, Field(ge=0.0, le=1e9, allow_inf_nan=False)]  # N s/m
#: Plausible natural frequencies of a road vehicle on a rigid road [Hz].
VEHICLE_FREQUENCY_RANGE = (0.1, 500.0)
#: Slowest speed accepted [m/s] (slower needs millions of steps; see the cost guard).
MIN_SPEED = 0.01
Ratio = Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)]

#: Units shown with "what is allowed" in messages, by key.
UNITS = {
    "span": "m", "mass_per_length": "kg/m", "flexural_rigidity": "N m^2",
    "mass": "kg", "body_mass": "kg", "axle_mass": "kg", "axle_masses": "kg",
    "pitch_inertia": "kg m^2", "axle_spacing": "m",
    "stiffness": "N/m", "suspension_stiffness": "N/m", "tyre_stiffness": "N/m",
    "damping": "N s/m", "suspension_damping": "N s/m", "tyre_damping": "N s/m",
    "roughness_coefficients": "m^3", "band": "rad/m", "speeds": "m/s", "speeds_kmh": "km/h",
    "approach_length": "m", "time_step": "s",
}


#: What a value means, added when it is out of range (the usual slip is a percentage).
HINTS = {
    "damping_ratio": "a fraction of critical, e.g. 0.02 for 2 %",
    "cg_position": "a fraction of axle_spacing behind the front axle, e.g. 0.5",
    "peak_factor": "sigmas added to the deterministic peak, the paper uses 1",
    "waviness": "the PSD exponent w, usually 2",
}


class _Strict(BaseModel):
    # strict: no strings or booleans as numbers, no floats as counts (TOML integers
    # are accepted where a real number is expected)
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)


class BridgeModel(_Strict):
    span: Annotated[float, Field(ge=1.0, le=MAX_SPAN, allow_inf_nan=False)] = Field(
        description="Span length [m]")
    mass_per_length: Annotated[float, Field(ge=1.0, le=1e6, allow_inf_nan=False)] = Field(
        description="Mass per unit length [kg/m]")
    flexural_rigidity: PositiveFloat = Field(description="EI [N m^2]")
    damping_ratio: Ratio | Annotated[list[Ratio], Field(min_length=1, max_length=MAX_MODES)] = (
        Field(0.02, description="Modal damping ratio, one value or one per mode [-]"))
    modes: Annotated[int, Field(ge=1, le=MAX_MODES)] | None = Field(
        None, description="Number of bending modes (default from the frequencies in play)")

    @model_validator(mode="after")
    def _ratios_match_modes(self) -> BridgeModel:
        if isinstance(self.damping_ratio, list) and self.modes is not None \
                and len(self.damping_ratio) != self.modes:
            raise ValueError(f"damping_ratio: {len(self.damping_ratio)} values: give one ratio "
                             f"per mode (modes = {self.modes}) or a single ratio")
        return self


AxleMassPair = Annotated[list[AxleMass], Field(min_length=2, max_length=2)]
StiffnessPair = Annotated[list[Stiffness], Field(min_length=2, max_length=2)]
DampingPair = Annotated[list[Damping], Field(min_length=2, max_length=2)]


class SprungMassModel(_Strict):
    model: Literal["sprung-mass"]
    mass: Mass = Field(description="[kg]")
    stiffness: Stiffness = Field(description="[N/m]")
    damping: Damping = Field(description="[N s/m]")


class QuarterCarModel(_Strict):
    model: Literal["quarter-car"]
    body_mass: Mass = Field(description="[kg]")
    axle_mass: AxleMass = Field(description="[kg]")
    suspension_stiffness: Stiffness = Field(description="[N/m]")
    suspension_damping: Damping = Field(description="[N s/m]")
    tyre_stiffness: Stiffness = Field(description="[N/m]")
    tyre_damping: Damping = Field(description="[N s/m]")


class HalfCarModel(_Strict):
    model: Literal["half-car"]
    body_mass: Mass = Field(description="[kg]")
    pitch_inertia: Inertia = Field(description="[kg m^2]")
    axle_spacing: Annotated[float, Field(ge=0.1, le=MAX_AXLE_SPACING, allow_inf_nan=False)] = (
        Field(description="[m]"))
    cg_position: Annotated[float, Field(ge=0, le=1, allow_inf_nan=False)] = Field(
        0.5, description="a1 = distance of the centre of mass behind the front axle / axle_spacing")
    axle_masses: AxleMassPair = Field(description="[kg], front then rear")
    suspension_stiffness: StiffnessPair = Field(description="[N/m]")
    suspension_damping: DampingPair = Field(description="[N s/m]")
    tyre_stiffness: StiffnessPair = Field(description="[N/m]")
    tyre_damping: DampingPair = Field(description="[N s/m]")


VehicleModel = Annotated[SprungMassModel | QuarterCarModel | HalfCarModel,
                         Field(discriminator="model")]
VEHICLE_MODELS = ("sprung-mass", "quarter-car", "half-car")
#: Axles of each model (the length of the per-axle lists).
PAIR_FIELDS = ("axle_masses", "suspension_stiffness", "suspension_damping", "tyre_stiffness",
               "tyre_damping")


def _no_duplicates(values: Sequence[Any], what: str) -> None:
    seen: set = set()
    for i, v in enumerate(values):
        if v in seen:
            raise ValueError(f"[{i}]: {_show(v)}: appears twice; give each {what} once")
        seen.add(v)


class SurfaceModel(_Strict):
    classes: Annotated[list[str], Field(max_length=MAX_SURFACES)] | None = Field(
        None, description="Named classes (paper Table 1, ISO 8608)")
    roughness_coefficients: Annotated[list[NonNegativeFloat], Field(max_length=MAX_SURFACES)] \
        | None = Field(None, description="Explicit Sd(Omega0) values [m^3]")
    class_value: Literal["upper", "mean", "lower"] = "upper"
    band: Annotated[list[Annotated[float, Field(ge=BAND_RANGE[0], le=BAND_RANGE[1],
                                                 allow_inf_nan=False)]],
                    Field(min_length=2, max_length=2)] = Field(
        [0.06, 18.0], description="[low, high] spatial-frequency band [rad/m]")
    waviness: Annotated[float, Field(gt=0, lt=10, allow_inf_nan=False)] = 2.0

    @field_validator("classes")
    @classmethod
    def _known(cls, v: list[str] | None) -> list[str] | None:
        if v is None:
            return v
        known = known_classes()
        for i, name in enumerate(v):
            if name not in known:
                hint = ""
                alias = name.strip().lower().replace(" ", "-").replace("_", "-")
                if alias in known:
                    hint = f" (did you mean {alias!r}?)"
                raise ValueError(f"[{i}]: {name!r}: not a surface class{hint}; "
                                 f"use one of {', '.join(known)}")
        _no_duplicates(v, "class")
        return v

    @field_validator("roughness_coefficients")
    @classmethod
    def _plausible(cls, v: list[float] | None) -> list[float] | None:
        if v is None:
            return v
        for i, sd in enumerate(v):
            if sd > 1e-2:
                raise ValueError(f"[{i}]: {_show(sd)}: far beyond any road (ISO class H is "
                                 "below 1e-3 m^3); give Sd(Omega0) in m^3, e.g. 2e-6 for 'good'")
        _no_duplicates(v, "coefficient")
        return v

    @field_validator("band")
    @classmethod
    def _ordered(cls, v: list[float]) -> list[float]:
        if not v[0] < v[1]:
            raise ValueError(f"reversed or empty band {_show(v)}: give [low, high] with "
                             "low < high [rad/m], e.g. [0.06, 18.0]")
        return v

    @model_validator(mode="after")
    def _one_source(self) -> SurfaceModel:
        if self.classes is None and self.roughness_coefficients is None:
            raise ValueError("classes: required key is missing: give classes (e.g. "
                             "[\"good\"]) or roughness_coefficients")
        n = len(self.classes or []) + len(self.roughness_coefficients or [])
        if n == 0:
            raise ValueError("classes: an empty list: name at least one surface class")
        if n > MAX_SURFACES:
            raise ValueError(f"classes: {n} surfaces: at most {MAX_SURFACES} in one case")
        return self


SpeedList = Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False)]],
                      Field(min_length=1, max_length=MAX_SPEEDS)]


class AnalysisModel(_Strict):
    speeds: SpeedList | None = Field(None, description="Vehicle speeds [m/s]")
    speeds_kmh: SpeedList | None = Field(
        None, description="Vehicle speeds [km/h] (instead of speeds)")
    peak_factor: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 1.0
    axle_roughness: Literal["same-track", "independent"] = "same-track"
    start: Literal["stationary", "rest"] = "stationary"
    approach_length: Annotated[float, Field(ge=0, le=10000, allow_inf_nan=False)] = 40.0
    time_step: Annotated[float, Field(ge=1e-5, le=0.1, allow_inf_nan=False)] | None = None
    frequency_points: Annotated[int, Field(ge=8, le=MAX_FREQUENCY_POINTS)] | None = None
    error_estimate: bool = True

    @field_validator("speeds", "speeds_kmh")
    @classmethod
    def _distinct(cls, v: list[float] | None) -> list[float] | None:
        if v is not None:
            _no_duplicates(v, "speed")
        return v

    @model_validator(mode="after")
    def _one_speed_list(self) -> AnalysisModel:
        if self.speeds is not None and self.speeds_kmh is not None:
            raise ValueError("speeds_kmh: given together with speeds: give speeds (m/s) or "
                             "speeds_kmh, not both")
        for key, values, scale in (("speeds", self.speeds, 1.0),
                                   ("speeds_kmh", self.speeds_kmh, 1 / 3.6)):
            unit = "m/s" if key == "speeds" else "km/h"
            for i, v in enumerate(values or []):
                if v * scale < MIN_SPEED:
                    raise ValueError(f"{key}[{i}]: {_show(v)}: too slow to analyse; at least "
                                     f"{MIN_SPEED / scale:g} {unit}")
                if v * scale > 150:
                    hint = " (is it in km/h? then use speeds_kmh)" if key == "speeds" else ""
                    raise ValueError(f"{key}[{i}]: {_show(v)}: beyond road traffic; at most "
                                     f"{150 / scale:g} {unit}{hint}")
        return self


class CheckModel(_Strict):
    codes: Annotated[list[str], Field(max_length=MAX_CODES)] = Field(
        ["aashto-lrfd", "as5100.2", "sia160"],
        description="Provision ids (`vbicheck codes list`)")
    effect: Literal["deflection", "moment", "both"] = "deflection"

    @field_validator("codes")
    @classmethod
    def _distinct(cls, v: list[str]) -> list[str]:
        _no_duplicates(v, "provision id")
        return v


class CaseModel(_Strict):
    title: Annotated[str, Field(max_length=500)] = ""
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


# ---------------------------------------------------------------------------
# Messages
# ---------------------------------------------------------------------------


def _show(value: Any) -> str:
    """A value as the user typed it (short)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = f"{value:g}"
        if float(text) != value and math.isfinite(value):
            text = repr(value)
    elif isinstance(value, int):
        text = str(value)
    elif isinstance(value, str):
        text = repr(value)
    elif isinstance(value, list | tuple):
        text = "[" + ", ".join(_show(v) for v in value) + "]"
    elif isinstance(value, dict):
        text = "a table"
    else:
        text = repr(value)
    text = text.replace("\n", "\\n")
    return text if len(text) <= 60 else text[:57] + "..."


def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "text"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def _unit(where: str) -> str:
    key = re.sub(r"\[\d+\]$", "", where.rsplit(".", 1)[-1])
    unit = UNITS.get(key)
    return f" [{unit}]" if unit else ""


def _number(x: Any) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


def _allowed(err: dict, where: str) -> str:
    """What is allowed, from a pydantic error."""
    text = _allowed_bare(err, where)
    hint = HINTS.get(re.sub(r"\[\d+\]$", "", where.rsplit(".", 1)[-1]))
    if hint and err.get("type", "") in ("greater_than", "greater_than_equal", "less_than",
                                         "less_than_equal"):
        text += f" ({hint})"
    return text


def _allowed_bare(err: dict, where: str) -> str:
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    value = err.get("input")
    unit = _unit(where)
    if kind == "greater_than":
        return f"must be > {_number(ctx.get('gt'))}{unit}"
    if kind == "greater_than_equal":
        return f"must be >= {_number(ctx.get('ge'))}{unit}"
    if kind == "less_than":
        return f"must be < {_number(ctx.get('lt'))}{unit}"
    if kind == "less_than_equal":
        extra = " (is it in mm?)" if where.endswith(("span", "axle_spacing")) else ""
        return f"must be <= {_number(ctx.get('le'))}{unit}{extra}"
    if kind == "finite_number":
        return f"must be a finite number{unit}, not inf or nan"
    if kind in ("float_type", "float_parsing"):
        quoted = " (write numbers without quotes)" if isinstance(value, str) else ""
        return f"must be a number{unit}, not {_type_name(value)}{quoted}"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        if isinstance(value, float):
            return "must be a whole number, written without a decimal point"
        return f"must be a whole number, not {_type_name(value)}"
    if kind in ("string_type", "string_sub_type"):
        return f"must be text in quotes, not {_type_name(value)}"
    if kind == "bool_type":
        return f"must be true or false, not {_type_name(value)}"
    if kind == "list_type":
        return f"must be a list [...], not {_type_name(value)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            return f"must be one table [{where}], not an array of tables [[{where}]]"
        return f"must be a table of keys, not {_type_name(value)}"
    if kind in ("too_short", "too_long"):
        n = len(value) if isinstance(value, list) else "?"
        key = re.sub(r"\[\d+\]$", "", where.rsplit(".", 1)[-1])
        if key in PAIR_FIELDS:
            return f"must have 2 values (front, rear axle), not {n}"
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        if kind == "too_short":
            return f"must have at least {lo} value{'s' if lo != 1 else ''}, not {n}"
        return f"must have at most {hi} values, not {n}"
    if kind == "string_too_long":
        return f"must be at most {ctx.get('max_length')} characters"
    if kind == "literal_error":
        return f"must be one of {ctx.get('expected', '')}".replace(" or ", ", ")
    msg = str(err.get("msg", "invalid"))
    if msg.startswith("Input should be "):
        msg = "must be " + msg[len("Input should be "):]
    return msg


_TAG = re.compile(r"^(constrained-|list\[|function-|nullable|int$|float$|str$|bool$|"
                  r"tagged-union|union)")


def _where(loc: Sequence[Any]) -> str:
    parts: list[str] = []
    for p in loc:
        if isinstance(p, int):
            if parts:
                parts[-1] += f"[{p}]"
            continue
        p = str(p)
        if p in VEHICLE_MODELS or _TAG.match(p):
            continue  # union and discriminator tags pydantic inserts
        parts.append(p)
    return ".".join(parts)


def _keys_at(loc: Sequence[Any]) -> list[str]:
    """The keys the schema allows in the table at ``loc`` (for spelling hints)."""
    model: Any = CaseModel
    for p in loc:
        if isinstance(p, int):
            continue
        p = str(p)
        if p in VEHICLE_MODELS:
            model = {"sprung-mass": SprungMassModel, "quarter-car": QuarterCarModel,
                     "half-car": HalfCarModel}[p]
            continue
        fields = getattr(model, "model_fields", {})
        if p not in fields:
            return []
        ann = fields[p].annotation
        model = next((c for c in (ann, *getattr(ann, "__args__", ()))
                      if isinstance(c, type) and issubclass(c, BaseModel)), None)
        if model is None:
            return []
    return list(getattr(model, "model_fields", {}))


def _is_type_error(err: dict) -> bool:
    return err.get("type", "").endswith(("_type", "_parsing"))


def _pick(errors: list[dict]) -> dict:
    """The most telling error: a misspelt key before the "missing" key it causes; for a
    union (one number or a list) the branch that matches what was typed, not the type
    mismatch of the other branch."""
    extra = [e for e in errors if e.get("type") == "extra_forbidden"]
    if extra:
        return extra[0]
    first_where = _where(errors[0].get("loc", ()))
    same = [e for e in errors if _where(e.get("loc", ())).startswith(first_where)]
    specific = [e for e in same if not _is_type_error(e)]
    if specific:
        return specific[0]
    return errors[0]


def _format_error(errors: list[dict]) -> str:
    err = _pick(errors)
    where = _where(err.get("loc", ()))
    kind = err.get("type", "")
    value = err.get("input")
    if kind == "extra_forbidden":
        known = _keys_at(err.get("loc", ())[:-1])
        key = str(err.get("loc", ("",))[-1])
        close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
        if close:
            return f"{where}: unknown key (did you mean {close[0]!r}?)"
        listed = f"; allowed here: {', '.join(known)}" if known else ""
        return f"{where}: unknown key{listed}"
    if kind == "missing":
        return f"{where}: required key is missing"
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        tag = value.get("model") if isinstance(value, dict) else None
        models = ", ".join(VEHICLE_MODELS)
        if kind == "union_tag_not_found" or tag is None:
            return f"{where}.model: required key is missing: use one of {models}"
        return f"{where}.model: {_show(tag)}: not a vehicle model; use one of {models}"
    if kind == "value_error":
        # our validators: "FIELD: VALUE: allowed" or "[i]: VALUE: allowed" relative to `where`
        msg = str(err.get("msg", ""))
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        m = re.match(r"^(\[\d+\]|[a-z_]+(?:\[\d+\])?): (.*)$", msg)
        if m:
            head, rest = m.groups()
            where = f"{where}{head}" if head.startswith("[") else (
                f"{where}.{head}" if where else head)
            return f"{where}: {rest}"
        return f"{where or '(document)'}: {msg}"
    allowed = _allowed(err, where)
    if isinstance(value, dict) or (isinstance(value, list) and value
                                   and all(isinstance(v, dict) for v in value)):
        return f"{where}: {allowed}"
    return f"{where or '(document)'}: {_show(value)}: {allowed}"


def _one_line(text: str) -> str:
    return " ".join(str(text).split())


# ---------------------------------------------------------------------------
# Loading
# ---------------------------------------------------------------------------


def validate_document(doc: Any, source: str = "<string>") -> CaseModel:
    """Validate a parsed TOML document against the case schema."""
    if not isinstance(doc, dict):
        raise CaseFileError(source, "a case file is a TOML table")
    try:
        return CaseModel.model_validate(doc)
    except ValidationError as exc:
        raise CaseFileError(source, _one_line(_format_error(exc.errors()))) from None


def _toml_error(exc: tomllib.TOMLDecodeError, text: str) -> str:
    msg = str(exc)
    m = re.search(r"\(at line (\d+), column (\d+)\)", msg)
    if m:
        lines = text.splitlines()
        n = int(m.group(1))
        if 1 <= n <= len(lines):
            shown = lines[n - 1].strip()
            if len(shown) > 50:
                shown = shown[:47] + "..."
            if shown:
                msg += f": {shown!r}"
    return f"not valid TOML: {msg}"


def parse_case(data: bytes | str, source: str = "<string>", *,
               codes_dirs: Iterable[str | Path] | None = ()) -> Case:
    """Parse and validate a case from TOML text or bytes.

    ``codes_dirs``: extra provision folders whose ids ``[check].codes`` may
    name besides the shipped ones; ``None`` skips the id check.
    """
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
        raise CaseFileError(source, f"not UTF-8 text (byte {exc.start}: "
                                    f"0x{raw[exc.start]:02x}); save the case as UTF-8") from None
    if text.startswith("\ufeff"):
        text = text[1:]  # a byte-order mark some editors write
    if "\x00" in text:
        raise CaseFileError(source, "contains NUL bytes: not a text file; save the case as "
                                    "UTF-8 text")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseFileError(source, _one_line(_toml_error(exc, text))) from None
    model = validate_document(doc, source)
    try:
        case = _to_case(model, doc, source, hashlib.sha256(raw).hexdigest())
        check_plausible(case)
        check_cost(case)
        if codes_dirs is not None:
            check_codes(case, codes_dirs)
    except (CaseFileError, ProvisionError):
        raise
    except VbiCheckError as exc:
        raise CaseFileError(source, _one_line(str(exc))) from None
    return case


def load_case(path: str | Path, *, codes_dirs: Iterable[str | Path] | None = ()) -> Case:
    """Read and validate a case file (TOML).

    ``codes_dirs``: extra provision folders whose ids ``[check].codes`` may
    name (pass the same folders as to :func:`vbicheck.workflow.run_case`).
    """
    p = Path(path)
    try:
        if p.is_dir():
            raise CaseFileError(str(path), "is a folder, not a case file")
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise CaseFileError(str(path), f"{size} bytes: far larger than a case file (at "
                                           f"most {MAX_FILE_BYTES} bytes); is this the right "
                                           "file?")
        raw = p.read_bytes()
    except FileNotFoundError:
        raise CaseFileError(str(path), "no such file") from None
    except PermissionError:
        raise CaseFileError(str(path), "cannot be read (permission denied)") from None
    except OSError as exc:
        raise CaseFileError(str(path), f"cannot be read ({exc.strerror or exc})") from None
    return parse_case(raw, str(path), codes_dirs=codes_dirs)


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
    labels = [x.label for x in surfaces]
    if len(set(labels)) != len(labels):
        dup = next(lab for lab in labels if labels.count(lab) > 1)
        raise CaseFileError(source, f"surface.roughness_coefficients: two surfaces are both "
                                    f"labelled {dup!r}; give distinct values")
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
    schema["description"] = ("A vbicheck case (TOML): a bridge, a vehicle, the surface "
                             "classes, the analysis options and the code provisions to "
                             "check. SI units unless a key's name says otherwise.")
    return schema


# ---------------------------------------------------------------------------
# Checks beyond the schema (also used by `vbicheck sweep` on modified cases)
# ---------------------------------------------------------------------------


def check_plausible(case: Case) -> None:
    """Refuse a bridge or vehicle whose natural frequencies no real one has (a unit slip:
    EI in MN m^2, a mass in tonnes, a stiffness in kN/m).

    Raises :class:`CaseFileError` naming the field most likely at fault.
    """
    with np.errstate(all="ignore"):
        f1 = float(bm.natural_frequencies(case.bridge, 1)[0]) / (2 * np.pi)
    lo, hi = BRIDGE_FREQUENCY_RANGE
    if not lo <= f1 <= hi:
        b = case.bridge
        raise CaseFileError(case.source, _one_line(
            f"bridge.flexural_rigidity: {_show(b.flexural_rigidity)}: with span "
            f"{_show(b.span)} m and mass_per_length {_show(b.mass_per_length)} kg/m the "
            f"fundamental frequency is {f1:.3g} Hz, outside {lo:g}..{hi:g} Hz of real "
            "bridges; give EI in N m^2 and the mass in kg/m (e.g. 1.275e11 and 12000)"))
    v = case.vehicle
    if v.n_dof == 0:
        return
    try:
        with np.errstate(all="ignore"):
            fv = vm.natural_frequencies(v) / (2 * np.pi)
    except (np.linalg.LinAlgError, ValueError):
        fv = np.array([np.nan])
    lo, hi = VEHICLE_FREQUENCY_RANGE
    if np.all(np.isfinite(fv)) and fv.min() >= lo and fv.max() <= hi:
        return
    sprung = v.model == "sprung-mass"
    if not np.all(np.isfinite(fv)):
        where, what = "vehicle", "has no finite natural frequencies"
    elif fv.min() < lo:
        where = "vehicle.stiffness" if sprung else "vehicle.suspension_stiffness"
        what = f"gives a vehicle frequency of {fv.min():.3g} Hz"
    else:
        where = "vehicle.stiffness" if sprung else "vehicle.tyre_stiffness"
        what = f"gives a vehicle frequency of {fv.max():.3g} Hz"
    value = v.parameters.get(where.split(".")[-1]) if "." in where else None
    shown = f"{_show(value)}: " if value is not None else ""
    raise CaseFileError(case.source, _one_line(
        f"{where}: {shown}{what}, outside {lo:g}..{hi:g} Hz of road vehicles; give masses "
        "in kg, stiffnesses in N/m and the pitch inertia in kg m^2"))


@dataclass(frozen=True)
class CostEstimate:
    """Size of an analysis, estimated before it runs.

    Attributes
    ----------
    steps: time steps of each speed's crossing (the finest run)
    frequency_points: spatial-frequency quadrature nodes
    inputs: roughness inputs per node (1 same-track, n_axles independent)
    states: size of the coupled state vector
    modes: bridge modes
    seconds: estimated run time on a typical 2020s core, error estimate included [s]
    memory: estimated peak memory of the largest crossing [bytes]
    """

    steps: tuple[int, ...]
    frequency_points: int
    inputs: int
    states: int
    modes: int
    seconds: float
    memory: float

    @property
    def total_steps(self) -> int:
        return int(sum(self.steps))


#: Calibrated on the paper's Example 2 (tests/test_case_loading.py shows the order of
#: magnitude): per step x state^3 (eigen-decomposition) and per step x node x input x
#: state^2 (random part), in seconds; bytes per step x state^2 held at once.
_SECONDS_PER_EIG = 30e-9
_SECONDS_PER_RANDOM = 3e-9
_BYTES_PER_STEP_STATE2 = 64.0


def _step_count(bridge: Bridge, vehicle: Vehicle, speed: float, dt: float) -> int:
    """Number of steps of :func:`~vbicheck.core.crossing.time_grid` without building it."""
    offsets = np.asarray(vehicle.axle_offsets, dtype=float)
    with np.errstate(all="ignore"):
        events = np.unique(np.concatenate([[0.0], offsets, offsets + bridge.span]) / speed)
        gaps = np.diff(events)
        approx = float(np.sum(np.maximum(1.0, np.ceil(gaps / dt - 1e-9))))
    if not math.isfinite(approx) or approx > 1e15:
        return 10**15
    if approx < 2e5:  # cheap: count the real grid
        return int(time_grid(bridge, vehicle, speed, dt).size - 1)
    return int(approx)


def estimate_cost(bridge: Bridge, vehicle: Vehicle, roughness: Roughness,
                  speeds: Sequence[float], settings: AnalysisSettings,
                  random: bool = True) -> CostEstimate:
    """Estimate the time steps, quadrature nodes, run time and memory of an analysis.

    Uses :func:`~vbicheck.core.settings.resolve` (the resolution the analysis
    will use) and counts the steps of
    :func:`~vbicheck.core.crossing.time_grid` at every speed.
    """
    with np.errstate(all="ignore"):
        res = resolve(bridge, vehicle, roughness, np.asarray(speeds, dtype=float), settings)
    states = 2 * (res.modes + vehicle.n_dof)
    same_track = settings.axle_roughness == "same-track"
    inputs = 1 if same_track else max(1, vehicle.n_axles)
    nodes = quadrature_size(res.band, res.frequency_points,
                        vehicle.length if same_track else 0.0)
    if not random or vehicle.n_dof == 0:
        nodes = 0
    steps = tuple(_step_count(bridge, vehicle, float(v), res.time_step) for v in speeds)
    per_step = _SECONDS_PER_EIG * states**3 + _SECONDS_PER_RANDOM * nodes * inputs * states**2
    seconds = per_step * sum(steps)
    if settings.error_estimate:  # coarse companion: half the steps and nodes, fewer modes
        seconds *= 1.3
    memory = _BYTES_PER_STEP_STATE2 * max(steps) * states**2
    return CostEstimate(steps=steps, frequency_points=int(nodes), inputs=inputs,
                        states=states, modes=res.modes, seconds=float(seconds),
                        memory=float(memory))


def _duration(seconds: float) -> str:
    if not seconds < 1e9:
        return "longer than anyone can wait"
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * 86400:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.0f} days"


def check_cost(case: Case, *, max_seconds: float = MAX_ESTIMATED_SECONDS,
               max_memory: float = MAX_ESTIMATED_BYTES) -> CostEstimate:
    """Refuse a case that would run for hours or exhaust the memory.

    The message names the setting most responsible and how to shrink it.
    """
    need_random = any(s.coefficient > 0 for s in case.surfaces)
    est = estimate_cost(case.bridge, case.vehicle, case.roughness, case.speeds, case.settings,
                        random=need_random)
    if est.seconds <= max_seconds and est.memory <= max_memory:  # False for nan
        return est
    default = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                      AnalysisSettings(axle_roughness=case.settings.axle_roughness))
    st = case.settings
    slowest = min(case.speeds)
    if st.time_step is not None and st.time_step < 0.5 * default.time_step:
        where, value = "analysis.time_step", _show(st.time_step)
        fix = f"use a larger time_step or leave it out (default {default.time_step:.2g} s)"
    elif st.frequency_points is not None and st.frequency_points > 2 * default.frequency_points:
        where, value = "analysis.frequency_points", _show(st.frequency_points)
        fix = (f"use fewer frequency_points or leave it out (default "
               f"{default.frequency_points})")
    elif est.modes > 20:
        where, value = "bridge.modes", str(est.modes)
        fix = "use fewer modes (mid-span results converge with 5 to 10)"
    elif slowest < 2.0:
        where, value = "analysis.speeds", f"{slowest:g} m/s"
        fix = "a crawling vehicle needs very many steps; use speeds of 2 m/s or more"
    elif len(case.speeds) > 20:
        where, value = "analysis.speeds", f"{len(case.speeds)} speeds"
        fix = "use fewer speeds (or `vbicheck sweep` over a coarser grid)"
    else:
        where, value = "analysis", "this case"
        fix = "use fewer speeds, surfaces, modes or frequency points"
    size = (f"{len(case.speeds)} speed(s), {est.total_steps} time steps in all, "
            f"{est.frequency_points} frequency points, {est.modes} modes")
    need = f"about {_duration(est.seconds)}"
    if est.memory > max_memory:
        need += f" and {est.memory / 1e9:.0f} GB of memory"
    raise CaseFileError(case.source, _one_line(
        f"{where}: {value}: {size} would take {need} (at most {_duration(max_seconds)} and "
        f"{max_memory / 1e9:.0f} GB); {fix}"))


def check_codes(case: Case, codes_dirs: Iterable[str | Path] = ()) -> None:
    """Every id in ``[check].codes`` names a provision (shipped or in ``codes_dirs``)."""
    if not case.check.codes:
        return
    from .provisions import load_provisions

    known = load_provisions(tuple(codes_dirs))  # a broken provision file: ProvisionError
    for i, pid in enumerate(case.check.codes):
        if pid not in known:
            hint = ""
            alias = pid.strip().lower().replace(" ", "-").replace("_", "-")
            if alias in known:
                hint = f" (did you mean {alias!r}?)"
            raise CaseFileError(case.source, _one_line(
                f"check.codes[{i}]: {pid!r}: not a provision id{hint}; use one of "
                f"{', '.join(known)} (`vbicheck codes list`)"))
