"""The case-file schema (pydantic): one model per TOML table, unknown keys rejected.

The format is the public contract of the interface specification, section 1.
Every bound here is a type constraint or a validator whose ``ValueError``
reads ``"FIELD: VALUE: what is allowed"``; :mod:`vbicheck.messages`
turns them into one line. ``vbicheck schema`` prints the JSON Schema of these models as
shipped in the package (``python -m vbicheck.case`` regenerates it after a change).
"""

from __future__ import annotations

import datetime as _dt
import re
from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from ..core.surface import Roughness, class_coefficient, known_classes
from ..limits import (
    BAND_RANGE,
    FEWEST_FREQUENCY_POINTS,
    MAX_CODES,
    MAX_FREQUENCY_POINTS,
    MAX_MODES,
    MAX_SECTIONS,
    MAX_SPAN,
    MAX_SPANS,
    MAX_SPEED,
    MAX_SPEEDS,
    MAX_SURFACES,
    MIN_SPAN,
    MIN_SPEED,
)
from .fields import PositiveFloat, Ratio, Strict, no_duplicates
from .messages import Vocabulary, meant, show
from .objects import CheckSpec
from .vehicle_schema import PAIR_FIELDS, VEHICLE_SCHEMAS, ConvoyMember, VehicleModel

#: What a value means, added when it is out of range (the usual slip is a percentage).
HINTS = {
    "damping_ratio": "a fraction of critical, e.g. 0.02 for 2 %",
    "cg_position": "a fraction of axle_spacing behind the front axle, e.g. 0.5",
    "peak_factor": "sigmas added to the deterministic peak, the paper uses 1",
    "waviness": "the PSD exponent w, usually 2",
}
#: Why a lower bound is there, added only below it.
LOWER_HINTS = {
    "frequency_points": "fewer leave the error estimate nothing coarser to compare with; "
                        "leave it out for the default",
}


SpanLength = Annotated[float, Field(ge=MIN_SPAN, le=MAX_SPAN, allow_inf_nan=False)]
MassPerLength = Annotated[float, Field(ge=1.0, le=1e6, allow_inf_nan=False)]


def _per_span(item):
    return Annotated[list[item], Field(min_length=1, max_length=MAX_SPANS)]


class BridgeModel(Strict):
    span: SpanLength | None = Field(
        None, description="Span length of a simply supported bridge [m]")
    spans: _per_span(SpanLength) | None = Field(
        None, description="Span lengths of a bridge continuous over pinned supports, left "
                          "to right [m] (instead of span)")
    mass_per_length: MassPerLength | _per_span(MassPerLength) = Field(
        description="Mass per unit length [kg/m], one value or one per span")
    flexural_rigidity: PositiveFloat | _per_span(PositiveFloat) = Field(
        description="EI [N m^2], one value or one per span")
    damping_ratio: Ratio | Annotated[list[Ratio], Field(min_length=1, max_length=MAX_MODES)] = (
        Field(0.02, description="Modal damping ratio, one value or one per mode [-]"))
    modes: Annotated[int, Field(ge=1, le=MAX_MODES)] | None = Field(
        None, description="Number of bending modes (default from the frequencies in play)")

    @model_validator(mode="after")
    def _one_geometry(self) -> BridgeModel:
        if self.span is None and self.spans is None:
            raise ValueError("span: required key is missing: give span (a simply supported "
                             "bridge) or spans (a continuous one)")
        if self.span is not None and self.spans is not None:
            raise ValueError("spans: given together with span: give span or spans, not both")
        n = 1 if self.spans is None else len(self.spans)
        for key in ("mass_per_length", "flexural_rigidity"):
            value = getattr(self, key)
            if isinstance(value, list) and len(value) not in (1, n):
                raise ValueError(f"{key}: {len(value)} values for {n} span(s): give one value "
                                 "or one per span")
        return self

    @model_validator(mode="after")
    def _ratios_match_modes(self) -> BridgeModel:
        if isinstance(self.damping_ratio, list) and self.modes is not None \
                and len(self.damping_ratio) != self.modes:
            raise ValueError(f"damping_ratio: {len(self.damping_ratio)} values: give one ratio "
                             f"per mode (modes = {self.modes}) or a single ratio")
        if isinstance(self.damping_ratio, list) and len(self.damping_ratio) > 1 \
                and self.modes is None:
            # n ratios fix n modes and leave the mode truncation unestimated: that changed
            # verdicts (two measured ratios on Example 2: 2 modes, a pass where 5 fail)
            # without a word; it is said in the case file instead
            n = len(self.damping_ratio)
            raise ValueError(f"damping_ratio: {n} values fix the number of modes at {n}, "
                             "whose truncation is then not estimated: give modes = "
                             f"{n} too, or a single ratio for every mode")
        return self


