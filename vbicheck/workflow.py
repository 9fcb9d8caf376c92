"""The one orchestrator: case -> analysis -> amplification -> code checks -> result object."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from .case import Case
from .core import vehicle as vm
from .core.amplification import Amplification, Histories
from .core.crossing import Crossing
from .core.model import Model
from .core.surface import Roughness
from .limits import ERROR_FLOOR, MAX_FREQUENCY_POINTS, MAX_MODES
from .results import CaseResult, ResultRow
from .units import speed_text

TWO_PI = 2.0 * np.pi
Progress = Callable[[str, int, int], None]


def hogging_sections(model: Model) -> frozenset[str]:
    """The user sections (``moment:x=...``) whose moment's larger static extreme is hogging:
    a provision takes them by its negative-moment rule (``BridgeQuantities``)."""
    return frozenset(e.name for e in model.effects
                     if e.kind == "moment" and e.is_section and e.sense < 0)


def case_model(case: Case, spectrum=None) -> Model:
    """The frozen :class:`~vbicheck.core.model.Model` of a case (bridge, vehicle,
    roughness spectrum shape and analysis settings); ``spectrum`` a tabulated shape
    instead of the case's power law."""
    rough = case.roughness if spectrum is None else replace(case.roughness, spectrum=spectrum)
    return Model(case.bridge, case.vehicle, rough, case.settings)


def spectra(case: Case) -> list:
    """The distinct spectrum shapes of the case's surfaces (:meth:`Case.spectrum_shapes`);
    the random part runs once per shape (``sigma ~ sqrt(Sd)`` holds only within one)."""
    return case.spectrum_shapes()


def _needs_random(case: Case, spectrum) -> bool:
    return any(s.coefficient > 0 for s in case.surfaces if s.spectrum == spectrum)


@dataclasses.dataclass(frozen=True)
class Runs:
    """The crossings of one spectrum shape per speed: the analysis, and (with the error
    estimate) its coarse companion, its mode-truncation companions with modes fewer
    (:meth:`~vbicheck.core.settings.Resolution.modes_companion`) and more
    (:meth:`~vbicheck.core.settings.Resolution.more_modes_companion`), and its time-step
    companion (:meth:`~vbicheck.core.settings.Resolution.step_companion`)."""

    base: dict[float, Crossing]
    coarse: dict[float, Crossing] | None = None
    modes: dict[float, Crossing] | None = None
    step: dict[float, Crossing] | None = None
    more: dict[float, Crossing] | None = None


def _crossings(model: Model, case: Case, res, need_random: bool, *, companions: bool,
               coarse: dict | None = None, progress: Progress | None = None) -> Runs:
    """Every speed at ``res``; with ``companions`` the companion runs of
    :func:`~vbicheck.core.settings.companions`, the coarse one unless given (a
    refinement's coarse companion is the run before). The crossings are shared with a
    forked child process where that is allowed (:func:`vbicheck.forking.share`; the same
    results)."""
    from .core.linalg import prepare_blas_limit
    from .core.settings import SUBSET_STRIDE
    from .core.settings import companions as companion_runs
    from .forking import share

    kinds = [("base", res, SUBSET_STRIDE if companions else 0)]
    if companions:
        kinds += [(kind, r, 0) for kind, r in
                  companion_runs(res, case.bridge, coarse=coarse is None)]
    # longest first (the child and this process take the next as they finish one): the
    # runs over the whole grid, then the slowest speeds (the most steps)
    plan = sorted(((kind, r, sub, float(v)) for kind, r, sub in kinds for v in case.speeds),
                  key=lambda j: (j[0] != "base", j[3]))

    def job(r, sub, v):
        return lambda: model.crossing(v, r, random=need_random, subset=sub)

    # what the crossings share, made here before the fork so that the child inherits it
    # instead of making it again: the frequency grids and the BLAS thread limiter
    if need_random:
        for _, r, _ in kinds:
            model.analysis_grid(r)
    prepare_blas_limit()

    done = (lambda n: progress("analysis", n, len(plan))) if progress else None
    crossings = share([job(r, sub, v) for _, r, sub, v in plan], done=done)
    # each kind's crossings keyed in the case's order of speeds
    out: dict[str, dict[float, Crossing]] = {
        kind: dict.fromkeys(float(v) for v in case.speeds) for kind, _, _ in kinds}
    for (kind, _, _, v), cr in zip(plan, crossings, strict=True):
        out[kind][v] = cr
    return Runs(out["base"], coarse if coarse is not None else out.get("coarse"),
                out.get("modes"), out.get("step"), out.get("more"))


