"""Parametric sweeps over speed, span, number of spans and axle spacing (the paper's Section 5).

A span value scales every span of a continuous bridge together (the longest takes the
value, the others keep their proportion); a number of spans gives that many equal spans
as long as the case's longest. The case's ``[analysis] sections`` move with their span:
a section at ``x`` in span ``k`` keeps its place ``(x - x_k) / L_k`` in span ``k``; on a
bridge with fewer spans than ``k`` it is dropped (a warning says where), and its
columns are empty there. Columns keep the case's names for its sections
(``daf moment:x=42.5``), the ``sections`` column gives where they are at each point.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..case import Case, CheckSpec, check_cost, check_plausible
from ..case.objects import provenance
from ..core import vehicle as vm
from ..core.bridge import ModalBridge
from ..core.bridge.effects import section_label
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
    """One grid point: the case with its span, axle spacing and one speed.

    ``span`` is the longest span [m]; ``sections`` the position [m from the left end]
    of each of the case's sections at this point, in the case's order (None: dropped,
    its span does not exist here); ``section_labels`` their names in the case.
    """

    case: Case
    span: float
    axle_spacing: float
    speed: float
    n_spans: int = 1
    sections: tuple[float | None, ...] = ()
    section_labels: tuple[str, ...] = ()
    where: str = ""


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A parametric study: the tidy table (one row per grid point x surface) and its grid.

    frame columns: speed [m/s], span (the longest span) [m], spans (every span
    length, left to right, joined by ``;``) [m], n_spans, sections (where the case's
    sections are at the point, joined by ``;``, ``-`` for a dropped one; only when the
    case has sections) [m], axle_spacing [m], f1 (bridge fundamental) [Hz],
    frequency_ratio (vehicle body bounce / f1, see :func:`body_bounce_frequency`)
    [-], length_ratio (axle spacing / span) [-], surface, roughness_coefficient
    [m^3], daf, daf_moment, dlc_1.. (front first) [-], the maxima of the
    summary table (SI), lift_off, error_daf, error_daf_moment, ``daf <effect>``
    per load effect (a section's under the case's name), static_deflection [m].

    ``spans`` are the swept longest spans [m], ``span_counts`` the numbers of spans,
    ``warnings`` the sections dropped where their span does not exist,
    ``lift_off_warnings`` one per row with lift-off (outside the model's validity: a
    wheel leaves the surface), naming its grid point; the JSON's ``warnings`` hold both.
    """

    case: Case
    speeds: tuple[float, ...]
    spans: tuple[float, ...]
    axle_spacings: tuple[float, ...]
    frame: pd.DataFrame
    seconds: float = 0.0
    span_counts: tuple[int, ...] = ()
    warnings: tuple[str, ...] = ()
    lift_off_warnings: tuple[str, ...] = ()

    def lift_off_summary(self) -> str | None:
        """One line summarising the rows with lift-off (None when there are none): how many,
        on which surfaces and at which speeds; they are outside the model's validity."""
        f = self.frame
        lifted = f[f["lift_off"].astype(bool)] if "lift_off" in f.columns else f.iloc[:0]
        if lifted.empty:
            return None
        surfaces = ", ".join(repr(str(s)) for s in dict.fromkeys(lifted["surface"]))
        lo, hi = float(lifted["speed"].min()), float(lifted["speed"].max())
        speeds = f"{lo:g} m/s" if lo == hi else f"{lo:g}-{hi:g} m/s"
        return (f"lift-off (invalid) in {len(lifted)} of {len(f)} rows (on {surfaces}, at "
                f"{speeds}): a wheel would leave the surface and the linear model no longer "
                "holds there; marked in the table, hollow in the figures, each listed in "
                "the JSON's warnings")

    @property
    def base_span(self) -> float:
        """The longest span of the single-value figures: the case's, else the first. [m]"""
        s = self.case.bridge.span
        return s if s in self.spans else self.spans[0]

    @property
    def base_span_count(self) -> int:
        """The number of spans of the single-value figures: the case's, else the first."""
        k = self.case.bridge.n_spans
        counts = self.span_counts or (k,)
        return k if k in counts else counts[0]

    @property
    def continuous(self) -> bool:
        """True when any grid point has more than one span."""
        return max(self.span_counts or (self.case.bridge.n_spans,)) > 1

    @property
    def base_axle_spacing(self) -> float:
        s = self.case.vehicle.length
        return s if s in self.axle_spacings else self.axle_spacings[0]

    def to_json_dict(self) -> dict[str, Any]:
        """The grid and the rows; a row's ``spans`` and ``sections`` as lists [m]
        (``null`` for a section dropped at that point)."""
        rows = self.frame.to_dict(orient="records")
        for r in rows:
            r["spans"] = _numbers(r["spans"])
            if "sections" in r:
                r["sections"] = _numbers(r["sections"])
        return {
            **provenance(self.case), "speeds": list(self.speeds), "spans": list(self.spans),
            "span_counts": list(self.span_counts or (self.case.bridge.n_spans,)),
            "axle_spacings": list(self.axle_spacings),
            "case_spans": list(self.case.bridge.spans),
            "sections": list(self.case.settings.sections),
            "warnings": list(self.warnings) + list(self.lift_off_warnings),
            "results": rows,
        }


