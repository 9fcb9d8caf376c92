"""Parametric sweeps over speed, span and axle spacing (the paper's Section 5)."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .. import __version__
from ..case import Case, CheckSpec, check_cost, check_plausible
from ..core import vehicle as vm
from ..errors import InputError, VbiCheckError
from .runner import Progress, run_many

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

from ..properties import bounce_frequency_hz, frequency_ratio
from .limits import (  # noqa: E402,F401 - re-exported names
    FIGURE_FORMATS,
    MAX_AXLE_SPACING,
    MAX_GRID_POINTS,
    MAX_SPAN,
    MAX_SPEED,
    MAX_SWEEP_SECONDS,
    MIN_AXLE_SPACING,
)


@dataclass(frozen=True, eq=False)
class SweepPoint:
    """One grid point: the case with its span, axle spacing and one speed."""

    case: Case
    span: float
    axle_spacing: float
    speed: float
    n_spans: int = 1


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A parametric study: the tidy table (one row per grid point x surface) and its grid.

    frame columns: speed [m/s], span [m], axle_spacing [m], f1 (bridge
    fundamental) [Hz], frequency_ratio (vehicle body bounce / f1, see
    :func:`body_bounce_frequency`) [-],
    length_ratio (axle spacing / span) [-], surface, roughness_coefficient
    [m^3], daf, daf_moment, dlc_1.. (front first) [-], the maxima of the
    summary table (SI), static_deflection [m], lift_off, error_daf.
    """

    case: Case
    speeds: tuple[float, ...]
    spans: tuple[float, ...]
    axle_spacings: tuple[float, ...]
    frame: pd.DataFrame
    seconds: float = 0.0

    @property
    def base_span(self) -> float:
        s = self.case.bridge.span
        return s if s in self.spans else self.spans[0]

    @property
    def base_axle_spacing(self) -> float:
        s = self.case.vehicle.length
        return s if s in self.axle_spacings else self.axle_spacings[0]

    def to_json_dict(self) -> dict[str, Any]:
        return {
            "vbicheck_version": __version__, "case_sha256": self.case.sha256,
            "title": self.case.title, "speeds": list(self.speeds), "spans": list(self.spans),
            "axle_spacings": list(self.axle_spacings),
            "results": self.frame.to_dict(orient="records"),
        }


def vehicle_with_axle_spacing(case: Case, spacing: float) -> vm.Vehicle:
    """The case's vehicle with front-to-last-axle length ``spacing``, by its model's rule
    (:func:`vbicheck.vehicles.registry.with_axle_spacing`): the half car scales its pitch
    inertia with ``(spacing / S0)^2`` (paper Section 5.3); a truck scales every position
    with ``spacing / S0`` and every pitch inertia with its square. Both keep the vehicle
    frequencies; a one-axle model or a convoy is an :class:`InputError`.

    Parameters
    ----------
    case : Case
        The case whose vehicle is changed.
    spacing : float
        Front-to-last-axle length. [m]
    """
    from ..vehicles.registry import with_axle_spacing

    return with_axle_spacing(case.vehicle, spacing)


def sweep_grid(case: Case, speeds: Sequence[float], spans: Sequence[float] | None = None,
               axle_spacings: Sequence[float] | None = None,
               span_counts: Sequence[int] | None = None) -> list[SweepPoint]:
    """Validate the grid and build one case per point (checks plausibility and cost).

    A span value scales every span of a continuous bridge together (the longest takes
    the value); ``span_counts`` repeats the longest span that many times."""
    speeds = tuple(float(v) for v in speeds)
    spans = tuple(float(s) for s in spans) if spans else (case.bridge.span,)
    if axle_spacings:
        spacings = tuple(float(s) for s in axle_spacings)
    else:
        spacings = (case.vehicle.length,)
    for what, values, lower, upper in (
            ("speeds", speeds, 0.0, MAX_SPEED), ("spans", spans, 0.0, MAX_SPAN),
            ("axle spacings", spacings if axle_spacings else (1.0,), MIN_AXLE_SPACING,
             MAX_AXLE_SPACING)):
        if not values:
            raise InputError(f"sweep {what}: give at least one value")
        for v in values:
            low_ok = v >= lower if lower > 0 else v > 0
            if not (math.isfinite(v) and low_ok and v <= upper):
                bound = f">= {lower:g}" if lower > 0 else "> 0"
                unit = "m/s" if what == "speeds" else "m"
                raise InputError(f"sweep {what}: {v:g}: must be {bound} and <= {upper:g} "
                                 f"[{unit}]")
    bridges = ({int(k): case.bridge.with_span_count(k) for k in span_counts} if span_counts
               else {case.bridge.n_spans: case.bridge})
    n = len(speeds) * len(spans) * len(spacings) * len(bridges)
    if n > MAX_GRID_POINTS:
        raise InputError(f"sweep: {len(spans)} span(s) x {len(spacings)} axle spacing(s) x "
                         f"{len(speeds)} speed(s) = {n} grid points; at most "
                         f"{MAX_GRID_POINTS} (use a coarser grid)")
    vehicles = {s: (vehicle_with_axle_spacing(case, s) if axle_spacings else case.vehicle)
                for s in spacings}
    no_checks = CheckSpec(codes=(), effect=case.check.effect)
    points: list[SweepPoint] = []
    total_seconds = 0.0
    for count, span in ((k, sp) for k in bridges for sp in spans):
        bridge = bridges[count].with_span(span)
        for s in spacings:
            base = dataclasses.replace(case, bridge=bridge, vehicle=vehicles[s], speeds=speeds,
                                       check=no_checks,
                                       source=f"{case.source} (span {span:g} m, axle spacing "
                                              f"{s:g} m)")
            check_plausible(base)
            for v in speeds:
                pc = dataclasses.replace(base, speeds=(v,))
                est = check_cost(pc)
                total_seconds += est.seconds
                points.append(SweepPoint(case=pc, span=span, axle_spacing=s, speed=v,
                                         n_spans=count))
    if total_seconds > MAX_SWEEP_SECONDS:
        raise InputError(f"sweep: {n} grid points would take about "
                         f"{total_seconds / 3600:.1f} h of computing (at most "
                         f"{MAX_SWEEP_SECONDS / 3600:.0f} h); use a coarser grid")
    return points