def analyse(
    case: Case, *, progress: Progress | None = None, resolution=None, spectrum=None
) -> Runs:
    """Crossings at every speed of the case and, with the error estimate, its
    companions (:class:`Runs`: ``.base``, ``.coarse``, ``.modes``, ``.more``, ``.step``),
    for the surfaces of one spectrum shape (None: the case's power law)."""
    model = case_model(case, spectrum)
    res = resolution or model.resolve(case.speeds)
    return _crossings(model, case, res, _needs_random(case, spectrum),
                      companions=case.settings.error_estimate, progress=progress)


#: above this speed [m/s] (144 km/h) a speed given in m/s is more likely a km/h value
PLAUSIBLE_SPEED = 40.0


#: below this speed [km/h] in every value, speeds given in km/h are more likely m/s values
PLAUSIBLE_KMH = 40.0


def speed_warnings(case: Case) -> list[str]:
    """A plausibility warning for speeds above :data:`PLAUSIBLE_SPEED` given in m/s, and
    for speeds given in km/h that are all below :data:`PLAUSIBLE_KMH` (m/s values)."""
    if case.speeds_in_kmh:
        top = max(case.speeds, default=0.0) * 3.6
        if not case.speeds or top >= PLAUSIBLE_KMH:
            return []
        return [f"analysis.speeds_kmh: every speed is below {PLAUSIBLE_KMH:g} km/h (the "
                f"fastest {top:.3g} km/h = {top / 3.6:.3g} m/s): did you mean m/s? then "
                "give speeds"]
    fast = [v for v in case.speeds if v > PLAUSIBLE_SPEED]
    if not fast:
        return []
    named = fast[:NAMED_SPEEDS]  # (a sweep of 200 speeds named 49 on one line)
    more = (f" and {len(fast) - len(named)} more up to {max(fast):g} m/s "
            f"({max(fast) * 3.6:.0f} km/h)" if len(fast) > len(named) else "")
    values = ", ".join(f"{v:g}" for v in named)
    kmh = ", ".join(f"{v * 3.6:.0f}" for v in named)
    verb = "is" if len(fast) == 1 else "are"
    return [f"analysis.speeds: {values} m/s ({kmh} km/h){more} {verb} above "
            f"{PLAUSIBLE_SPEED:g} m/s ({PLAUSIBLE_SPEED * 3.6:.0f} km/h) for highway traffic: "
            "did you mean km/h? then give speeds_kmh"]


#: implausible speeds a warning names one by one (the rest are counted)
NAMED_SPEEDS = 8


#: a measured spectrum's sampling scatter (relative standard error of the PSD,
#: ``sqrt(2 / dof)``) above which its row is warned of
MEASURED_SCATTER = 0.3


