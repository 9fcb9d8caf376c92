"""International Roughness Index: the golden quarter-car at 80 km/h (ASTM E1926, Sayers 1995).

States ``x = [z_s, z_s', z_u, z_u']`` (sprung and unsprung motion in slope
units) driven by the profile slope; parameters per unit sprung mass
``k1 = 653 s^-2`` (tyre), ``k2 = 63.3 s^-2`` (suspension), ``c = 6.0 s^-1``,
``mu = 0.15`` (Sayers, Gillespie & Paterson 1986, World Bank Technical Paper
46; ASTM E1926). The recursion ``x_{i+1} = ST x_i + PR s_i`` with
``ST = exp(A dt)``, ``PR = A^-1 (ST - I) B`` and ``dt = spacing / v`` is the
exact state-transition discretisation for a profile that is linear between
samples. The input ``s_i = (y_{i+k} - y_i) / (k spacing)`` is the slope of the
250 mm moving average, ``k = max(1, round(0.25 / spacing))`` (so it averages
only for intervals below about 0.167 m, as in the Sayers listing). The state
starts at the mean slope of the first 11 m with zero relative velocity and is
carried through the whole profile; a segment's IRI is the mean of
``|z_s' - z_u'|`` over the steps that end inside it. IRI is a slope: m/km
(= mm/m) when the elevations are in m times 1000.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError

K1 = 653.0  # k_t / m_s [s^-2]
K2 = 63.3  # k_s / m_s [s^-2]
C = 6.0  # c_s / m_s [s^-1]
MU = 0.15  # m_u / m_s [-]
SPEED = 80.0 / 3.6  # [m/s]
BASE = 0.25  # moving-average base [m]
LEAD = 11.0  # initialisation length [m]


def golden_car() -> tuple[np.ndarray, np.ndarray]:
    """State matrix A [1/s] and input vector B [1/s] of the golden car (slope input)."""
    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [-K2, -C, K2, C],
            [0.0, 0.0, 0.0, 1.0],
            [K2 / MU, C / MU, -(K1 + K2) / MU, -C / MU],
        ]
    )
    b = np.array([0.0, 0.0, 0.0, K1 / MU])
    return a, b


def transition(spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """``ST = exp(A dt)`` [-] and ``PR = A^-1 (ST - I) B`` [-] for ``spacing`` [m] at 80 km/h."""
    from scipy.linalg import expm

    a, b = golden_car()
    st = expm(a * (spacing / SPEED))
    pr = np.linalg.solve(a, (st - np.eye(4)) @ b)
    return st, pr


@dataclass(frozen=True, eq=False)
class IRIResult:
    """IRI of one channel, overall and per segment.

    Attributes
    ----------
    overall : float
        Overall IRI. [m/km]
    starts, ends : numpy.ndarray
        Starts and ends of the segments. [m]
    values : numpy.ndarray
        IRI per segment. [m/km]
    moving_average : float
        Moving-average base used. [m]
    rectified : numpy.ndarray
        The rectified slope ``|z_s' - z_u'|`` after each step. [-]
    """

    overall: float
    starts: np.ndarray
    ends: np.ndarray
    values: np.ndarray
    moving_average: float
    rectified: np.ndarray


def rectified_slope(y: np.ndarray, spacing: float, moving_average: bool = True) -> np.ndarray:
    """``|z_s' - z_u'|`` after each step of the recursion for profile ``y``.

    Exact recursion evaluated by modal decomposition of ``ST`` (four first-order
    filters, ``scipy.signal.lfilter``), identical to the step-by-step loop to
    rounding.

    Parameters
    ----------
    y : numpy.ndarray
        Profile elevations. [m]
    spacing : float
        Sample interval. [m]
    moving_average : bool
        Whether the moving-average base is applied.

    Returns
    -------
    numpy.ndarray
        The rectified slope after each step. [-]
    """
    from scipy.signal import lfilter

    y = np.asarray(y, dtype=float)
    k = max(1, int(round(BASE / spacing))) if moving_average else 1
    if y.size < k + 2:
        raise InputError(f"IRI: {y.size} samples are too few for a {k * spacing:g} m slope base")
    s = (y[k:] - y[:-k]) / (k * spacing)
    lead = min(int(round(LEAD / spacing)), y.size - 1)
    s0 = (y[lead] - y[0]) / (lead * spacing)
    st, pr = transition(spacing)
    lam, v = np.linalg.eig(st)
    vinv = np.linalg.inv(v)
    q0 = vinv @ np.array([s0, 0.0, s0, 0.0])
    bq = vinv @ pr
    cq = np.array([-1.0, 0.0, 1.0, 0.0]) @ v
    out = np.zeros(s.size)
    for j in range(4):
        q, _ = lfilter([bq[j]], [1.0, -lam[j]], s.astype(complex), zi=[lam[j] * q0[j]])
        out += (cq[j] * q).real
    return np.abs(out)


def iri(
    y: np.ndarray,
    spacing: float,
    segment: float | None = None,
    start: float = 0.0,
    moving_average: bool = True,
) -> IRIResult:
    """IRI of profile ``y``, overall and per ``segment``.

    Segments are the complete ones from ``start`` (a segment at the end of the
    profile lacks the last moving-average base); a shorter remainder counts in
    the overall value only. A segment must be at least the slope base ``k spacing``
    [m], so that every one holds a step.

    Parameters
    ----------
    y : numpy.ndarray
        Profile elevations. [m]
    spacing : float
        Sample interval. [m]
    segment : float, optional
        Segment length (None: one segment). [m]
    start : float
        The first sample's distance. [m]
    moving_average : bool
        Whether the moving-average base is applied.

    Returns
    -------
    IRIResult
        IRI overall and per segment. [m/km]
    """
    r = rectified_slope(y, spacing, moving_average)
    k = max(1, int(round(BASE / spacing))) if moving_average else 1
    x_end = start + spacing * np.arange(1, r.size + 1)  # where each step ends
    total = spacing * (y.size - 1)
    seg = total if segment is None else float(segment)
    # a segment at least the slope base k spacing holds a step, the last one too (the
    # profile's last k - 1 intervals end no step); a shorter one could hold none
    if not (np.isfinite(seg) and seg >= k * spacing * (1 - 1e-9)):
        raise InputError(
            f"segment: {segment!r} m must be at least the slope base {k * spacing:g} m (the "
            "sample interval, or the 250 mm moving average when it applies)"
        )
    n_seg = max(1, int(np.floor(total / seg + 1e-9)))
    edges = start + seg * np.arange(n_seg + 1)
    which = np.searchsorted(edges, x_end - 1e-9 * spacing, side="left") - 1
    inside = (which >= 0) & (which < n_seg)
    sums = np.bincount(which[inside], weights=r[inside], minlength=n_seg)
    cnt = np.bincount(which[inside], minlength=n_seg)
    values = 1000.0 * sums / np.maximum(cnt, 1)
    return IRIResult(
        overall=1000.0 * float(r.mean()),
        starts=edges[:-1].copy(),
        ends=edges[1:].copy(),
        values=values,
        moving_average=k * spacing if k > 1 else 0.0,
        rectified=r,
    )