def body_bounce_frequency(vehicle: vm.Vehicle) -> float:
    """The vehicle's body-bounce frequency on a rigid road [Hz] (see
    :func:`vbicheck.core.vehicle.bounce_frequency`)."""
    return bounce_frequency_hz(vehicle)


def _sweep_task(point: SweepPoint) -> dict[str, Any]:
    """Records of one grid point (all surfaces); raises nothing expected."""
    from ..workflow import run_case

    result = run_case(point.case)
    f1 = result.bridge_frequencies[0]
    frame = result.summary_frame()
    records = []
    for rec in frame.to_dict(orient="records"):
        out = {"speed": point.speed, "span": point.span, "axle_spacing": point.axle_spacing,
               "n_spans": point.n_spans,
               "f1": f1,
               "frequency_ratio": frequency_ratio(point.case.bridge, point.case.vehicle),
               "length_ratio": point.axle_spacing / point.span}
        out.update({k: v for k, v in rec.items() if k != "speed"})
        out["static_deflection"] = result.statics.deflection
        records.append(out)
    return {"records": records, "vehicle_frequencies": list(result.vehicle_frequencies)}


def _sweep_task_safe(point: SweepPoint) -> dict[str, Any]:
    try:
        return _sweep_task(point)
    except VbiCheckError as exc:
        return {"error": f"{point.case.source}, speed {point.speed:g} m/s: "
                         f"{' '.join(str(exc).split())}"}


def _sweep_lost(point: SweepPoint, reason: str) -> dict[str, Any]:
    return {"error": f"{point.case.source}, speed {point.speed:g} m/s: not computed: {reason}"}


def sweep(case: Case, speeds: Sequence[float], spans: Sequence[float] | None = None,
          axle_spacings: Sequence[float] | None = None, *, workers: int = 1,
          scheduler: str | None = None, progress: Progress | None = None,
          span_counts: Sequence[int] | None = None) -> SweepResult:
    """Analyse ``case`` at every grid point (span x axle spacing x speed).

    Spans change the bridge frequency with m and EI kept (paper Section 5.2);
    axle spacings keep the vehicle frequencies by each model's rule
    (:func:`vehicle_with_axle_spacing`; the half car's pitch inertia scales with
    S^2, Section 5.3). Each point is analysed on its own,
    so a point's values do not depend on the rest of the grid.
    """
    import pandas as pd

    t0 = time.perf_counter()
    points = sweep_grid(case, speeds, spans, axle_spacings, span_counts)
    outs = run_many(_sweep_task_safe, points, workers=workers, scheduler=scheduler,
                    progress=progress, stage="sweep", on_lost=_sweep_lost)
    errors = [o["error"] for o in outs if "error" in o]
    if errors:
        raise InputError(errors[0] + (f" (and {len(errors) - 1} more grid points)"
                                      if len(errors) > 1 else ""))
    records = [r for o in outs for r in o["records"]]
    frame = pd.DataFrame.from_records(records)
    frame = frame.sort_values(["n_spans", "span", "axle_spacing", "speed"], kind="mergesort",
                              ignore_index=True)
    sp = tuple(dict.fromkeys(p.span for p in points))
    ax = tuple(dict.fromkeys(p.axle_spacing for p in points))
    return SweepResult(case=case, speeds=tuple(float(v) for v in speeds), spans=sp,
                       axle_spacings=ax, frame=frame, seconds=time.perf_counter() - t0)


