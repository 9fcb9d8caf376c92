"""core/bridge/effects.py and core/bridge/continuous.py at the places mutation testing found
unpinned (``benchmarks/mutation.sh bridge``; docs/validation.md, "Mutation testing").

Each expectation is a closed form (of a beam's statics, of a function whose maximum is
known), an invariant or a published value, with the tolerance stated beside it.
"""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core.bridge import ContinuousBridge
from vbicheck.core.bridge.effects import axles_on, loaded_part, max_static
from vbicheck.errors import PhysicsError

# ------------------------------------------------------------- the static maximum's scan


def _bumps(length, peaks):
    """A line that is not piecewise cubic: narrow Gaussian bumps ``(height, centre, width)``
    on ``[0, length]`` [m], zero off it; its maximum is the highest bump's height when the
    bumps are far apart (> 20 widths: the tails add below 1e-170)."""
    def line(x):
        x = np.asarray(x, dtype=float)
        v = sum(h * np.exp(-(((x - c) / w) ** 2)) for h, c, w in peaks)
        return np.where((x >= 0.0) & (x <= length), v, 0.0)
    return line


@pytest.mark.parametrize("peaks", [
    # the highest bump off every scan point (0.5123 m: 2e-4 m from the nearest of 4001 on
    # 10 m, a scan-only value 1.6e-5 low), a lower one exactly on a point of a 50-point scan
    # (6.1224 m) and beyond 1 m; the golden section must find the top to 1e-12
    [(1.0, 0.5123, 0.05), (0.99, 30 * 10.0 / 49, 0.05)],
    # the top 1 mm from the left end, between the first two scan points (2.5 mm apart)
    [(1.0, 0.001, 0.05)],
    # and 1 mm from the right end, between the last two
    [(1.0, 9.999, 0.05)],
    # the same away from the ends with a wider bump, the lower one first
    [(0.97, 2.0, 0.3), (1.0, 7.777, 0.3)],
])
def test_the_scan_of_a_line_that_is_not_cubic_finds_its_maximum_between_the_points(peaks):
    L = 10.0
    got = max_static(_bumps(L, peaks), [1.0], [0.0], L, ())
    # the golden section stops at 1e-9 m, a value below the top by (1e-9 / 0.05)^2 = 4e-16
    assert abs(got - max(h for h, _, _ in peaks)) <= 1e-12


def test_the_scan_of_a_line_that_is_not_cubic_reaches_the_right_end():
    # sin(pi x / 2L) rises to 1 at the right end x = L (the last scan point)
    L = 10.0
    got = max_static(lambda x: np.where((x >= 0) & (x <= L), np.sin(np.pi * x / (2 * L)), 0.0),
                     [1.0], [0.0], L, ())
    assert abs(got - 1.0) <= 1e-12  # the end value itself, to round-off


def test_the_scan_sums_the_axles_of_a_line_that_is_not_cubic():
    # two unit loads 3 m apart on one narrow bump of height 1 at 4.321 m (width 0.05 m):
    # one axle at a time is on it, the other's share is exp(-3600) = 0; then two loads
    # 0.02 m apart: the top of exp(-((x - c)/w)^2) + exp(-((x - c - d)/w)^2) is at the
    # midpoint, 2 exp(-(d / 2w)^2) (closed form, for d < sqrt(2) w)
    L, c, w = 10.0, 4.321, 0.05
    line = _bumps(L, [(1.0, c, w)])
    assert abs(max_static(line, [1.0, 1.0], [0.0, 3.0], L, ()) - 1.0) <= 1e-12
    d = 0.02
    exact = 2 * np.exp(-((d / (2 * w)) ** 2))
    assert abs(max_static(line, [1.0, 1.0], [0.0, d], L, ()) - exact) <= 1e-12


# ------------------------------------------------------------- the continuous beam's modes


@pytest.mark.parametrize("spans, m, ei", [
    ((10.0, 40.0), 1.2e4, 5.0e10),                      # very unequal spans
    ((20.0, 30.0), (1.2e4, 2.0e4), (8.0e10, 2.0e10)),   # mass and stiffness per span
])
def test_default_modes_of_a_continuous_bridge_reach_the_target_frequency(spans, m, ei):
    # ModalBridge.default_modes: the first mode whose frequency reaches 2.5 x the highest
    # frequency in play (at least 3, at most 60). The count is read here from the 30 lowest
    # frequencies of the same beam, for targets half-way (geometrically) between two of
    # them, where the meshes of different mode counts (frequencies within 1e-5) agree;
    # the bound of the eigen-solve (interlacing: the simple spans' modes below the target
    # plus one per span and support) must not cut the count short
    w = ContinuousBridge(spans, m, ei).frequencies(30)
    for k in (8, 20):  # target between w[k - 1] and w[k]: k modes below it
        target = float(np.sqrt(w[k - 1] * w[k]))
        assert w[k] / w[k - 1] > 1.01 and target > 2.5 * w[0]  # room on both sides
        assert ContinuousBridge(spans, m, ei).default_modes(target / 2.5) == k + 1, k


