"""DAF, DLC, maxima and the lift-off flag (vbicheck/core/amplification.py) against their
definitions, on crossings whose histories are written here in closed form.

Written against the survivors of ``benchmarks/mutation.sh quick
'vbicheck.core.amplification.*'`` (docs/validation.md, "Mutation testing"). The
definitions (docs/method.md, section 4; the paper's Eqs. 25-26):

    DAF_E = max_t ( |E_det(t)| + kappa sigma_E(t) ) / E_st
    DLC_j = max over the time axle j is on the bridge of ( P_j(t) + kappa sigma_Pj(t) ) / P_st,j

the contact-force minimum ``min (P_j - kappa sigma_j)`` over the time axle j is on the
bridge, lift-off when it drops below zero, and every maximum of a sampled history is
the sampled maximum refined by the parabola through it and its neighbours, except at
the ends of the history, next to a masked-out sample or next to a jump (an axle over a
support: shears and reactions).

The synthetic crossing's histories are parabolas in the sample index (or linear with a
jump), so every extreme has a closed form: the vertex of a parabola, which the parabolic
refinement reproduces exactly. ``sigma = sqrt(variance * Sd)``, the variance written as
``s(t)^2 / Sd`` so that ``sigma = s``. Tolerance: round-off only (a few operations on
numbers of order one), 1e-12 relative; the accuracy target (1e-3) is far above it and
every mutant below changes a number by far more (>= 1e-4 relative, usually > 1e-2).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vbicheck.core.amplification import (
    DEFLECTION,
    MOMENT,
    Amplification,
    EffectResult,
    Statics,
    amplification,
    peak,
    statics,
)
from vbicheck.core.bridge import Bridge
from vbicheck.core.crossing import Crossing
from vbicheck.core.model import Model
from vbicheck.core.vehicle import GRAVITY, moving_forces, quarter_car

RTOL = 1e-12  # round-off of a few operations on numbers of order one (module docstring)
N_T = 41  # samples of the synthetic crossing
IDX = np.arange(N_T, dtype=float)  # sample index (the time axis: t = i dt)
SD = 16e-6  # roughness coefficient [m^3]
KAPPA = 2.0  # peak factor [-]
P_ST = (1.0e5, 8.0e4)  # static axle loads, front first [N]
OFFSETS = (0.0, 4.0)  # axle offsets [m]
SPAN = 30.0  # [m]
FRONT = 0.85 * IDX  # front-axle position [m]: enters at i = 0, the rear leaves at i = 40
ON = np.stack([(FRONT - d >= 0) & (FRONT - d <= SPAN) for d in OFFSETS])
# the front axle is on for i <= 35, the rear from i = 5 on
EVENT = 20  # a sample at which an axle is over a support (the shear below jumps there)


def hump(top: float, at: float, curv: float) -> np.ndarray:
    """``top - curv (i - at)^2``: a parabola in the sample index."""
    return top - curv * (IDX - at) ** 2


def top_of_sum(top1, at1, c1, top2, at2, c2) -> float:
    """Maximum of ``hump(top1, at1, c1) + hump(top2, at2, c2)`` over real i (closed form:
    the sum is the parabola of curvature c1 + c2 with its vertex at the weighted mean)."""
    return top1 + top2 - c1 * c2 * (at1 - at2) ** 2 / (c1 + c2)


# (deterministic hump, sigma hump) per effect: (top, at, curvature), in the effect's unit and
# design sense (downward deflection positive, as the crossing stores it).
DEFL_DET, DEFL_SIG = (2.0e-3, 14.3, 2.0e-6), (2.0e-4, 16.6, 2.0e-7)
MOM_DET, MOM_SIG = (1.2e6, 18.2, 900.0), (9.0e4, 12.7, 50.0)
REAC_DET, REAC_SIG = (1.1e5, 22.3, 60.0), (6.0e3, 25.4, 5.0)  # 2.3 and 5.4 from EVENT
BODY_SIG = (0.4, 9.6, 2.0e-4)
STATIC = {DEFLECTION: 1.6e-3, MOMENT: 1.0e6, "shear:support-1": 9.0e4,
          "reaction:support-2": 1.0e5}


def shear_det() -> np.ndarray:
    """A shear that grows linearly and drops by 1e5 N as an axle passes the support at
    sample EVENT (the new value from that sample on): the maximum of its magnitude is the
    last sample before the jump, 7.375e4 N (a parabola through the jump would overshoot
    by 7.6 %)."""
    return np.where(IDX < EVENT, 5.0e4 + 1.25e3 * IDX, -5.0e4 + 1.25e3 * IDX)


SHEAR_SIG = np.full(N_T, 4.0e3)  # a constant sigma [N]


def axle_histories(dip: float = 0.0):
    """Contact forces: deterministic ``P (1 + 0.002 (i - 20))`` and sigma a hump, with
    large values off the span that a maximum or minimum over the whole crossing would
    take (front axle: 2.5 P after it has left; rear axle: -P before it has entered;
    sigma twice its on-span maximum off the span).
    ``dip`` [N] lowers the rear axle's on-span force (a uniform shift)."""
    det, sig = [], []
    for j, (p, top, at, curv) in enumerate(
        ((P_ST[0], 2.4e4, 17.3, 40.0), (P_ST[1], 3.0e4, 24.6, 60.0))
    ):
        d = p * (1.0 + 0.002 * (IDX - 20.0)) - (dip if j == 1 else 0.0)
        s = hump(top, at, curv)
        off = ~ON[j]
        d = np.where(off, 2.5 * p if j == 0 else -p, d)
        det.append(d)
        sig.append(np.where(off, 2.0 * top, s))  # off the span: twice the on-span top
    return det, sig