def check_figure_options(case: Case, fmt: str = "svg", surface: str | None = None) -> None:
    """Refuse a figure format or surface :func:`write_sweep_figures` cannot use, before
    anything is computed (the CLI calls this first; the writer calls it again)."""
    if fmt not in FIGURE_FORMATS:
        raise InputError(f"sweep figure format {fmt!r}: use svg or png")
    labels = [x.label for x in case.surfaces]
    if surface is not None and surface not in labels:
        raise InputError(f"sweep figure surface {surface!r} is not a surface of the case; "
                         f"use one of {', '.join(labels)}")


def figure_surface(result: SweepResult, surface: str | None = None) -> str:
    """The surface the span and axle-spacing figures show: ``surface``, else "good"
    (the paper's), else the first rough one."""
    labels = list(dict.fromkeys(result.frame["surface"]))
    if surface is not None:
        check_figure_options(result.case, "svg", surface)
        return surface
    if "good" in labels:
        return "good"
    rough = result.frame[result.frame["roughness_coefficient"] > 0]["surface"]
    return str(rough.iloc[0]) if len(rough) else labels[0]


def sweep_figures(result: SweepResult, surface: str | None = None) -> dict[str, Figure]:
    """The paper's Section 5 figures from a sweep, by file stem.

    * ``daf-by-surface``, ``dlc-by-surface``: against speed, one line per surface class
      (Fig. 11/12), at the case's span and axle spacing;
    * ``daf-by-frequency-ratio``, ``dlc-by-frequency-ratio`` (more than one span): one
      line per span, labelled with the vehicle-to-bridge frequency ratio (Fig. 13/14);
    * ``daf-by-axle-spacing``, ``dlc-by-axle-spacing`` (more than one spacing): one line
      per axle spacing (Fig. 15/16).

    DLC is the front axle's (as in the paper).
    """
    from ..report.figures import sweep_figure

    f = result.frame
    span0, s0 = result.base_span, result.base_axle_spacing
    surf = figure_surface(result, surface)
    out: dict[str, Figure] = {}
    base = f[(f["span"] == span0) & (f["axle_spacing"] == s0)]
    where = f"L = {span0:g} m" + (f", S = {s0:g} m" if result.case.vehicle.n_axles > 1 else "")
    dlc_label = "DLC, front axle [-]" if result.case.vehicle.n_axles > 1 else "DLC [-]"

    def pair(stem: str, frame, group: str, about: str) -> None:
        """The DAF and the DLC figure of one grouping (the paper draws them in pairs)."""
        for metric, column, ylabel in (("DAF", "daf", "DAF (mid-span deflection) [-]"),
                                       ("DLC", "dlc_1", dlc_label)):
            out[f"{metric.lower()}-by-{stem}"] = sweep_figure(
                frame, "speed", column, group, xlabel="speed [m/s]", ylabel=ylabel,
                title=f"{metric} for different {about}")

    pair("surface", base, "surface", f"surface conditions ({where})")
    if len(result.spans) > 1:
        sub = f[(f["axle_spacing"] == s0) & (f["surface"] == surf)].copy()
        sub["frequency ratio"] = [f"{r:.2f} (L = {L:g} m, f1 = {f1:.2f} Hz)" for r, L, f1 in
                                  zip(sub["frequency_ratio"], sub["span"], sub["f1"], strict=True)]
        sub = sub.sort_values(["frequency_ratio", "speed"], ascending=[False, True],
                              kind="mergesort")
        pair("frequency-ratio", sub, "frequency ratio",
             f"vehicle/bridge frequency ratios ({surf!r} surface)")
    if len(result.axle_spacings) > 1:
        sub = f[(f["span"] == span0) & (f["surface"] == surf)].copy()
        sub["axle spacing"] = [f"S = {s:g} m (S/L = {r:.2f})" for s, r in
                               zip(sub["axle_spacing"], sub["length_ratio"], strict=True)]
        pair("axle-spacing", sub, "axle spacing",
             f"axle spacings, L = {span0:g} m ({surf!r} surface)")
    return out


def write_sweep_figures(result: SweepResult, folder: str | Path, fmt: str = "svg",
                        surface: str | None = None) -> list[Path]:
    """Write :func:`sweep_figures` to ``folder`` as ``<stem>.svg`` or ``.png``."""
    from ..report.figures import save_figure

    check_figure_options(result.case, fmt, surface)
    d = Path(folder)
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{folder}: cannot create the figure folder ({exc.strerror})"
                         ) from None
    return [save_figure(fig, d / f"{stem}.{fmt}")
            for stem, fig in sweep_figures(result, surface).items()]