def measured_spectrum_warnings(case: Case, f1_hz: float) -> list[str]:
    """A warning per surface whose spectrum is estimated from a measured profile (a
    ``psd`` row) where its estimate is least certain among the spatial frequencies at which
    the bridge's fundamental ``f1_hz`` [Hz] is excited at the case's speeds
    (``Omega = 2 pi f1 / v``), when the PSD's sampling scatter there, ``sqrt(2 / dof)``,
    exceeds :data:`MEASURED_SCATTER`: the row's DAF then rests on a PSD few profile
    segments estimate, which its numerical error estimate does not include (a tester's
    finding: the 200 m example profile gave its psd row a DAF of 1.34 at 35 m/s, below
    the 'good' class, though its Sd lies above good's)."""
    out = []
    for s in case.surfaces:
        if s.spectrum is None or not s.spectrum.dof:
            continue
        # (the fewest degrees of freedom; of equal ones the fastest speed, the most dynamic)
        dof, _, worst = min((s.spectrum.dof_at(2 * np.pi * f1_hz / v), -v, v)
                            for v in case.speeds)
        scatter = float(np.sqrt(2.0 / dof))
        if scatter <= MEASURED_SCATTER:
            continue
        n = f1_hz / worst
        fit = s.label.removesuffix(" psd") + " fit"
        fit_note = (f"; the '{fit}' row's Sd(Omega0) has a stated interval"
                    if any(x.label == fit for x in case.surfaces) else "")
        out.append(
            f"surface '{s.label}': the measured spectrum rests on about {dof:.0f} degrees of "
            f"freedom at {n:.3g} cycles/m ({1 / n:.3g} m wavelengths), where the bridge's "
            f"fundamental ({f1_hz:.3g} Hz) is excited at "
            f"{speed_text(worst, case.speeds_in_kmh)}: sampling alone scatters the PSD "
            f"there by about {scatter:.0%} (sigma by about half that), which the numerical "
            f"error estimate does not include; a longer profile (more segments) narrows it"
            f"{fit_note}")
    return out


def setting_warnings(case: Case) -> list[str]:
    """A warning for a setting the case file gives that the analysis does not use:
    ``analysis.approach_length`` with ``start = "stationary"`` (the run-up is only for a
    start from rest)."""
    given = case.document.get("analysis", {})
    if "approach_length" in given and case.settings.start == "stationary":
        return [f"analysis.approach_length = {given['approach_length']!r} is not used: it is "
                "the run-up of start = 'rest', and the case starts stationary (the vehicle in "
                "stationary random motion when it reaches the bridge)"]
    return []


#: how often a case is re-run finer when a check's margin lies within its error estimate;
#: each level doubles the frequency points, divides the step by 1.5 and adds two modes
#: (about 3x the cost of the level before), so two levels cost about 13x the first run
MAX_REFINEMENTS = 2


def run_case(
    case: Case,
    *,
    codes_dirs: Sequence[Path] = (),
    progress: Progress | None = None,
    max_refinements: int = MAX_REFINEMENTS,
) -> CaseResult:
    """Analyse every speed x surface of ``case`` and check it against the case's provisions.

    When a check's margin lies within the numerical error estimate of its DAF (the
    comparison does not decide) and a provision's verdict depends on it
    (:func:`refinement_decides`), the analysis is repeated with :meth:`Resolution.refined`
    (its companion for the error estimate is then the run before) up to
    ``max_refinements`` times; a check still undecided stays ``incomplete``.
    """
    if not isinstance(case, Case):  # a path, as the CLI takes it
        raise TypeError(f"run_case takes a Case (vbicheck.load_case(path)), not "
                        f"{type(case).__name__} {case!r}")
    t0 = time.perf_counter()
    model = case_model(case)
    res = model.resolve(case.speeds)
    runs = {sp: analyse(case, progress=progress, resolution=res, spectrum=sp)
            for sp in spectra(case)}
    with_error = case.settings.error_estimate
    result = _assemble(case, model, res, res.coarsened() if with_error else None,
                       runs, codes_dirs, t0, refinements=0)
    for level in range(1, max_refinements + 1):
        if not with_error or not refinement_decides(result.checks):
            break
        finer = res.refined(add_modes=case.bridge.modes is None)
        if finer.frequency_points > MAX_FREQUENCY_POINTS or finer.modes > MAX_MODES:
            break
        if finer.modes > res.modes:  # the step its highest mode needs (settings.resolve)
            finer = finer.step_for(float(case.bridge.frequencies(finer.modes)[-1]))
        runs = {sp: _crossings(case_model(case, sp), case, finer, _needs_random(case, sp),
                               companions=True, coarse=prev.base)
                for sp, prev in runs.items()}
        result = _assemble(case, model, finer, res, runs, codes_dirs, t0, refinements=level)
        res = finer
    return result


