"""Validation cases shared by the test suite and ``vbicheck validate``.

Each case compares a vbicheck number with a reference (a closed form, a value
published in the paper, a Monte Carlo ensemble or an invariant) within a
tolerance whose reason is stated. ``tests/`` assert the same items, so the
report a user reads and the tests CI runs cannot drift apart.
"""


from __future__ import annotations

from .closed_forms import (  # noqa: F401
    closed_form_items,
    fd_beam_frequencies,
    moving_force_daf,
    moving_force_daf_series,
)
from .items import (  # noqa: F401
    GOOD,
    PAPER_ABSOLUTE,
    PAPER_CLASSES,
    PAPER_RELATIVE,
    ValidationItem,
    paper_tolerance,  # noqa: F401
)
from .paper import PAPER_DEVIATIONS, TOTAL_WEIGHT, PaperRow, example_path, paper_items, paper_rows  # noqa: F401
from .statistics import crawl_amplification, invariant_items, monte_carlo_items  # noqa: F401


def run_validation(quick: bool = False) -> list[ValidationItem]:
    """All validation items; ``quick`` uses a smaller Monte Carlo ensemble (150 samples,
    a band of about 25 %); otherwise each example's ensemble is the smallest that resolves
    10 % over its points, as ``vbicheck verify`` takes by default."""
    return (
        closed_form_items()
        + paper_items()
        + invariant_items()
        + monte_carlo_items(n_samples=150 if quick else None)
    )