# ------------------------------------------------------------- axles on a loaded length


def test_axles_on_a_short_part_and_without_axles():
    # a part shorter than 1 m holds one axle (any positive length holds one); no axles,
    # none; a part of zero length, none (the docstring's count)
    assert axles_on([0.0, 3.0], 0.5) == 1
    assert axles_on([0.0, 0.4, 3.0], 0.5) == 2
    assert axles_on([], 5.0) == 0
    assert axles_on([0.0, 3.0], 0.0) == 0


# ------------------------------------------------------------- Krylov-Duncan functions


def test_krylov_duncan_functions_against_their_closed_forms():
    # S, T, U, V = (cosh z + cos z)/2, (sinh z + sin z)/2, (cosh z - cos z)/2,
    # (sinh z - sin z)/2 (e.g. Timoshenko, Young & Weaver, Vibration Problems in
    # Engineering, 4th ed., 5.3); the code sums their series below z = 2 and uses these
    # forms above. From z = 0.5 on the forms lose at most 10 bits to cancellation: 1e-13
    from vbicheck.core.bridge.continuous import _krylov

    z = np.array([0.5, 1.0, 1.5, 1.99, 2.0, 2.5, 4.0, 9.0])
    ch, c, sh, s = np.cosh(z), np.cos(z), np.sinh(z), np.sin(z)
    exact = ((ch + c) / 2, (sh + s) / 2, (ch - c) / 2, (sh - s) / 2)
    for got, want in zip(_krylov(z), exact, strict=True):
        np.testing.assert_allclose(got, want, rtol=1e-13)
    # at small z, where the closed forms cancel, the leading terms of the series:
    # S = 1 + z^4/24, T = z + z^5/120, U = z^2/2 + z^6/720, V = z^3/6 + z^7/5040
    # (the next terms are z^8 below these: 1e-24 at z = 1e-3)
    z = np.array([1e-3, 1e-2])
    want = (1 + z**4 / 24, z + z**5 / 120, z**2 / 2 + z**6 / 720, z**3 / 6 + z**7 / 5040)
    for got, w in zip(_krylov(z), want, strict=True):
        np.testing.assert_allclose(got, w, rtol=1e-14)


def test_derivatives_at_a_support_are_the_limits_from_the_chosen_span():
    # at a support the slope, curvature and its derivative are taken on the side of the
    # span asked for (a shear face, a reaction): the limits from inside that span, here
    # 1e-9 m from the support (the third derivative changes by w'''' 1e-9 m, ~1e-11 of it)
    br = ContinuousBridge((25.0, 35.0, 25.0), 1.2e4, 5.0e10)
    modes, eps = 6, 1e-9
    for k, x in enumerate(br.supports):
        for span, side in ((k - 1, -1.0), (k, 1.0)):
            if not 0 <= span < br.n_spans:
                continue
            for order in (1, 2, 3):
                got = br.derivatives(np.array([x]), modes, order, span)
                limit = br.derivatives(np.array([x + side * eps]), modes, order)
                scale = np.abs(br.derivatives(np.linspace(0, 85, 341), modes, order)).max(0)
                np.testing.assert_allclose(got, limit, rtol=0, atol=1e-9 * scale.max(),
                                           err_msg=f"support {k + 1}, span {span + 1}")


def test_continuous_coefficients_are_cached_read_only():
    # the coefficients are computed once per effect and mode count and shared by every
    # crossing of an analysis: a caller must not be able to change them in place
    br = ContinuousBridge((30.0, 30.0), 1.2e4, 5.0e10)
    e = br.effects()[0]
    c = br.coefficients(e, 3)
    assert br.coefficients(e, 3) is c
    with pytest.raises(ValueError):
        c[0] = 0.0


# ------------------------------------------------------------- loaded parts


