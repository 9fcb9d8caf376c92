"""Case files: the TOML schema (pydantic, unknown keys rejected) and loading into core objects.

The format is the public contract of the interface specification, section 1.
Every problem becomes one :class:`~vbicheck.errors.CaseFileError` line naming
the file, the field, the value and what is allowed::

    cases/a.toml: vehicle.tyre_stiffness[1]: -3.6e+07: must be >= 1 [N/m]

A case is validated completely before anything is computed: the schema
(types, signs, finiteness, list lengths, known names), the cross-field rules
(a band low < high, one damping ratio per mode, ...), plausibility of the
bridge (its fundamental frequency, which catches EI typed in MN m^2), the
provision ids of ``[check].codes`` and a cost guard (:func:`estimate_cost`)
that refuses an analysis that would run for hours or exhaust the memory.

Modules
-------
schema, vehicle_schema, fields
    The pydantic models of the tables (the vehicle tables apart, as :data:`VehicleModel`).
messages
    pydantic and TOML errors as one line (:func:`one_line_error`): :mod:`vbicheck.messages`,
    the one formatter of case and provision files.
loading
    :func:`read_case` (a path), :func:`parse_case` (text or bytes), :func:`load_case`.
guards
    Plausibility (:func:`check_plausible`) and provision ids.
cost
    The cost guard (:func:`estimate_cost`, :func:`check_cost`).
objects
    The validated :class:`Case` and its parts.
"""

from __future__ import annotations

from ..limits import (
    BAND_RANGE,
    BRIDGE_FREQUENCY_RANGE,
    MAX_AXLE_SPACING,
    MAX_CODES,
    MAX_ESTIMATED_BYTES,
    MAX_ESTIMATED_SECONDS,
    MAX_FILE_BYTES,
    MAX_FREQUENCY_POINTS,
    MAX_MODES,
    MAX_SPAN,
    MAX_SPEED,
    MAX_SPEEDS,
    MAX_SURFACES,
    MIN_SPEED,
    VEHICLE_FREQUENCY_RANGE,
)
from ..units import UNITS
from .cost import CostEstimate, check_cost, estimate_cost, step_count
from .guards import check_codes, check_plausible
from .loading import load_case, parse_case, read_case, to_case, validate_document
from .messages import Vocabulary, one_line_error
from .objects import DEFAULT_SPEEDS, Case, CheckSpec, ProjectInfo, SurfaceCase
from .schema import (
    CASE_VOCABULARY,
    HINTS,
    AnalysisModel,
    BridgeModel,
    CaseModel,
    CheckModel,
    ProjectModel,
    SurfaceModel,
    json_schema,
)
from .vehicle_schema import (
    PAIR_FIELDS,
    VEHICLE_MODELS,
    VEHICLE_SCHEMAS,
    HalfCarModel,
    QuarterCarModel,
    SprungMassModel,
    VehicleModel,
    build_vehicle,
)

#: The name of :func:`step_count` before the package split (kept for callers).
_step_count = step_count

__all__ = [
    "BAND_RANGE", "BRIDGE_FREQUENCY_RANGE", "CASE_VOCABULARY", "DEFAULT_SPEEDS", "HINTS",
    "MAX_AXLE_SPACING", "MAX_CODES", "MAX_ESTIMATED_BYTES", "MAX_ESTIMATED_SECONDS",
    "MAX_FILE_BYTES", "MAX_FREQUENCY_POINTS", "MAX_MODES", "MAX_SPAN", "MAX_SPEED",
    "MAX_SPEEDS", "MAX_SURFACES", "MIN_SPEED", "PAIR_FIELDS", "UNITS",
    "VEHICLE_FREQUENCY_RANGE", "VEHICLE_MODELS", "VEHICLE_SCHEMAS",
    "AnalysisModel", "BridgeModel", "Case", "CaseModel", "CheckModel", "CheckSpec",
    "CostEstimate", "HalfCarModel", "ProjectInfo", "ProjectModel", "QuarterCarModel",
    "SprungMassModel", "SurfaceCase", "SurfaceModel", "VehicleModel", "Vocabulary",
    "build_vehicle", "check_codes", "check_cost", "check_plausible", "estimate_cost",
    "json_schema", "load_case", "one_line_error", "parse_case", "read_case", "step_count",
    "to_case", "validate_document",
]
