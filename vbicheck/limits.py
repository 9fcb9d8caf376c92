"""The limits of vbicheck in one place: what a case, a sweep or a review may ask for.

Every limit is checked before anything is computed, by the case loader
(:mod:`vbicheck.case`), the batch runner (:mod:`vbicheck.batch`) and the CLI.
Units in brackets; each bound is the edge of what a road bridge or a road
vehicle can be, or what one run may cost.
"""

from __future__ import annotations

# ---------------------------------------------------------------------------
# Road traffic and geometry
# ---------------------------------------------------------------------------

#: Fastest speed accepted [m/s] (540 km/h: beyond any road vehicle; a value above it is
#: usually km/h typed as m/s).
MAX_SPEED = 150.0
#: Slowest speed accepted [m/s] (slower needs millions of steps; see the cost guard).
MIN_SPEED = 0.01
#: Longest span [m] (catches lengths typed in mm).
MAX_SPAN = 5000.0
#: Longest axle spacing [m].
MAX_AXLE_SPACING = 100.0
#: Plausible fundamental frequency of a bridge (catches EI in MN m^2 or kN m^2) [Hz].
BRIDGE_FREQUENCY_RANGE = (0.05, 500.0)
#: Plausible natural frequencies of a road vehicle on a rigid road [Hz].
VEHICLE_FREQUENCY_RANGE = (0.1, 500.0)
#: Band limits of a road-roughness PSD [rad/m] (ISO 8608 covers 0.07-17.8 rad/m).
BAND_RANGE = (1e-4, 200.0)

# ---------------------------------------------------------------------------
# Size of one case
# ---------------------------------------------------------------------------

#: Most bridge modes.
MAX_MODES = 60
#: Most speeds of one case (also the most values of a sweep's speed grid).
MAX_SPEEDS = 200
#: Most surfaces of one case.
MAX_SURFACES = 50
#: Most provision ids in ``[check].codes``.
MAX_CODES = 50
#: Most spatial-frequency points of one case.
MAX_FREQUENCY_POINTS = 20000
#: A case file is a page of text; anything larger is not a case file [bytes].
MAX_FILE_BYTES = 1_000_000
#: Largest estimated run time of one case (on a typical 2020s core) [s].
MAX_ESTIMATED_SECONDS = 1800.0
#: Largest estimated peak memory of one case [bytes].
MAX_ESTIMATED_BYTES = 8e9

# ---------------------------------------------------------------------------
# Batch work
# ---------------------------------------------------------------------------

#: Most local worker processes accepted.
MAX_WORKERS = 256
#: Most grid points (span x axle spacing x speed) of one sweep.
MAX_GRID_POINTS = 2000
#: Largest estimated run time of a whole sweep (one core) [s].
MAX_SWEEP_SECONDS = 6 * 3600.0
