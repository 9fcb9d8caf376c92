"""Named load effects of a beam on pinned supports and their exact static influence lines.

An effect is one linear output of the bridge, named ``<kind>:<place>``:

* ``deflection:span-N`` / ``moment:span-N``: at mid-span of span N (downward
  deflection, sagging moment positive);
* ``moment:support-K``: over interior support K, as a positive *hogging* magnitude;
* ``shear:support-K``: the shear force at support K on the face of the longer
  adjacent span (the left one when both are equal), as the upward force the
  support exerts on that face (positive for loads on that span);
* ``reaction:support-K``: the upward support reaction;
* ``deflection:x=12.5`` / ``moment:x=12.5``: at a user section [m from the left
  end], in the sense (sagging or hogging, down or up) of its larger static extreme.

Supports are numbered 1 ... n+1 from the left end, spans 1 ... n.

Influence lines (value per unit downward force at ``x``) are exact: the support
moments follow from the three-moment equation of Clapeyron with each span's own
EI (e.g. Timoshenko & Young, *Theory of Structures*, 2nd ed., Section 9.2), and
every effect follows from the statics of the span it lies in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from itertools import accumulate

import numpy as np

from ..linalg import sorted_unique

KINDS = ("deflection", "moment", "shear", "reaction")
UNITS = {"deflection": "m", "moment": "N m", "shear": "N", "reaction": "N"}


@dataclass(frozen=True)
class Effect:
    """One named load effect.

    Attributes
    ----------
    name : str
        ``<kind>:<place>``, e.g. ``moment:support-2``.
    kind : str
        "deflection", "moment", "shear" or "reaction".
    x : float
        Position of the section or support. [m]
    span : int
        Index (0-based) of the span whose side of the section is evaluated (for a
        support section: the face or side used; for a reaction: the support index).
    side : int
        For a shear face: +1 the face right of the support, -1 the face left of it.
    sense : float
        +1 or -1: the design sense relative to the raw sign convention (downward
        deflection, sagging moment, upward force); 0 until decided from the static
        extremes (user sections).
    """

    name: str
    kind: str
    x: float
    span: int
    side: int = 0
    sense: float = 1.0

    @property
    def is_section(self) -> bool:
        """True for a user section's effect (``moment:x=12.5``, ``[analysis] sections``)."""
        return ":x=" in self.name

    @property
    def unit(self) -> str:
        """SI unit of the effect."""
        return UNITS[self.kind]

    def oriented(self, sense: float) -> Effect:
        """The same effect with its design sense fixed."""
        return replace(self, sense=float(sense))


def section_label(x: float) -> str:
    """The place part of a user section's name, ``x=12.5``."""
    return f"x={float(x):g}"


def section_faults(sections: Sequence[float], spans: Sequence[float]) -> list[tuple[int, str]]:
    """Why user sections [m from the left end] of a bridge of ``spans`` [m] cannot be
    computed: (index, reason) for a section off the bridge, at a support (named, with the
    effects that already hold it), or named as an earlier one (:func:`section_label` keeps
    six significant digits: the later one's effects were silently dropped). Empty when all
    can be. The case file's check and the bridge's own say the same."""
    length = float(sum(spans))
    tol = 1e-9 * max(length, 1.0)
    supports = [0.0, *accumulate(map(float, spans))]
    out: list[tuple[int, str]] = []
    named: dict[str, int] = {}
    for i, x in enumerate(sections):
        x = float(x)
        if not (np.isfinite(x) and -tol <= x <= length + tol):
            out.append((i, f"beyond the bridge; give a position between 0 and {length:g} m "
                           "from the left end"))
            continue
        k = min(range(len(supports)), key=lambda j: abs(supports[j] - x))
        if abs(supports[k] - x) <= tol:
            n = k + 1  # supports are numbered from 1 at the left end
            if 0 < k < len(spans):
                out.append((i, f"support {n}, where the deflection is zero; its moment is "
                               f"moment:support-{n}, its shear and reaction shear:support-{n} "
                               f"and reaction:support-{n} already"))
            else:
                end = "left" if k == 0 else "right"
                out.append((i, f"the {end} end support {n}, where the deflection and the "
                               f"moment are zero; its shear and reaction are shear:support-{n} "
                               f"and reaction:support-{n} already"))
            continue
        label = section_label(x)
        if label in named:
            j = named[label]
            out.append((i, f"its name {label} is that of sections[{j}] "
                           f"({float(sections[j]):g}): a section's name keeps six significant "
                           "digits; give positions that differ in them"))
            continue
        named[label] = i
    return out