def test_a_zero_inside_the_middle_of_three_spans_against_the_three_moment_equation():
    # spans 10, 40, 10 m (one EI), the sagging moment at x = 48.6 m (38.6 m into span 2):
    # for a unit load at a in span 2 (b = L2 - a), Clapeyron's three-moment equation
    #   2 (L1 + L2) M2 + L2 M3 = -a b (L2 + b) / L2,  L2 M2 + 2 (L2 + L3) M3 = -a b (L2 + a) / L2
    # gives the support moments (sagging positive), and the section's moment for a < p is
    # a (L2 - p) / L2 + M2 (1 - p / L2) + M3 p / L2. Its root a0 splits span 2: hogging from
    # support 2 to a0, sagging from a0 to support 3 (the section near it); each part ends
    # there (the fitted cubic's root, to round-off: 1e-9 m on 60 m)
    from scipy.optimize import brentq

    L1, L2, L3, p = 10.0, 40.0, 10.0, 38.6
    br = ContinuousBridge((L1, L2, L3), 1.2e4, 5.0e10)
    (e,) = [e for e in br.effects((L1 + p,)) if e.name == "moment:x=48.6"]

    def moment(a):
        b = L2 - a
        A = np.array([[2 * (L1 + L2), L2], [L2, 2 * (L2 + L3)]])
        m2, m3 = np.linalg.solve(A, [-a * b * (L2 + b) / L2, -a * b * (L2 + a) / L2])
        return a * (L2 - p) / L2 + m2 * (1 - p / L2) + m3 * p / L2

    a0 = brentq(moment, 20.0, p, xtol=1e-14)
    sagging = br.loaded_part(e.oriented(1.0), [0.0, 1.2, 5.0])
    assert sagging.start == pytest.approx(L1 + a0, abs=1e-9) and sagging.end == L1 + L2
    assert sagging.axles == 2  # 1.98 m: the axles 1.2 m apart
    hogging = br.loaded_part(e.oriented(-1.0), [0.0, 1.2, 5.0])
    assert hogging.start == L1 and hogging.end == pytest.approx(L1 + a0, abs=1e-9)
    assert hogging.axles == 3  # 38 m


@pytest.mark.parametrize("scale", [5e-14, 1.0, 1e3])
def test_a_loaded_part_ends_at_the_roots_of_a_cubic_whatever_its_size(scale):
    # scale (x - 2)(8 - x)(x + 5): positive exactly on (2, 8) for every scale; a
    # deflection line per unit load is ~1e-11 m/N on a short stiff span, a moment line ~10 m:
    # the sign is read relative to the line's own size (1e-12 of it), not in absolute terms
    def line(x):
        x = np.asarray(x, dtype=float)
        return scale * (x - 2.0) * (8.0 - x) * (x + 5.0)

    part = loaded_part(line, 10.0, (0.0, 10.0))
    assert part.start == pytest.approx(2.0, abs=1e-9)  # the cubic's roots, to round-off
    assert part.end == pytest.approx(8.0, abs=1e-9)


def test_a_lobe_of_round_off_size_is_not_loaded():
    # a line that touches zero at its kinks (every continuous-beam line does at the
    # supports) and goes on with values of round-off size, 1e-14 of its top: the part ends
    # at the zero (the sign is read against 1e-12 of the line's largest sample value)
    def line(x):
        x = np.asarray(x, dtype=float)
        return np.where(x <= 10.0, x * (10.0 - x), 1e-14 * (x - 10.0) * (20.0 - x))

    part = loaded_part(line, 20.0, (0.0, 10.0, 20.0))
    assert part.start == 0.0 and part.end == 10.0


def test_the_real_root_beside_a_complex_pair_ends_the_part():
    # (x - 7.5)((x - 7.6)^2 + 0.25^2): one real root, 7.5 m, and a complex pair whose real
    # part 7.6 m lies between the same two samples (0.42 m apart); the part is [7.5, 10]
    def line(x):
        x = np.asarray(x, dtype=float)
        return (x - 7.5) * ((x - 7.6) ** 2 + 0.25**2)

    part = loaded_part(line, 10.0, (0.0, 10.0))
    assert part.start == pytest.approx(7.5, abs=1e-9) and part.end == 10.0


@pytest.mark.parametrize("scale", [1.0, 1e-6])
def test_a_line_that_is_not_cubic_is_bisected_whatever_its_size(scale):
    # sin(pi x / 10)(1 - x / 100) with a kink at 7 m: the piece [7, 30] is not a cubic
    # (its fit misses by 1e-2 of the line), so its zeros at 10 and 20 m are bisected on
    # the line itself (to 1e-9 m), for a line of any size
    def line(x):
        x = np.asarray(x, dtype=float)
        return scale * np.sin(np.pi * x / 10.0) * (1.0 - x / 100.0)

    part = loaded_part(line, 30.0, (7.0,))
    assert part.start == 0.0 and part.end == pytest.approx(10.0, abs=1e-9)
    lobe = loaded_part(lambda x: -line(x), 30.0, (7.0,))
    assert lobe.start == pytest.approx(10.0, abs=1e-9) and lobe.end == pytest.approx(20.0, abs=1e-9)


