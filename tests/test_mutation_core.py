"""The numerical core at the places mutation testing found unpinned (vbicheck/core).

Written against the survivors of ``benchmarks/mutation.sh core`` (docs/validation.md,
"Mutation testing"); each expectation is a closed form of the beam or vehicle, with the
tolerance stated beside it. Public functions only: the hot path (propagation, knots,
crossing) is being rewritten, these tests must hold across it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vbicheck.core.bridge import (
    Bridge,
    ContinuousBridge,
    make_bridge,
    modal_curvature_moment,
    modal_mass_inverse,
)
from vbicheck.core.bridge.effects import default_effects
from vbicheck.errors import PhysicsError

L, M, EI = 40.0, 1.2e4, 5.0e10          # span [m], mass [kg/m], EI [N m^2]
W1 = (math.pi / L) ** 2 * math.sqrt(EI / M)   # first circular frequency [rad/s]
RTOL = 1e-12  # closed forms evaluated in a few floating-point operations


def test_make_bridge_picks_the_closed_form_only_for_one_span_with_one_value():
    assert type(make_bridge([L], M, EI)) is Bridge
    assert type(make_bridge([L], [M], [EI])) is Bridge
    assert make_bridge([L], M, EI).damping_ratio == 0.02       # the default
    b = make_bridge([L], [M], [EI], damping_ratio=[0.01, 0.02, 0.03])
    assert type(b) is Bridge and b.damping_ratio == (0.01, 0.02, 0.03)
    two = make_bridge([30.0, 40.0], M, EI)
    assert type(two) is ContinuousBridge and two.spans == (30.0, 40.0)


def test_modal_mass_inverse_is_two_over_m_l_for_sine_modes():
    b = Bridge(L, M, EI)
    assert modal_mass_inverse(b) == pytest.approx(2 / (M * L), rel=RTOL)
    assert isinstance(modal_mass_inverse(b), float)
    assert isinstance(modal_mass_inverse(b, 5), float)
    np.testing.assert_allclose(b.modal_mass_inverse(5), np.full(5, 2 / (M * L)), rtol=RTOL)
    # a continuous bridge's modes are mass-normalised: 1 for each
    c = make_bridge([30.0, 40.0], M, EI)
    np.testing.assert_allclose(c.modal_mass_inverse(3), np.ones(3), rtol=RTOL)
    assert modal_mass_inverse(c, 3) == 1.0


def test_sine_mode_frequencies_and_wavenumbers():
    b = Bridge(L, M, EI)
    i = np.arange(1, 6)
    np.testing.assert_allclose(b.frequencies(5), i**2 * W1, rtol=RTOL)
    np.testing.assert_allclose(b.wavenumbers(5), i * math.pi / L, rtol=RTOL)


def test_sine_mode_derivatives_and_their_support():
    b = Bridge(L, M, EI)
    k = np.arange(1, 4) * math.pi / L
    x = np.array([0.0, 7.3, 20.0, 33.1, L])
    kx = x[:, None] * k
    exact = (np.sin(kx), k * np.cos(kx), -(k**2) * np.sin(kx), -(k**3) * np.cos(kx),
             k**4 * np.sin(kx), k**5 * np.cos(kx))  # the cycle of four (order 4 was cos)
    for order in range(6):
        np.testing.assert_allclose(b.derivatives(x, 3, order), exact[order], rtol=1e-12,
                                   atol=1e-12 * k[-1] ** order)
    # the slope at the supports is the limit from the span (the wheel on the span)
    assert b.slopes(np.array([0.0]), 1)[0, 0] == pytest.approx(math.pi / L, rel=RTOL)
    assert b.slopes(np.array([L]), 1)[0, 0] == pytest.approx(-math.pi / L, rel=RTOL)
    # off the span (the wheel on the rigid road) every derivative is zero
    off = np.array([-1e-9, -5.0, L + 1e-9, L + 5.0])
    for order in range(4):
        assert not np.any(b.derivatives(off, 3, order))


def test_moment_coefficients_are_ei_k2_sin_kx_with_the_sense():
    b = Bridge(L, M, EI)
    k = np.arange(1, 4) * math.pi / L
    (mid,) = [e for e in default_effects(b.spans) if e.name == "moment:span-1"]
    np.testing.assert_allclose(b.coefficients(mid, 3), EI * k**2 * np.sin(k * mid.x),
                               rtol=RTOL)
    np.testing.assert_allclose(modal_curvature_moment(b, 13.0, 3),
                               EI * k**2 * np.sin(k * 13.0), rtol=RTOL)
    (defl,) = [e for e in default_effects(b.spans) if e.name == "deflection:span-1"]
    np.testing.assert_allclose(b.coefficients(defl, 3), np.sin(k * defl.x), rtol=RTOL,
                               atol=1e-15)


@pytest.mark.parametrize("highest, expected", [
    (0.0, 3),                       # the minimum
    (W1 * 16 / 2.5, 4),             # target 16 w1: n = ceil(sqrt(16)) = 4 exactly
    (W1 * 16.01 / 2.5, 5),
    (W1 * 1e6, 60),                 # the maximum
])
def test_default_modes_of_sine_modes(highest, expected):
    assert Bridge(L, M, EI).default_modes(highest) == expected


def test_default_modes_given_by_modes_or_by_the_damping_ratios():
    assert Bridge(L, M, EI, modes=7).default_modes(1e9) == 7
    assert Bridge(L, M, EI, damping_ratio=(0.02, 0.03)).default_modes(1e9) == 2
    np.testing.assert_array_equal(Bridge(L, M, EI, damping_ratio=0.03).damping_ratios(4),
                                  np.full(4, 0.03))


@pytest.mark.parametrize("kwargs", [
    {"damping_ratio": 1.0}, {"damping_ratio": -1e-9}, {"damping_ratio": math.nan},
    {"damping_ratio": (0.02, 1.0)}, {"modes": 0}, {"damping_ratio": (0.02, 0.03), "modes": 3},
    {"span": 0.0}, {"mass_per_length": -1.0}, {"flexural_rigidity": math.inf},
])
def test_bad_bridge_properties_are_refused(kwargs):
    args = {"span": L, "mass_per_length": M, "flexural_rigidity": EI} | kwargs
    with pytest.raises(PhysicsError, match=r"^bridge\."):
        Bridge(**args)


def test_zero_damping_and_one_mode_are_allowed():
    b = Bridge(L, M, EI, damping_ratio=0.0, modes=1)
    assert b.default_modes(1e9) == 1 and b.damping_ratios(1)[0] == 0.0


def test_make_bridge_passes_the_mode_count_and_refuses_mismatched_lists():
    assert make_bridge([L], M, EI, modes=5).modes == 5
    assert make_bridge([30.0, 40.0], M, EI, modes=4).modes == 4
    with pytest.raises(PhysicsError, match=r"^bridge\.mass_per_length: 2 values for 1 spans"):
        make_bridge([L], [M, M], EI)


def test_span_of_numbers_the_spans_from_the_left_support():
    c = make_bridge([30.0, 40.0], M, EI)
    x = np.array([-1.0, 0.0, 15.0, 30.0 - 1e-9, 30.0, 50.0, 70.0, 80.0])
    np.testing.assert_array_equal(c.span_of(x), [0, 0, 0, 0, 1, 1, 1, 1])
    assert not np.any(Bridge(L, M, EI).span_of(x))


def test_modal_curvature_moment_uses_the_rigidity_of_the_span_it_lies_in():
    # the sagging moment per unit modal coordinate is -EI_j phi'' with EI_j of the span j
    # of x: a second span twice as stiff doubles it against the first span's EI
    c = make_bridge([30.0, 40.0], M, [EI, 2 * EI])
    for x, ei, j in ((12.0, EI, 0), (52.0, 2 * EI, 1)):
        np.testing.assert_allclose(modal_curvature_moment(c, x, 3),
                                   -ei * c.derivatives(np.array(x), 3, 2, j), rtol=RTOL)


def test_a_hogging_moment_influence_line_carries_its_design_sense():
    # two equal spans L: support moment under a unit load at a in span 1 (three-moment
    # equation) M_B = -a (L^2 - a^2) / (4 L^2) [m], hogging; its design sense is -1, so the
    # influence line of moment:support-2 is positive where the raw moment is hogging
    span, a = 30.0, np.array([7.5, 15.0, 22.5])
    c = make_bridge([span, span], M, EI)
    (e,) = [e for e in c.effects() if e.name == "moment:support-2"]
    assert e.sense == -1.0
    np.testing.assert_allclose(c.influence(e, a), a * (span**2 - a**2) / (4 * span**2),
                               rtol=1e-12)
    np.testing.assert_allclose(c.influences([e], a)[:, 0], c.influence(e, a), rtol=1e-12)


def test_continuous_coefficients_are_the_mode_derivatives_of_each_effect():
    # deflection: phi; moment: -EI_j phi''; shear on a face: -side EI_j phi''' (the moment
    # gradient, upward); exact identities of the modal model, so round-off only
    c = make_bridge([30.0, 40.0], M, [EI, 2 * EI])
    eff = {e.name: e for e in c.effects([52.0])}
    n = 3
    d = eff["deflection:span-2"]
    np.testing.assert_allclose(c.coefficients(d, n), c.derivatives(np.array(d.x), n, 0, 1),
                               rtol=RTOL)
    mo = eff["moment:x=52"]
    np.testing.assert_allclose(c.coefficients(mo, n),
                               -2 * EI * c.derivatives(np.array(52.0), n, 2, 1), rtol=RTOL)
    for name, j in (("shear:support-1", 0), ("shear:support-3", 1)):
        s = eff[name]
        ei = EI if j == 0 else 2 * EI
        np.testing.assert_allclose(
            c.coefficients(s, n), -s.side * ei * c.derivatives(np.array(s.x), n, 3, j),
            rtol=RTOL)
    assert eff["shear:support-1"].side == 1 and eff["shear:support-3"].side == -1


def test_user_sections_add_their_effects():
    c = make_bridge([30.0, 40.0], M, EI)
    names = [e.name for e in c.effects([12.0])]
    assert names[-2:] == ["deflection:x=12", "moment:x=12"]


def test_damping_ratios_given_as_a_list_fix_the_modes():
    b = Bridge(L, M, EI, damping_ratio=[0.01, 0.02])
    assert b.damping_ratio == (0.01, 0.02) and b.default_modes(1e9) == 2
    np.testing.assert_array_equal(b.damping_ratios(2), [0.01, 0.02])


def test_small_positive_bridge_properties_are_allowed():
    b = Bridge(0.5, 0.5, 0.5)
    assert b.frequencies(1)[0] == pytest.approx((math.pi / 0.5) ** 2, rel=RTOL)


def test_a_moment_with_the_opposite_design_sense_has_opposite_coefficients():
    b = Bridge(L, M, EI)
    (mid,) = [e for e in default_effects(b.spans) if e.name == "moment:span-1"]
    np.testing.assert_allclose(b.coefficients(mid.oriented(-1.0), 3),
                               -b.coefficients(mid, 3), rtol=RTOL)


def test_support_reactions_of_each_mode_balance_its_inertia():
    # a free-vibration mode is in equilibrium under its inertial load m w^2 phi: the modal
    # support reactions sum to m w^2 int(phi) and their moment about x = 0 to
    # m w^2 int(x phi). Observed 2.3e-7 relative (mode 4, finite-element phi''' of the
    # continuous beam, trapezoid on 1 mm); tolerance 2e-6
    c = make_bridge([30.0, 40.0], M, [EI, 2 * EI])
    n = 4
    eff = {e.name: e for e in c.effects()}
    r = np.array([c.coefficients(eff[f"reaction:support-{k}"], n) for k in (1, 2, 3)])
    x = np.linspace(0.0, 70.0, 70001)
    phi = c.shapes(x, n)
    inertia = M * c.frequencies(n) ** 2
    np.testing.assert_allclose(r.sum(axis=0), inertia * np.trapezoid(phi, x, axis=0),
                               rtol=2e-6)
    np.testing.assert_allclose(c.supports @ r, inertia * np.trapezoid(x[:, None] * phi, x,
                                                                      axis=0), rtol=2e-6)
