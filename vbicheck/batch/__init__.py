"""Batch work: review of many submissions and parametric sweeps (the paper's Section 5).

Library functions that return result objects; the CLI (:mod:`vbicheck.cli.batch`)
formats them. Both run their items in-process, in local processes
(``workers > 1``) or on a Dask distributed cluster (``scheduler``), with
identical results: every item is computed by the same pure function of its
input, and the results are put back in input order.

* :mod:`.runner` (and :mod:`.dask`): :func:`run_many`, the process and Dask runner.
* :mod:`.submissions`: finding and reading the case files of a review.
* :mod:`.outcome`: the outcome of each submission and of the review.
* :mod:`.reviewing`: :func:`review` runs every submission (a case file) through
  :func:`vbicheck.workflow.run_case` and gives one :class:`Outcome` each:
  "pass", "fail" (which code, speed and surface exceeded, by how much),
  "incomplete" (no valid comparison: which provision, why) or "error" (the
  one-line reason). One bad submission never stops the others.
* :mod:`.sweeping`: :func:`sweep` runs a case over a grid of speeds, spans (Section
  5.2: the span sets the bridge frequency) and axle spacings (Section 5.3: the
  pitch inertia scales with S^2 so that the vehicle frequencies stay) and
  returns a tidy table.

Grid values arrive as numbers; the ``A:B:STEP`` text grammar belongs to the
command line (:mod:`vbicheck.cli.params`).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

#: public name -> submodule; loaded on first use, so that importing a light part
#: (the limits, for the command line's start-up) does not load the analysis
_WHERE = {
    "SUMMARY_COLUMNS": "outcome",
    "GoverningCheck": "outcome",
    "Outcome": "outcome",
    "ReviewResult": "outcome",
    "ReviewOptions": "reviewing",
    "incomplete_reasons": "reviewing",
    "outcome_of": "reviewing",
    "review": "reviewing",
    "review_one": "reviewing",
    "Progress": "runner",
    "check_workers": "runner",
    "run_many": "runner",
    "FIGURE_FORMATS": "limits",
    "MAX_GRID_POINTS": "limits",
    "MAX_SWEEP_SECONDS": "limits",
    "MAX_WORKERS": "limits",
    "MAX_SPEED": "limits",
    "MIN_AXLE_SPACING": "limits",
    "Submission": "submissions",
    "collect_submissions": "submissions",
    "read_submission": "submissions",
    "safe_stem": "submissions",
    "SweepPoint": "sweeping",
    "SweepResult": "sweeping",
    "body_bounce_frequency": "sweeping",
    "check_figure_options": "sweeping",
    "figure_surface": "sweeping",
    "sweep": "sweeping",
    "sweep_figures": "sweeping",
    "sweep_grid": "sweeping",
    "vehicle_with_axle_spacing": "sweeping",
    "write_sweep_figures": "sweeping",
}

if TYPE_CHECKING:  # pragma: no cover
    from .limits import (  # noqa: F401
        FIGURE_FORMATS,
        MAX_GRID_POINTS,
        MAX_SPEED,
        MAX_SWEEP_SECONDS,
        MAX_WORKERS,
        MIN_AXLE_SPACING,
    )
    from .outcome import SUMMARY_COLUMNS, GoverningCheck, Outcome, ReviewResult  # noqa: F401
    from .reviewing import ReviewOptions, incomplete_reasons, outcome_of, review, review_one  # noqa: F401
    from .runner import Progress, check_workers, run_many  # noqa: F401
    from .submissions import Submission, collect_submissions, read_submission, safe_stem  # noqa: F401
    from .sweeping import (  # noqa: F401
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



def __getattr__(name: str) -> Any:
    """The names of :data:`_WHERE`, imported from their submodule on first use."""
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'vbicheck.batch' has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value

__all__ = [  # noqa: F822 - resolved by __getattr__
    "FIGURE_FORMATS", "MAX_GRID_POINTS", "MAX_SWEEP_SECONDS", "MAX_WORKERS", "SUMMARY_COLUMNS",
    "MAX_SPEED", "MIN_AXLE_SPACING", "GoverningCheck", "incomplete_reasons", "read_submission",
    "Outcome", "Progress", "ReviewOptions", "ReviewResult", "Submission", "SweepPoint",
    "SweepResult", "body_bounce_frequency", "check_figure_options", "check_workers",
    "collect_submissions", "figure_surface", "outcome_of", "review",
    "review_one", "run_many", "safe_stem", "sweep", "sweep_figures", "sweep_grid",
    "vehicle_with_axle_spacing", "write_sweep_figures",
]