def crossing(dip: float = 0.0, events=(EVENT,)) -> Crossing:
    det_ax, sig_ax = axle_histories(dip)
    rows = {
        DEFLECTION: (hump(*DEFL_DET), hump(*DEFL_SIG)),
        MOMENT: (hump(*MOM_DET), hump(*MOM_SIG)),
        "shear:support-1": (shear_det(), SHEAR_SIG),
        "reaction:support-2": (hump(*REAC_DET), hump(*REAC_SIG)),
        "force:axle-1": (det_ax[0], sig_ax[0]),
        "force:axle-2": (det_ax[1], sig_ax[1]),
        "acceleration:body": (0.3 * np.sin(IDX), hump(*BODY_SIG)),
    }
    return Crossing(
        speed=17.0,
        time=IDX * 0.05,
        front=FRONT,
        deterministic=np.array([d for d, _ in rows.values()]),
        variance=np.array([s**2 / SD for _, s in rows.values()]),
        on_span=ON,
        resolution=None,
        n_axles=2,
        axle_roughness="same-track",
        start="stationary",
        outputs=tuple(rows),
        events=np.array(events, dtype=int),
    )


def reference() -> Statics:
    return Statics(axle_loads=P_ST, deflection=STATIC[DEFLECTION], moment=STATIC[MOMENT],
                   effects=dict(STATIC), units={})


def scaled(h, factor):
    """A hump multiplied by ``factor`` (top and curvature)."""
    return (h[0] * factor, h[1], h[2] * factor)


# ------------------------------------------------------------------------------ DAF


def test_daf_of_every_effect_is_eq25_of_the_closed_form_histories():
    a = amplification(crossing(), reference(), SD, KAPPA)
    assert isinstance(a, Amplification)
    assert set(a.effects) == set(STATIC)
    for name, det, sig in ((DEFLECTION, DEFL_DET, DEFL_SIG), (MOMENT, MOM_DET, MOM_SIG),
                           ("reaction:support-2", REAC_DET, REAC_SIG)):
        e = a.effects[name]
        # max_t (E_det + kappa sigma) / E_st: the vertex of the sum of two parabolas
        expected = top_of_sum(*det, *scaled(sig, KAPPA)) / STATIC[name]
        assert e.daf == pytest.approx(expected, rel=RTOL), name
        assert e.static == STATIC[name]
        assert e.max_deterministic == pytest.approx(det[0], rel=RTOL), name
        assert e.max_rms == pytest.approx(sig[0], rel=RTOL), name
        assert (e.error, e.error_modes, e.error_step) == (None, None, None)
    # the row's pair is span 1's deflection and moment
    assert a.daf == a.effects[DEFLECTION].daf and a.daf_moment == a.effects[MOMENT].daf
    assert a.max_deterministic_deflection == pytest.approx(DEFL_DET[0], rel=RTOL)
    assert a.max_deterministic_moment == pytest.approx(MOM_DET[0], rel=RTOL)
    assert a.max_rms_deflection == pytest.approx(DEFL_SIG[0], rel=RTOL)
    assert a.max_rms_moment == pytest.approx(MOM_SIG[0], rel=RTOL)
    assert a.max_rms_body_acceleration == pytest.approx(BODY_SIG[0], rel=RTOL)
    # the front-axle position at the largest sampled sigma of the deflection (i = 17)
    assert a.position_of_max_rms_deflection == FRONT[17]