def refinement_decides(checks) -> bool:
    """Whether a finer analysis could change a provision's verdict: some provision has an
    undecided check (its margin within the error estimate) and no decided exceedance. A
    provision a valid check already exceeds stays exceeded however its undecided checks
    come out, so they are left undecided (and listed so) rather than refined at about 3x
    the cost per level (the three-span example: 2 s instead of 12 s for the same
    verdicts)."""
    from .compare import governing
    from .verdicts import CheckVerdict

    return any(g.verdict != CheckVerdict.EXCEEDED and any(c.undecided for c in g.excluded)
               for g in governing(checks).values())


def _assemble(case: Case, model: Model, res, coarse_res, runs: dict,
              codes_dirs: Sequence[Path], t0: float, *, refinements: int) -> CaseResult:
    """Rows, checks and verdict of computed crossings: ``runs`` maps each spectrum shape
    to its crossings per speed and their companion runs (or None)."""
    first = runs.get(None, next(iter(runs.values())))
    base, coarse = first.base, first.coarse
    t1 = time.perf_counter()
    ref = model.statics()
    rows: list[ResultRow] = []
    warnings: list[str] = []
    kappa = case.settings.peak_factor
    for v in case.speeds:
        # each crossing of this speed prepared once for every class
        at_speed = {sp: _speed_histories(run, v, ref) for sp, run in runs.items()}
        for s in case.surfaces:
            h = at_speed[s.spectrum]
            a = h.base.amplification(s.coefficient, kappa)
            err: dict = {}
            if h.coarse is not None:
                a, err = _with_errors(a, h, s.coefficient, kappa)
            rows.append(
                ResultRow.from_amplification(
                    a, speed=v, surface=s.label, roughness_coefficient=s.coefficient, error=err
                )
            )
            if a.lift_off:
                warnings.append(lift_off_warning(a.min_contact_force, case.vehicle.labels,
                                                 speed_text(v, case.speeds_in_kmh), s.label,
                                                 kappa))
    warnings.extend(opposite_sense_warnings(model, ref))
    if case.settings.error_estimate and case.bridge.modes is not None and res.modes > 1:
        warnings.append(f"bridge.modes = {case.bridge.modes} fixes the number of modes: their "
                        "truncation is part of the model, so the error estimate has no "
                        "mode-truncation part measured alone (only the coarse companion's "
                        "two modes fewer; leave bridge.modes out to have it measured)")
    f_bridge = tuple(float(w / TWO_PI) for w in case.bridge.frequencies(res.modes))
    f_vehicle = tuple(float(w / TWO_PI) for w in vm.natural_frequencies(case.vehicle))
    from .compare import overall_verdict, provision_warning_items, run_checks

    # the warnings about the provisions themselves, recorded as made: the report says them
    # beside each provision's verdict rather than among the analysis's
    notes: list[str] = []
    for own, text in provision_warning_items(case.check.codes, codes_dirs, case.check.effect):
        warnings.append(text)
        if own:
            notes.append(text)
    warnings.extend(speed_warnings(case))
    warnings.extend(setting_warnings(case))
    warnings.extend(measured_spectrum_warnings(case, f_bridge[0]))
    if refinements:
        warnings.append(
            f"refined {refinements} time(s) (frequency points {res.frequency_points}, step "
            f"{res.time_step * 1e3:.3g} ms, {res.modes} modes) because a check's margin was "
            "within the numerical error estimate")

    from .quantities import BridgeQuantities

    parts = model.loaded_parts
    quantities = BridgeQuantities(
        # one span: the fundamental frequency only, as BridgeQuantities.simple_span
        frequencies=f_bridge if case.bridge.n_spans > 1 else f_bridge[:1],
        spans=case.bridge.spans, n_axles=case.vehicle.n_axles,
        loaded_lengths={name: p.length for name, p in parts.items() if p.length > 0},
        axles_on_lines={name: p.axles for name, p in parts.items() if p.axles},
        hogging_sections=hogging_sections(model))
    low = under_counted(case, f_bridge, f_vehicle)
    checks = run_checks(
        rows,
        quantities=quantities,
        provision_ids=case.check.codes,
        effect=case.check.effect,
        codes_dirs=codes_dirs,
        under_counted=low,
    )
    from .compare import check_status_warnings

    status = check_status_warnings(checks, case.check.codes, codes_dirs)
    warnings.extend(status)
    notes.extend(status)
    t2 = time.perf_counter()
    return CaseResult(
        case=case,
        bridge_frequencies=f_bridge,
        vehicle_frequencies=f_vehicle,
        statics=ref,
        resolution=res,
        coarse_resolution=coarse_res if coarse is not None else None,
        rows=tuple(rows),
        crossings=base,
        spectrum_crossings={s.label: runs[s.spectrum].base for s in case.surfaces
                            if s.spectrum is not None},
        checks=tuple(checks),
        verdict=overall_verdict(checks, case.check.codes),
        warnings=tuple(warnings),
        provision_notes=tuple(notes),
        timings={"analysis": t1 - t0, "checks": t2 - t1},
        refinements=refinements,
        codes_dirs=tuple(Path(d) for d in codes_dirs),
        loaded_parts=dict(parts),
    )