def test_a_jump_at_a_kink_ends_the_part_where_the_sign_changes():
    # a line that jumps from positive to negative at a kink (5 m): the part ends at the
    # kink itself, from either side (loaded_part's docstring: "a jump ... ends it where
    # the sign changes")
    def line(x):
        x = np.asarray(x, dtype=float)
        return np.where(x < 5.0, 1.0 - x / 10.0, -1.0)

    part = loaded_part(line, 10.0, (0.0, 5.0, 10.0))
    assert part.start == 0.0 and part.end == 5.0
    mirror = loaded_part(lambda x: line(10.0 - np.asarray(x, dtype=float)), 10.0,
                         (0.0, 5.0, 10.0))
    assert mirror.start == 5.0 and mirror.end == 10.0


def test_a_zero_just_past_a_kink_ends_the_part_there_not_at_the_kink():
    # x (5.05 - x) with a kink at 5 m: positive up to the kink and 0.25 there, zero at
    # 5.05 m, before the next piece's first sample (5.104 m, half of its 5/24 m spacing):
    # the part ends at the root in the next piece, not at the kink (where the line jumps
    # to zero or below, it ends at the kink: the test above); and mirrored, it starts at
    # 4.95 m. The root of a quadratic, exact to round-off (1e-9 m)
    def line(x):
        x = np.asarray(x, dtype=float)
        return x * (5.05 - x)

    part = loaded_part(line, 10.0, (0.0, 5.0, 10.0))
    assert part.start == 0.0 and part.end == pytest.approx(5.05, abs=1e-9)
    mirror = loaded_part(lambda x: line(10.0 - np.asarray(x, dtype=float)), 10.0,
                         (0.0, 5.0, 10.0))
    assert mirror.start == pytest.approx(4.95, abs=1e-9) and mirror.end == 10.0


def test_the_mode_cache_does_not_change_the_modes():
    # a continuous bridge solves its mesh once and serves fewer modes from a larger solve
    # on the same mesh: the frequencies asked in any order are those of a fresh bridge
    # (to the dense eigen-solver's round-off, 1e-12; another mesh differs by 1e-7), and as
    # many as asked
    spans, m, ei = (30.0, 30.0), 1.2e4, 5.0e10
    fresh = {n: ContinuousBridge(spans, m, ei).frequencies(n) for n in (1, 2, 10)}
    br = ContinuousBridge(spans, m, ei)
    for n in (10, 1, 2, 1, 10):  # 1 and 2 modes share a mesh (20 elements a span), 10 not
        w = br.frequencies(n)
        assert w.shape == (n,)
        np.testing.assert_allclose(w, fresh[n], rtol=1e-12)


def test_a_fixed_mesh_is_even_and_refuses_too_many_modes():
    # elements_per_span is rounded up to an even count (mid-span a node): 21 is 22
    spans, m, ei = (30.0, 30.0), 1.2e4, 5.0e10
    np.testing.assert_array_equal(
        ContinuousBridge(spans, m, ei, elements_per_span=21).frequencies(3),
        ContinuousBridge(spans, m, ei, elements_per_span=22).frequencies(3))
    assert not np.array_equal(
        ContinuousBridge(spans, m, ei, elements_per_span=20).frequencies(3),
        ContinuousBridge(spans, m, ei, elements_per_span=22).frequencies(3))
    # one span of two elements: 4 free DOFs (two slopes at the supports, the mid-span
    # deflection and slope) serve at most 2 modes; the 2-element beam's first frequency is
    # the simple span's to 0.6 % (pi^2 sqrt(EI/m)/L^2 = 22.34 rad/s; observed 22.47)
    coarse = ContinuousBridge((30.0,), m, ei, elements_per_span=2)
    w = coarse.frequencies(2)
    assert w[0] == pytest.approx(np.pi**2 * np.sqrt(ei / m) / 30.0**2, rel=0.01)
    with pytest.raises(PhysicsError, match="3 modes need a finer mesh"):
        ContinuousBridge((30.0,), m, ei, elements_per_span=2).frequencies(3)


