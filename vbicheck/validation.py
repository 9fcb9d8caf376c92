"""Validation cases shared by the test suite and ``vbicheck validate``.

Each case compares a vbicheck number with a reference (a closed form, a value
published in the paper, a Monte Carlo ensemble or an invariant) within a
tolerance whose reason is stated. ``tests/`` assert the same items, so the
report a user reads and the tests CI runs cannot drift apart.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .case import Case, load_case
from .core import bridge as bm
from .core.amplification import Amplification, Statics, amplification, statics
from .core.bridge import Bridge
from .core.crossing import Crossing, analyse_crossing
from .core.settings import AnalysisSettings, resolve
from .core.surface import Roughness
from .core.vehicle import moving_forces
from .resources import data_dir

G = 9.81
#: the paper's Table 1 "good" upper limit, used in Sections 4.1.2 and 4.2.2 [m^3]
GOOD = 2.0e-6
PAPER_CLASSES = {
    "smooth": 0.0,
    "very-good": 0.5e-6,
    "good": 2.0e-6,
    "average": 8.0e-6,
    "poor": 32.0e-6,
}
#: method-notes Section 3: the paper prints two or three digits and read
#: several values off its own figures: +-3 % or +-0.02, whichever is larger.
PAPER_RELATIVE, PAPER_ABSOLUTE = 0.03, 0.02


@dataclass(frozen=True)
class ValidationItem:
    """One validation comparison.

    ``status`` is "pass", "fail", or "documented deviation" (a published number
    that this implementation does not reproduce, with the reason in ``note``).
    """

    group: str
    name: str
    source: str
    reference: float
    value: float
    deviation: float
    tolerance: float
    tolerance_kind: str
    passed: bool
    unit: str = ""
    note: str = ""
    status: str = ""

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _item(
    group,
    name,
    source,
    reference,
    value,
    tolerance,
    kind="relative",
    unit="",
    note="",
    documented: str | None = None,
) -> ValidationItem:
    if kind == "relative":
        dev = (value - reference) / reference if reference else value
    else:
        dev = value - reference
    ok = bool(abs(dev) <= tolerance)
    status = "pass" if ok else ("documented deviation" if documented else "fail")
    return ValidationItem(
        group=group,
        name=name,
        source=source,
        reference=float(reference),
        value=float(value),
        deviation=float(dev),
        tolerance=float(tolerance),
        tolerance_kind=kind,
        passed=ok,
        unit=unit,
        note=documented or note,
        status=status,
    )


def _paper_item(name, source, reference, value, unit="", documented=None) -> ValidationItem:
    tol = max(PAPER_RELATIVE * abs(reference), PAPER_ABSOLUTE)
    return _item(
        "paper",
        name,
        source,
        reference,
        value,
        tol,
        "absolute",
        unit,
        note=f"+-{tol:.3g} (3 % or 0.02, whichever is larger)",
        documented=documented,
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
    w2 = eigsh(k, k=modes, sigma=0, which="LM", return_eigenvectors=False) / bridge.mass_per_length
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
            5e-4,
            note="tolerance: peak sampling and the frozen-step error (observed 1e-5)",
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
                5e-4,
            )
        )
    return items


# --------------------------------------------------------------------------- the paper


def example_path(name: str) -> str:
    """Path of a bundled example case (examples/ in a checkout)."""
    from pathlib import Path

    for base in (
        data_dir("codes").parent / "examples",
        Path(__file__).resolve().parent.parent / "examples",
    ):
        if (base / name).is_file():
            return str(base / name)
    raise FileNotFoundError(name)


@lru_cache(maxsize=8)
def _paper_run(name: str, span: float | None = None) -> tuple[Case, dict[float, Crossing], Statics]:
    case = load_case(example_path(name))
    if span is not None:
        case = dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, span=span))
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds), case.settings)
    crossings = {
        v: analyse_crossing(case.bridge, case.vehicle, case.roughness, v, case.settings, res)
        for v in case.speeds
    }
    return case, crossings, statics(case.bridge, case.vehicle)


def _amp(
    name: str, speed: float, sd: float, span: float | None = None
) -> tuple[Amplification, Statics]:
    _, crossings, ref = _paper_run(name, span)
    return amplification(crossings[speed], ref, sd, 1.0), ref


QC, HC = "paper-example-1.toml", "paper-example-2.toml"
#: The paper's axle-force figure normalises by the total weight 392 kN (method notes Section 2).
TOTAL_WEIGHT = 392.4e3

_QC_AXLE_15 = (
    "0.195 against 0.16: the paper's value at 15 m/s is below what its own body "
    "acceleration (0.18 g x 36 t = 0.165 x 392 kN) and the tyre-force spectrum give; "
    "the 35 m/s value (0.31) is reproduced"
)
_HC_DLC_POOR = (
    "2.57 against 2.49 (3.3 %): the DLC increments here are 4-5 % above the paper's "
    "for every class; the RMS axle forces of Section 4.2.2 agree within 3 %"
)


def _over_static(name: str, speed: float, sd: float, attribute: str) -> float:
    """An amplification attribute (a deflection [m]) divided by delta_st."""
    a, ref = _amp(name, speed, sd)
    return getattr(a, attribute) / ref.deflection


@dataclass(frozen=True)
class PaperRow:
    """A published number: where, what, the reference value and how to compute ours."""

    section: str
    quantity: str
    reference: float
    compute: Callable[[], float]
    unit: str = ""
    documented: str | None = None


def paper_rows() -> list[PaperRow]:
    """Every row of method-notes Section 3 that is consistent (inconsistent rows are
    documented in tests/validation/README.md, not tested)."""
    rows: list[PaperRow] = []
    for v, ref in zip((15.0, 25.0, 35.0), (1.01, 1.00, 1.03), strict=True):
        rows.append(
            PaperRow(
                "4.1.1",
                f"quarter car, smooth, {v:g} m/s: max deflection / delta_st",
                ref,
                lambda v=v: _over_static(QC, v, 0.0, "max_deterministic_deflection"),
            )
        )
    for v, ref in zip((15.0, 25.0, 35.0), (0.34, 0.47, 0.57), strict=True):
        rows.append(
            PaperRow(
                "4.1.2",
                f"quarter car, good, {v:g} m/s: max RMS deflection / delta_st",
                ref,
                lambda v=v: _over_static(QC, v, GOOD, "max_rms_deflection"),
            )
        )
    rows.append(
        PaperRow(
            "4.1.2",
            "quarter car, good, 15 m/s: position of the max RMS deflection / L",
            0.36,
            lambda: _amp(QC, 15.0, GOOD)[0].position_of_max_rms_deflection / 40.0,
        )
    )
    for v, ref in zip((15.0, 35.0), (0.18, 0.28), strict=True):
        rows.append(
            PaperRow(
                "4.1.2",
                f"quarter car, good, {v:g} m/s: RMS body acceleration / g",
                ref,
                lambda v=v: _amp(QC, v, GOOD)[0].max_rms_body_acceleration / G,
            )
        )
    for v, ref in zip((15.0, 35.0), (0.16, 0.31), strict=True):
        rows.append(
            PaperRow(
                "4.1.2",
                f"quarter car, good, {v:g} m/s: RMS axle force / 392 kN",
                ref,
                lambda v=v: _amp(QC, v, GOOD)[0].max_rms_axle_force[0] / TOTAL_WEIGHT,
                documented=_QC_AXLE_15 if v == 15.0 else None,
            )
        )
    rows.append(
        PaperRow(
            "4.2.1",
            "half car, smooth, 35 m/s: max axle force / static",
            1.035,
            lambda: max(_amp(HC, 35.0, 0.0)[0].dlc),
        )
    )
    for v, ref in zip((15.0, 25.0, 35.0), (0.25, 0.33, 0.39), strict=True):
        rows.append(
            PaperRow(
                "4.2.2",
                f"half car, good, {v:g} m/s: max RMS deflection / delta_st",
                ref,
                lambda v=v: _over_static(HC, v, GOOD, "max_rms_deflection"),
            )
        )
    rows.append(
        PaperRow(
            "4.2.2",
            "half car, good, 15 m/s: position of the max RMS deflection / L",
            0.38,
            lambda: _amp(HC, 15.0, GOOD)[0].position_of_max_rms_deflection / 40.0,
        )
    )
    for v, ref in zip((15.0, 25.0, 35.0), (0.12, 0.16, 0.19), strict=True):
        rows.append(
            PaperRow(
                "4.2.2",
                f"half car, good, {v:g} m/s: max RMS axle force / 392 kN",
                ref,
                lambda v=v: max(_amp(HC, v, GOOD)[0].max_rms_axle_force) / TOTAL_WEIGHT,
            )
        )
    for cls, ref in zip(PAPER_CLASSES, (1.02, 1.21, 1.40, 1.78, 2.56), strict=True):
        rows.append(
            PaperRow(
                "5.1",
                f"half car, 35 m/s, {cls}: DAF",
                ref,
                lambda cls=cls: _amp(HC, 35.0, PAPER_CLASSES[cls])[0].daf,
            )
        )
    for cls, ref in zip(PAPER_CLASSES, (1.03, 1.21, 1.39, 1.75, 2.49), strict=True):
        rows.append(
            PaperRow(
                "5.1",
                f"half car, 35 m/s, {cls}: DLC (front axle)",
                ref,
                lambda cls=cls: _amp(HC, 35.0, PAPER_CLASSES[cls])[0].dlc[0],
                documented=_HC_DLC_POOR if cls == "poor" else None,
            )
        )
    for span, ref in ((40.0, 1.40), (20.0, 1.22)):
        rows.append(
            PaperRow(
                "5.2",
                f"half car, good, 35 m/s, L = {span:g} m: DAF",
                ref,
                lambda span=span: _amp(HC, 35.0, GOOD, span)[0].daf,
            )
        )
    for span, ref in ((40.0, 3.18), (30.0, 5.66), (20.0, 12.72)):
        rows.append(
            PaperRow(
                "5.2",
                f"bridge f1 for L = {span:g} m",
                ref,
                lambda span=span: (
                    bm.natural_frequencies(
                        dataclasses.replace(Bridge(40.0, 12000.0, 1.275e11), span=span), 1
                    )[0]
                    / (2 * np.pi)
                ),
                unit="Hz",
            )
        )
    return rows


def paper_items() -> list[ValidationItem]:
    return [
        _paper_item(
            f"{r.section}: {r.quantity}",
            f"paper Section {r.section}",
            r.reference,
            r.compute(),
            r.unit,
            r.documented,
        )
        for r in paper_rows()
    ]


# ----------------------------------------------------------------- Monte Carlo, invariants


def monte_carlo_items(n_samples: int = 400, seed: int = 20261214) -> list[ValidationItem]:
    from .verification import compare_with_ensemble

    items = []
    for name in ("example-1-defaults.toml", HC):
        case = load_case(example_path(name))
        rep = compare_with_ensemble(case, n_samples=n_samples, seed=seed)
        for p in rep["points"]:
            items.append(
                _item(
                    "Monte Carlo",
                    f"{name}: sigma of {p['quantity']} at x = {p['position']:.1f} m",
                    f"ensemble of {n_samples} profiles (seed {seed}), RK4 time integration",
                    p["spectral"],
                    p["ensemble"],
                    p["band"],
                    note="3 standard errors of a standard deviation, 3/sqrt(2N)",
                )
            )
    return items


CRAWL = 1.0  # m/s


def crawl_amplification(speed: float = CRAWL) -> tuple[Amplification, float]:
    """Example 2 on a smooth surface at crawl ``speed`` [m/s], and the speed
    parameter ``alpha = v / (2 f1 L)``: the moving-force series (Frýba) gives a
    dynamic increment of order alpha, the tolerance of the DAF -> 1 invariant."""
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


def run_validation(quick: bool = False) -> list[ValidationItem]:
    """All validation items; ``quick`` uses a smaller Monte Carlo ensemble."""
    return (
        closed_form_items()
        + paper_items()
        + invariant_items()
        + monte_carlo_items(n_samples=150 if quick else 400)
    )
