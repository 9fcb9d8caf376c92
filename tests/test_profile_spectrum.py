"""ISO 8608 spectrum estimate and fit: sinusoids, white noise, recovery of known classes,
and the spectrum shapes shared with the analysis."""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core import profile as pr
from vbicheck.core import surface as sf
from vbicheck.core.settings import frequency_grid


def test_sinusoid_power_at_its_frequency_with_its_variance():
    dx, n_s, amp = 0.05, 0.37, 0.003  # cycles/m, m
    x = dx * np.arange(int(1000 / dx) + 1)
    z = amp * np.sin(2 * np.pi * n_s * x + 0.4)
    s = pr.estimate_psd(z, dx)
    assert s.frequency[np.argmax(s.gd)] == pytest.approx(n_s, abs=1.0 / s.segment_length)
    near = np.abs(s.frequency - n_s) < 4.0 / s.segment_length  # the Hann main lobe is +-2 lines
    dn = s.frequency[1] - s.frequency[0]
    # variance A^2/2; the Welch average of a sinusoid whose period does not divide the
    # segment scatters by the scalloping of the window within +-1 %
    assert s.gd[near].sum() * dn == pytest.approx(amp**2 / 2, rel=0.01)
    band = (s.frequency >= pr.ISO_BAND[0]) & ~near
    assert s.gd[band].sum() * dn < 1e-4 * amp**2  # Hann side lobes within the fit band


def test_white_noise_level_and_parseval():
    rng = np.random.default_rng(7)
    dx, sigma = 0.1, 0.002
    z = rng.normal(0, sigma, 40001)
    s = pr.estimate_psd(z, dx, band=(0.02, 2.0))
    level = 2 * dx * sigma**2  # one-sided white PSD [m^3]
    inner = (s.frequency > 0.05) & (s.frequency < 4.5)
    # mean of ~4000 lines with nu = 18.5 each: relative SE 0.5 %
    assert s.gd[inner].mean() == pytest.approx(level, rel=0.02)
    dn = s.frequency[1] - s.frequency[0]
    assert s.gd.sum() * dn == pytest.approx(sigma**2, rel=0.02)
    # Welch 1967: nu = 2K / (1 + 2 sum (1 - l/K) rho_l); Hann at 50 % overlap: the overlap
    # sum of w_j w_(j+N/2) is N/16, sum w^2 = 3N/8, rho_1 = (1/6)^2 = 1/36
    k = s.segments
    assert s.dof == pytest.approx(2 * k / (1 + 2 * (1 - 1 / k) / 36), rel=1e-3)
    # and the stated dof is the observed scatter of the lines: var(G/level) = 2/nu
    ratio = s.gd[inner] / level
    assert ratio.var() == pytest.approx(2 / s.dof, rel=0.1)  # ~4000 lines (a few hundred
    # independent ones once the line correlation is counted): SE of a variance ~5 %


#: (class, waviness, length [m], spacing [m]): several classes, waviness values, lengths
RECOVERY = [("iso-B", 2.0, 400.0, 0.05), ("iso-D", 2.5, 600.0, 0.1), ("iso-C", 1.7, 200.0, 0.05)]
SEEDS = range(30)


def _fits():
    out = []
    for name, w, length, dx in RECOVERY:
        lo, hi = sf.ISO_CLASSES_GD[name]
        gd = float(np.sqrt(lo * hi))
        sd = sf.iso_to_angular(gd, w)
        band = (2 * np.pi * 0.0025, 2 * np.pi * min(10.0, 0.5 / dx))
        for seed in SEEDS:
            _, z = sf.synthetic_profile(length, dx, sd, sf.PowerLaw(w), band, seed)
            out.append((name, gd, w, pr.fit_power_law(pr.estimate_psd(z, dx))))
    return out


