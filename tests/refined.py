"""The refined run the error estimate is validated against (tests/test_estimates_cases.py,
tests/test_invariants.py, benchmarks/error_sources.py and error_readings.py)."""

from __future__ import annotations

import dataclasses

from vbicheck.core.settings import FAST_MODE_PHASE

#: Modes the refined run adds. With six, the end supports' reactions of the three-span
#: example at 15 m/s and of the five-axle truck at 30 m/s (smooth surface) were about 1e-4
#: from a run with 18 more (and a quarter of the step and knot spacing), as far as from the
#: run itself: their truncation converges slowly and not group by group of modes. With
#: twelve, the refined run is within 0.16 of the DAF's error estimate of that one on the
#: three-span example (15, 25, 35 m/s) and the truck (25, 30 m/s), medians 0.002-0.009.
MODES_ADDED = 12


def refined_resolution(case, res, *, modes: int = MODES_ADDED, step: float = 0.5,
                       points: int = 2, knots: float = 0.5):
    """``res`` refined: ``modes`` modes more, the step times ``step`` (and at most
    FAST_MODE_PHASE per step of the highest mode), ``points`` times the frequency points,
    and the knots at ``knots`` times the spacing the default rule (KNOT_PHASE rad of the
    highest mode's wavenumber, settings.resolve) gives that mode, never wider than ``knots``
    times this run's: with the knots of ``res`` kept, the added modes would advance up to
    twice KNOT_PHASE between knots and the reference carry the knots' error of modes the run
    does not have (the five-axle truck's support reaction at 30 m/s: 6.3e-4 from six modes
    more on the run's knots, 1e-4 on their own)."""
    n = res.modes + modes
    k_high = float(case.bridge.wavenumbers(n)[-1])  # [rad/m]
    w_high = float(case.bridge.frequencies(n)[-1])  # [rad/s]
    own = res.knots_for(k_high).knot_spacing  # the default rule's, at most this run's
    return dataclasses.replace(
        res, modes=n, frequency_points=points * res.frequency_points, max_time_step=1.0,
        knot_spacing=knots * own, time_step=min(res.time_step * step, FAST_MODE_PHASE / w_high))
