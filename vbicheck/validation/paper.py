"""The paper's published numbers (its Sections 4.1, 4.2, 5.1, 5.2) with its settings."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..case import Case, load_case
from ..core import bridge as bm
from ..core.amplification import Amplification, Statics, amplification, statics
from ..core.bridge import Bridge
from ..core.crossing import Crossing, analyse_crossing
from ..core.settings import resolve
from ..resources import data_dir
from .items import (
    GOOD,
    PAPER_CLASSES,
    G,
    ValidationItem,
    _paper_item,
)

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


#: row id -> (vbicheck's value, why it differs from the paper)
PAPER_DEVIATIONS = {
    "4.1.2: quarter car, good, 15 m/s: max RMS deflection / delta_st": (
        0.3574,
        "0.357 against 0.34 (+5 %): the paper's text calls its 35 m/s value 0.57 "
        "'1.5 times the result at 15 m/s', i.e. 0.38; vbicheck's ratio is 1.54",
    ),
    "4.1.2: quarter car, good, 35 m/s: max RMS deflection / delta_st": (
        0.5511,
        "0.551 against 0.57 (-3.3 %), with the 15 m/s value the paper's 1.5 ratio",
    ),
    "4.1.2: quarter car, good, 15 m/s: RMS axle force / 392 kN": (
        0.1953,
        "0.195 against 0.16: below what the paper's own body acceleration gives",
    ),
    "4.2.2: half car, good, 15 m/s: max RMS axle force / 392 kN": (
        0.1337,
        "0.134 against 0.12: about +0.01 at every speed (the DLC increments too)",
    ),
    "4.2.2: half car, good, 25 m/s: max RMS axle force / 392 kN": (
        0.1708,
        "0.171 against 0.16: about +0.01 at every speed (the DLC increments too)",
    ),
    "4.2.2: half car, good, 35 m/s: max RMS axle force / 392 kN": (
        0.1973,
        "0.197 against 0.19: about +0.01 at every speed (the DLC increments too)",
    ),
    "5.1: half car, 35 m/s, poor: DLC (front axle)": (
        2.5716,
        "2.57 against 2.49 (3.3 %): every DLC increment is 4-5 % above the paper's",
    ),
}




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
            r.documented or PAPER_DEVIATIONS.get(f"{r.section}: {r.quantity}", (None, None))[1],
        )
        for r in paper_rows()
    ]


