"""Design-code dynamic allowances as cited data: load, validate and evaluate.

Every provision is one TOML file under the top-level ``codes/`` folder (shipped
in a wheel as ``vbicheck/_data/codes``), laid out as
``codes/<code>/<edition>/<id>.toml``; ``codes/README.md`` documents the format.
A user adds a folder of their own with ``--codes-dir``.

A provision gives either an *increment* (``DAF = 1 + increment``, the increment
as a fraction or in percent), a *factor* (``DAF = factor``), or states that
the dynamic amplification is *included* in the load model (no separate value).
Its value depends on at most one variable of the registry
:data:`vbicheck.quantities.VARIABLES` (none, a bridge frequency [Hz], the span or
loaded length [m or ft], the number of axles, or the distance of the section from an
expansion joint [m or ft]) through a rule of a small fixed set of forms
(:mod:`.rules`); text is never evaluated. Each file states the load-effect kinds it
covers, global or local scope and, where the code defines it, how the variable is taken
per effect. Outside the stated valid range a provision is *not applicable*
(:class:`~vbicheck.errors.NotApplicableError` with the reason): it is never
extrapolated.

Modules: :mod:`.rules` (rule forms), :mod:`.model` (file schema and
:class:`Provision`), :mod:`.loading` (reading and checks), :mod:`.messages` (one-line
errors), :mod:`.evaluate` (:func:`evaluate` for a bridge and a named load effect).
"""

from ..quantities import VARIABLES, BridgeQuantities, EffectName, parse_effect
from .evaluate import Allowance, allowance_curve, evaluate
from .loading import (
    DAF_SANITY,
    MAX_FILE_BYTES,
    get_provision,
    global_use,
    load_file,
    load_provisions,
    provisions_by_id,
    read_capped,
    unknown_id_message,
)
from .model import (
    FORMAT_VERSION,
    QUANTITY_KINDS,
    SCOPES,
    STATUSES,
    VERIFY_TEXT,
    AppliesTo,
    PerEffect,
    Provision,
    Quantity,
    Source,
    StatusRange,
    ValidRange,
    Variable,
    needs_verification,
    weakest,
)
from .rules import FORMS, Rule

__all__ = [
    "DAF_SANITY", "FORMAT_VERSION", "FORMS", "MAX_FILE_BYTES", "QUANTITY_KINDS", "SCOPES",
    "STATUSES", "VARIABLES", "VERIFY_TEXT", "Allowance", "AppliesTo", "BridgeQuantities",
    "EffectName", "PerEffect", "Provision", "Quantity", "Rule", "Source", "StatusRange",
    "ValidRange", "Variable", "allowance_curve", "evaluate", "get_provision", "load_file",
    "load_provisions", "global_use", "needs_verification", "parse_effect", "provisions_by_id",
    "read_capped", "unknown_id_message", "weakest",
]