@pytest.mark.parametrize("field", ["mass_per_length", "flexural_rigidity"])
@pytest.mark.parametrize("bad", [float("inf"), float("nan"), 0.0, -1.0])
def test_a_continuous_bridge_refuses_a_value_per_span_that_is_not_finite_and_positive(field, bad):
    good = {"mass_per_length": 1.2e4, "flexural_rigidity": 5.0e10}
    for value in (bad, (good[field], bad)):  # one value, or one of the values per span
        with pytest.raises(PhysicsError, match=f"bridge.{field}: .* must be a finite number > 0"):
            ContinuousBridge((30.0, 30.0), **{**good, field: value})
    # any positive finite value is taken, however small (0.5 kg/m, 0.5 N m^2)
    assert ContinuousBridge((30.0, 30.0), **{**good, field: 0.5}).frequencies(1)[0] > 0


@pytest.mark.parametrize("bad", [float("inf"), float("nan"), 0.0, -1.0])
def test_a_continuous_bridge_refuses_a_span_that_is_not_finite_and_positive(bad):
    with pytest.raises(PhysicsError, match="bridge.spans: .* must be a finite length > 0 m"):
        ContinuousBridge((30.0, bad), 1.2e4, 5.0e10)
    assert ContinuousBridge((30.0, 0.5), 1.2e4, 5.0e10).span == 30.0  # any positive length


def test_a_continuous_bridge_keeps_its_spans_and_values_in_one_form():
    # spans as a tuple of floats whatever was given (the bridge is hashable, equal to one
    # given the same numbers); one mass or EI for all spans collapses to the number
    m, ei = 1.2e4, 5.0e10
    a = ContinuousBridge([30, 40], [m, m], [ei, ei])
    assert a.spans == (30.0, 40.0) and isinstance(a.spans, tuple)
    assert a.mass_per_length == m and a.flexural_rigidity == ei
    same = ContinuousBridge((30.0, 40.0), m, ei)
    assert a == same and hash(a) == hash(same)
    b = ContinuousBridge((30.0, 40.0), [m, 2 * m], (ei, 3 * ei))
    assert b.mass_per_length == (m, 2 * m) and b.flexural_rigidity == (ei, 3 * ei)
    assert b.masses == (m, 2 * m) and a.masses == (m, m)


def test_a_continuous_bridge_checks_its_damping_against_its_modes():
    m, ei = 1.2e4, 5.0e10
    b = ContinuousBridge((30.0, 40.0), m, ei, damping_ratio=[0.01, 0.02], modes=2)
    assert b.damping_ratio == (0.01, 0.02) and isinstance(b.damping_ratio, tuple)
    assert b.default_modes(100.0) == 2
    with pytest.raises(PhysicsError, match="2 values given but bridge.modes = 3"):
        ContinuousBridge((30.0, 40.0), m, ei, damping_ratio=(0.01, 0.02), modes=3)
    with pytest.raises(PhysicsError, match="bridge.modes: 0 must be >= 1"):
        ContinuousBridge((30.0, 40.0), m, ei, modes=0)


def test_the_static_maximum_at_a_stationary_point_inside_a_piece():
    # mid-span deflection of a simple span, g(a) = a (3 L^2 - 4 a^2) / (48 EI) for a load at
    # a <= L/2 (mirrored beyond), under two loads P1 (front) and P2 a distance d behind.
    # With the front axle at x in (L/2, L/2 + d) the total is P1 g(L - x) + P2 g(x - d),
    # stationary where P1 (3 L^2 - 12 (L - x)^2) = P2 (3 L^2 - 12 (x - d)^2): inside a
    # piece (no axle on a kink) and, for P1 != P2, off its middle. max_static finds it as
    # the root of the piece's cubic (exact to round-off: 1e-12)
    from scipy.optimize import brentq

    from vbicheck.core.bridge import Bridge, static_effect
    from vbicheck.core.bridge.effects import Effect

    L, m, ei = 30.0, 1.2e4, 5.0e10
    br = Bridge(L, m, ei)
    e = Effect("deflection:span-1", "deflection", L / 2, 0)

    def g(a):
        return a * (3 * L**2 - 4 * a**2) / (48 * ei)

    for p1, p2, d in ((1.0e5, 1.0e5, 4.0), (1.0e5, 1.6e5, 4.0), (1.6e5, 0.7e5, 7.5)):
        def slope(x, p1=p1, p2=p2, d=d):
            return p1 * (3 * L**2 - 12 * (L - x) ** 2) - p2 * (3 * L**2 - 12 * (x - d) ** 2)

        x = brentq(slope, L / 2, L / 2 + d, xtol=1e-14)
        exact = p1 * g(L - x) + p2 * g(x - d)
        assert static_effect(br, e, [p1, p2], [0.0, d]) == pytest.approx(exact, rel=1e-12)
        # and through max_static itself, the kinks (supports, section) given here
        got = max_static(lambda x: br.influence(e, x), [p1, p2], [0.0, d], L, (0.0, L / 2, L))
        assert got == pytest.approx(exact, rel=1e-12)