#: the peak factor of the paper's DAF (mean + 1 sigma): below it the random part of the
#: roughness is under-counted and a covered check is not decided
MIN_PEAK_FACTOR = 1.0
#: the default band of spatial frequencies [rad/m] (ISO 8608's, case-file default)
DEFAULT_BAND = Roughness.band


def under_counted(case: Case, bridge_hz: Sequence[float], vehicle_hz: Sequence[float]) -> str:
    """Why the DAFs of ``case`` are only lower bounds, or "": a peak factor below
    :data:`MIN_PEAK_FACTOR`, or a ``surface.band`` that leaves out the spatial frequency
    ``2 pi f / v`` (inside :data:`DEFAULT_BAND`) at which a vehicle mode or an analysed
    bridge mode (``bridge_hz``, ``vehicle_hz`` [Hz]; a support's shear and a hogging
    moment's f2 rest on the higher ones) is excited at one of the case's speeds [m/s]: that
    part of the roughness never enters sigma. A covered check is then not decided (an
    exceeded one is: more roughness only raises the DAF)."""
    kappa = case.settings.peak_factor
    rough = case.vehicle.n_dof > 0 and any(s.coefficient > 0 for s in case.surfaces)
    if not rough:
        return ""  # no random part to count (a moving force, a smooth deck)
    if kappa < MIN_PEAK_FACTOR:
        return (f"analysis.peak_factor {kappa:g} is below {MIN_PEAK_FACTOR:g} (the paper's "
                "DAF, mean + 1 sigma): the roughness's random part is under-counted, so a "
                "DAF below the allowance does not show that it is covered")
    lo, hi = case.roughness.band
    named = [(f, "the bridge's fundamental" if i == 0 else f"the bridge's mode {i + 1}")
             for i, f in enumerate(bridge_hz)] + [
        (f, f"the vehicle's mode {i + 1}") for i, f in enumerate(vehicle_hz)]
    for f, what in named:
        for v in case.speeds:
            omega = 2.0 * np.pi * f / v
            if DEFAULT_BAND[0] <= omega <= DEFAULT_BAND[1] and not lo <= omega <= hi:
                return (f"surface.band [{lo:g}, {hi:g}] rad/m leaves out {omega:.3g} rad/m, "
                        f"where {what} ({f:.3g} Hz) is excited at {v:g} m/s: that part of "
                        "the roughness never enters the DAF, so a DAF below the allowance "
                        "does not show that it is covered")
    return ""