class SurfaceModel(Strict):
    classes: Annotated[list[str], Field(max_length=MAX_SURFACES)] | None = Field(
        None, description="Named classes (paper Table 1, ISO 8608)")
    roughness_coefficients: Annotated[
        list[Annotated[float, Field(ge=0, allow_inf_nan=False, json_schema_extra={
            "maximum": MAX_ROUGHNESS_COEFFICIENT})]],
        Field(max_length=MAX_SURFACES)] | None = Field(
            None, description="Explicit Sd(Omega0) values [m^3]")
    class_value: Literal["upper", "mean", "lower"] = "upper"
    band: Annotated[list[Annotated[float, Field(ge=BAND_RANGE[0], le=BAND_RANGE[1],
                                                 allow_inf_nan=False)]],
                    Field(min_length=2, max_length=2)] = Field(
        list(Roughness.band), description="[low, high] spatial-frequency band [rad/m]")
    waviness: Annotated[float, Field(gt=0, lt=10, allow_inf_nan=False)] = 2.0
    profiles: Annotated[list[Annotated[str, Field(min_length=1)]],
                        Field(max_length=MAX_SURFACES // 2)] | None = Field(
        None, description="Measured profile files (CSV or ERD), relative to the case file")
    psd: Annotated[str, Field(min_length=1)] | None = Field(
        None, description="A PSD table file (CSV), relative to the case file")
    profile_band: Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False)]],
                            Field(min_length=2, max_length=2)] | None = Field(
        None, description="[low, high] fit band of the profiles [cycles/m], default "
                          "ISO 8608 [0.011, 2.83]")

    @field_validator("classes")
    @classmethod
    def _known(cls, v: list[str] | None) -> list[str] | None:
        if v is None:
            return v
        known = known_classes()
        for i, name in enumerate(v):
            if name not in known:
                raise ValueError(f"[{i}]: {name!r}: not a surface class"
                                 f"{meant(name, known, typos=True)}; "
                                 f"use one of {', '.join(known)}")
        no_duplicates(v, "class")
        return v

    @field_validator("roughness_coefficients")
    @classmethod
    def _plausible(cls, v: list[float] | None) -> list[float] | None:
        if v is None:
            return v
        for i, sd in enumerate(v):
            if sd > MAX_ROUGHNESS_COEFFICIENT:
                raise ValueError(
                    f"[{i}]: {show(sd)}: above {MAX_ROUGHNESS_COEFFICIENT:g} m^3, far beyond any "
                    f"road (ISO 8608's roughest class, iso-H, reaches {ISO_H_UPPER:.3g} m^3); "
                    "give Sd(Omega0) in m^3, e.g. 2e-6 for 'good'")
        no_duplicates(v, "coefficient")
        return v

    @field_validator("band")
    @classmethod
    def _ordered(cls, v: list[float]) -> list[float]:
        if not v[0] < v[1]:
            raise ValueError(f"reversed or empty band {show(v)}: give [low, high] with "
                             "low < high [rad/m], e.g. [0.06, 18.0]")
        return v

    @model_validator(mode="after")
    def _one_source(self) -> SurfaceModel:
        if (self.classes is None and self.roughness_coefficients is None
                and not self.profiles and self.psd is None):
            raise ValueError("classes: required key is missing: give classes (e.g. "
                             "[\"good\"]) or roughness_coefficients")
        n = len(self.classes or []) + len(self.roughness_coefficients or [])
        if n == 0 and not self.profiles and self.psd is None:
            raise ValueError("classes: an empty list: name at least one surface class")
        if n > MAX_SURFACES:
            raise ValueError(f"classes: {n} surfaces: at most {MAX_SURFACES} in one case")
        return self


