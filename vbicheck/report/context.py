"""The report contexts, one import away: re-exports of the modules that build them.

* :mod:`.numbers`: number formatting (``fixed``, ``sci``, ``general`` ...);
* :mod:`.labels`: label tables (case-file keys, setting meanings, figure captions);
* :mod:`.records`: what the contexts are given (provision metadata, figures, date);
* :mod:`.case_context`: the design-check report's context (:func:`build_context`);
* :mod:`.validation_context`: the validation report's context.
"""

from __future__ import annotations

from .case_context import build_context, figure_keys
from .labels import (
    AXLE_ROUGHNESS_TEXT,
    CASE_KEYS,
    CLASS_VALUE_TEXT,
    CONFIRMED,
    EFFECT_TEXT,
    FIGURE_KEYS,
    FIGURE_TEXT,
    START_TEXT,
    STATUS_TEXT,
    VALIDATION_GROUPS,
    VERDICT_TEXT,
)
from .numbers import NA, error_text, fixed, general, join_list, plain, sci
from .records import FigureInput, ProvisionInfo, ReportEnvironment
from .validation_context import build_validation_context, item_status, validation_row

__all__ = ["AXLE_ROUGHNESS_TEXT", "CASE_KEYS", "CLASS_VALUE_TEXT", "CONFIRMED", "EFFECT_TEXT",
           "FIGURE_KEYS", "FIGURE_TEXT", "NA", "START_TEXT", "STATUS_TEXT", "VALIDATION_GROUPS",
           "VERDICT_TEXT", "FigureInput", "ProvisionInfo", "ReportEnvironment", "build_context",
           "build_validation_context", "error_text", "figure_keys", "fixed", "general",
           "item_status", "join_list", "plain", "sci", "validation_row"]