#: the raw sign convention's sense of each kind, and its opposite
_SENSES = {"deflection": ("downward", "upward"), "moment": ("sagging", "hogging"),
           "shear": ("upward", "downward"), "reaction": ("upward", "downward")}


def opposite_sense_warnings(model: Model, ref) -> list[str]:
    """One warning per effect whose opposite sense has the larger static extreme
    (``ref.opposite``): its DAF is that of its own sense, the other is not checked unless
    a section computes it."""
    out = []
    # a user section's effects take the sense of their larger extreme
    sections = {(e.kind, round(e.x, 9)) for e in model.effects if e.is_section}
    for e in model.effects:
        if e.name not in ref.opposite or (e.kind, round(e.x, 9)) in sections:
            continue
        own, other = _SENSES[e.kind][::1 if (e.sense or 1.0) > 0 else -1]
        remedy = (f"add {e.x:g} to analysis.sections to compute the {other} sense there"
                  if e.kind in ("deflection", "moment") else
                  f"the {other} sense at a support is not computed")
        out.append(f"{e.name}: its {other} extreme under the static axle loads "
                   f"({ref.opposite[e.name]:.4g} {e.unit}) exceeds its {own} one "
                   f"({ref.effects[e.name]:.4g} {e.unit}), the sense its DAF and checks take; "
                   + remedy)
    return out


def lift_off_warning(min_forces, labels, speed: str, surface: str, kappa: float) -> str:
    """The warning of a row with lift-off: which axle's contact force minus ``kappa`` sigma
    drops lowest below zero ([N] per axle in ``min_forces``, in the order of the vehicle's
    axle ``labels``; a vehicle of one axle is not named), and which others go below zero
    too. ``speed`` as the case gives speeds, e.g. "25 m/s"."""
    below = sorted((p, label) for p, label in zip(min_forces, labels, strict=True) if p < 0)
    p, lowest = below[0]
    others = ", ".join(f"'{label}'" for _, label in below[1:])
    plural = "s" if len(below) > 2 else ""
    also = f" (axle{plural} {others} below zero too)" if others else ""
    which = f" of axle '{lowest}'" if len(labels) > 1 else ""
    return (f"lift-off: at {speed} on '{surface}' the contact force{which} minus "
            f"{kappa:g} sigma drops to {p / 1e3:.1f} kN{also}; a wheel would leave the surface "
            "and the linear model no longer holds")


def daf_error(value: float, coarse: float, modes: float = 0.0, step: float = 0.0) -> float:
    """Estimated error of a DAF ``value`` [-]: its coarse companion's difference
    ``|value - coarse|`` plus the mode truncation and the time step each measured alone (``modes``,
    ``step``: what :func:`~vbicheck.core.settings.companion_drop` modes fewer plus what as
    many more change, and 1.5 times the
    step change, on a subset of the quadrature), never below ``ERROR_FLOOR * |value|``.
    The coarse companion changes the frequency points, the step and the modes at once, and
    their effects can cancel (Example 2 at 15 m/s: the moment DAF moves -1.6e-4 with twice
    the points and +4.6e-4 with six modes more; the three-span example at 25 m/s: span 1's
    moment DAF 3.5e-4 from the coarse companion against an actual 1.4e-3, mostly the
    step's); adding the sources measured alone bounds that cancellation."""
    return max(abs(value - coarse) + modes + step, ERROR_FLOOR * abs(value))


@dataclasses.dataclass(frozen=True)
class _SpeedHistories:
    """The :class:`~vbicheck.core.amplification.Histories` of one speed's crossings of one
    spectrum shape, each prepared once for every class: the analysis and, with the error
    estimate, its coarse companion, its panel subset, the mode-truncation companions (modes
    fewer, modes more) and the time-step companion (None when not run)."""

    base: Histories
    coarse: Histories | None = None
    subset: Histories | None = None
    modes: Histories | None = None
    step: Histories | None = None
    more: Histories | None = None