def _speed_list(scale: float) -> object:
    """A list of speeds in a unit of ``scale`` m/s. The bounds a speed may take
    (:data:`MIN_SPEED`, :data:`MAX_SPEED`) are checked with their own messages by
    :meth:`AnalysisModel._one_speed_list`, and stated in the JSON Schema here, so that a
    pipeline validating case files with the schema refuses what vbicheck refuses."""
    bounds = {"minimum": round(MIN_SPEED / scale, 12), "maximum": round(MAX_SPEED / scale, 12)}
    return Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False,
                                                 json_schema_extra=bounds)]],
                     Field(min_length=1, max_length=MAX_SPEEDS)]


#: the upper value of ISO 8608's roughest class, iso-H, as vbicheck's Sd(Omega0) at
#: waviness 2 [m^3] (0.033; class G's is 0.0082)
ISO_H_UPPER = class_coefficient("iso-H")
#: the largest Sd(Omega0) a case may give [m^3]: three times ISO 8608's roughest class.
#: It was 1e-2, below iso-H's own upper and mean values, which refused the class's Sd
#: typed by hand while classes = ["iso-H"] ran (a tester's finding).
MAX_ROUGHNESS_COEFFICIENT = 0.1

SpeedList = _speed_list(1.0)
SpeedKmhList = _speed_list(1 / 3.6)


class AnalysisModel(Strict):
    speeds: SpeedList | None = Field(None, description="Vehicle speeds [m/s]")
    speeds_kmh: SpeedKmhList | None = Field(
        None, description="Vehicle speeds [km/h] (instead of speeds)")
    peak_factor: Annotated[float, Field(ge=0, le=10, allow_inf_nan=False)] = 1.0
    axle_roughness: Literal["same-track", "independent"] = "same-track"
    start: Literal["stationary", "rest"] = "stationary"
    approach_length: Annotated[float, Field(ge=0, le=10000, allow_inf_nan=False)] = 40.0
    time_step: Annotated[float, Field(ge=1e-5, le=0.1, allow_inf_nan=False)] | None = None
    frequency_points: Annotated[int, Field(ge=FEWEST_FREQUENCY_POINTS,
                                           le=MAX_FREQUENCY_POINTS)] | None = None
    error_estimate: bool = True
    sections: Annotated[list[Annotated[float, Field(gt=0, allow_inf_nan=False)]],
                        Field(max_length=MAX_SECTIONS)] = Field(
        [], description="Extra sections where deflection and moment are computed "
                        "[m from the left end]")

    @field_validator("sections")
    @classmethod
    def _distinct_sections(cls, v: list[float]) -> list[float]:
        no_duplicates(v, "section")
        return v

    @field_validator("speeds", "speeds_kmh")
    @classmethod
    def _distinct(cls, v: list[float] | None) -> list[float] | None:
        if v is not None:
            no_duplicates(v, "speed")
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
                    raise ValueError(f"{key}[{i}]: {show(v)}: too slow to analyse; at least "
                                     f"{MIN_SPEED / scale:g} {unit}")
                if v * scale > MAX_SPEED:
                    hint = " (is it in km/h? then use speeds_kmh)" if key == "speeds" else ""
                    raise ValueError(f"{key}[{i}]: {show(v)}: beyond road traffic; at most "
                                     f"{MAX_SPEED / scale:g} {unit}{hint}")
        return self


class CheckModel(Strict):
    codes: Annotated[list[str], Field(max_length=MAX_CODES)] = Field(
        list(CheckSpec.codes),
        description="Provision ids (`vbicheck codes list`); an empty list checks nothing and "
                    "the verdict is incomplete")
    effect: Literal["auto", "deflection", "moment", "both"] = Field(
        CheckSpec.effect,
        description="Which DAF each provision is compared with: \"auto\" the effects "
                    "the provision covers (bending moment, shear, reactions for most "
                    "codes); \"deflection\" the paper's comparison; \"moment\"; "
                    "\"both\" deflection and moment")

    @field_validator("codes")
    @classmethod
    def _distinct(cls, v: list[str]) -> list[str]:
        no_duplicates(v, "provision id")
        return v


ProjectText = Annotated[str, Field(max_length=200)]
_ISO_DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")


