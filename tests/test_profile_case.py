"""Profiles and PSD tables in a case: ``[surface] profiles`` and ``psd``, one random run per
spectrum shape, the case hash over the referenced files."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from vbicheck.case import load_case
from vbicheck.core import surface as sf
from vbicheck.profiles.io import write_csv
from vbicheck.workflow import run_case, spectra

ROOT = Path(__file__).resolve().parents[1]

#: a stiff 25 m span under a quarter car (the "good" submission of tests/cases), with the
#: surface table replaced and one speed without the error estimate
BASE = ROOT / "tests" / "cases" / "good" / "bridge-b-quarter-car.toml"


def _case(tmp_path, surface: str, name: str = "case.toml"):
    text = BASE.read_text(encoding="utf-8")
    assert '[surface]\nclasses = ["good"]\n' in text and "[analysis]\n" in text
    text = text.replace('[surface]\nclasses = ["good"]\n', f"[surface]\n{surface}\n")
    text = text.replace("[analysis]\n", "[analysis]\nerror_estimate = false\n")
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return load_case(p)


def _power_law_case(tmp_path, sd: float = 3.0e-6):
    """A case with the coefficient ``sd`` [m^3] and the same power law as a PSD table."""
    om = np.geomspace(0.03, 30.0, 9)
    (tmp_path / "pl.csv").write_text("frequency [rad/m],psd [m^3]\n" + "".join(
        f"{float(a)!r},{float(sd * a**-2.0)!r}\n" for a in om))
    return _case(tmp_path, f'roughness_coefficients = [{sd!r}]\npsd = "pl.csv"')


def test_power_law_table_equals_the_coefficient_path(tmp_path):
    sd = 3.0e-6
    case = _power_law_case(tmp_path, sd)
    assert [s.label for s in case.surfaces] == ["Sd=3e-06", "pl.csv psd"]
    assert len(spectra(case)) == 2  # the table is its own shape, run on its own
    res = run_case(case)
    a, b = res.rows
    assert b.roughness_coefficient == pytest.approx(sd, rel=1e-12)  # the table at 1 rad/m
    for key in ("daf", "daf_moment"):
        assert getattr(b, key) == pytest.approx(getattr(a, key), rel=1e-6)
    assert b.max_rms_deflection == pytest.approx(a.max_rms_deflection, rel=1e-6)


def test_profile_gives_the_class_daf_within_its_sampling_uncertainty(tmp_path):
    gd = 256e-6  # iso-C mean
    x, z = sf.synthetic_profile(400.0, 0.05, sf.iso_to_angular(gd), sf.PowerLaw(2.0),
                                (2 * np.pi * 0.0025, 2 * np.pi * 10.0), seed=4)
    write_csv(tmp_path / "deck.csv", x, z)
    case = _case(tmp_path, 'classes = ["iso-C"]\nclass_value = "mean"\nprofiles = ["deck.csv"]')
    assert [s.label for s in case.surfaces] == ["iso-C", "deck.csv fit", "deck.csv psd"]
    res = run_case(case)
    cls, fit, psd = res.rows
    rec = case.profiles[0]
    # Uncertainty: the fitted Gd(n0) carries the standard error se of ln Gd(n0) from the
    # chi-square degrees of freedom (docs/profiles.md); sigma ~ sqrt(Sd) within one shape,
    # so the class DAF evaluated at Sd exp(-+3 se) brackets what a profile of that class can
    # give at 3 standard errors. The tabulated row integrates the same estimate over the
    # band, so its variance carries at most the same relative error.
    from vbicheck.core.amplification import amplification, statics

    ref = statics(case.bridge, case.vehicle)
    cr = res.crossings[20.0]
    sd = sf.iso_to_angular(gd)
    ch = rec["channels"][0]
    for row, se in ((fit, ch["fixed_waviness_fit"]["gd_n0_se_log"]), (psd, ch["gd_n0_se_log"])):
        lo = amplification(cr, ref, sd * np.exp(-3 * se), 1.0).daf
        hi = amplification(cr, ref, sd * np.exp(3 * se), 1.0).daf
        assert lo < cls.daf < hi
        assert lo <= row.daf <= hi, (row.surface, row.daf, lo, cls.daf, hi)
    # the sqrt(Sd) scaling of the power-law rows is exact: the fit row is the class row
    # evaluated at its own coefficient
    assert fit.daf == pytest.approx(amplification(cr, ref, fit.roughness_coefficient, 1.0).daf,
                                    rel=1e-12)
    # the tabulated row has its own random run
    assert res.spectrum_crossings["deck.csv psd"][20.0] is not cr


def test_case_hash_covers_the_referenced_files(tmp_path):
    x, z = sf.synthetic_profile(200.0, 0.05, 2e-6, sf.PowerLaw(2.0), (0.0157, 62.8), seed=1)
    write_csv(tmp_path / "deck.csv", x, z)
    surface = 'classes = ["good"]\nprofiles = ["deck.csv"]'
    first = _case(tmp_path, surface)
    assert [f.name for f in first.surface_files] == ["deck.csv"]
    import hashlib

    assert first.surface_files[0].sha256 == hashlib.sha256(
        (tmp_path / "deck.csv").read_bytes()).hexdigest()
    write_csv(tmp_path / "deck.csv", x, 1.01 * z)
    second = _case(tmp_path, surface)
    assert second.sha256 != first.sha256  # same case text, different profile
    plain = _case(tmp_path, 'classes = ["good"]', "plain.toml")
    raw = (tmp_path / "plain.toml").read_bytes()
    assert plain.sha256 == hashlib.sha256(raw).hexdigest()  # no files: unchanged


def test_missing_profile_file_is_one_line(tmp_path):
    from vbicheck.errors import InputError

    with pytest.raises(InputError, match="no-such.csv.*no such file"):
        _case(tmp_path, 'classes = ["good"]\nprofiles = ["no-such.csv"]')


def test_each_wheel_path_of_an_erd_file_is_a_surface(tmp_path):
    x, z = sf.synthetic_profile(200.0, 0.05, 2e-6, sf.PowerLaw(2.0), (0.0157, 62.8), seed=2)
    head = ["ERDFILEV2.00", f"2, {x.size}, -1, 1, 5, 0.0500, -1,", "UNITSNAM mm      mm",
            "XUNITS  m", "SHORTNAM left    right", "END"]
    rows = [f"{1e3 * a:.4f} {2e3 * a:.4f}" for a in z]
    (tmp_path / "deck.erd").write_text("\n".join(head + rows) + "\n")
    case = _case(tmp_path, 'profiles = ["deck.erd"]')
    assert [s.label for s in case.surfaces] == [
        "deck.erd:left fit", "deck.erd:left psd", "deck.erd:right fit", "deck.erd:right psd"]
    left_fit, _, right_fit, _ = case.surfaces
    # twice the elevation: four times the coefficient (same fit, exact up to the 4 decimals)
    assert right_fit.coefficient == pytest.approx(4 * left_fit.coefficient, rel=1e-5)
    assert len(case.spectrum_shapes()) == 3  # the power law and two measured shapes
    assert [c["channel"] for c in case.profiles[0]["channels"]] == ["left", "right"]


def test_a_psd_table_narrower_than_the_band_is_refused_when_the_case_is_read(tmp_path):
    """Refused while the case file is read (its name in front, nothing computed), not when
    the analysis starts (the line lacked the case file's name)."""
    from vbicheck.errors import VbiCheckError

    om = np.geomspace(0.1, 5.0, 9)
    (tmp_path / "short.csv").write_text("frequency [rad/m],psd [m^3]\n" + "".join(
        f"{float(a)!r},{float(3e-6 * a**-2.0)!r}\n" for a in om))
    with pytest.raises(VbiCheckError) as exc:
        _case(tmp_path, 'psd = "short.csv"', name="narrow.toml")
    text = str(exc.value)
    assert text.startswith(f"{tmp_path / 'narrow.toml'}: surface.band: [0.06, 18] rad/m is "
                           "not inside the PSD table short.csv ([0.1, 5] rad/m)"), text


def test_a_profile_too_short_for_the_fit_band_names_that_band(tmp_path):
    """The 90.91 m wavelength is the fit band's (ISO 8608's 0.011 cycles/m, or
    surface.profile_band), not surface.band's: the message names it and the case key
    (a tester's finding)."""
    from vbicheck.case import load_case
    from vbicheck.errors import InputError

    rows = "\n".join(f"{0.1 * i:.1f},{0.001 * ((i * 7) % 5):.4f}" for i in range(610))
    (tmp_path / "short.csv").write_text("distance [m],elevation [m]\n" + rows + "\n",
                                        encoding="utf-8")
    src = (ROOT / "examples" / "measured-profile" / "measured-profile.toml").read_text(
        encoding="utf-8")
    case = tmp_path / "case.toml"
    case.write_text(re.sub(r'profiles = \[[^\]]*\]', 'profiles = ["short.csv"]', src),
                    encoding="utf-8")
    with pytest.raises(InputError) as err:
        load_case(case)
    text = str(err.value)
    assert "surface.profiles[0]: " in text and "of the fit band (ISO 8608's" in text, text
    assert "surface.band" not in text.replace("surface.profile_band", "")


@pytest.mark.parametrize("length, warned", [(200.0, True), (3000.0, False)])
def test_a_psd_row_resting_on_few_profile_segments_is_warned(tmp_path, length, warned):
    # a tester's finding: the 200 m example profile (one Welch segment of 182 m: about 2
    # degrees of freedom per 1/12 octave at the 40 m bridge's wavelengths) gave its psd row
    # a DAF below the 'good' class at 35 m/s though its Sd lies above good's, with a ± of
    # the numerical error only. Here (25 m, f1 about 8 Hz, 20 m/s: 0.4 cycles/m) 200 m give
    # 6 degrees of freedom, 58 % scatter; 3000 m about 177, 11 %, under the 30 % warned of
    from vbicheck.workflow import MEASURED_SCATTER, measured_spectrum_warnings

    x, z = sf.synthetic_profile(length, 0.05, sf.iso_to_angular(64e-6), sf.PowerLaw(2.0),
                                (2 * np.pi * 0.0025, 2 * np.pi * 10.0), seed=1)
    write_csv(tmp_path / "deck.csv", x, z)
    case = _case(tmp_path, 'classes = ["good"]\nprofiles = ["deck.csv"]')
    psd = next(s for s in case.surfaces if s.label == "deck.csv psd").spectrum
    f1 = float(case.bridge.frequencies(1)[0] / (2 * np.pi))
    dof = min(psd.dof_at(2 * np.pi * f1 / v) for v in case.speeds)
    assert bool(np.sqrt(2 / dof) > MEASURED_SCATTER) is warned
    w = measured_spectrum_warnings(case, f1)
    assert len(w) == int(warned)
    if warned:
        assert w[0].startswith("surface 'deck.csv psd': the measured spectrum rests on about")
        assert "'deck.csv fit' row" in w[0]
        assert w[0] in run_case(case).warnings


def test_a_psd_table_given_as_it_is_has_no_sampling_warning(tmp_path):
    from vbicheck.workflow import measured_spectrum_warnings

    case = _power_law_case(tmp_path)
    assert case.surfaces[1].spectrum.dof == ()
    assert case.surfaces[1].spectrum.dof_at(1.0) == float("inf")
    assert measured_spectrum_warnings(case, 5.0) == []


def test_dof_at_takes_the_fewer_of_the_two_nodes_it_interpolates():
    tab = sf.Tabulated((1.0, 2.0, 4.0), (1.0, 0.5, 0.25), "t", dof=(4.0, 10.0, float("inf")))
    assert tab.dof_at(1.5) == 4.0 and tab.dof_at(3.9) == 10.0 and tab.dof_at(2.0) == 4.0
    assert tab.dof_at(0.5) == 4.0 and tab.dof_at(9.0) == float("inf")  # beyond: the end's
    with pytest.raises(ValueError, match="2 degrees of freedom for 3 nodes"):
        sf.Tabulated((1.0, 2.0, 4.0), (1.0, 0.5, 0.25), "t", dof=(4.0, 10.0))