def default_effects(spans: Sequence[float], sections: Sequence[float] = ()) -> tuple[Effect, ...]:
    """The effects computed by default, in a fixed order.

    Every span's mid-span deflection and sagging moment, every interior support's
    hogging moment, shear and reaction at every support, then the deflection and
    moment at each user section [m from the left end].
    """
    spans = [float(s) for s in spans]
    supports = np.concatenate([[0.0], np.cumsum(spans)])
    n = len(spans)
    out: list[Effect] = []
    for j in range(n):
        mid = float(supports[j] + 0.5 * spans[j])
        out.append(Effect(f"deflection:span-{j + 1}", "deflection", mid, j))
        out.append(Effect(f"moment:span-{j + 1}", "moment", mid, j))
    for k in range(1, n):
        out.append(Effect(f"moment:support-{k + 1}", "moment", float(supports[k]), k - 1,
                          sense=-1.0))
    for k in range(n + 1):
        if k == 0:
            span, side = 0, 1
        elif k == n:
            span, side = n - 1, -1
        else:  # the face of the longer adjacent span, the left one when equal
            span, side = (k, 1) if spans[k] > spans[k - 1] else (k - 1, -1)
        out.append(Effect(f"shear:support-{k + 1}", "shear", float(supports[k]), span, side))
    for k in range(n + 1):
        out.append(Effect(f"reaction:support-{k + 1}", "reaction", float(supports[k]), k))
    for x in sections:
        j = int(np.clip(np.searchsorted(supports, x, side="right") - 1, 0, n - 1))
        label = section_label(x)
        out.append(Effect(f"deflection:{label}", "deflection", float(x), j, sense=0.0))
        out.append(Effect(f"moment:{label}", "moment", float(x), j, sense=0.0))
    return tuple(out)


# ----------------------------------------------------------------- influence lines