class ProjectModel(Strict):
    """The optional ``[project]`` table: who and what a report is for (all free text)."""

    project: ProjectText = ""
    structure: ProjectText = ""
    client: ProjectText = ""
    document_number: ProjectText = ""
    revision: ProjectText = ""
    prepared_by: ProjectText = ""
    checked_by: ProjectText = ""
    approved_by: ProjectText = ""
    date: str | _dt.date = Field("", description="ISO date YYYY-MM-DD (text or a TOML date)")

    @field_validator("date")
    @classmethod
    def _iso_date(cls, v: str | _dt.date) -> str:
        if isinstance(v, _dt.date):  # a TOML date (strict mode refuses a date-time)
            return v.isoformat()
        if v == "":
            return v
        try:
            ok = bool(_ISO_DATE.match(v)) and _dt.date.fromisoformat(v).isoformat() == v
        except ValueError:
            ok = False
        if not ok:
            raise ValueError(f"{show(v)}: not a date; give an ISO date YYYY-MM-DD, e.g. "
                             "2024-05-01")
        return v


#: Most members of a convoy (``[[vehicles]]``) before repeats.
MAX_CONVOY = 20


class CaseModel(Strict):
    title: Annotated[str, Field(max_length=500)] = ""
    project: ProjectModel = ProjectModel()
    bridge: BridgeModel
    vehicle: VehicleModel | None = Field(
        None, description="One vehicle (a model, or preset = \"ID\" from `vbicheck vehicles "
                          "list` with keys that override it)")
    vehicles: Annotated[list[ConvoyMember], Field(min_length=1, max_length=MAX_CONVOY)] \
        | None = Field(None, description="A convoy instead of [vehicle]: vehicle tables front "
                                         "first, each after the first with gap [m]")
    surface: SurfaceModel
    analysis: AnalysisModel = AnalysisModel()
    check: CheckModel = CheckModel()

    @model_validator(mode="after")
    def _one_vehicle_table(self) -> CaseModel:
        if self.vehicle is None and self.vehicles is None:
            raise ValueError("vehicle: required key is missing: give [vehicle] (or a convoy "
                             "as [[vehicles]])")
        if self.vehicle is not None and self.vehicles is not None:
            raise ValueError("vehicles: given together with [vehicle]: give one vehicle as "
                             "[vehicle] or a convoy as [[vehicles]], not both")
        return self

    @model_validator(mode="after")
    def _sections_on_the_bridge(self) -> CaseModel:
        from ..core.bridge.effects import section_faults

        b = self.bridge
        spans = [b.span] if b.spans is None else b.spans
        sections = self.analysis.sections
        faults = section_faults(sections, spans)
        if faults:  # the first, in one line
            i, why = faults[0]
            raise ValueError(f"analysis.sections[{i}]: {show(sections[i])}: {why}")
        return self


#: What the messages of a case file may name (see :func:`~vbicheck.case.messages.one_line_error`).
CASE_VOCABULARY = Vocabulary(
    root=CaseModel, tags=VEHICLE_SCHEMAS, tag_noun="vehicle model", hints=HINTS,
    upper_hints={"span": "is it in mm?", "axle_spacing": "is it in mm?"},
    lower_hints=LOWER_HINTS,
    pair_fields=PAIR_FIELDS,
)


def json_schema_text() -> str:
    """:func:`json_schema` as ``vbicheck schema`` prints it (and as it is shipped in
    :func:`vbicheck.resources.case_schema_file`)."""
    import json

    return json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"


def json_schema() -> dict:
    """JSON Schema of case files (for submitters to validate before submitting)."""
    schema = CaseModel.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = "vbicheck case file"
    schema["description"] = ("A vbicheck case (TOML): a bridge, a vehicle, the surface "
                             "classes, the analysis options and the code provisions to "
                             "check. SI units unless a key's name says otherwise.")
    # a vehicle table may name a library preset instead of giving every key
    from ..vehicles.library import preset_json_schema

    defs = schema["$defs"]
    props = schema["properties"]
    by_model = props["vehicle"]["anyOf"][0]
    props["vehicle"]["anyOf"].insert(
        1, preset_json_schema(defs, by_model["discriminator"]["mapping"]))
    members = props["vehicles"]["anyOf"][0]
    members["items"] = {"anyOf": [members["items"], preset_json_schema(
        defs, members["items"]["discriminator"]["mapping"])]}
    schema["oneOf"] = [{"required": ["vehicle"]}, {"required": ["vehicles"]}]
    # the class names are a fixed set (provision ids are not: --codes-dir adds to them)
    for branch in defs["SurfaceModel"]["properties"]["classes"]["anyOf"]:
        if branch.get("type") == "array":
            branch["items"] = {"type": "string", "enum": list(known_classes())}
    return schema