def _joined(values: Sequence[float | None]) -> str:
    """Lengths [m] joined by ``;``, each exact (shortest round trip), ``-`` for None."""
    import numpy as np

    return ";".join("-" if v is None else np.format_float_positional(float(v), trim="-")
                    for v in values)


def _numbers(text: str) -> list[float | None]:
    """The inverse of :func:`_joined`."""
    return [None if t == "-" else float(t) for t in str(text).split(";")]


def moved_sections(case_bridge: ModalBridge, bridge: ModalBridge,
                   sections: Sequence[float]) -> tuple[float | None, ...]:
    """Where the case's ``sections`` lie on a scaled or re-counted ``bridge``.

    A section at ``x`` in span ``k`` of ``case_bridge`` keeps its place in span ``k``:
    ``x' = x'_k + (x - x_k) L'_k / L_k`` (``x_k`` the left support of span ``k``,
    ``L_k`` its length). A span scaled by a factor moves the section by that factor.
    A section whose span ``bridge`` does not have gives None.

    Parameters
    ----------
    case_bridge : ModalBridge
        The bridge the sections were given for.
    bridge : ModalBridge
        The bridge of the grid point.
    sections : sequence of float
        Positions from the left end of ``case_bridge``. [m]

    Returns
    -------
    tuple of float or None
        Positions from the left end of ``bridge`` [m], in the order given.
    """
    old, new = case_bridge.supports, bridge.supports
    out: list[float | None] = []
    for x in sections:
        k = int(case_bridge.span_of(float(x)))
        if k >= bridge.n_spans:
            out.append(None)
            continue
        place = (float(x) - old[k]) / case_bridge.spans[k]
        out.append(float(new[k] + place * bridge.spans[k]))
    return tuple(out)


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
    the value, the others in proportion); ``span_counts`` gives that many equal spans
    as long as the case's longest. The case's sections move with their span
    (:func:`moved_sections`); those whose span a point lacks are left out there
    (:func:`dropped_sections` words the warning).
    """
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
        counts = f"{len(bridges)} span count(s) x " if span_counts else ""
        raise InputError(f"sweep: {counts}{len(spans)} span(s) x {len(spacings)} axle "
                         f"spacing(s) x {len(speeds)} speed(s) = {n} grid points; at most "
                         f"{MAX_GRID_POINTS} (use a coarser grid)")
    vehicles = {s: (vehicle_with_axle_spacing(case, s) if axle_spacings else case.vehicle)
                for s in spacings}
    no_checks = CheckSpec(codes=(), effect=case.check.effect)
    labels = tuple(section_label(x) for x in case.settings.sections)
    points: list[SweepPoint] = []
    total_seconds = 0.0
    for count, span in ((k, sp) for k in bridges for sp in spans):
        bridge = bridges[count].with_span(span)
        where = moved_sections(case.bridge, bridge, case.settings.sections)
        settings = dataclasses.replace(case.settings,
                                       sections=tuple(x for x in where if x is not None))
        if span_counts:
            shape = f"{count} span{'s' if count > 1 else ''} of {span:g} m"
        else:
            shape = f"longest span {span:g} m" if count > 1 else f"span {span:g} m"
        if spans != (case.bridge.span,) or span_counts:
            _check_point_frequency(bridge, count, span, bool(span_counts),
                                   spans != (case.bridge.span,))
        for s in spacings:
            base = dataclasses.replace(case, bridge=bridge, vehicle=vehicles[s], speeds=speeds,
                                       settings=settings, check=no_checks,
                                       source=f"{case.source} ({shape}, axle spacing "
                                              f"{s:g} m)")
            check_plausible(base)
            for v in speeds:
                pc = dataclasses.replace(base, speeds=(v,))
                est = check_cost(pc)
                total_seconds += est.seconds
                points.append(SweepPoint(case=pc, span=span, axle_spacing=s, speed=v,
                                         n_spans=count, sections=where,
                                         section_labels=labels,
                                         where=shape + (f", axle spacing {s:g} m"
                                                        if case.vehicle.n_axles > 1 else "")))
    if total_seconds > MAX_SWEEP_SECONDS:
        raise InputError(f"sweep: {n} grid points would take about "
                         f"{total_seconds / 3600:.1f} h of computing (at most "
                         f"{MAX_SWEEP_SECONDS / 3600:.0f} h); use a coarser grid")
    return points


def _check_point_frequency(bridge: ModalBridge, count: int, span: float,
                           counted: bool, spanned: bool) -> None:
    """Refuse a grid point whose bridge (the case's EI and mass per length on the swept
    span) has a fundamental frequency no real bridge has, naming the grid value at fault
    (``--spans``, else ``--span-counts``), not the case's EI (which is plausible on the
    case's own bridge)."""
    import numpy as np

    from ..core import bridge as bm
    from ..limits import BRIDGE_FREQUENCY_RANGE

    with np.errstate(all="ignore"):
        f1 = float(bm.natural_frequencies(bridge, 1)[0]) / (2 * np.pi)
    lo, hi = BRIDGE_FREQUENCY_RANGE
    if not lo <= f1 <= hi:
        where = f"{count} span(s) of {span:g} m" if counted else f"a longest span of {span:g} m"
        option = f"--spans {span:g}" if spanned else f"--span-counts {count}"
        raise InputError(f"{option}: the grid point's bridge ({where}, the case's EI "
                         f"and mass per length) has a fundamental frequency of {f1:.3g} Hz, "
                         f"outside {lo:g}..{hi:g} Hz of real bridges; give spans whose "
                         "frequency is in that range")


