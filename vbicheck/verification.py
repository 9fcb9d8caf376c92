"""``vbicheck verify``: the spectral sigma against a seeded Monte Carlo ensemble."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from .case import Case
from .core.montecarlo import model_ensemble

#: agreement band, in standard errors of the ensemble sigma: at least this many ...
STANDARD_ERRORS = 3.0
#: ... and enough that a correct model fails the whole comparison by chance with this
#: probability at most (Bonferroni over the points compared: 3.5 standard errors for 24
#: points, 3.75 for 57; three per point alone fail one comparison in seven at 57 points)
FAMILY_FALSE_ALARM = 0.01


def band_standard_errors(n_points: int) -> float:
    """Standard errors of the agreement band for ``n_points`` compared points: the
    two-sided normal quantile of ``FAMILY_FALSE_ALARM / n_points``, at least
    :data:`STANDARD_ERRORS`."""
    from statistics import NormalDist

    z = NormalDist().inv_cdf(1.0 - FAMILY_FALSE_ALARM / (2.0 * max(n_points, 1)))
    return max(STANDARD_ERRORS, z)


def describe(name: str, n_spans: int = 1) -> str:
    """Readable label of an output name: ``deflection:span-1`` -> "mid-span deflection"
    (on a simple span; "mid-span deflection, span 2" on a continuous one),
    ``force:axle-1`` -> "axle 1 force", ``moment:support-2`` -> "moment at support 2"."""
    kind, _, place = name.partition(":")
    if kind == "force":
        return f"axle {place.split('-')[1]} force"
    if kind == "acceleration":
        return "body acceleration"
    if place.startswith("span-"):
        label = f"mid-span {kind}"
        return label if n_spans == 1 else f"{label}, span {place[5:]}"
    if place.startswith("support-"):
        return f"{kind} at support {place[8:]}"
    return f"{kind} at {place}"


#: units of the outputs by kind [SI]
_UNITS = {"deflection": "m", "moment": "N m", "shear": "N", "reaction": "N", "force": "N",
          "acceleration": "m/s^2"}
#: a band wider than this (relative) cannot tell a sign or factor slip of the size the
#: suite guards against (0.1 % target, slips of a few per cent) from sampling noise
WEAK_BAND = 0.10
#: the front-axle positions compared, as fractions of the bridge's length
FRACTIONS = (0.25, 0.5, 0.75, 1.0)


def output_unit(name: str) -> str:
    """SI unit of an output named ``<kind>:<place>``."""
    return _UNITS.get(name.partition(":")[0], "")


def samples_to_resolve(n_points: int) -> int:
    """The smallest ensemble whose band over ``n_points`` compared points is at most
    :data:`WEAK_BAND` (``band_standard_errors(n) / sqrt(2 N)``): the default of
    ``vbicheck verify``."""
    z = band_standard_errors(n_points)
    return max(10, int(np.ceil((z / WEAK_BAND) ** 2 / 2.0)))


def _power_note(band: float, n_samples: int, n_points: int, agree: bool) -> str:
    """What the comparison can and cannot detect with this ensemble size."""
    if n_points == 0:
        return "nothing was compared: no output has a random response at the positions"
    if band <= WEAK_BAND:
        return ""
    needed = samples_to_resolve(n_points)
    head = (f"N = {n_samples} resolves only differences above {band:.0%} (the band of "
            f"{n_points} points)")
    if not agree:  # a point outside even this wide band is a disagreement all the same
        return f"{head}; a point lies outside it all the same"
    return (f"{head}: too few samples to decide agreement (a slip of a few per cent would "
            f"pass); N >= {needed}, or leave --monte-carlo out, resolves {WEAK_BAND:.0%}")


class _Record(Mapping):
    """Read-only mapping view of a frozen dataclass's fields (``rec["ratio"]`` is
    ``rec.ratio``), so a result reads like the JSON it writes; :meth:`to_dict` gives it."""

    def __getitem__(self, key: str) -> Any:
        if key in self._names():
            return getattr(self, key)
        raise KeyError(key)

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    def _names(self) -> tuple[str, ...]:
        return tuple(f.name for f in fields(self))  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: nested records as dicts, tuples as lists."""
        def plain(v: Any) -> Any:
            if isinstance(v, _Record):
                return v.to_dict()
            if isinstance(v, tuple | list):
                return [plain(x) for x in v]
            return v
        return {k: plain(getattr(self, k)) for k in self._names()}


@dataclass(frozen=True, eq=False)
class VerificationPoint(_Record):
    """One output at one front-axle position: spectral against ensemble sigma.

    Attributes
    ----------
    output : str
        Output name.
    quantity : str
        Readable label of the output.
    unit : str
        SI unit of the output.
    position : float
        Front-axle position. [m]
    spectral, ensemble : float
        Spectral and ensemble sigma. [unit]
    ratio : float
        Ensemble / spectral. [-]
    band : float
        Three standard errors, relative. [-]
    agree : bool
        Whether the point agrees.
    """

    output: str
    quantity: str
    unit: str
    position: float
    spectral: float
    ensemble: float
    ratio: float
    band: float
    agree: bool