class InfluenceLines:
    """Exact static influence lines of a beam continuous over pinned supports.

    Parameters
    ----------
    spans : sequence of float
        Span lengths, left to right. [m]
    flexural_rigidity : sequence of float
        EI of each span. [N m^2]
    """

    def __init__(self, spans: Sequence[float], flexural_rigidity: Sequence[float]) -> None:
        self.spans = np.asarray(spans, dtype=float)
        self.ei = np.asarray(flexural_rigidity, dtype=float)
        self.supports = np.concatenate([[0.0], np.cumsum(self.spans)])
        n = self.spans.size
        f = self.spans / self.ei  # L/EI per span
        # three-moment equation for the interior support moments (sagging positive)
        a = np.zeros((max(n - 1, 0), max(n - 1, 0)))
        for i in range(n - 1):
            a[i, i] = 2.0 * (f[i] + f[i + 1])
            if i > 0:
                a[i, i - 1] = f[i]
            if i < n - 2:
                a[i, i + 1] = f[i + 1]
        self._ainv = np.linalg.inv(a) if n > 1 else np.zeros((0, 0))

    @property
    def length(self) -> float:
        """Total length. [m]"""
        return float(self.supports[-1])

    def _locate(self, x: np.ndarray):
        """Span index, local position a and on-bridge mask of loads at ``x``."""
        n = self.spans.size
        j = np.clip(np.searchsorted(self.supports, x, side="right") - 1, 0, n - 1)
        a = x - self.supports[j]
        on = (x >= 0.0) & (x <= self.length)
        return j, a, on

    def support_moments(self, x: np.ndarray) -> np.ndarray:
        """Sagging-positive moments at all n+1 supports per unit load at ``x``,
        shape ``x.shape + (n+1,)`` (zero at the end supports). [m]"""
        x = np.asarray(x, dtype=float)
        n = self.spans.size
        out = np.zeros(x.shape + (n + 1,))
        if n == 1:
            return out
        j, a, on = self._locate(x)
        L, ei = self.spans[j], self.ei[j]
        b = L - a
        # rotations of the loaded simple span: theta_left ~ a b (L + b), theta_right ~ a b (L + a)
        rhs = np.zeros(x.shape + (n - 1,))
        right = -a * b * (L + a) / (L * ei)  # equation of the span's right support (index j)
        left = -a * b * (L + b) / (L * ei)  # equation of its left support (index j - 1)
        for i in range(n - 1):  # interior support i + 1 is between spans i and i + 1
            rhs[..., i] = np.where(j == i, right, 0.0) + np.where(j == i + 1, left, 0.0)
        rhs = np.where(on[..., None], rhs, 0.0)
        out[..., 1:n] = rhs @ self._ainv.T
        return out

    def line(self, effect: Effect, x: np.ndarray, ms: np.ndarray | None = None) -> np.ndarray:
        """Value of ``effect`` (raw sign, before its sense) per unit downward force at
        ``x`` [m]: m/N for a deflection, m for a moment, - for a shear or reaction.
        ``ms``: the :meth:`support_moments` at ``x`` if already known."""
        x = np.asarray(x, dtype=float)
        j, a, on = self._locate(x)
        if ms is None:
            ms = self.support_moments(x)
        if effect.kind == "reaction":
            k = effect.span
            total = np.zeros(x.shape)
            if k > 0:
                total += self._face(k - 1, -1, j, a, ms, limit=False)
            if k < self.spans.size:
                total += self._face(k, 1, j, a, ms)
            return np.where(on, total, 0.0)
        if effect.kind == "shear":
            return np.where(on, self._face(effect.span, effect.side, j, a, ms), 0.0)
        s = effect.span
        L, ei = self.spans[s], self.ei[s]
        u = (effect.x - self.supports[s]) / L
        ml, mr = ms[..., s], ms[..., s + 1]
        inside = j == s
        p = u * L  # section position in the span
        if effect.kind == "moment":
            simple = np.where(a <= p, a * (L - p) / L, p * (L - a) / L)
            value = np.where(inside, simple, 0.0) + ml * (1.0 - u) + mr * u
        else:
            simple = np.where(
                a <= p,
                a * (L - p) * (L**2 - a**2 - (L - p) ** 2),
                (L - a) * p * (L**2 - (L - a) ** 2 - p**2),
            ) / (6.0 * L * ei)
            end = L**2 / (6.0 * ei) * u * (1.0 - u)
            value = np.where(inside, simple, 0.0) + end * (ml * (2.0 - u) + mr * (1.0 + u))
        return np.where(on, value, 0.0)

    def _face(self, s: int, side: int, j, a, ms, limit: bool = True) -> np.ndarray:
        """Upward force of the support on the end face of span ``s`` (left end when
        ``side`` = +1, right end when -1) per unit load; ``limit``: a load exactly on
        the support counts as just inside the span (the face's extreme)."""
        L = self.spans[s]
        ml, mr = ms[..., s], ms[..., s + 1]
        inside = j == s
        if side > 0:
            return np.where(inside, (L - a) / L, 0.0) + (mr - ml) / L
        # a load exactly at the right end support belongs to the next span in
        # _locate; its limit from inside this span is the full load
        at_end = (j == s + 1) & (a == 0.0) & limit
        return np.where(inside, a / L, 0.0) + np.where(at_end, 1.0, 0.0) + (ml - mr) / L