def dropped_sections(case: Case, points: Sequence[SweepPoint]) -> tuple[str, ...]:
    """One warning per section of ``case`` left out at some grid points (its span is
    missing there), naming the section, its span and the numbers of spans."""
    out = []
    for i, x in enumerate(case.settings.sections):
        counts = sorted({p.n_spans for p in points if p.sections and p.sections[i] is None})
        if counts:
            k = int(case.bridge.span_of(x)) + 1
            out.append(f"analysis.sections: {x:g} m lies in span {k}, which a bridge of "
                       f"{', '.join(map(str, counts))} span(s) does not have; its effects "
                       f"are left out there (empty in the CSV and JSON rows)")
    return tuple(out)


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
    # a moved section keeps the case's name, so that one column follows it over the grid
    names = {section_label(x): label for x, label in
             zip(point.sections, point.section_labels, strict=True) if x is not None}
    records = []
    for rec in frame.to_dict(orient="records"):
        out: dict[str, Any] = {"speed": point.speed, "span": point.span,
                               "spans": _joined(point.case.bridge.spans),
                               "n_spans": point.n_spans}
        if point.section_labels:
            out["sections"] = _joined(point.sections)
        out.update({"axle_spacing": point.axle_spacing, "f1": f1,
                    "frequency_ratio": frequency_ratio(point.case.bridge, point.case.vehicle),
                    "length_ratio": point.axle_spacing / point.span})
        out.update({_case_name(k, names): v for k, v in rec.items() if k != "speed"})
        out["static_deflection"] = result.statics.deflection
        records.append(out)
    # the run's own lift-off warnings (one per row outside the model's validity)
    lifted = [f"{point.where}: {w}" for w in result.warnings if w.startswith(LIFT_OFF_PREFIX)]
    return {"records": records, "vehicle_frequencies": list(result.vehicle_frequencies),
            "lift_off": lifted}


