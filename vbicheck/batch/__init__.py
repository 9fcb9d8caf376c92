"""Batch work: review of many submissions and parametric sweeps (the paper's Section 5).

Library functions that return result objects; the CLI (:mod:`vbicheck.cli.batch`)
formats them. Both run their items in-process, in local processes
(``workers > 1``) or on a Dask distributed cluster (``scheduler``), with
identical results: every item is computed by the same pure function of its
input, and the results are put back in input order.

* :mod:`.runner` (and :mod:`.dask`): :func:`run_many`, the process and Dask runner.
* :mod:`.submissions`: finding and reading the case files of a review.
* :mod:`.outcome`: the outcome of each submission and of the review.
* :mod:`.review`: :func:`review` runs every submission (a case file) through
  :func:`vbicheck.workflow.run_case` and gives one :class:`Outcome` each:
  "pass", "fail" (which code, speed and surface exceeded, by how much),
  "incomplete" (no valid comparison: which provision, why) or "error" (the
  one-line reason). One bad submission never stops the others.
* :mod:`.sweep`: :func:`sweep` runs a case over a grid of speeds, spans (Section
  5.2: the span sets the bridge frequency) and axle spacings (Section 5.3: the
  pitch inertia scales with S^2 so that the vehicle frequencies stay) and
  returns a tidy table.

Grid values arrive as numbers; the ``A:B:STEP`` text grammar belongs to the
command line (:mod:`vbicheck.cli.params`).
"""

from __future__ import annotations

from .outcome import SUMMARY_COLUMNS, GoverningCheck, Outcome, ReviewResult
from .review import ReviewOptions, incomplete_reasons, outcome_of, review, review_one
from .runner import MAX_WORKERS, Progress, check_workers, run_many
from .submissions import Submission, collect_submissions, read_submission, safe_stem
from .sweep import (
    FIGURE_FORMATS,
    MAX_GRID_POINTS,
    MAX_SWEEP_SECONDS,
    SweepPoint,
    SweepResult,
    body_bounce_frequency,
    check_figure_options,
    figure_surface,
    sweep,
    sweep_figures,
    sweep_grid,
    vehicle_with_axle_spacing,
    write_sweep_figures,
)


def parse_values(text: str, option: str = "", *, unit: str, lower: float = 0.0,
                 upper: float = float("inf"), limit: int = 200) -> tuple[float, ...]:
    """Kept for callers of the earlier module: the ``A:B:STEP`` / ``v1,v2,...`` grammar of
    :func:`vbicheck.cli.params.parse_grid`, raising :class:`~vbicheck.errors.InputError`
    prefixed by ``option``."""
    from ..cli.params import parse_grid
    from ..errors import InputError

    try:
        return parse_grid(text, unit=unit, lower=lower, upper=upper, limit=limit)
    except ValueError as exc:
        raise InputError(f"{option}: {exc}" if option else str(exc)) from None


__all__ = [
    "FIGURE_FORMATS", "MAX_GRID_POINTS", "MAX_SWEEP_SECONDS", "MAX_WORKERS", "SUMMARY_COLUMNS",
    "GoverningCheck", "incomplete_reasons", "read_submission",
    "Outcome", "Progress", "ReviewOptions", "ReviewResult", "Submission", "SweepPoint",
    "SweepResult", "body_bounce_frequency", "check_figure_options", "check_workers",
    "collect_submissions", "figure_surface", "outcome_of", "parse_values", "review",
    "review_one", "run_many", "safe_stem", "sweep", "sweep_figures", "sweep_grid",
    "vehicle_with_axle_spacing", "write_sweep_figures",
]