def max_static(
    line, loads: Sequence[float], offsets: Sequence[float], length: float, kinks: Sequence[float],
    samples: int = 4001,
) -> float:
    """Maximum over vehicle positions of ``sum_j P_j line(x_front - d_j)``.

    Every influence line of :class:`InfluenceLines` is a cubic in the load position between
    the ends and the ``kinks`` (the beam's static deflection under a point load), so the sum is a
    cubic of the front position between the points where some axle meets one of them:
    its maximum on each piece is at an end (the limit from inside, and the value at the
    point itself) or at a root of the derivative, found exactly (no search). A piece on
    which ``line`` is not a cubic (a line from elsewhere) is scanned with ``samples``
    points over the whole range and refined by golden section.

    Parameters
    ----------
    line : callable
        Maps load positions [m] to the effect per unit force.
    loads : sequence of float
        Axle loads. [N]
    offsets : sequence of float
        Axle offsets behind the front axle. [m]
    length : float
        Length of the bridge. [m]
    kinks : sequence of float
        Positions where the line has a kink, a jump or a change of its cubic (the
        section, the supports). [m]
    samples : int
        Scan points for a piece on which ``line`` is not a cubic.
    """
    loads_a = np.asarray(loads, dtype=float)
    offsets_a = np.asarray(offsets, dtype=float)
    top = length + offsets_a.max()

    def total(front: np.ndarray) -> np.ndarray:
        return (line(front[..., None] - offsets_a) * loads_a).sum(axis=-1)

    points = np.concatenate([[0.0, length], np.asarray(kinks, dtype=float)])
    breaks = sorted_unique(np.clip((points[:, None] + offsets_a[None, :]).ravel(), 0.0, top))
    breaks = sorted_unique(np.concatenate([[0.0, top], breaks]))
    a, b = breaks[:-1], breaks[1:]
    keep = b - a > 1e-12 * max(top, 1.0)
    a, b = a[keep], b[keep]
    # seven Chebyshev points per piece: a cubic fit, checked by its residual
    u = np.cos(np.pi * (np.arange(7) + 0.5) / 7)
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    values = total(mid[:, None] + half[:, None] * u[None, :])  # (pieces, 7)
    vander = np.vander(u, 4, increasing=True)  # c0 + c1 u + c2 u^2 + c3 u^3
    coef = np.linalg.lstsq(vander, values.T, rcond=None)[0].T  # (pieces, 4)
    scale = max(float(np.abs(values).max()), 1e-300)
    cubic = np.abs(values - coef @ vander.T).max(axis=1) <= 1e-9 * scale
    candidates = [total(breaks), (coef @ np.ones(4))[cubic],
                  (coef @ np.array([1.0, -1.0, 1.0, -1.0]))[cubic]]
    # stationary points: 3 c3 u^2 + 2 c2 u + c1 = 0 inside (-1, 1)
    c1, c2, c3 = coef[:, 1], 2.0 * coef[:, 2], 3.0 * coef[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(np.where(c2 * c2 - 4 * c3 * c1 >= 0, c2 * c2 - 4 * c3 * c1, np.nan))
        quad = np.abs(c3) > 1e-12 * (np.abs(c1) + np.abs(c2) + 1e-300)
        r1 = np.where(quad, (-c2 + disc) / (2 * c3), -c1 / c2)
        r2 = np.where(quad, (-c2 - disc) / (2 * c3), np.nan)
    for r in (r1, r2):
        ok = cubic & np.isfinite(r) & (np.abs(r) < 1.0)
        if np.any(ok):
            candidates.append(total(mid[ok] + half[ok] * r[ok]))
    best = max(float(np.max(c)) for c in candidates if np.size(c))
    if np.all(cubic):
        return best
    return max(best, _scan(total, top, samples))


def _scan(total, top: float, samples: int) -> float:
    """Maximum of ``total`` over ``[0, top]`` [m]: a scan, then golden section about the
    best sample (for lines that are not piecewise cubic)."""
    front = np.linspace(0.0, top, samples)
    values = total(front)
    k = int(np.argmax(values))
    lo, hi = front[max(k - 1, 0)], front[min(k + 1, front.size - 1)]
    g = 0.5 * (np.sqrt(5.0) - 1.0)
    x1, x2 = hi - g * (hi - lo), lo + g * (hi - lo)
    f1, f2 = float(total(np.array(x1))), float(total(np.array(x2)))
    while hi - lo > 1e-10 * max(top, 1.0):
        if f1 >= f2:
            hi, x2, f2 = x2, x1, f1
            x1 = hi - g * (hi - lo)
            f1 = float(total(np.array(x1)))
        else:
            lo, x1, f1 = x1, x2, f2
            x2 = lo + g * (hi - lo)
            f2 = float(total(np.array(x2)))
    return max(float(values[k]), f1, f2)


# ----------------------------------------------------------------- loaded part

#: sample points inside each piece of an influence line on which its sign is read
PART_SAMPLES = 24


@dataclass(frozen=True)
class LoadedPart:
    """The loaded part of an effect's influence line and the axles that fit on it.

    Attributes
    ----------
    start, end : float
        Ends of the contiguous part of the influence line of the governing sign (the
        effect's design sense) that contains the line's extreme. [m from the left end]
    peak : float
        A load position at the line's extreme, to 1/:data:`PART_SAMPLES` of its piece (a
        shear's: its support, the limit from the face). [m]
    axles : int or None
        Most axles of the vehicle inside the part at once (None: no vehicle given). [-]
    """

    start: float
    end: float
    peak: float
    axles: int | None = None

    @property
    def length(self) -> float:
        """Loaded length ``end - start``. [m]"""
        return float(self.end - self.start)


def loaded_part(line, length: float, kinks: Sequence[float], *, bisections: int = 60) -> LoadedPart:
    """The contiguous positive part of an influence line that contains its maximum.

    ``line`` is positive where a downward load increases the effect in its design sense.
    Between the bridge ends and the ``kinks`` (supports, the section) every line of
    :class:`InfluenceLines` is a cubic of the load position: its sign is read on
    :data:`PART_SAMPLES` points inside each piece, and where it changes the end of the part
    is the root of the piece's cubic (fitted to those points, exact to round-off), or the
    piece's end (a zero or a jump at a support or at the section). A piece whose samples
    are not a cubic (a line from elsewhere) is refined by bisection of the line itself
    (``bisections`` halvings). A zero *touched* without a change of sign (a continuous
    beam's line is zero over every support it does not belong to) does not end the
    part: the hogging moment over the interior support of two spans is loaded over both
    spans. A jump (a shear at the face of its support) ends it where the sign changes.

    Parameters
    ----------
    line : callable
        Maps load positions [m] to the effect (in its design sense) per unit downward
        force.
    length : float
        Length of the bridge. [m]
    kinks : sequence of float
        Positions where the line has a kink, a jump or a change of its cubic. [m]
    bisections : int
        Halvings of a sampling interval for a piece that is not a cubic.

    Returns
    -------
    LoadedPart
        ``start``, ``end`` and ``peak`` [m] (``axles`` None). A line with no positive
        value gives a part of zero length at its maximum.
    """
    points = sorted_unique(np.clip(np.concatenate([[0.0, length], np.asarray(kinks, float)]),
                                   0.0, length))
    a, b = points[:-1], points[1:]
    keep = b - a > 1e-12 * max(length, 1.0)
    a, b = a[keep], b[keep]
    n = PART_SAMPLES
    u = 2.0 * (np.arange(n) + 0.5) / n - 1.0  # inside each piece: at a kink, a limit
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    x = (mid[:, None] + half[:, None] * u[None, :]).ravel()
    values = np.asarray(line(x), dtype=float)
    at = np.asarray(line(points), dtype=float)  # a shear's extreme is at its support
    scale = max(float(np.abs(values).max()), float(np.abs(at).max()), 1e-300)
    tol = 1e-12 * scale
    positive = values > tol
    k = int(np.argmax(values))
    peak = float(x[k])
    if at.max() > values[k]:  # the extreme at a point (a shear's support): its side
        peak = float(points[int(np.argmax(at))])
        right = int(np.searchsorted(x, peak))
        k = max((i for i in (right - 1, right) if 0 <= i < x.size), key=lambda i: values[i])
    if not positive[k]:
        return LoadedPart(peak, peak, peak)
    vander = np.vander(u, 4, increasing=True)
    coef = np.linalg.lstsq(vander, values.reshape(-1, n).T, rcond=None)[0].T  # (pieces, 4)
    cubic = np.abs(values.reshape(-1, n) - coef @ vander.T).max(axis=1) <= 1e-9 * scale

    def root(piece: int, u0: float, u1: float) -> float | None:
        """The root of piece ``piece``'s cubic nearest ``u0`` between ``u0`` and ``u1``
        (local coordinates, u0 where the line is positive), None when there is none."""
        c = coef[piece][::-1]  # c3 ... c0
        big = np.abs(c).max()
        c = c[int(np.argmax(np.abs(c) > 1e-12 * big)):]
        r = np.roots(c) if c.size > 1 else np.array([])
        r = r.real[np.abs(r.imag) <= 1e-7 * (1.0 + np.abs(r.real))]
        lo, hi = min(u0, u1) - 1e-12, max(u0, u1) + 1e-12
        r = r[(r >= lo) & (r <= hi)]
        if r.size == 0:
            return None
        best = float(r[np.argmin(np.abs(r - u0))])
        return float(mid[piece] + half[piece] * np.clip(best, -1.0, 1.0))

    def bisect(p: float, q: float) -> float:
        for _ in range(bisections):  # line(p) > 0 >= line(q)
            m = 0.5 * (p + q)
            if m in (p, q):
                break
            if float(line(np.array(m))) > tol:
                p = m
            else:
                q = m
        return float(0.5 * (p + q))

    def crossing(inside: int, outside: int) -> float:
        pi, po = divmod(inside, n)[0], divmod(outside, n)[0]
        if not (cubic[pi] and cubic[po]):
            return bisect(x[inside], x[outside])
        ui, uo = u[inside % n], u[outside % n]
        if pi == po:
            r = root(pi, ui, uo)
            return bisect(x[inside], x[outside]) if r is None else r
        edge = 1.0 if po > pi else -1.0  # the piece end between the two samples
        r = root(pi, ui, edge)
        if r is not None:
            return r
        if float(coef[po] @ np.array([1.0, -edge, 1.0, -edge])) <= tol:
            return float(mid[pi] + half[pi] * edge)  # a zero or a jump at the kink
        r = root(po, -edge, uo)
        return float(mid[pi] + half[pi] * edge) if r is None else r

    lo, hi = k, k
    while lo > 0 and positive[lo - 1]:
        lo -= 1
    while hi < x.size - 1 and positive[hi + 1]:
        hi += 1
    start = 0.0 if lo == 0 else crossing(lo, lo - 1)
    end = length if hi == x.size - 1 else crossing(hi, hi + 1)
    # a crossing at a piece end (a support, a jump) is that point to round-off
    for name, value in (("start", start), ("end", end)):
        near = float(points[np.argmin(np.abs(points - value))])
        if abs(near - value) <= 1e-9 * max(length, 1.0):
            start, end = (near, end) if name == "start" else (start, near)
    return LoadedPart(start, end, peak)


def axles_on(offsets: Sequence[float], length: float) -> int:
    """Most axles inside a part of ``length`` [m] at once, over every vehicle position.

    An axle at an end of the loaded part adds nothing (the line is zero there, or it is
    the far side of a jump), so two axles exactly ``length`` apart (to 1e-9 of it) do
    not both count: the count is ``max_i #{j : 0 <= d_j - d_i < length}`` with ``d`` the
    axle offsets [m]. A part of zero length holds no axle.

    Parameters
    ----------
    offsets : sequence of float
        Axle offsets behind the front axle. [m]
    length : float
        Loaded length. [m]

    Returns
    -------
    int
        Number of axles. [-]
    """
    d = np.sort(np.asarray(offsets, dtype=float))
    if length <= 0.0 or d.size == 0:
        return 0
    reach = np.searchsorted(d, d + length * (1.0 - 1e-9), side="left")
    return int(np.max(reach - np.arange(d.size)))