#: how :func:`vbicheck.workflow.run_case` begins the warning of a row with lift-off
LIFT_OFF_PREFIX = "lift-off:"


def _case_name(column: str, names: dict[str, str]) -> str:
    """``daf moment:x=25.5`` under the case's name of that section (``names``: the
    point's place label -> the case's)."""
    head, sep, place = column.rpartition(":")
    return f"{head}{sep}{names[place]}" if sep and place in names else column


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
    """Analyse ``case`` at every grid point (span count x span x axle spacing x speed).

    Spans change the bridge frequency with m and EI kept (paper Section 5.2; every
    span scaled with the longest, sections moved with their span, see
    :func:`moved_sections`);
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
    # a point with more spans or sections adds columns: the per-effect DAFs last
    effects = [c for c in frame.columns if c.startswith("daf ")]
    frame = frame[[c for c in frame.columns if c not in effects] + effects]
    frame = frame.sort_values(["n_spans", "span", "axle_spacing", "speed"], kind="mergesort",
                              ignore_index=True)
    sp = tuple(dict.fromkeys(p.span for p in points))
    ax = tuple(dict.fromkeys(p.axle_spacing for p in points))
    counts = tuple(dict.fromkeys(p.n_spans for p in points))
    return SweepResult(case=case, speeds=tuple(float(v) for v in speeds), spans=sp,
                       axle_spacings=ax, frame=frame, seconds=time.perf_counter() - t0,
                       span_counts=counts, warnings=dropped_sections(case, points),
                       lift_off_warnings=tuple(w for o in outs for w in o.get("lift_off", ())))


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


def lengths_text(spans: str) -> str:
    """A row's ``spans`` for people: ``25 + 35 + 25`` (to the centimetre) [m]."""
    return " + ".join(f"{round(v, 2):g}" for v in _numbers(spans))