def _speed_histories(run: Runs, speed: float, ref) -> _SpeedHistories:
    """The histories of ``run``'s crossings at ``speed`` (:class:`_SpeedHistories`)."""
    cr = run.base[speed]
    base = Histories(cr, ref)
    if run.coarse is None:
        return _SpeedHistories(base)
    subset = Histories(dataclasses.replace(cr, variance=cr.variance_subset), ref)

    def of(companion: dict | None) -> Histories | None:
        return None if companion is None else Histories(companion[speed], ref)

    return _SpeedHistories(base, of(run.coarse), subset, of(run.modes), of(run.step),
                           of(run.more))


def _subset_part(sub: dict, companion: Histories | None, coefficient: float,
                 kappa: float) -> dict:
    """Per effect, |DAF of the run on its panel subset (``sub``: name -> DAF) - DAF of the
    ``companion`` run on the same subset| (one source of error measured alone), or {}. [-]"""
    if companion is None:
        return {}
    other = companion.dafs(coefficient, kappa)
    return {name: abs(daf - other[name]) for name, daf in sub.items()}


def _both(fewer: dict, more: dict) -> dict:
    """Per effect, the sum of the two mode-truncation parts of the error estimate (a missing
    one counts 0; not a number when either is). Against a run with 18 modes more, the larger
    of the two left 2 of the three-span example's 100 DAFs above their estimates at each of
    25 and 35 m/s (an end support's reaction and shear on the smooth surface; at 35 m/s
    3.9e-4 against an actual 5.6e-4; the 2 at 15 m/s lie at the floor, ``ERROR_FLOOR``):
    on a continuous bridge the groups of modes do not contribute in decreasing order, so
    neither the last group kept nor the next one bounds what all the dropped modes give; on
    a simple span neither does modes fewer alone everywhere (Example 2 at 20 and 30 m/s, on
    a 25 m span: settings.companions)."""
    return {name: float(fewer.get(name, 0.0) + more.get(name, 0.0))
            for name in {*fewer, *more}}


def _with_errors(a: Amplification, h: _SpeedHistories, coefficient: float,
                 kappa: float) -> tuple[Amplification, dict]:
    """``a`` with each effect's DAF error estimated from the companion runs of ``h`` (their
    DAFs, and the coarse companion's DLC: nothing else of them is needed), and the row's
    error record."""
    coarse = h.coarse.dafs(coefficient, kappa)
    sub = h.subset.dafs(coefficient, kappa)
    # the truncation: the companions with modes fewer and with modes more
    # (settings.companions), their differences added
    modes = _both(_subset_part(sub, h.modes, coefficient, kappa),
                  _subset_part(sub, h.more, coefficient, kappa))
    step = _subset_part(sub, h.step, coefficient, kappa)
    effects = {
        name: dataclasses.replace(
            e, error=daf_error(e.daf, coarse[name], modes.get(name, 0.0), step.get(name, 0.0)),
            error_modes=modes.get(name), error_step=step.get(name))
        for name, e in a.effects.items()
    }
    a = dataclasses.replace(a, effects=effects)
    # the row's mid-span pair is span 1's deflection and moment effects
    defl, mom = a.effects["deflection:span-1"], a.effects["moment:span-1"]
    dlc = h.coarse.dlc(coefficient, kappa)
    return a, {
        "daf": defl.error, "daf_moment": mom.error,
        "dlc": [abs(x - y) for x, y in zip(a.dlc, dlc, strict=True)],
        "modes": {"daf": defl.error_modes or 0.0, "daf_moment": mom.error_modes or 0.0},
        "step": {"daf": defl.error_step or 0.0, "daf_moment": mom.error_step or 0.0},
    }