def test_static_maxima_of_two_equal_spans_against_the_three_moment_equation():
    # two equal spans L, one load P. A load at a in span 1 gives the hogging moment
    # a (L^2 - a^2) / (4 L^2) over the middle support (three-moment equation), so the
    # sagging moment at mid-span of span 1 is a/2 - a (L^2 - a^2)/(8 L^2) for a <= L/2,
    # rising to its top 13 P L / 64 with the load at mid-span (its slope 1/2 - (L^2 -
    # 3a^2)/(8 L^2) > 0 there, -0.53 just beyond), and mirrored for span 2; the hogging
    # moment's top is at a = L/sqrt(3), P L / (6 sqrt 3), inside a piece (a cubic's
    # stationary point). No load lifts a simple span: its upward deflection is 0.
    # Exact to round-off: 1e-12 of the value (the upward one: of the downward, P L^3/48EI)
    from vbicheck.core.bridge import Bridge, static_effect

    L, m, ei, P = 30.0, 1.2e4, 5.0e10, 1.0e5
    two = ContinuousBridge((L, L), m, ei)
    names = {e.name: e for e in two.effects()}
    for name in ("moment:span-1", "moment:span-2"):
        got = static_effect(two, names[name], [P], [0.0])
        assert got == pytest.approx(13 * P * L / 64, rel=1e-12), name
    hog = names["moment:support-2"]
    assert hog.sense == -1.0
    assert static_effect(two, hog, [P], [0.0]) == pytest.approx(P * L / (6 * np.sqrt(3)),
                                                                  rel=1e-12)
    one = Bridge(L, m, ei)
    down = next(e for e in one.effects() if e.name == "deflection:span-1")
    assert static_effect(one, down, [P], [0.0]) == pytest.approx(P * L**3 / (48 * ei), rel=1e-12)
    up = static_effect(one, down.oriented(-1.0), [P], [0.0])
    assert abs(up) <= 1e-12 * P * L**3 / (48 * ei)


def test_a_single_load_deflects_a_section_most_off_the_section():
    # a simple span's deflection at p under a load at a >= p is P p t (L^2 - p^2 - t^2) /
    # (6 EI L), t = L - a (Timoshenko & Young; Maxwell's reciprocity), greatest at
    # t = sqrt((L^2 - p^2) / 3): P p (L^2 - p^2)^(3/2) / (9 sqrt(3) EI L) (Roark's maximum
    # deflection of a beam under an off-centre load): a stationary point inside a piece
    from vbicheck.core.bridge import Bridge, static_effect

    L, m, ei, P, p = 30.0, 1.2e4, 5.0e10, 1.0e5, 11.1
    br = Bridge(L, m, ei)
    e = next(e for e in br.effects((p,)) if e.name == "deflection:x=11.1").oriented(1.0)
    exact = P * p * (L**2 - p**2) ** 1.5 / (9 * np.sqrt(3) * ei * L)
    assert static_effect(br, e, [P], [0.0]) == pytest.approx(exact, rel=1e-12)


@pytest.mark.parametrize("spans", [(30.0,), (30.0, 30.0), (25.0, 35.0, 25.0)])
def test_the_static_maximum_is_at_least_every_position_and_not_above_them(spans):
    # an invariant of a maximum over vehicle positions: at least the sum at every one of
    # 20001 front positions (to round-off, 1e-12 of the effect's size), and above their
    # best by no more than the sum changes over one spacing (its largest step between two
    # neighbours: a top at a kink lies within one spacing of a sample; 1e-4 of the size)
    from vbicheck.core.bridge import Bridge, static_effect

    m, ei = 1.2e4, 5.0e10
    br = ContinuousBridge(spans, m, ei) if len(spans) > 1 else Bridge(spans[0], m, ei)
    L = sum(spans)
    vehicles = (([6e4, 1.2e5], [0.0, 4.3]), ([6e4, 1.2e5, 1.2e5], [0.0, 4.3, 5.6]))
    for e in br.effects((0.37 * L, 0.81 * L)):
        for sense in (1.0, -1.0):
            eo = e.oriented(sense)
            for loads, offsets in vehicles:
                front = np.linspace(0.0, L + offsets[-1], 20001)
                sums = sum(P * br.influence(eo, front - d) for P, d in zip(loads, offsets,
                                                                           strict=True))
                size = max(np.abs(sums).max(), 1e-300)
                got = static_effect(br, eo, loads, offsets)
                assert got >= sums.max() - 1e-12 * size, (e.name, sense)
                assert got <= sums.max() + np.abs(np.diff(sums)).max(), (e.name, sense)


