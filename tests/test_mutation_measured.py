"""Measured profiles, the IRI, trucks, the small linear algebra and the model
(vbicheck/core/profile.py, iri.py, trucks.py, linalg.py, model.py) against closed forms,
published values and the documented rules.

Written against the survivors of ``benchmarks/mutation.sh measured`` (docs/validation.md,
"Mutation testing"). The golden car (k1 = 653 s^-2, k2 = 63.3 s^-2, c = 6.0 s^-1,
mu = 0.15, 80 km/h) is that of ASTM E1926 and Sayers, Gillespie & Paterson (1986), World
Bank Technical Paper 46, as /work/shared/reference/profiles-iri.md section 3.1 tabulates
it; the ISO 8608 conventions are those of docs/profiles.md.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from vbicheck.core import iri
from vbicheck.core import profile as pr
from vbicheck.core import trucks as tr
from vbicheck.errors import InputError, PhysicsError

# products and quotients of a few numbers: 1e-12 relative is round-off
RTOL = 1e-12


# --------------------------------------------------------------------------- profile.py


def test_a_profile_holds_its_channels_as_rows():
    p = pr.Profile(np.arange(10), 0.5, start=2.0)
    assert p.elevation.shape == (1, 10)  # one channel from a 1-D array
    np.testing.assert_array_equal(p.distance, 2.0 + 0.5 * np.arange(10))
    assert p.length == 4.5


@pytest.mark.parametrize("spacing", [0.0, -0.1, np.inf, np.nan])
def test_a_profile_refuses_a_sample_interval_that_is_not_positive_and_finite(spacing):
    with pytest.raises(InputError, match="sample interval .* must be > 0"):
        pr.Profile(np.zeros(20), spacing, source="p.csv")


def test_a_profile_needs_eight_samples_and_names_a_drop_out():
    pr.Profile(np.zeros(8), 0.1)  # eight are enough
    with pytest.raises(InputError, match="7 samples; a profile needs at least 8"):
        pr.Profile(np.zeros(7), 0.1)
    z = np.zeros((2, 20))
    z[1, 5] = np.nan
    with pytest.raises(InputError, match=r"p.csv: right at x = 0.5 m is not a number"):
        pr.Profile(z, 0.1, channels=("left", "right"), source="p.csv")


@pytest.mark.parametrize("band", [(2.0, 1.0), (1.0, 1.0), (0.0, 1.0), (-0.1, 1.0),
                                  (0.1, np.inf), (np.nan, 1.0)])
def test_a_band_must_be_low_below_high_and_positive(band):
    with pytest.raises(InputError, match=r"must be \[low, high\] with 0 < low < high"):
        pr.check_band(band, 0.01, 1e4, "p.csv")


def test_a_band_may_reach_the_nyquist_frequency_and_two_wavelengths_of_its_low_end():
    # Nyquist 1 / (2 dx) = 5 cycles/m at dx = 0.1 m; two wavelengths of 0.02 cycles/m: 100 m
    pr.check_band((0.02, 5.0), 0.1, 100.0, "p.csv")
    with pytest.raises(InputError, match="above the Nyquist frequency 5 cycles/m"):
        pr.check_band((0.02, 5.01), 0.1, 100.0, "p.csv")
    with pytest.raises(InputError, match="above the Nyquist frequency"):
        pr.check_band((0.02, 7.6), 0.1, 100.0, "p.csv")  # 1.5 Nyquist
    with pytest.raises(InputError, match="profile is 99.9 m long"):
        pr.check_band((0.02, 5.0), 0.1, 99.9, "p.csv")


def test_the_fitted_line_is_the_iso_power_law():
    fit = pr.Fit(2e-4, 2.5, pr.ISO_BAND, 0.1, 0.0, 0.0, 1.0, 10)
    n = np.array([0.05, 0.1, 0.2, 1.0])
    np.testing.assert_allclose(fit.gd(n), 2e-4 * (n / 0.1) ** -2.5, rtol=RTOL)


def _sine_profile(rms_slope: float, dx: float = 0.01, wavelength: float = 5.0) -> pr.Profile:
    # z = a sin(2 pi x / L) over whole periods: the sampled slope's RMS is
    # (2 a sin(pi dx / L) / dx) / sqrt(2)
    x = dx * np.arange(int(round(100.0 / dx)) + 1)
    a = rms_slope * np.sqrt(2) * dx / (2 * np.sin(np.pi * dx / wavelength))
    return pr.Profile(a * np.sin(2 * np.pi * x / wavelength), dx, source="p.csv")


def test_a_profile_steeper_than_an_rms_slope_of_2_is_refused():
    pr.check_plausible(_sine_profile(1.6))  # 20 % below the limit (the detrend changes the
    # RMS by far less: the sine has no trend over whole periods)
    with pytest.raises(InputError, match="RMS slope of 2.4 "):
        pr.check_plausible(_sine_profile(2.4))


def _lines(step: float = 0.01, top: float = 4.0) -> pr.Spectrum:
    # lines at k * step, a smooth spectrum Gd = 1 / (1 + n^2)
    n = step * np.arange(int(round(top / step)) + 1)
    return pr.Spectrum(n, 1.0 / (1.0 + n**2), 10.0, 1.0 / step, 5)


def _octave_means(spec: pr.Spectrum, lo: float, hi: float):
    # the definition (docs/profiles.md): the mean of the lines in each 1/12-octave band
    # [lo 2^(i/12), lo 2^((i+1)/12)) inside [lo, hi], empty bands left out
    n, g = spec.frequency, spec.gd
    out_n, out_g = [], []
    i = 0
    while lo * 2 ** (i / 12) <= hi * (1 + 1e-12):
        a, b = lo * 2 ** (i / 12), lo * 2 ** ((i + 1) / 12)
        sel = (n >= a * (1 - 1e-12)) & (n < b * (1 - 1e-12)) & (n <= hi * (1 + 1e-12))
        if sel.any():
            out_n.append(n[sel].mean())
            out_g.append(g[sel].mean())
        i += 1
    return np.array(out_n), np.array(out_g)


@pytest.mark.parametrize("ends", [(11, 20), (25, 47), (113, 220)])
def test_the_smoothed_psd_is_the_mean_of_the_lines_in_each_twelfth_octave(ends):
    # bands less than an octave whose ends are lines (bit for bit), so the end lines count
    # and no other line lies on a band edge; lines below and above the band are left out
    spec = _lines()
    band = (spec.frequency[ends[0]], spec.frequency[ends[1]])
    n, g = pr.smoothed_psd(spec, band)
    n_ref, g_ref = _octave_means(spec, *band)
    np.testing.assert_allclose(n, n_ref, rtol=RTOL)
    np.testing.assert_allclose(g, g_ref, rtol=RTOL)


def _fitted(lo: float, hi: float) -> pr.Fit:
    return pr.Fit(2e-4, 2.2, (lo, hi), 0.1, 0.05, 0.3, 1.0, 12)


def _line(n, fit):  # the ISO line written out: Gd(n0) (n / n0)^-w, n0 = 0.1 cycles/m
    return fit.gd_n0 * (np.asarray(n) / 0.1) ** -fit.waviness


def test_the_measured_table_is_the_smoothed_estimate_with_the_fitted_line_beyond_it():
    # docs/profiles.md: inside the fit band the 1/12-octave smoothed estimate, beyond it the
    # fitted line, on three log-spaced nodes from each end of the analysis band to the fit
    # band's end; per unit of the fitted Sd(Omega0) (the coefficient the row reports)
    spec = _lines()
    fit = _fitted(0.1105, 2.2055)  # no line on a band edge (lines at 0.01 k)
    band = (2 * np.pi * 0.03, 2 * np.pi * 3.5)  # rad/m, beyond the fit band at both ends
    tab = pr.tabulated_spectrum(spec, fit, band, "deck.csv")
    assert tab.label == "deck.csv"
    n_s, g_s = _octave_means(spec, *fit.band)
    below = np.geomspace(0.03, fit.band[0], 4)[:-1]
    above = np.geomspace(fit.band[1], 3.5, 4)[1:]
    n = np.concatenate([below, n_s, above])
    gd = np.concatenate([_line(below, fit), g_s, _line(above, fit)])
    np.testing.assert_allclose(tab.omega, 2 * np.pi * n, rtol=RTOL)
    np.testing.assert_allclose(np.array(tab.values) * fit.sd_omega0, gd / (2 * np.pi),
                               rtol=1e-9)
    assert fit.sd_omega0 == pytest.approx(2e-4 * (0.2 * np.pi) ** 2.2 / (2 * np.pi), rel=RTOL)


def test_a_measured_table_for_a_band_inside_the_estimate_is_the_estimate_alone():
    # an analysis band between the first two and the last two smoothed points: no line nodes
    spec = _lines()
    fit = _fitted(0.1105, 2.2055)  # no line on a band edge (lines at 0.01 k)
    n_s, g_s = _octave_means(spec, *fit.band)
    band = (np.pi * (n_s[0] + n_s[1]), np.pi * (n_s[-2] + n_s[-1]))  # rad/m: the midpoints
    tab = pr.tabulated_spectrum(spec, fit, band, "deck.csv")
    np.testing.assert_allclose(tab.omega, 2 * np.pi * n_s, rtol=RTOL)
    np.testing.assert_allclose(np.array(tab.values) * fit.sd_omega0, g_s / (2 * np.pi),
                               rtol=1e-9)


def test_welch_segments_are_the_shortest_holding_two_wavelengths_of_the_band_end():
    # docs/profiles.md: segments of two of the band's longest wavelengths, 50 % overlap:
    # 2 / 0.02 = 100 m = 2000 samples at 0.05 m exactly (an integer: neither 1999 nor
    # 2001), K = 1 + (N - 1 - 2000) // 1000 segments; at least 8 samples (0.8 m at 0.1 m
    # for a band starting at 4 cycles/m, where two wavelengths are 5 samples)
    z = np.random.default_rng(2).normal(0, 1e-3, 10001)
    s = pr.estimate_psd(z, 0.05, band=(0.02, 2.0))
    assert s.segment_length == pytest.approx(100.0, rel=RTOL) and s.segments == 9
    assert s.frequency[1] == pytest.approx(0.01, rel=RTOL)  # 1 / segment length
    assert pr.estimate_psd(z, 0.1, band=(4.0, 5.0)).segment_length == pytest.approx(0.8)
    # a profile exactly two wavelengths long (the shortest check_band accepts) is one
    # segment of its whole length
    one = pr.estimate_psd(z[:2001], 0.05, band=(0.02, 2.0))
    assert one.segments == 1 and one.segment_length == pytest.approx(100.0, rel=RTOL)


def test_the_estimate_warns_of_nothing():
    # the zero-frequency line is set to 0 (the difference filter's gain is 0 there): no
    # division warning reaches the user, for a rough profile, a constant grade (x / 0 at
    # n = 0) or a flat one (0 / 0)
    import warnings

    x = 0.05 * np.arange(4001)
    for z in (np.random.default_rng(4).normal(0, 1e-3, 4001), 0.02 * x, np.full(4001, 1.5)):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            s = pr.estimate_psd(z, 0.05)
        assert s.gd[0] == 0.0


def test_the_intervals_are_normal_in_ln_gd_and_in_w_at_95_percent_by_default():
    # z_0.975 = 1.959963985 (normal quantile)
    fit = pr.Fit(2e-4, 2.3, pr.ISO_BAND, 0.15, 0.07, -0.4, 1.0, 20)
    z = 1.959963985
    assert fit.interval() == pytest.approx((2e-4 * np.exp(-z * 0.15), 2e-4 * np.exp(z * 0.15)),
                                           rel=1e-9)
    assert fit.waviness_interval() == pytest.approx((2.3 - z * 0.07, 2.3 + z * 0.07), rel=1e-9)
    lo, hi = fit.waviness_interval(0.5)  # z_0.75 = 0.6744897502
    assert (lo, hi) == pytest.approx((2.3 - 0.6744897502 * 0.07, 2.3 + 0.6744897502 * 0.07),
                                     rel=1e-9)


#: lines at 0.011 + 0.0047 j cycles/m (j >= -2): the ISO band's lower end is a line, no
#: other line lies on a 1/12-octave edge (the nearest is 0.2 % away), 2.831 (j = 600) is
#: a line that the every-second rule keeps
LINES = 0.011 + 0.0047 * np.arange(-2, 800)
BAND = (0.011, 0.011 + 0.0047 * 600)


def _chi2_spectrum(seed: int, dof: float = 10.0, kink: bool = False) -> pr.Spectrum:
    # lines G (n / n0)^-w chi2_nu / nu, independent (what Welch's lines are, every second
    # one), G = 2e-4 m^3, w = 2; with a kink (w = 1.5 below 0.3 cycles/m, 3 above) the
    # spectrum is no power law and the scatter about one line exceeds sampling
    rng = np.random.default_rng(seed)
    w = np.where(LINES < 0.3, 1.5, 3.0) if kink else 2.0
    base = 0.3 if kink else 0.1
    g = 2e-4 * (0.3 / 0.1) ** (-1.5 if kink else 0.0) * (LINES / base) ** -w
    return pr.Spectrum(LINES, g * rng.chisquare(dof, LINES.size) / dof, dof, 200.0, 9)


def _reference_fit(spec: pr.Spectrum, band, waviness=None):
    # docs/profiles.md "Fit", written out: every second line of the band from its first,
    # 1/12-octave bands from the band's lower end, nu_b = m nu, ln G_b less
    # psi(nu_b / 2) - ln(nu_b / 2), weights 1 / psi'(nu_b / 2), weighted least squares
    # (numpy.polyfit), the covariance times max(1, reduced chi-square)
    from scipy.special import digamma, polygamma

    lo, hi = band
    idx = np.flatnonzero((spec.frequency >= lo) & (spec.frequency <= hi))[::2]
    n, g = spec.frequency[idx], spec.gd[idx]
    which = np.floor(np.log(n / lo) / (np.log(2) / 12) + 1e-12).astype(int)
    bands = sorted(set(which))
    m = np.array([np.sum(which == b) for b in bands], dtype=float)
    gb = np.array([g[which == b].mean() for b in bands])
    nb = np.array([n[which == b].mean() for b in bands])
    nu = m * spec.dof
    y = np.log(gb) - (digamma(nu / 2) - np.log(nu / 2))
    var = polygamma(1, nu / 2)
    x = np.log(nb / 0.1)
    if waviness is None:
        (slope, icept), cov = np.polyfit(x, y, 1, w=1 / np.sqrt(var), cov="unscaled")
        resid = y - (icept + slope * x)
        chi2 = np.sum(resid**2 / var) / max(1, len(bands) - 2)
        cov = cov * max(1.0, chi2)
        se_w, se_g = np.sqrt(np.diag(cov))
        corr = -cov[0, 1] / (se_w * se_g)
        return np.exp(icept), -slope, se_g, se_w, corr, chi2, len(bands)
    yy = y + waviness * x
    c = np.sum(yy / var) / np.sum(1 / var)
    chi2 = np.sum((yy - c) ** 2 / var) / max(1, len(bands) - 1)
    se = np.sqrt(max(1.0, chi2) / np.sum(1 / var))
    return np.exp(c), waviness, se, 0.0, 0.0, chi2, len(bands)


def _fields(f: pr.Fit):
    return (f.gd_n0, f.waviness, f.se_log_gd, f.se_waviness, f.correlation, f.reduced_chi2,
            f.bands)


@pytest.mark.parametrize("kink", [False, True])
@pytest.mark.parametrize("waviness", [None, 2.0])
def test_the_power_law_fit_is_the_documented_weighted_regression(kink, waviness):
    for seed in range(3):
        spec = _chi2_spectrum(seed, kink=kink)
        fit = pr.fit_power_law(spec, BAND, waviness)
        ref = _reference_fit(spec, BAND, waviness)
        # two least-squares routes: agreement to round-off of the normal equations
        np.testing.assert_allclose(_fields(fit)[:6], ref[:6], rtol=1e-9, atol=1e-12)
        assert fit.bands == ref[6] and fit.band == BAND
    # the kinked spectrum is no power law: its scatter is beyond sampling (the Birge ratio
    # widens the interval; classify's notice is at chi2 > 2, observed 3.9); a power law's
    # reduced chi-square of 65 degrees of freedom is 1 +- 0.18
    chi2 = pr.fit_power_law(_chi2_spectrum(0, kink=kink), BAND).reduced_chi2
    assert (chi2 > 2) == kink, chi2


def test_the_stated_errors_of_the_fit_are_the_scatter_of_its_estimates():
    # 400 spectra of independent chi2 lines (nu = 10): the mean of ln Gd(n0) and w is the
    # truth within 3 standard errors of the mean, and their spread is the stated standard
    # error within 10 % (the SE of an SD from 400 samples is 3.5 %); the correlation too
    fits = [pr.fit_power_law(_chi2_spectrum(100 + s), BAND) for s in range(400)]
    lg = np.log([f.gd_n0 for f in fits]) - np.log(2e-4)
    w = np.array([f.waviness for f in fits]) - 2.0
    se_g = np.mean([f.se_log_gd for f in fits])
    se_w = np.mean([f.se_waviness for f in fits])
    assert abs(lg.mean()) < 3 * se_g / 20 and abs(w.mean()) < 3 * se_w / 20
    assert lg.std() == pytest.approx(se_g, rel=0.1) and w.std() == pytest.approx(se_w, rel=0.1)
    assert np.corrcoef(lg, w)[0, 1] == pytest.approx(np.mean([f.correlation for f in fits]),
                                                     abs=0.1)
    # a power law: the reduced chi-square is about 1 (mean of 400: 1 within 0.1)
    assert np.mean([f.reduced_chi2 for f in fits]) == pytest.approx(1.0, abs=0.1)


def test_a_fit_needs_three_lines_and_a_spectrum_without_zeros():
    spec = _chi2_spectrum(1)
    # lines 20, 22, 24 kept (0.0956 ... 0.1144 cycles/m, 9.8 % apart: three 1/12-octave
    # bands, 5.9 % wide), one degree of freedom: the reference's numbers
    three = (LINES[20], LINES[24] + 1e-4)
    fit = pr.fit_power_law(spec, three)
    assert fit.bands == 3
    np.testing.assert_allclose(_fields(fit)[:6], _reference_fit(spec, three)[:6], rtol=1e-9)
    with pytest.raises(InputError, match=r"holds 2 spectral lines; widen it"):
        pr.fit_power_law(spec, (LINES[20], LINES[22] + 1e-4))
    with pytest.raises(InputError, match=r"holds 0 spectral lines"):
        pr.fit_power_law(spec, (LINES[50] + 1e-4, LINES[51] - 1e-4))
    g = spec.gd.copy()
    g[40] = 0.0  # a kept line (j = 38 from the band's first)
    with pytest.raises(InputError, match=r"^profile: the PSD is zero somewhere in the band, "
                       r"or round-off everywhere \(below 1e-20 m\^3\): a flat, constant or "
                       r"evenly inclined profile has no roughness to fit$"):
        pr.fit_power_law(pr.Spectrum(LINES, g, 10.0, 200.0, 9), BAND)
    # round-off everywhere (an evenly inclined profile gave 2e-34 m^3 and was classified);
    # a spectrum a few decades above the floor (still far below any road) is fitted
    with pytest.raises(InputError, match=r"round-off everywhere"):
        pr.fit_power_law(pr.Spectrum(LINES, spec.gd * (0.9e-20 / spec.gd.max()), 10.0,
                                     200.0, 9), BAND)
    pr.fit_power_law(pr.Spectrum(LINES, spec.gd * (1e-16 / spec.gd.max()), 10.0, 200.0, 9),
                     BAND)


# --------------------------------------------------------------------------- iri.py


def _golden_car():
    # the golden car written out (profiles-iri.md 3.1): states [z_s, z_s', z_u, z_u'] in
    # slope units, per unit sprung mass, driven by the profile slope; 80 km/h
    k1, k2, c, mu = 653.0, 63.3, 6.0, 0.15
    a = np.array([[0, 1, 0, 0], [-k2, -c, k2, c], [0, 0, 0, 1],
                  [k2 / mu, c / mu, -(k1 + k2) / mu, -c / mu]])
    return a, np.array([0, 0, 0, k1 / mu]), 80 / 3.6


def _golden_gain(wavelength: float) -> float:
    # |H| of z_s' - z_u' to the input slope at f = v / L
    a, b, v = _golden_car()
    w = 2 * np.pi * v / wavelength
    return abs(np.array([-1.0, 0, 1.0, 0]) @ np.linalg.solve(1j * w * np.eye(4) - a, b))


@pytest.mark.parametrize("moving_average", [True, False])
def test_the_iri_of_a_sinusoid_per_segment_with_and_without_the_moving_average(moving_average):
    # y = A sin(2 pi x / L): the input slope over a base b is A (2 pi / L) sinc(b / L) cos(.),
    # so after the start transient the rectified slope averages
    # (2 / pi) |H(v / L)| A (2 pi / L) sinc(b / L); b = 0.25 m (k = 25 at 0.01 m) with the
    # moving average, b = dx without. L = 1.07 m, where sinc(0.25 / L) = 0.91 tells them apart.
    a_amp, lam, dx = 0.002, 1.07, 0.01
    x = dx * np.arange(int(round(600 / dx)) + 1)
    y = a_amp * np.sin(2 * np.pi * x / lam)
    res = iri.iri(y, dx, segment=100.0, moving_average=moving_average)
    base = 0.25 if moving_average else dx
    slope = a_amp * 2 * np.pi / lam * np.sinc(base / lam)
    expected = 1000 * (2 / np.pi) * _golden_gain(lam) * slope
    # from 200 m on (the body mode, decay 2.6/s, has died out: e^-23); 100 m segments hold
    # 93 periods whose samples fall at incommensurate phases: the mean of |cos| and the
    # O((dx / L)^2) of the sampling to 1e-3 (observed at most 4e-4)
    np.testing.assert_allclose(res.values[2:], expected, rtol=1e-3)
    assert res.moving_average == (0.25 if moving_average else 0.0)  # the base reported [m]
    np.testing.assert_array_equal(res.rectified, iri.rectified_slope(y, dx, moving_average))


def test_the_moving_average_base_is_reported_only_when_it_averages():
    # k = max(1, round(0.25 / dx)): two samples at 0.125 m, none at 0.25 m (Sayers' rule)
    y = np.cumsum(np.random.default_rng(1).normal(0, 1e-3, 400))
    assert iri.iri(y, 0.125).moving_average == 0.25
    assert iri.iri(y, 0.25).moving_average == 0.0


def test_only_complete_segments_are_reported_and_each_averages_its_own_steps():
    # 400 samples at 0.25 m (99.75 m, k = 1: steps end at 0.25 j, j = 1 ... 399); 49.9 m
    # segments: one complete one, holding the 199 steps that end by 49.75 m; the
    # remainder counts in the overall value only
    y = np.cumsum(np.random.default_rng(3).normal(0, 1e-3, 400))
    r = iri.rectified_slope(y, 0.25)
    res = iri.iri(y, 0.25, segment=49.9, start=10.0)
    assert res.starts.tolist() == [10.0] and res.ends.tolist() == [pytest.approx(59.9)]
    np.testing.assert_allclose(res.values, [1000 * r[:199].mean()], rtol=RTOL)
    assert res.overall == pytest.approx(1000 * r.mean(), rel=RTOL)
    # a segment of one sample interval holds one step each
    one = iri.iri(y, 0.25, segment=0.25)
    np.testing.assert_allclose(one.values, 1000 * r, rtol=RTOL)


@pytest.mark.parametrize("segment", [0.1, 0.0, np.inf, np.nan])
def test_a_segment_shorter_than_the_sample_interval_is_refused(segment):
    y = np.zeros(100)
    with pytest.raises(InputError, match="must be at least the slope base 0.25 m"):
        iri.iri(y, 0.25, segment=segment)



def test_a_profile_shorter_than_11_m_starts_at_its_own_mean_slope():
    # Sayers' start: the mean slope of the first 11 m (profiles-iri.md 3.4), of the whole
    # profile when it is shorter; then x_(i+1) = ST x_i + PR s_i with ST = exp(A dx / v),
    # PR = A^-1 (ST - I) B (3.2), written out here step by step
    dx = 0.25  # k = 1: plain first differences
    y = 0.02 * np.arange(25) * dx + np.random.default_rng(5).normal(0, 1e-3, 25)  # 6 m
    a, b, v = _golden_car()
    st = expm(a * dx / v)
    pr_ = np.linalg.solve(a, (st - np.eye(4)) @ b)
    s0 = (y[-1] - y[0]) / (6.0)
    x = np.array([s0, 0.0, s0, 0.0])
    ref = []
    for si in np.diff(y) / dx:
        x = st @ x + pr_ * si
        ref.append(abs(x[0] - x[2]))
    np.testing.assert_allclose(iri.rectified_slope(y, dx), ref, rtol=1e-9,
                               atol=1e-12 * max(ref))
    # a constant grade shorter than 11 m: the start is its steady state, nothing moves
    assert iri.iri(0.03 * dx * np.arange(25), dx).overall == pytest.approx(0.0, abs=1e-9)


def test_the_slope_needs_two_samples_beyond_its_base():
    # k + 2 samples at least (k = 1 at 0.25 m): three give two steps, two are refused
    assert iri.rectified_slope(np.array([0.0, 0.01, 0.0]), 0.25).size == 2
    with pytest.raises(InputError, match="IRI: 2 samples are too few for a 0.25 m slope base"):
        iri.rectified_slope(np.array([0.0, 0.01]), 0.25)


def test_a_segment_shorter_than_the_moving_average_base_is_refused():
    # with the 250 mm moving average at 0.025 m (k = 10) the profile's last 0.225 m end no
    # step: a 0.2 m segment there held none and was reported as an IRI of 0 m/km
    y = np.cumsum(np.random.default_rng(0).normal(0, 1e-3, 4001))
    with pytest.raises(InputError, match="must be at least the slope base 0.25 m"):
        iri.iri(y, 0.025, segment=0.2)
    res = iri.iri(y, 0.025, segment=0.25)  # the base itself: every segment holds steps
    assert res.values.size == 400 and np.all(res.values > 0)
    assert iri.iri(y, 0.025, segment=0.2, moving_average=False).values.size == 500


# --------------------------------------------------------------------------- trucks.py


def _rigid3(**change):
    # a three-axle rigid truck (tests/test_vehicles_core.py's)
    p = dict(body_mass=18000.0, pitch_inertia=90000.0, cg_distance=3.2,
             axle_positions=[0.0, 4.2, 5.5], axle_masses=[700.0, 1000.0, 900.0],
             suspension_stiffness=[4.0e5, 1.0e6, 8.0e5], suspension_damping=[1e4] * 3,
             tyre_stiffness=[1.75e6, 3.5e6, 3.0e6], tyre_damping=[0.0] * 3)
    return dict(p, **change)


def _tractor(**change):  # VBI-2D's 2A3 tractor (tests/test_vehicles_core.py's cantero_2a3)
    return dict(dict(body_mass=4500.0, pitch_inertia=4604.0, cg_distance=0.5,
                     fifth_wheel=2.65, axle_positions=[0.0, 3.0], axle_masses=[700.0, 1100.0],
                     suspension_stiffness=[4e5, 1e6], suspension_damping=[1e3, 1e3],
                     tyre_stiffness=[1.75e6, 3.5e6], tyre_damping=[1e4, 1e4]), **change)


def _trailer(**change):  # its tridem semitrailer, measured from the kingpin
    return dict(dict(body_mass=31450.0, pitch_inertia=16302.0, cg_distance=6.15,
                     fifth_wheel=0.0, axle_positions=[7.95, 9.05, 10.15],
                     axle_masses=[750.0] * 3, suspension_stiffness=[7.5e5] * 3,
                     suspension_damping=[1e3] * 3, tyre_stiffness=[3.5e6] * 3,
                     tyre_damping=[1e4] * 3), **change)


@pytest.mark.parametrize("key, value, message", [
    ("body_mass", 0.0, "vehicle.body_mass: 0.0 must be a finite number > 0"),
    ("body_mass", np.inf, "vehicle.body_mass: inf must be a finite number > 0"),
    ("axle_masses", [0.0, 1000.0, 900.0],
     "vehicle.axle_masses[0]: 0.0 must be a finite number > 0"),
    ("suspension_stiffness", [4e5, 0.0, 8e5],
     "vehicle.suspension_stiffness[1]: 0.0 must be a finite number > 0"),
    ("tyre_damping", [0.0, -1.0, 0.0],
     "vehicle.tyre_damping[1]: -1.0 must be a finite number >= 0"),
    ("axle_positions", [0.0, np.nan, 5.5],
     "vehicle.axle_positions[1]: nan must be a finite number"),
    ("axle_positions", [0.5, 4.2, 5.5], "vehicle.axle_positions[0]: 0.5: must be 0"),
    ("axle_positions", [0.0, 0.0, 5.5],
     "vehicle.axle_positions[1]: 0: must be greater than axle_positions[0] = 0"),
    ("axle_positions", [0.0, 4.2, 3.0],
     "vehicle.axle_positions[2]: 3: must be greater than axle_positions[1] = 4.2"),
    ("tyre_stiffness", [1.75e6, 0.0, 3e6],
     "vehicle.tyre_stiffness[1]: 0.0 must be a finite number > 0"),
    ("groups", [1, 1], "vehicle.groups: [1, 1]: the axles of each group, front first, "
                       "must be >= 1 and add up to the 3 axles"),
    ("pitch_inertia", 0.0, "vehicle.pitch_inertia: 0.0 must be a finite number > 0"),
    ("cg_distance", np.nan, "vehicle.cg_distance: nan must be a finite number"),
])
def test_a_truck_key_out_of_range_is_one_message_naming_it(key, value, message):
    with pytest.raises(PhysicsError) as exc:
        tr.rigid_truck(**_rigid3(**{key: value}))
    assert str(exc.value).startswith(message), str(exc.value)


@pytest.mark.parametrize("inertia, message", [
    ([0.0], "vehicle.group_inertia[0]: 0.0 must be a finite number > 0"),
    ([np.nan], "vehicle.group_inertia[0]: nan must be a finite number > 0"),
    ([1.0, 2.0], "vehicle.group_inertia: 2 values but groups has 1 group(s) of two or more"),
])
def test_a_walking_beam_inertia_out_of_range_is_refused_by_name(inertia, message):
    with pytest.raises(PhysicsError) as exc:
        tr.rigid_truck(**_rigid3(), groups=[1, 2], group_inertia=inertia)
    assert str(exc.value).startswith(message), str(exc.value)


def test_a_walking_beam_without_an_inertia_takes_its_axle_masses_about_the_pivot():
    # docs/vehicles.md: default sum m_j e_j^2; axles 1000 and 900 kg at 4.2 and 5.5 m,
    # pivot 4.85 m: (1000 + 900) 0.65^2 = 802.75 kg m^2; a given 0.5 kg m^2 is taken
    v = tr.rigid_truck(**_rigid3(), groups=[1, 2])
    assert v.mass[4, 4] == pytest.approx(1900.0 * 0.65**2, rel=RTOL)
    assert v.dof_names[4] == "group 2-3 pitch"
    assert tr.rigid_truck(**_rigid3(), groups=[1, 2], group_inertia=[0.5]).mass[4, 4] == 0.5


def test_a_fifth_wheel_is_checked_by_name_and_place():
    with pytest.raises(PhysicsError, match="vehicle.fifth_wheel: a rigid truck has no fifth"):
        tr.body(**_rigid3(), fifth_wheel=2.0, role="rigid")
    with pytest.raises(PhysicsError, match="vehicle.tractor.fifth_wheel: nan must be a finite"):
        tr.tractor_semitrailer(_tractor(fifth_wheel=np.nan), _trailer())
    with pytest.raises(PhysicsError, match="vehicle.tractor.fifth_wheel: 0: outside the tractor"):
        tr.tractor_semitrailer(_tractor(fifth_wheel=0.0), _trailer())
    with pytest.raises(PhysicsError, match="vehicle.trailer.fifth_wheel: 7.95: outside the "
                       "trailer; the kingpin must be >= 0 \\(its front end\\) and ahead of its "
                       "first axle at 7.95 m"):
        tr.tractor_semitrailer(_tractor(), _trailer(fifth_wheel=7.95))
    three = dict(axle_positions=[0.0, 3.0, 4.3], axle_masses=[700.0] * 3,
                 suspension_stiffness=[4e5] * 3, suspension_damping=[1e3] * 3,
                 tyre_stiffness=[1.75e6] + [3.5e6] * 2, tyre_damping=[1e4] * 3)
    with pytest.raises(PhysicsError, match="must be > 0 and <= its last axle at 4.3 m behind"):
        tr.tractor_semitrailer(_tractor(fifth_wheel=4.4, **three), _trailer())
    # inside: 0.5 m behind the steer axle, between the drive axles, at the last axle
    for fw in (0.5, 3.6, 4.3):
        tr.tractor_semitrailer(_tractor(fifth_wheel=fw, **three), _trailer())


def test_a_truck_takes_any_positive_mass_and_inertia_and_zero_suspension_damping():
    # the rules are > 0 for masses, inertias and stiffnesses, >= 0 for dampings
    v = tr.rigid_truck(**_rigid3(pitch_inertia=0.5, suspension_damping=[0.0] * 3))
    assert v.mass[1, 1] == 0.5 and np.all(v.damping == 0.0)
    # the centre of mass may be at or ahead of the front axle (any finite distance)
    for cg in (0.0, -0.5):
        tr.rigid_truck(**_rigid3(cg_distance=cg))


def test_a_trailer_axle_ahead_of_its_front_end_or_the_kingpin_is_refused():
    with pytest.raises(PhysicsError,
                       match=r"vehicle.trailer.axle_positions\[0\]: -1: must be >= 0"):
        tr.tractor_semitrailer(_tractor(), _trailer(axle_positions=[-1.0, 9.05, 10.15]))
    with pytest.raises(PhysicsError, match="vehicle.trailer.fifth_wheel: 0: outside the trailer"):
        tr.tractor_semitrailer(_tractor(), _trailer(axle_positions=[0.0, 9.05, 10.15]))
    # an axle 0.5 m behind the front end, the kingpin 0.2 m behind it: inside
    tr.tractor_semitrailer(_tractor(), _trailer(fifth_wheel=0.2,
                                                axle_positions=[0.5, 9.05, 10.15]))


def test_a_trailer_measured_from_another_origin_is_the_same_vehicle():
    # the trailer's frame origin is only a reference: the kingpin and every position 1 m
    # further back describe the same articulated vehicle (axles 8.0 ... 10.2 m behind the
    # fifth wheel, 2.65 m behind the steer axle)
    a = tr.tractor_semitrailer(_tractor(), _trailer())
    b = tr.tractor_semitrailer(_tractor(), _trailer(fifth_wheel=1.0, cg_distance=7.15,
                                                    axle_positions=[8.95, 10.05, 11.15]))
    np.testing.assert_allclose(b.axle_offsets, [0.0, 3.0, 10.6, 11.7, 12.8], rtol=RTOL)
    for name in ("mass", "stiffness", "damping", "gravity_loads", "contact"):
        np.testing.assert_allclose(getattr(b, name), getattr(a, name), rtol=RTOL, atol=1e-9)


def test_dof_names_axle_labels_and_parameters_of_a_rigid_truck_with_walking_beams():
    # docs/vehicles.md: body bounce and pitch, then each unit's bounce (and pitch for a
    # group); axles labelled front, axle 2 ...; two beams with their own inertias
    p = _rigid3(axle_positions=[0.0, 4.2, 5.5, 7.0, 8.3], axle_masses=[700.0] + [900.0] * 4,
                suspension_stiffness=[4e5] + [5e5] * 4, suspension_damping=[1e4] * 5,
                tyre_stiffness=[1.75e6] + [3.5e6] * 4, tyre_damping=[0.0] * 5)
    v = tr.rigid_truck(**p, groups=[1, 2, 2], group_inertia=[150.0, 260.0])
    assert v.dof_names == ("body bounce", "body pitch", "axle 1", "group 2-3 bounce",
                           "group 2-3 pitch", "group 4-5 bounce", "group 4-5 pitch")
    assert v.axle_labels == ("front", "axle 2", "axle 3", "axle 4", "axle 5")
    # the kinetic energy: each beam's mass (its axles') and its own pitch inertia
    np.testing.assert_allclose(np.diag(v.mass), [18000.0, 90000.0, 700.0, 1800.0, 150.0,
                                                 1800.0, 260.0], rtol=RTOL)
    assert v.parameters["groups"] == [1, 2, 2]
    assert v.parameters["group_inertia"] == [150.0, 260.0]
    assert "groups" not in tr.rigid_truck(**_rigid3()).parameters
    assert tr.rigid_truck(**_rigid3()).dof_names == ("body bounce", "body pitch", "axle 1",
                                                     "axle 2", "axle 3")


def test_dof_names_axle_labels_and_parameters_of_a_tractor_semitrailer():
    v = tr.tractor_semitrailer(_tractor(), _trailer())
    assert v.dof_names == ("tractor bounce", "tractor pitch", "trailer pitch",
                           "tractor axle 1", "tractor axle 2", "trailer axle 1",
                           "trailer axle 2", "trailer axle 3")
    assert v.axle_labels == ("steer", "drive", "trailer 1", "trailer 2", "trailer 3")
    assert "groups" not in v.parameters["tractor"] and "groups" not in v.parameters["trailer"]
    w = tr.tractor_semitrailer(
        _tractor(fifth_wheel=3.0, axle_positions=[0.0, 3.0, 4.3], axle_masses=[700.0] * 3,
                 suspension_stiffness=[4e5] * 3, suspension_damping=[1e3] * 3,
                 tyre_stiffness=[1.75e6] + [3.5e6] * 2, tyre_damping=[1e4] * 3,
                 groups=[1, 2], group_inertia=[200.0]),
        _trailer(axle_positions=[7.95], axle_masses=[750.0], suspension_stiffness=[7.5e5],
                 suspension_damping=[1e3], tyre_stiffness=[3.5e6], tyre_damping=[1e4]))
    assert w.dof_names == ("tractor bounce", "tractor pitch", "trailer pitch",
                           "tractor axle 1", "tractor group 2-3 bounce",
                           "tractor group 2-3 pitch", "trailer axle 1")
    assert w.axle_labels == ("steer", "drive 1", "drive 2", "trailer")
    assert w.parameters["tractor"]["groups"] == [1, 2]
    assert w.parameters["tractor"]["group_inertia"] == [200.0]
    # a tridem walking beam is named by its first and last axle
    t = tr.tractor_semitrailer(_tractor(), _trailer(groups=[3], group_inertia=[300.0]))
    assert t.dof_names[-2:] == ("trailer group 1-3 bounce", "trailer group 1-3 pitch")


# --------------------------------------------------------------------------- linalg.py


def test_the_lowest_modes_of_a_pencil_with_their_vectors():
    # k v = w2 m v for a random symmetric positive definite pair: the `count` lowest w2,
    # ascending, each with its own M-orthonormal vector (residuals to round-off); the
    # eigenvalues against scipy's generalised solver
    from scipy.linalg import eigh as scipy_eigh

    from vbicheck.core.linalg import lowest_modes

    rng = np.random.default_rng(8)
    a, b = rng.normal(size=(6, 6)), rng.normal(size=(6, 6))
    k, m = a @ a.T + 6 * np.eye(6), b @ b.T + 6 * np.eye(6)
    w2, v = lowest_modes(k, m, 3)
    np.testing.assert_allclose(w2, scipy_eigh(k, m, eigvals_only=True)[:3], rtol=1e-12)
    np.testing.assert_allclose(k @ v, m @ v * w2, rtol=0, atol=1e-12 * np.abs(k).max())
    np.testing.assert_allclose(v.T @ m @ v, np.eye(3), rtol=0, atol=1e-12)


def test_sorted_unique_drops_every_repeat():
    from vbicheck.core.linalg import sorted_unique

    assert sorted_unique([3.0, 3.0]).tolist() == [3.0]
    assert sorted_unique([2.0, 1.0]).tolist() == [1.0, 2.0]
    assert sorted_unique([2.0, 1.0, 2.0, 1.0]).tolist() == [1.0, 2.0]
    assert sorted_unique([5.0]).tolist() == [5.0] and sorted_unique([]).size == 0


# --------------------------------------------------------------------------- model.py


def test_a_model_crossing_has_its_random_part_unless_told_not_to():
    # verify and run read the random part of Model.crossing: by default it is computed
    from vbicheck.core.bridge import Bridge
    from vbicheck.core.crossing import crossing
    from vbicheck.core.model import Model
    from vbicheck.core.surface import Roughness
    from vbicheck.core.vehicle import quarter_car

    model = Model(Bridge(20.0, 1.0e4, 2.0e10, damping_ratio=0.02),
                  quarter_car(36000, 4000, 1.8e7, 1.44e5, 7.2e7, 1.44e5),
                  Roughness(band=(0.5, 4.0)))
    res = model.resolve([20.0])
    cr = model.crossing(20.0, res)
    assert cr.variance.max() > 0
    ref = crossing(model, 20.0, res, random=True)
    np.testing.assert_array_equal(cr.variance, ref.variance)
    assert model.crossing(20.0, res, random=False).variance.max() == 0
    # the error estimate's panel subset is passed on (workflow asks for every 4th panel)
    sub = model.crossing(20.0, res, subset=4)
    assert cr.variance_subset is None and sub.variance_subset is not None
    np.testing.assert_array_equal(sub.variance_subset,
                                  crossing(model, 20.0, res, subset=4).variance_subset)
