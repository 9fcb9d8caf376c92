"""Monte Carlo cross-checks and invariants of the spectral solution."""

from __future__ import annotations

import numpy as np

from ..case import load_case
from ..core import bridge as bm
from ..core.amplification import Amplification, amplification, statics
from ..core.crossing import analyse_crossing
from ..core.settings import resolve
from .items import (
    ValidationItem,
    _item,
)
from .paper import HC, _paper_run, example_path

# ----------------------------------------------------------------- Monte Carlo, invariants


def monte_carlo_items(n_samples: int | None = None, seed: int = 20261214
                      ) -> list[ValidationItem]:
    """The Monte Carlo items of both examples, each point within its band; ``n_samples``
    None: the ensemble that resolves 10 % (:func:`vbicheck.verification.samples_to_resolve`).
    A smaller one's band is wider, and its note says that it decides no agreement."""
    from ..verification import WEAK_BAND, compare_with_ensemble

    items = []
    for name in ("example-1-defaults.toml", HC):
        case = load_case(example_path(name))
        rep = compare_with_ensemble(case, n_samples=n_samples, seed=seed)
        weak = ("" if rep["resolving_power"] <= WEAK_BAND else
                f"; a band above {WEAK_BAND:.0%}: too few samples to decide an agreement "
                "(vbicheck verify would say 'not decided')")
        for p in rep["points"]:
            items.append(
                _item(
                    "Monte Carlo",
                    f"{name}: sigma of {p['quantity']} at x = {p['position']:.1f} m",
                    f"ensemble of {rep['n_samples']} profiles (seed {seed}), RK4 time "
                    "integration",
                    p["spectral"],
                    p["ensemble"],
                    p["band"],
                    note=(f"{rep['standard_errors']:.2f} standard errors of a standard "
                          "deviation, z/sqrt(2N) (z = 3 or the 1 % family-wise quantile "
                          f"over the points compared){weak}"),
                )
            )
    return items


CRAWL = 1.0  # m/s


def crawl_amplification(speed: float = CRAWL) -> tuple[Amplification, float]:
    """Example 2 on a smooth surface at crawl ``speed``, and the speed parameter
    ``alpha = v / (2 f1 L)``: the moving-force series (Frýba) gives a dynamic increment
    of order alpha, the tolerance of the DAF -> 1 invariant.

    Parameters
    ----------
    speed : float
        Crawl speed. [m/s]

    Returns
    -------
    amplification : Amplification
        Amplification of the crossing.
    alpha : float
        Speed parameter ``v / (2 f1 L)``. [-]
    """
    case = load_case(example_path("example-2-defaults.toml"))
    res = resolve(case.bridge, case.vehicle, case.roughness, np.array([speed]), case.settings)
    cr = analyse_crossing(
        case.bridge, case.vehicle, case.roughness, speed, case.settings, res, random=False
    )
    f1 = bm.natural_frequencies(case.bridge, 1)[0] / (2 * np.pi)
    return amplification(cr, statics(case.bridge, case.vehicle), 0.0, 1.0), speed / (
        2 * f1 * case.bridge.span
    )


def invariant_items() -> list[ValidationItem]:
    _, crossings, ref = _paper_run("example-2-defaults.toml")
    cr = crossings[35.0]
    a1 = amplification(cr, ref, 2e-6, 1.0)
    a4 = amplification(cr, ref, 8e-6, 1.0)
    a0 = amplification(cr, ref, 0.0, 1.0)
    a_crawl, alpha = crawl_amplification()

    return [
        _item(
            "invariant",
            "sigma scales with sqrt(Sd): RMS deflection, Sd x 4",
            "sigma ~ sqrt(Sd)",
            2.0,
            a4.max_rms_deflection / a1.max_rms_deflection,
            1e-12,
        ),
        _item(
            "invariant",
            "smooth surface: RMS deflection",
            "Sd = 0 gives sigma = 0",
            0.0,
            a0.max_rms_deflection,
            1e-15,
            "absolute",
            "m",
        ),
        _item(
            "invariant",
            f"crawl speed ({CRAWL:g} m/s): DAF",
            "quasi-static crossing gives DAF -> 1",
            1.0,
            a_crawl.daf,
            alpha,
            "absolute",
            note="tolerance alpha = v/(2 f1 L): the moving-force increment at this speed",
        ),
    ]


