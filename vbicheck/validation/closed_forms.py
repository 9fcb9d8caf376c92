"""Closed-form validation cases: beam frequencies, static deflection, a moving constant force."""

from __future__ import annotations

import dataclasses

import numpy as np

from ..core import bridge as bm
from ..core.amplification import amplification, statics
from ..core.bridge import Bridge
from ..core.crossing import analyse_crossing
from ..core.settings import AnalysisSettings, resolve
from ..core.surface import Roughness
from ..core.vehicle import moving_forces
from .items import (
    ValidationItem,
    _item,
)

# --------------------------------------------------------------------------- closed forms


def moving_force_daf_series(alpha: float, terms: int = 399, samples: int = 4001) -> float:
    """Exact mid-span DAF of a constant force crossing an undamped simply supported beam.

    Frýba, *Vibration of Solids and Structures under Moving Loads*, Ch. 1:
    ``w(L/2, t) / (P L^3 / 48 EI) = (96/pi^4) sum_j sin(j pi/2) / (j^2 (j^2 - alpha^2))
    [sin(j w t) - (alpha/j) sin(j^2 w1 t)]`` with ``w = pi c / L``, ``alpha = w / w1 =
    c / (2 f1 L)``; maximised over the crossing ``0 <= t <= L/c`` (the j = 1 term at
    ``alpha = 1`` by its limit).
    """
    tau = np.linspace(0.0, np.pi, samples)  # w t
    total = np.zeros_like(tau)
    for j in range(1, terms + 1, 2):
        sign = 1.0 if (j // 2) % 2 == 0 else -1.0
        if abs(j * j - alpha * alpha) < 1e-9:
            # limit alpha -> j (only j = 1 in practice): [sin(x) - x cos(x)] / (2 j^4), x = j w t
            term = (np.sin(j * tau) - (j * tau) * np.cos(j * tau)) / (2.0 * j**4)
        else:
            term = (np.sin(j * tau) - (alpha / j) * np.sin(j * j * tau / alpha)) / (
                j * j * (j * j - alpha * alpha)
            )
        total += sign * term
    return float((96.0 / np.pi**4) * total.max())


def moving_force_daf(bridge: Bridge, alpha: float, modes: int = 9) -> float:
    """vbicheck's mid-span DAF for a constant force at speed ``alpha * 2 f1 L`` (no damping)."""
    beam = dataclasses.replace(bridge, damping_ratio=0.0, modes=modes)
    f1 = bm.natural_frequencies(beam, 1)[0] / (2 * np.pi)
    speed = alpha * 2.0 * f1 * beam.span
    vehicle = moving_forces([100e3])
    settings = AnalysisSettings(error_estimate=False)
    res = resolve(beam, vehicle, Roughness(), np.array([speed]), settings)
    cr = analyse_crossing(beam, vehicle, Roughness(), speed, settings, res, random=False)
    return amplification(cr, statics(beam, vehicle), 0.0, 1.0).daf


def fd_beam_frequencies(bridge: Bridge, modes: int = 3, nodes: int = 600) -> np.ndarray:
    """Beam frequencies by central finite differences (an independent check). [rad/s]"""
    n = nodes - 1  # interior points
    hx = bridge.span / nodes
    from scipy.sparse import diags
    from scipy.sparse.linalg import eigsh

    d4 = diags([1.0, -4.0, 6.0, -4.0, 1.0], [-2, -1, 0, 1, 2], shape=(n, n), dtype=float).tolil()
    d4[0, 0] = d4[-1, -1] = 5.0  # simply supported ends (w = w'' = 0, ghost node = -w1)
    k = d4.tocsc() * bridge.flexural_rigidity / hx**4
    from ..core.bridge.continuous import ARPACK_START_SEED

    v0 = np.random.default_rng(ARPACK_START_SEED).standard_normal(n)  # the same every run
    w2 = eigsh(k, k=modes, sigma=0, which="LM", return_eigenvectors=False,
               v0=v0) / bridge.mass_per_length
    return np.sqrt(np.sort(w2))


def closed_form_items() -> list[ValidationItem]:
    paper_bridge = Bridge(40.0, 12000.0, 1.275e11, 0.02)
    items = []
    fd = fd_beam_frequencies(paper_bridge)
    for i, w in enumerate(fd):
        items.append(
            _item(
                "closed form",
                f"beam frequency, mode {i + 1}",
                "finite-difference eigenvalues of EI w'''' = m w'' (600 nodes, error ~1e-5)",
                w,
                bm.natural_frequencies(paper_bridge, i + 1)[-1],
                1e-4,
                unit="rad/s",
            )
        )
    p = 392.4e3
    ref = p * 40.0**3 / (48 * 1.275e11)
    items.append(
        _item(
            "closed form",
            "static mid-span deflection, one 392.4 kN axle",
            "P L^3 / (48 EI) (method notes: 4.10 mm)",
            ref,
            bm.static_midspan_deflection(paper_bridge, [p], [0.0]),
            1e-9,
            unit="m",
        )
    )
    # two equal axles S apart, symmetric about mid-span vs the larger of the two cases
    s = 2.0
    b = (40.0 - s) / 2
    two = 2 * 196.2e3 * b * (3 * 40.0**2 - 4 * b**2) / (48 * 1.275e11)
    items.append(
        _item(
            "closed form",
            "static mid-span deflection, two 196.2 kN axles 2 m apart",
            "Eq. (24) superposed, axles symmetric about mid-span (paper 4.10 mm)",
            two,
            bm.static_midspan_deflection(paper_bridge, [196.2e3] * 2, [0.0, s]),
            1e-9,
            unit="m",
        )
    )
    items.append(
        _item(
            "closed form",
            "static mid-span moment, one axle",
            "P L / 4",
            p * 40.0 / 4,
            bm.static_midspan_moment(paper_bridge, [p], [0.0]),
            1e-9,
            unit="N m",
        )
    )
    items.append(
        _item(
            "closed form",
            "moving constant force, mid-span DAF at alpha = 1",
            "Frýba Ch. 1: (96/pi^4)(pi/2) = 1.5481, reached as the force leaves",
            96 / np.pi**4 * np.pi / 2,
            moving_force_daf(paper_bridge, 1.0),
            5e-5,
            note="tolerance: peak sampling and the frozen-step error (observed 1e-5); the "
                 "test suite's (tests/validation/test_closed_forms.py)",
        )
    )
    for alpha in (0.1, 0.25, 0.5, 0.62):
        items.append(
            _item(
                "closed form",
                f"moving constant force, mid-span DAF at alpha = {alpha}",
                "Frýba Ch. 1 modal series (399 terms, maximised over the crossing)",
                moving_force_daf_series(alpha),
                moving_force_daf(paper_bridge, alpha),
                5e-5,
            )
        )
    return items


