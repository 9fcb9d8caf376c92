"""``vbicheck verify``: the spectral sigma against a seeded Monte Carlo ensemble."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from .case import Case
from .core.crossing import analyse_crossing
from .core.montecarlo import ensemble
from .core.settings import resolve

#: agreement band, in standard errors of the ensemble sigma
STANDARD_ERRORS = 3.0


def output_names(n_axles: int) -> list[str]:
    """Names of the output rows of a crossing."""
    return (
        ["mid-span deflection", "mid-span moment"]
        + [f"axle {j + 1} force" for j in range(n_axles)]
        + ["body acceleration"]
    )


def compare_with_ensemble(
    case: Case,
    *,
    n_samples: int,
    seed: int,
    speed: float | None = None,
    fractions=(0.25, 0.5, 0.75, 1.0),
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """Spectral and ensemble sigma of every output at front-axle positions ``fractions * span``.

    Returns a JSON-ready dict with one point per output and position; sigma is
    scaled to the case's roughest surface (the ratio does not depend on it).
    """
    v = float(speed if speed is not None else max(case.speeds))
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray([v]), case.settings)
    t0 = time.perf_counter()
    cr = analyse_crossing(case.bridge, case.vehicle, case.roughness, v, case.settings, res)
    t1 = time.perf_counter()
    positions = np.asarray(fractions, dtype=float) * case.bridge.span
    mc = ensemble(
        case.bridge,
        case.vehicle,
        case.roughness,
        v,
        case.settings,
        res,
        positions,
        n_samples,
        seed,
        progress=progress,
    )
    t2 = time.perf_counter()
    sd = max((s.coefficient for s in case.surfaces), default=0.0) or 2e-6
    band = STANDARD_ERRORS * mc.relative_standard_error
    names = output_names(case.vehicle.n_axles)
    points = []
    for k, x in enumerate(mc.positions):
        for row, name in enumerate(names):
            spectral = float(np.sqrt(max(np.interp(x, cr.front, cr.variance[row]), 0.0) * sd))
            ens = float(mc.sigma[row, k] * np.sqrt(sd))
            if spectral == 0.0:
                continue
            ratio = ens / spectral
            points.append(
                {
                    "quantity": name,
                    "position": float(x),
                    "spectral": spectral,
                    "ensemble": ens,
                    "ratio": ratio,
                    "band": band,
                    "agree": bool(abs(ratio - 1.0) <= band),
                }
            )
    return {
        "speed": v,
        "n_samples": mc.n_samples,
        "seed": mc.seed,
        "roughness_coefficient": sd,
        "standard_errors": STANDARD_ERRORS,
        "relative_standard_error": mc.relative_standard_error,
        "rk4_time_step": mc.time_step,
        "resolution": res.to_dict(),
        "axle_roughness": case.settings.axle_roughness,
        "start": case.settings.start,
        "points": points,
        "agree": all(p["agree"] for p in points),
        "spectral_seconds": t1 - t0,
        "ensemble_seconds": t2 - t1,
    }


def verify_case(
    case: Case,
    *,
    n_samples: int,
    seed: int,
    speed: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> dict:
    """The report of ``vbicheck verify`` (see :func:`compare_with_ensemble`)."""
    return compare_with_ensemble(
        case, n_samples=n_samples, seed=seed, speed=speed, progress=progress
    )