def test_daf_scales_as_eq25_with_the_peak_factor_and_sqrt_sd():
    # kappa = 0 is the deterministic DAF; sigma ~ sqrt(Sd) (the variance is per unit Sd)
    cr, ref = crossing(), reference()
    a0 = amplification(cr, ref, SD, 0.0)
    assert a0.daf == pytest.approx(DEFL_DET[0] / STATIC[DEFLECTION], rel=RTOL)
    a4 = amplification(cr, ref, 4.0 * SD, 1.0)  # 1 x 2 sigma = kappa 2 at SD
    a2 = amplification(cr, ref, SD, KAPPA)
    for name in STATIC:
        assert a4.effects[name].daf == pytest.approx(a2.effects[name].daf, rel=RTOL), name
        assert a4.effects[name].max_rms == pytest.approx(2 * a2.effects[name].max_rms,
                                                         rel=RTOL), name


def test_a_shear_peak_at_a_jump_is_the_sample_and_smooth_effects_are_refined():
    # the shear's maximum of |det| + kappa sigma is the sample before the jump at the
    # support; the other effects are refined although a sample is at an event (they do
    # not jump), and the reaction's maxima 2.3 and 5.4 samples from the event are refined
    a = amplification(crossing(), reference(), SD, KAPPA)
    shear = a.effects["shear:support-1"]
    top = 5.0e4 + 1.25e3 * (EVENT - 1)
    assert shear.max_deterministic == top
    assert shear.daf == pytest.approx((top + KAPPA * 4.0e3) / STATIC["shear:support-1"],
                                      rel=RTOL)
    assert shear.max_rms == pytest.approx(4.0e3, rel=RTOL)
    # an event one sample from a smooth effect's peak blocks the parabola only for
    # shears and reactions: put it next to every peak in turn
    for k in (12, 13, 14, 15, 16, 17, 18, 19, 22, 23, 25, 26):
        b = amplification(crossing(events=(k,)), reference(), SD, KAPPA)
        assert b.effects[DEFLECTION].daf == pytest.approx(
            top_of_sum(*DEFL_DET, *scaled(DEFL_SIG, KAPPA)) / STATIC[DEFLECTION], rel=RTOL)
        assert b.effects[DEFLECTION].max_deterministic == pytest.approx(DEFL_DET[0], rel=RTOL)
        assert b.effects[MOMENT].max_rms == pytest.approx(MOM_SIG[0], rel=RTOL)
    # a reaction's peak next to an event is the sample (sample 22 for |det|, peak 22.3)
    b = amplification(crossing(events=(23,)), reference(), SD, KAPPA)
    r = b.effects["reaction:support-2"]
    assert r.max_deterministic == pytest.approx(hump(*REAC_DET)[22], rel=RTOL)
    assert r.max_deterministic < REAC_DET[0] * (1 - 1e-5)
    assert r.max_rms == pytest.approx(REAC_SIG[0], rel=RTOL)  # at 25.4: 2 samples away
    # the reaction's sigma next to an event: the sample (25 for the peak at 25.4)
    b = amplification(crossing(events=(24,)), reference(), SD, KAPPA)
    r = b.effects["reaction:support-2"]
    assert r.max_rms == pytest.approx(hump(*REAC_SIG)[25], rel=RTOL)
    assert r.max_rms < REAC_SIG[0] * (1 - 1e-4)
    assert r.max_deterministic == pytest.approx(REAC_DET[0], rel=RTOL)  # 22.3: 2 away


# ------------------------------------------------------------------------------ DLC


def test_dlc_and_the_rms_axle_force_are_eq26_over_the_time_on_the_span():
    a = amplification(crossing(), reference(), SD, KAPPA)
    for j, (p, top, at, curv) in enumerate(((P_ST[0], 2.4e4, 17.3, 40.0),
                                            (P_ST[1], 3.0e4, 24.6, 60.0))):
        # P + kappa sigma = P (1 + 0.002 (i - 20)) + kappa (top - curv (i - at)^2):
        # vertex at i* = at + 0.002 P / (2 kappa curv), on the span with its neighbours
        s = 0.002 * p
        i_star = at + s / (2 * KAPPA * curv)
        upper = p * (1 + 0.002 * (i_star - 20)) + KAPPA * (top - curv * (i_star - at) ** 2)
        assert a.dlc[j] == pytest.approx(upper / p, rel=RTOL), j
        assert a.max_rms_axle_force[j] == pytest.approx(top, rel=RTOL), j
        # P - kappa sigma: its minimum at i = at - s / (2 kappa curv)
        i_low = at - s / (2 * KAPPA * curv)
        lower = p * (1 + 0.002 * (i_low - 20)) - KAPPA * (top - curv * (i_low - at) ** 2)
        assert a.min_contact_force[j] == pytest.approx(lower, rel=RTOL), j
    assert isinstance(a.dlc, tuple) and len(a.dlc) == 2
    # the front axle's force after it has left (2.5 P) and the rear's before it enters
    # (-P) are not on the bridge: no DLC of 2.5, no lift-off
    assert max(a.dlc) < 2.0 and a.lift_off is False


