"""Limits of batch work (light: imported by the command line at start-up)."""

from __future__ import annotations

#: Most local worker processes accepted.
MAX_WORKERS = 256
#: Most grid points (span x axle spacing x speed) of one sweep.
MAX_GRID_POINTS = 2000
#: Largest estimated run time of a whole sweep (one core) [s].
MAX_SWEEP_SECONDS = 6 * 3600.0
#: Highest speed of a sweep or a verification [m/s] (the case files' own cap).
MAX_SPEED = 150.0
#: Shortest axle spacing of a sweep [m] (the case files' own minimum).
MIN_AXLE_SPACING = 0.1
#: Figure formats of a sweep.
FIGURE_FORMATS = ("svg", "png")

__all__ = ["FIGURE_FORMATS", "MAX_GRID_POINTS", "MAX_SPEED", "MAX_SWEEP_SECONDS", "MAX_WORKERS",
           "MIN_AXLE_SPACING"]