# ------------------------------------------------------------- influence lines


def test_support_moments_of_four_unequal_spans_against_the_three_moment_equation():
    # four spans (one EI), a unit load at a in span j: Clapeyron's equations
    #   L_i M_i + 2 (L_i + L_{i+1}) M_{i+1} + L_{i+1} M_{i+2} = -(loaded-span terms)
    # with the loaded span's terms a b (L + a) / L at its right support and a b (L + b) / L
    # at its left one (sagging positive; M at the end supports 0), solved here as their own
    # 3 x 3 system; the hogging lines over supports 2-4 are -M (exact to round-off: 1e-12).
    # And Maxwell's reciprocity: the deflection at x1 under a load at x2 is that at x2
    # under a load at x1
    spans = (20.0, 30.0, 25.0, 35.0)
    br = ContinuousBridge(spans, 1.2e4, 5.0e10)
    names = {e.name: e for e in br.effects()}
    supports = np.concatenate([[0.0], np.cumsum(spans)])
    A = np.zeros((3, 3))
    for i in range(3):  # the equation of interior support i + 2 (spans i, i + 1)
        A[i, i] = 2 * (spans[i] + spans[i + 1])
        if i > 0:
            A[i, i - 1] = spans[i]
        if i < 2:
            A[i, i + 1] = spans[i + 1]
    for j, frac in ((0, 0.3), (1, 0.5), (2, 0.71), (3, 0.45)):
        L = spans[j]
        a = frac * L
        b = L - a
        rhs = np.zeros(3)
        if j - 1 >= 0:
            rhs[j - 1] -= a * b * (L + b) / L   # left support of span j: equation j - 1
        if j <= 2:
            rhs[j] -= a * b * (L + a) / L       # right support of span j: equation j
        m = np.linalg.solve(A, rhs)
        x = np.array([supports[j] + a])
        for k in range(3):
            got = br.influence(names[f"moment:support-{k + 2}"], x)[0]
            assert got == pytest.approx(-m[k], rel=1e-12, abs=1e-12 * L), (j, k)
    x = np.linspace(1.0, 109.0, 13)
    e = [br.effects((s,))[-2] for s in x]  # deflection:x=s
    flex = np.array([[br.influence(ei.oriented(1.0), np.array([s]))[0] for s in x] for ei in e])
    np.testing.assert_allclose(flex, flex.T, rtol=1e-10, atol=1e-12 * np.abs(flex).max())


@pytest.mark.parametrize("spans", [(35.0, 25.0), (25.0, 35.0)])
def test_a_shear_line_at_its_support_is_the_limit_from_its_face(spans):
    # shear:support-2 is taken on the face of the longer span (left for 35 + 25, right for
    # 25 + 35); its line jumps at the support, and its value there is the limit from that
    # face (the face's extreme, which the loaded part and the static maximum start from):
    # 1e-9 m inside it the line differs by its slope times 1e-9 m (< 1e-9)
    br = ContinuousBridge(spans, 1.2e4, 5.0e10)
    e = next(e for e in br.effects() if e.name == "shear:support-2")
    x0 = spans[0]
    inside = x0 - 1e-9 if spans[0] > spans[1] else x0 + 1e-9
    at, near = br.influence(e, np.array([x0, inside]))
    assert at == pytest.approx(near, abs=1e-9)
    assert at > 0.9  # nearly the whole load on the face (the rest from continuity)


