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
#: Shortest span [m] (catches lengths typed in km; a case file and `codes daf --span` alike).
MIN_SPAN = 1.0
#: Most spans of a continuous bridge (``[bridge] spans``) and user sections
#: (``[analysis] sections``) in one case.
MAX_SPANS = 20
MAX_SECTIONS = 20
#: Longest axle spacing [m].
MAX_AXLE_SPACING = 100.0
#: Plausible fundamental frequency of a bridge (catches EI in MN m^2 or kN m^2) [Hz].
BRIDGE_FREQUENCY_RANGE = (0.05, 500.0)
#: Plausible natural frequencies of a road vehicle on a rigid road [Hz].
VEHICLE_FREQUENCY_RANGE = (0.1, 500.0)
#: Band limits of a road-roughness PSD [rad/m] (ISO 8608 covers 0.07-17.8 rad/m).
BAND_RANGE = (1e-4, 200.0)
#: Largest static mid-span deflection under the vehicle, as a fraction of the span [-].
#: Road bridges are designed to L/800 (AASHTO LRFD 2.5.2.6.2, vehicular load) or L/300 to
#: L/1000 elsewhere; the paper's Example 2 deflects L/9800. L/50 is 6 to 20 times beyond
#: any designed bridge, and beyond it the small-deflection, small-slope beam theory of the
#: model and its level road under the vehicle no longer hold.
MAX_DEFLECTION_RATIO = 1.0 / 50.0
#: Largest ratio of the vehicle's mass to the mass of the whole span [-]. The paper's
#: Example 2 has 0.083 (40 t on 40 m x 12 t/m); road decks weigh 5 to 20 t per metre and
#: lane, so even a 40 t truck on a 5 m span stays below 2. Beyond it the "bridge" is
#: lighter than what it carries (or its mass was typed in t/m).
MAX_MASS_RATIO = 2.0
#: Smallest modal damping ratio of the vehicle for a stationary start [-]: below 0.1 % of
#: critical a vehicle mode's stationary response (1/(2 zeta) >= 500 times static, over a
#: relative band 2 zeta <= 0.2 % wide) is narrower than any frequency grid resolves and
#: takes more than 1/(zeta omega), about 100 s of driving, to build up; undamped, it has
#: no steady state at all.
MIN_STATIONARY_DAMPING_RATIO = 1e-3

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
#: Fewest spatial-frequency points a case may ask for. The error estimate compares with a
#: companion run on half the points; below 64 (a companion of fewer than eight 4-node
#: panels over the band) it was seen to report 0.005 for a real DAF error of 0.017
#: (48 points, the paper's Example 2 at 25 m/s on "good"), and at 8 points the companion
#: was the same run. The default is at least 96.
FEWEST_FREQUENCY_POINTS = 64
#: A case file is a page of text; anything larger is not a case file [bytes].
MAX_FILE_BYTES = 1_000_000
#: Largest estimated run time of one case (on a typical 2020s core) [s].
MAX_ESTIMATED_SECONDS = 1800.0
#: Largest estimated peak memory of one case [bytes]. A review on an 8 GB runner runs one
#: case per worker (two on a 2-core runner): 2 x (2.5 GB + about 0.2 GB of interpreter and
#: libraries) leaves room for the parent process and the system. The estimate is calibrated
#: not to fall below the measured peak (:mod:`vbicheck.case.cost`).
MAX_ESTIMATED_BYTES = 2.5e9

# ---------------------------------------------------------------------------
# Batch work
# ---------------------------------------------------------------------------

#: Most local worker processes accepted.
MAX_WORKERS = 256
#: Most grid points (span x axle spacing x speed) of one sweep.
MAX_GRID_POINTS = 2000
#: Largest estimated run time of a whole sweep (one core) [s].
MAX_SWEEP_SECONDS = 6 * 3600.0

#: smallest reported DAF error, relative to the DAF: the companion runs can agree with
#: the analysis by chance closer than the analysis agrees with a refined one (observed
#: on Example 2: 1.6e-5 against an actual 9.7e-5, tests/test_invariants.py; the end
#: support's reaction on the smooth surface, whose truncation converges slowly and not
#: group by group of modes: the three-span example at 15 m/s 3.4e-5 against 1.8e-4, the
#: five-axle truck at 30 m/s 3.0e-5 against 1.5e-4, both against a run with 18 modes more),
#: so no estimate is below the accuracy the defaults aim for; a margin inside it is undecided
ERROR_FLOOR = 2e-4
