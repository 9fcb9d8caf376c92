"""Limits of batch work (light: imported by the command line at start-up).

The numbers live in :mod:`vbicheck.limits`; this adds what only a sweep needs.
"""

from __future__ import annotations

from ..limits import (  # noqa: F401 - the batch names of the shared limits
    MAX_AXLE_SPACING,
    MAX_GRID_POINTS,
    MAX_SPAN,
    MAX_SPANS,
    MAX_SPEED,
    MAX_SPEEDS,
    MAX_SWEEP_SECONDS,
    MAX_WORKERS,
)

#: Shortest axle spacing of a sweep [m] (the case files' own minimum, ``axle_spacing``
#: of the half-car schema).
MIN_AXLE_SPACING = 0.1
#: Figure formats of a sweep.
FIGURE_FORMATS = ("svg", "png")

__all__ = ["FIGURE_FORMATS", "MAX_AXLE_SPACING", "MAX_GRID_POINTS", "MAX_SPAN", "MAX_SPANS",
           "MAX_SPEED", "MAX_SPEEDS", "MAX_SWEEP_SECONDS", "MAX_WORKERS", "MIN_AXLE_SPACING"]