def test_static_reactions_of_two_axles_entering_and_leaving_a_simple_span():
    # reactions of a simple span per unit load at a: R1 = 1 - a/L, R2 = a/L, none for a
    # load off the span. Two loads P1 (front) and P2 d behind: R1 is greatest with the rear
    # load on support 1 (the front d further on), P2 + P1 (1 - d/L), or with the front
    # alone on it, P1; R2 with the front on support 2: P1 + P2 (1 - d/L). A simple span's
    # end shears are its reactions (the support's force on the face). Exact: 1e-12
    from vbicheck.core.bridge import Bridge, static_effect

    L, P1, P2, d = 30.0, 0.8e5, 1.2e5, 4.0
    br = Bridge(L, 1.2e4, 5.0e10)
    names = {e.name: e for e in br.effects()}
    r1 = static_effect(br, names["reaction:support-1"], [P1, P2], [0.0, d])
    assert r1 == pytest.approx(max(P1, P2 + P1 * (1 - d / L)), rel=1e-12)
    r2 = static_effect(br, names["reaction:support-2"], [P1, P2], [0.0, d])
    assert r2 == pytest.approx(P1 + P2 * (1 - d / L), rel=1e-12)
    for name, exact in (("shear:support-1", r1), ("shear:support-2", r2)):
        got = static_effect(br, names[name], [P1, P2], [0.0, d])
        assert got == pytest.approx(exact, rel=1e-12), name


def test_the_shear_over_a_support_between_equal_spans_is_on_the_left_face():
    # effects.py: the shear at an interior support is on the face of the longer adjacent
    # span, the left one when both are equal; the vehicle crosses left to right, so the two
    # faces' histories differ (the one not chosen is not the same check)
    faces = {e.name: (e.span, e.side) for e in ContinuousBridge((30.0, 30.0, 30.0), 1.2e4,
                                                                  5.0e10).effects()}
    assert faces["shear:support-2"] == (0, -1) and faces["shear:support-3"] == (1, -1)
    assert faces["shear:support-1"] == (0, 1) and faces["shear:support-4"] == (2, -1)


def test_a_section_takes_the_sense_of_its_larger_static_extreme():
    # a short middle span between long ones (40 + 10 + 40 m): loads on the long spans lift
    # it and hog it more than loads on it sag it, so its sections' deflection and moment
    # are checked upward and hogging: each section's sense gives the larger static extreme
    # (Model.effects), here -1 for all four
    from test_loaded_parts import sprung_mass_case  # (pytest puts tests/ on the path)

    from vbicheck.core.bridge import static_effect
    from vbicheck.core.model import Model
    from vbicheck.core.vehicle import static_axle_loads

    case = sprung_mass_case([40.0, 10.0, 40.0], [45.0, 41.0])
    model = Model(case.bridge, case.vehicle, settings=case.settings)
    loads, offsets = static_axle_loads(case.vehicle), case.vehicle.axle_offsets
    sections = [e for e in model.effects if "x=" in e.name]
    assert len(sections) == 4
    for e in sections:
        assert e.sense == -1.0, e.name
        chosen = static_effect(case.bridge, e, loads, offsets)
        other = static_effect(case.bridge, e.oriented(-e.sense), loads, offsets)
        assert chosen > 1.2 * other, e.name  # observed 1.28 to 7.4


# ------------------------------------------ the sparse eigensolver's fixed starting vector


def test_the_sparse_modes_are_the_same_to_the_last_bit_after_other_arpack_work():
    # above DENSE_DOFS unknowns ARPACK solves for the modes; its own starting vector comes
    # from a generator that every ARPACK call in the process advances, so without the
    # seeded one (ARPACK_START_SEED) the same bridge differs in the last bits after other
    # work (on one span, so that it is cheap enough for the `bridge` subset:
    # one 30 m span of 310 elements, 620 unknowns less the two pinned deflections)
    from scipy.sparse import diags
    from scipy.sparse.linalg import eigsh

    from vbicheck.core.bridge import continuous

    args = ((30.0,), (12000.0,), (1.275e11,), (310,), 4)
    assert 2 * 311 - 2 > continuous.DENSE_DOFS
    first = continuous._solve(*args)
    eigsh(diags(np.arange(1.0, 200.0)), k=3)  # other ARPACK work in the process
    again = continuous._solve(*args)
    assert np.array_equal(first.omega, again.omega)
    assert np.array_equal(first.w, again.w) and np.array_equal(first.t, again.t)
    # and they are the simple beam's, (n pi / L)^2 sqrt(EI / m): the mesh error of 310
    # cubic elements is far smaller than what is seen, the round-off of a stiffness matrix
    # of condition ~1e10 (4e-9 for mode 1 here, 6e-9 by the dense solver at 290 elements;
    # the shift-invert taken about 1 rad^2/s^2 instead of 0 gives 1e-7): 2e-8 holds both
    n = np.arange(1, 5)
    np.testing.assert_allclose(first.omega, (n * np.pi / 30.0) ** 2 * np.sqrt(1.275e11 / 12000.0),
                               rtol=2e-8)