def test_lift_off_is_a_contact_force_minus_kappa_sigma_below_zero_on_the_span():
    # the rear axle's on-span minimum of P - kappa sigma is 8e4 (1 + 0.002 (i - 20))
    # - 2 sigma ~ 2.0e4 N; lowering its force by more makes it negative
    low = amplification(crossing(), reference(), SD, KAPPA).min_contact_force[1]
    assert 1.5e4 < low < 2.5e4
    for dip, lifts in ((low - 1.0, False), (low + 1.0, True), (2 * low, True)):
        a = amplification(crossing(dip=dip), reference(), SD, KAPPA)
        assert a.min_contact_force[1] == pytest.approx(low - dip, rel=1e-9, abs=1e-6)
        assert a.lift_off is lifts, dip
        assert a.min_contact_force[0] > 0  # the front axle keeps contact


# --------------------------------------------------------------------------- peak


def test_peak_refinement_next_to_a_jump_and_two_samples_away():
    x = np.arange(12.0)
    v = 5.0 - 0.5 * (x - 6.2) ** 2  # vertex 5 at 6.2, largest sample at 6
    assert peak(v) == (pytest.approx(5.0, rel=RTOL), 6)
    for j in (5, 6, 7):  # a jump at the peak sample or a neighbour: the sample
        assert peak(v, jumps=np.array([j])) == (v[6], 6), j
    for j in (3, 4, 8, 9):  # two or more samples away: the vertex
        assert peak(v, jumps=np.array([j]))[0] == pytest.approx(5.0, rel=RTOL), j
    assert peak(v, jumps=np.array([], dtype=int))[0] == pytest.approx(5.0, rel=RTOL)
    # a mask keeping the peak and its neighbours: the vertex; cutting a neighbour: the
    # sample; the maximum of the kept samples only
    keep = (x >= 5) & (x <= 7)
    assert peak(v, keep) == (pytest.approx(5.0, rel=RTOL), 6)
    assert peak(v, x >= 6) == (v[6], 6)
    assert peak(v, x <= 6) == (v[6], 6)
    assert peak(v, x <= 4) == (v[4], 4)
    # a masked sample two away from the peak does not stop the parabola
    assert peak(v, x >= 5)[0] == pytest.approx(5.0, rel=RTOL)
    # the peak at the second sample is refined (its neighbours are the first and third)
    assert peak(v[5:])[0] == pytest.approx(5.0, rel=RTOL) and peak(v[5:])[1] == 1
    # a list and an integer history are accepted (float values)
    value, k = peak([0, 3, 4, 3, 0])
    assert (value, k) == (4.0, 2) and isinstance(value, float)


# ------------------------------------------------------------------- EffectResult


def test_effect_result_reports_its_error_parts_only_when_estimated():
    e = EffectResult(daf=1.1, static=2.0, max_deterministic=3.0, max_rms=0.5)
    assert e.to_dict() == {"daf": 1.1, "static": 2.0, "max_deterministic": 3.0,
                           "max_rms": 0.5}
    full = dataclasses.replace(e, error=1e-3, error_modes=2e-4, error_step=3e-4)
    assert full.to_dict() == {"daf": 1.1, "static": 2.0, "max_deterministic": 3.0,
                              "max_rms": 0.5, "error": 1e-3, "error_modes": 2e-4,
                              "error_step": 3e-4}
    # an error part measured as exactly zero is reported (zero is not "not run")
    zero = dataclasses.replace(e, error=1e-4, error_modes=0.0, error_step=0.0)
    assert zero.to_dict()["error_modes"] == 0.0 and zero.to_dict()["error_step"] == 0.0
    only = dataclasses.replace(e, error=1e-4)
    assert "error_modes" not in only.to_dict() and "error_step" not in only.to_dict()


# ------------------------------------------------------------------------- statics