def sweep_figures(result: SweepResult, surface: str | None = None) -> dict[str, Figure]:
    """The paper's Section 5 figures from a sweep, by file stem.

    * ``daf-by-surface``, ``dlc-by-surface``: against speed, one line per surface class
      (Fig. 11/12), at the case's span, number of spans and axle spacing;
    * ``daf-by-frequency-ratio``, ``dlc-by-frequency-ratio`` (more than one span): one
      line per span, labelled with the vehicle-to-bridge frequency ratio (Fig. 13/14);
    * ``daf-by-axle-spacing``, ``dlc-by-axle-spacing`` (more than one spacing): one line
      per axle spacing (Fig. 15/16);
    * ``daf-by-span-count``, ``dlc-by-span-count`` (more than one number of spans):
      against speed, one line per number of spans, like the span and axle-spacing
      figures; with a single speed, against the number of spans, one line per surface
      class (a line per count would be one point).

    Each figure holds the other grid variables at the case's values (else the first
    swept). Points of rows with lift-off (outside the model's validity) are hollow, as
    in the run report's figures, and the legend says so. DLC is the front axle's (as in
    the paper); DAF is ``daf``, the mid-span deflection of span 1.
    """
    from ..report.figures import sweep_figure

    f = result.frame
    span0, s0, n0 = result.base_span, result.base_axle_spacing, result.base_span_count
    surf = figure_surface(result, surface)
    out: dict[str, Figure] = {}
    at_n0 = f["n_spans"] == n0
    base = f[at_n0 & (f["span"] == span0) & (f["axle_spacing"] == s0)]
    shape = (f"spans {lengths_text(base['spans'].iloc[0])} m" if result.continuous
             else f"L = {span0:g} m")
    where = shape + (f", S = {s0:g} m" if result.case.vehicle.n_axles > 1 else "")
    dlc_label = "DLC, front axle [-]" if result.case.vehicle.n_axles > 1 else "DLC [-]"
    daf_label = ("DAF (deflection:span-1) [-]" if result.continuous
                 else "DAF (mid-span deflection) [-]")

    def pair(stem: str, frame, group: str, title: str, x: str = "speed",
             xlabel: str = "speed [m/s]") -> None:
        """The DAF and the DLC figure of one grouping (the paper draws them in pairs)."""
        for metric, column, ylabel in (("DAF", "daf", daf_label), ("DLC", "dlc_1", dlc_label)):
            out[f"{metric.lower()}-by-{stem}"] = sweep_figure(
                frame, x, column, group, xlabel=xlabel, ylabel=ylabel,
                title=title.format(metric=metric), integer_x=x == "n_spans",
                invalid="lift_off")

    pair("surface", base, "surface", f"{{metric}} for different surface conditions ({where})")
    if len(result.spans) > 1:
        sub = f[at_n0 & (f["axle_spacing"] == s0) & (f["surface"] == surf)].copy()
        ell = "Lmax" if result.continuous else "L"  # a continuous bridge: the longest span
        legend = f"frequency ratio ({n0} spans)" if result.continuous else "frequency ratio"
        sub[legend] = [f"{r:.2f} ({ell} = {L:g} m, f1 = {f1:.2f} Hz)" for r, L, f1 in
                       zip(sub["frequency_ratio"], sub["span"], sub["f1"], strict=True)]
        sub = sub.sort_values(["frequency_ratio", "speed"], ascending=[False, True],
                              kind="mergesort")
        pair("frequency-ratio", sub, legend,
             f"{{metric}} for different vehicle/bridge frequency ratios ({surf!r} surface)")
    if len(result.axle_spacings) > 1:
        sub = f[at_n0 & (f["span"] == span0) & (f["surface"] == surf)].copy()
        sub["axle spacing"] = [f"S = {s:g} m (S/L = {r:.2f})" for s, r in
                               zip(sub["axle_spacing"], sub["length_ratio"], strict=True)]
        pair("axle-spacing", sub, "axle spacing",
             f"{{metric}} for different axle spacings, {shape} ({surf!r} surface)")
    if len(result.span_counts) > 1:
        _span_count_pair(result, pair, span0, s0, surf)
    return out


def _span_count_pair(result: SweepResult, pair, span0: float, s0: float, surf: str) -> None:
    """The figures over the number of spans (see :func:`sweep_figures`)."""
    f = result.frame
    sub = f[(f["span"] == span0) & (f["axle_spacing"] == s0)].copy()
    axle = f", S = {s0:g} m" if result.case.vehicle.n_axles > 1 and len(result.axle_spacings) > 1 \
        else ""
    if len(result.speeds) > 1:
        sub = sub[sub["surface"] == surf]
        sub["spans"] = [f"{n} × {max(_numbers(L)):g} m (f1 = {f1:.2f} Hz)" for n, L, f1 in
                        zip(sub["n_spans"], sub["spans"], sub["f1"], strict=True)]
        pair("span-count", sub, "spans",
             f"{{metric}} for different numbers of spans ({surf!r} surface)")
    else:
        pair("span-count", sub, "surface",
             f"{{metric}} against the number of spans of {span0:g} m "
             f"(v = {result.speeds[0]:g} m/s{axle})", x="n_spans", xlabel="number of spans [-]")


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