@dataclass(frozen=True, eq=False)
class Verification(_Record):
    """The result of ``vbicheck verify`` (frozen, like every other result).

    Attributes
    ----------
    speed : float
        Vehicle speed. [m/s]
    n_samples : int
        Ensemble size.
    seed : int
        Seed of the ensemble.
    roughness_coefficient : float
        Sd the sigmas are scaled to. [m^3]
    standard_errors : float
        Standard errors of the band.
    relative_standard_error : float
        Relative standard error of an ensemble sigma. [-]
    rk4_time_step : float
        RK4 time step. [s]
    resolution : dict
        Numerical settings.
    axle_roughness : str
        Axle roughness setting.
    start : str
        Start of the random part.
    points : tuple of VerificationPoint
        The points compared.
    agree : bool
        Every point agrees, and at least one was compared.
    decided : bool
        Something was compared, and the band is at most :data:`WEAK_BAND` wide or a point
        lies outside it: an agreement within a wider band decides nothing (``vbicheck
        verify`` exits 3).
    resolving_power : float
        The relative band. [-]
    note : str
        What the comparison can and cannot detect.
    spectral_seconds, ensemble_seconds : float
        Wall-clock times. [s]
    """

    speed: float
    n_samples: int
    seed: int
    roughness_coefficient: float
    standard_errors: float
    relative_standard_error: float
    rk4_time_step: float
    resolution: dict
    axle_roughness: str
    start: str
    points: tuple[VerificationPoint, ...]
    agree: bool
    decided: bool
    resolving_power: float
    note: str
    spectral_seconds: float
    ensemble_seconds: float


def compare_with_ensemble(
    case: Case,
    *,
    n_samples: int | None,
    seed: int,
    speed: float | None = None,
    fractions=FRACTIONS,
    progress: Callable[[int, int], None] | None = None,
    before_ensemble: Callable[[int], None] | None = None,
) -> Verification:
    """Spectral and ensemble sigma of every output at front-axle positions
    ``fractions * length`` (the bridge's total length), with an ensemble of ``n_samples``
    (None: the smallest that resolves :data:`WEAK_BAND` over the points it may compare).
    ``before_ensemble(n)``, when given, is called with the ensemble's size before it is
    integrated (``vbicheck verify``'s cost guard: it may raise).

    Returns a frozen :class:`Verification` (readable as a mapping; ``to_dict()`` for JSON)
    with one point per output and position (``output`` its name, ``quantity`` a readable
    label); sigma is scaled to the case's roughest surface (the ratio does not depend on it).
    """
    from .workflow import case_model

    model = case_model(case)
    v = float(speed if speed is not None else max(case.speeds))
    res = model.resolve([v])
    t0 = time.perf_counter()
    cr = model.crossing(v, res)
    t1 = time.perf_counter()
    positions = np.asarray(fractions, dtype=float) * case.bridge.length
    sd = max((s.coefficient for s in case.surfaces), default=0.0) or 2e-6
    candidates = _candidates(model, cr, positions, sd, case.bridge.length)
    if n_samples is None:
        n_samples = samples_to_resolve(len(candidates))
    if before_ensemble is not None:
        before_ensemble(n_samples)
    mc = model_ensemble(model, v, res, positions, n_samples, seed, progress=progress)
    t2 = time.perf_counter()
    n_spans = case.bridge.n_spans
    pairs = []
    for name, k, x, spectral in candidates:
        ens = float(mc.sigma_of(name)[k] * np.sqrt(sd))
        if spectral == 0.0 and ens == 0.0:
            continue  # no random response at this point (e.g. the section is at rest)
        pairs.append((name, x, spectral, ens))
    z = band_standard_errors(len(pairs))
    band = z * mc.relative_standard_error
    points = []
    for name, x, spectral, ens in pairs:
        # a zero spectral sigma against a non-zero ensemble one disagrees (ratio inf)
        ratio = ens / spectral if spectral > 0.0 else float("inf")
        points.append(VerificationPoint(
            output=name, quantity=describe(name, n_spans), unit=output_unit(name),
            position=x, spectral=spectral, ensemble=ens, ratio=ratio,
            band=band, agree=bool(abs(ratio - 1.0) <= band)))
    # nothing compared is never agreement (all([]) would be True)
    agree = bool(points) and all(p.agree for p in points)
    return Verification(
        speed=v, n_samples=mc.n_samples, seed=mc.seed, roughness_coefficient=sd,
        standard_errors=z, relative_standard_error=mc.relative_standard_error,
        rk4_time_step=mc.time_step, resolution=res.to_dict(),
        axle_roughness=case.settings.axle_roughness, start=case.settings.start,
        points=tuple(points), agree=agree,
        decided=bool(points) and (band <= WEAK_BAND or not agree),
        resolving_power=band, note=_power_note(band, mc.n_samples, len(points), agree),
        spectral_seconds=t1 - t0, ensemble_seconds=t2 - t1)


def _candidates(model, cr, positions: np.ndarray, sd: float, length: float
                ) -> list[tuple[str, int, float, float]]:
    """The points that may be compared: (output, index of the position, position [m], its
    spectral sigma scaled to ``sd`` [m^3], in the output's unit), every output at every
    position but a support's shear and reaction where an axle stands on a support: they
    jump as the axle passes it, and the two methods may take either side of the jump (the
    sprung mass at the far support: 0.64 of the spectral sigma)."""
    from .core.crossing import event_positions

    events = event_positions(model.bridge, model.vehicle)
    tol = 1e-9 * max(length, 1.0)
    out = []
    for k, x in enumerate(positions):
        on_support = bool(np.any(np.abs(events - x) <= tol))
        for name in cr.outputs:
            if on_support and name.startswith(("shear:", "reaction:")):
                continue
            variance = max(float(np.interp(x, cr.front, cr.variance_of(name))), 0.0)
            out.append((name, k, float(x), float(np.sqrt(variance * sd))))
    return out


def verify_case(
    case: Case,
    *,
    n_samples: int | None,
    seed: int,
    speed: float | None = None,
    progress: Callable[[int, int], None] | None = None,
    before_ensemble: Callable[[int], None] | None = None,
) -> Verification:
    """The result of ``vbicheck verify`` (see :func:`compare_with_ensemble`)."""
    return compare_with_ensemble(
        case, n_samples=n_samples, seed=seed, speed=speed, progress=progress,
        before_ensemble=before_ensemble,
    )