def test_statics_of_one_axle_on_a_simple_span_are_the_beam_formulas():
    # one load P: deflection P L^3 / (48 EI) and moment P L / 4 at mid-span, shear and
    # reaction P at a support; the sampled maximum over positions (4001 positions, one at
    # mid-span) is exact to round-off
    L, mu, ei = 30.0, 1.0e4, 4.0e10
    bridge = Bridge(L, mu, ei, damping_ratio=0.02)
    p = 1.2e5
    s = statics(Model(bridge, moving_forces([p], [0.0])))
    assert s.axle_loads == (p,) and isinstance(s.axle_loads[0], float)
    assert s.deflection == pytest.approx(p * L**3 / (48 * ei), rel=1e-9)
    assert s.moment == pytest.approx(p * L / 4, rel=1e-9)
    assert s.effects[DEFLECTION] == s.deflection and s.effects[MOMENT] == s.moment
    for name in ("shear:support-1", "shear:support-2", "reaction:support-1",
                 "reaction:support-2"):
        assert s.effects[name] == pytest.approx(p, rel=1e-9), name
    assert s.units == {DEFLECTION: "m", MOMENT: "N m", "shear:support-1": "N",
                       "shear:support-2": "N", "reaction:support-1": "N",
                       "reaction:support-2": "N"}
    # statics(bridge, vehicle): the same for the default effects; a quarter car's static
    # load is (body + axle mass) g
    car = quarter_car(3.0e3, 400.0, 2.0e5, 6.0e3, 1.2e6, 800.0)
    q = statics(bridge, car)
    w = 3.4e3 * GRAVITY
    assert q.axle_loads == pytest.approx((w,), rel=1e-12)
    assert q.deflection == pytest.approx(w * L**3 / (48 * ei), rel=1e-9)
    assert q.moment == pytest.approx(w * L / 4, rel=1e-9)


def test_lift_off_edge_a_contact_force_of_exactly_zero_keeps_contact():
    # "a contact force minus kappa sigma drops below zero" (docs/method.md, section 4): a
    # minimum of exactly 0 N touches and is not lift-off; 0.5 N above it neither. One
    # axle, P = 8e4 N constant, sigma 3e4, 4e4, 3e4 N around the middle sample (exact in
    # binary: variance 1.6e9 N^2 at Sd = 1, kappa 2), so P - 2 sigma is 0 there exactly
    # and its parabola has its vertex at that sample (symmetric neighbours)
    n = 9
    sig = np.full(n, 1.0e4)
    sig[3:6] = (3.0e4, 4.0e4, 3.0e4)
    for extra, lifts in ((0.0, False), (0.5, False), (-0.5, True)):
        det = np.full(n, 8.0e4 + extra)
        cr = Crossing(
            speed=10.0, time=np.arange(n) * 0.1, front=np.arange(n) * 1.0,
            deterministic=np.array([det, det, det, np.zeros(n)]),
            variance=np.array([sig**2] * 4), on_span=np.ones((1, n), dtype=bool),
            resolution=None, n_axles=1, axle_roughness="same-track", start="stationary",
            outputs=(DEFLECTION, MOMENT, "force:axle-1", "acceleration:body"))
        ref = Statics(axle_loads=(8.0e4,), deflection=1.0, moment=1.0,
                      effects={DEFLECTION: 1.0, MOMENT: 1.0})
        a = amplification(cr, ref, 1.0, 2.0)
        assert a.min_contact_force == (extra,), extra
        assert a.lift_off is lifts, extra
        assert a.dlc == pytest.approx(((8.0e4 + extra + 8.0e4) / 8.0e4,), rel=RTOL)


def test_an_opposite_sense_excursion_is_not_the_effects_peak():
    """The history is in the effect's design sense: a larger excursion of the other sign (a
    short end span's mid-span moment hogging under loads on the next span) is not its DAF,
    which |E_det| made it (DAF 2.6 for a crawl)."""
    cr = crossing()
    row = cr.outputs.index(MOMENT)
    det = cr.deterministic.copy()
    det[row] = det[row] - 3.0 * MOM_DET[0] * np.exp(-((IDX - 30.0) / 2.0) ** 2)
    assert -det[row].min() > det[row].max()  # the other sign is the larger
    swung = amplification(dataclasses.replace(cr, deterministic=det), reference(), SD, KAPPA)
    plain = amplification(cr, reference(), SD, KAPPA)
    # the hogging dip lies far from the sagging hump (at 18.2): the DAF is the hump's
    assert swung.effects[MOMENT].daf == pytest.approx(plain.effects[MOMENT].daf, rel=1e-3)
    assert swung.effects[MOMENT].max_deterministic == pytest.approx(MOM_DET[0], rel=1e-3)