def test_recovery_of_gd_n0_and_waviness_with_stated_coverage():
    fits = _fits()
    assert len(fits) == 90
    in95 = sum(f.interval(0.95)[0] <= gd <= f.interval(0.95)[1] for _, gd, _, f in fits)
    in50 = sum(f.interval(0.50)[0] <= gd <= f.interval(0.50)[1] for _, gd, _, f in fits)
    w95 = sum(f.waviness_interval(0.95)[0] <= w <= f.waviness_interval(0.95)[1]
              for _, _, w, f in fits)
    # Binomial tolerances for n = 90 seeds: 95 % coverage, mean 85.5, sd 2.07: at least 80
    # (2.7 sd; P(X <= 79) = 0.4 %); 50 % coverage, mean 45, sd 4.7: 33 ... 57 (2.5 sd,
    # P = 1.2 %). The 50 % interval fails if the stated width is too wide or too narrow.
    # Observed when written: 88, 40, 86; the scatter of ln Gd(n0) over seeds matched the
    # stated standard error within 4 % in each configuration.
    assert in95 >= 80, in95
    assert 33 <= in50 <= 57, in50
    assert w95 >= 80, w95
    for name, _, _ in {(a, b, c) for a, b, c, _ in fits}:
        rel = [np.log(f.gd_n0 / gd) for a, gd, _, f in fits if a == name]
        se = np.mean([f.se_log_gd for a, _, _, f in fits if a == name])
        # the mean log error of 30 seeds is within 3 standard errors of zero (the random-phase
        # generator left biases of +0.006, +0.005, -0.001 here, well inside)
        assert abs(np.mean(rel)) < 3 * se / np.sqrt(len(rel)), (name, np.mean(rel), se)
    assert {pr.iso_class(f.gd_n0) for name, _, _, f in fits if name == "iso-B"} <= {"A", "B", "C"}


def test_classes_from_the_tables_of_surface():
    assert pr.iso_class(256e-6) == "C" and pr.iso_class(1e-9) == "A" and pr.iso_class(1.0) == "H"
    assert pr.iso_class(32e-6) == "B"  # limits belong to the class above (lower <= Gd < upper)
    assert pr.bridge_class(2.0e-6) == "good" and pr.bridge_class(1e-9) == "very-good"
    assert pr.bridge_class(40e-6) == "beyond-poor"


def test_too_short_profile_names_the_wavelength():
    with pytest.raises(ValueError, match="lowest wavelength 90.91 m"):
        pr.check_band(pr.ISO_BAND, 0.05, 150.0, "p.csv")


def test_fft_generator_is_the_monte_carlo_harmonic_sum():
    # synthetic_profile evaluates sample_profiles' cosines (same phases) by one inverse FFT
    band = (0.1, 40.0)
    x, z = sf.synthetic_profile(30.0, 0.05, 2e-6, sf.PowerLaw(2.0), band, 3)
    om, w, _ = sf.generator_grid(30.0, 0.05, band)
    r, _ = sf.sample_profiles(x, om, w, 2.0, 1, np.random.default_rng(3))
    np.testing.assert_allclose(z, np.sqrt(2e-6) * r[:, 0], rtol=0, atol=1e-12 * z.std())
    # and its variance sum(amp^2 / 2) is int G dOmega over the band: midpoint rule on cells
    # of 2 pi / 1920 rad/m (error ~ dOmega^2 G'' / 24, largest at 0.1 rad/m; 9e-5 observed)
    assert np.sum(sf.psd(om, 2e-6) * w) == pytest.approx(
        sf.profile_variance(2e-6, sf.Roughness(band=band)), rel=3e-4)


def test_tabulated_power_law_is_the_power_law():
    om = np.geomspace(0.05, 20.0, 7)
    tab = sf.Tabulated.from_psd(om, sf.psd(om, 3e-6, 2.3), 3e-6, "t.csv")
    q = np.geomspace(0.06, 18.0, 200)
    np.testing.assert_allclose(tab.shape(q), sf.psd(q, 1.0, 2.3), rtol=1e-12)
    rough = sf.Roughness(band=(0.06, 18.0), waviness=2.3, spectrum=tab)
    nodes, _ = frequency_grid(rough.band, 64)
    np.testing.assert_allclose(rough.shape(nodes), sf.psd(nodes, 1.0, 2.3), rtol=1e-12)
    with pytest.raises(ValueError, match="not inside the PSD table"):
        sf.Roughness(band=(0.01, 18.0), spectrum=tab)


def test_measured_table_follows_the_estimate_inside_and_the_fit_outside():
    _, z = sf.synthetic_profile(400.0, 0.05, 4e-6, sf.PowerLaw(2.0), (0.0157, 62.8), 11)
    spec = pr.estimate_psd(z, 0.05)
    fit = pr.fit_power_law(spec)
    tab = pr.tabulated_spectrum(spec, fit, (0.02, 18.0), "deck.csv")
    n_s, g_s = pr.smoothed_psd(spec, fit.band)
    np.testing.assert_allclose(tab.shape(2 * np.pi * n_s) * fit.sd_omega0,
                               g_s / (2 * np.pi), rtol=1e-9)
    below = np.array([0.025])  # rad/m, longer than the 91 m the profile resolves
    assert tab.shape(below)[0] * fit.sd_omega0 == pytest.approx(
        fit.gd(below / (2 * np.pi))[0] / (2 * np.pi), rel=1e-9)
