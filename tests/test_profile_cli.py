"""``vbicheck surface classify / generate``: the malformed-file corpus (one line, exit 2),
the JSON contract (interface.md section 4), units, ERD channels and the PSD plot."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from vbicheck.cli import app

ROOT = Path(__file__).resolve().parents[1]
MALFORMED = ROOT / "tests" / "cases" / "profiles-malformed"
runner = CliRunner()

#: what each malformed file's one line must name
EXPECTED = {
    "binary.csv": "binary data",
    # a header and no data: numpy's "input contained no data" warning came first (a tester's
    # finding), and "0 sample"
    "header-only.csv": "header-only.csv: 0 samples; a profile needs at least 8",
    "decreasing-distance.csv": "does not increase at row 32",
    "repeated-distance.csv": "does not increase at row 22",
    "non-uniform-distance.csv": "not uniformly sampled",
    "gap-in-distance.csv": "gap in distance between 9.75 m and 12 m",
    "nan-elevation.csv": "row 19, column 'elevation [mm]' is 'NaN'",
    "empty-cell.csv": "row 35, column 'elevation [mm]' is empty",
    "text-not-numbers.csv": "'one point three', not a number",
    "too-short-for-band.csv": "too short for the lowest wavelength 90.91 m of the band (ISO",
    "unknown-elevation-unit.csv": "unit 'inches'",
    "unknown-distance-unit.csv": "unit 'yd'",
    "mm-without-unit.csv": "are the elevations in mm?",
    "no-distance-column.csv": "needs one 'distance'",
    "empty.csv": "empty",
    "erd-no-unitsnam.erd": "no UNITSNAM line",
    "erd-sample-count.erd": "announces 12 samples, the data hold 8 rows",
    "erd-no-end.erd": "no END line",
    "erd-bad-line2.erd": "line 2 must be a comma list",
    "erd-wrong-unit.erd": "unit 'furlong'",
    "erd-short-row.erd": "data row 4 has 1 values, not 2",
    # a comma list of scale factors (a tester's file gave a traceback and exit 1)
    "erd-scalfact-list.erd": "scale factors are not supported",
    "erd-scalfact-text.erd": "SCALFACT 'abc': the scale factors must be numbers",
    # a 2 % grade and nothing else: no roughness (it was classified ISO A), named by its file
    "inclined.csv": "inclined.csv: the PSD is zero somewhere in the band, or round-off",
}


def classify(*args: str):
    return runner.invoke(app, ["surface", "classify", *args])


def test_corpus_and_table_agree():
    files = {p.name for p in MALFORMED.iterdir() if p.suffix in (".csv", ".erd")}
    assert files == set(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_malformed_profile_gives_one_line_and_exit_2(name):
    r = classify(str(MALFORMED / name))
    assert r.exit_code == 2, r.output
    assert r.stderr.startswith("error: ") and r.stderr.count("\n") == 1, r.stderr
    assert "Traceback" not in r.stderr
    assert EXPECTED[name] in r.stderr, r.stderr
    assert r.stdout == ""


def test_band_option_errors_are_one_line(tmp_path):
    f = tmp_path / "p.csv"
    assert runner.invoke(app, ["surface", "generate", "--class", "iso-C", "--length", "200",
                               "-o", str(f)]).exit_code == 0
    for band, text in [("2:1", "0 < LOW < HIGH"), ("abc", "LOW:HIGH"),
                       ("0.011:20", "above the Nyquist frequency 10 cycles/m")]:
        r = classify(str(f), "--band", band)
        assert r.exit_code == 2 and r.stderr.count("\n") == 1 and text in r.stderr, r.stderr
    r = classify(str(f), "--elevation-unit", "m")  # header says mm
    assert r.exit_code == 2 and "drop one of them" in r.stderr


def test_generate_then_classify_json_contract(tmp_path):
    f = tmp_path / "profile.csv"
    r = runner.invoke(app, ["surface", "generate", "--class", "iso-C", "--length", "400",
                            "--spacing", "0.05", "--seed", "1", "-o", str(f)])
    assert r.exit_code == 0, r.output
    assert "seed 1" in r.stderr  # the seed is reported
    r = classify(str(f), "--json", "-", "--segment", "100")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    for key in ("gd_n0", "waviness", "iso_class", "bridge_class", "iri", "segments"):
        assert key in d
    lo, hi = d["gd_n0_interval"]
    # iso-C mean Gd(n0) = 256e-6 m^3 lies in the 95 % interval for this seed (the
    # coverage over seeds is tested in test_profile_spectrum.py)
    assert lo < 256e-6 < hi
    assert d["iso_class"] == "C" and d["bridge_class"] == "poor"  # Sd(1 rad/m) = 16e-6
    assert [(s["start"], s["end"]) for s in d["segments"]] == [
        (0.0, 100.0), (100.0, 200.0), (200.0, 300.0), (300.0, 400.0)]
    # IRI of a class-C profile: 0.555 sqrt(256) = 8.9 m/km from random-vibration theory
    # (profiles reference 3.7, [V], a sanity check); one seed scatters by ~10 %
    assert 6.5 < d["iri"] < 11.5
    assert np.mean([s["iri"] for s in d["segments"]]) == pytest.approx(d["iri"], rel=0.01)


def test_units_from_header_or_option_give_the_same_result(tmp_path):
    x = 0.05 * np.arange(4001)
    z = 0.004 * np.sin(2 * np.pi * x / 7.0) + 0.001 * np.sin(2 * np.pi * x / 1.3)
    a, b = tmp_path / "m.csv", tmp_path / "mm.csv"
    a.write_text("distance,elevation\n" + "".join(f"{p},{q}\n" for p, q in zip(x, z, strict=True)))
    b.write_text("distance [mm];elevation [mm]\n" + "".join(
        f"{p * 1000};{q * 1000}\n" for p, q in zip(x, z, strict=True)))
    ra = json.loads(classify(str(a), "--json", "-").stdout)
    rb = json.loads(classify(str(b), "--json", "-").stdout)
    c = tmp_path / "opt.csv"
    c.write_text("distance,elevation\n"
                 + "".join(f"{p},{q * 1000}\n" for p, q in zip(x, z, strict=True)))
    rc = json.loads(classify(str(c), "--json", "-", "--elevation-unit", "mm").stdout)
    for r in (rb, rc):
        assert r["gd_n0"] == pytest.approx(ra["gd_n0"], rel=1e-9)
        assert r["iri"] == pytest.approx(ra["iri"], rel=1e-9)


def test_erd_channels_are_wheel_paths(tmp_path):
    rng = np.random.default_rng(5)
    n = 8001
    left = np.round(np.cumsum(rng.normal(0, 0.05, n)), 4)  # mm, a random walk: Gd ~ n^-2
    right = 2.0 * left
    head = ["ERDFILEV2.00", f"2, {n}, -1, 1, 5, 0.0250, -1,", "TITLE   test deck",
            "UNITSNAM mm      mm", "XUNITS  m", "END"]
    f = tmp_path / "deck.erd"
    rows = [f" {a:.4f} {b:.4f}" for a, b in zip(left, right, strict=True)]
    f.write_text("\r\n".join(head + rows) + "\r\n")
    r = classify(str(f), "--json", "-", "--band", "0.05:2.83")
    assert r.exit_code == 0, r.output
    d = json.loads(r.stdout)
    c1, c2 = d["channels"]
    # twice the amplitude: four times the PSD, twice the IRI, same waviness (exact: linear)
    assert c2["gd_n0"] == pytest.approx(4 * c1["gd_n0"], rel=1e-9)
    assert c2["iri"] == pytest.approx(2 * c1["iri"], rel=1e-9)
    assert c2["waviness"] == pytest.approx(c1["waviness"], abs=1e-9)
    assert d["gd_n0"] == c1["gd_n0"]  # the first channel at the top level


def test_plot_writes_a_png(tmp_path):
    f, png = tmp_path / "p.csv", tmp_path / "psd.png"
    runner.invoke(app, ["surface", "generate", "--class", "iso-B", "--length", "200", "-o", str(f)])
    r = classify(str(f), "--plot", str(png))
    assert r.exit_code == 0, r.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
    assert "ISO 8608" in r.stdout and "IRI" in r.stdout


def test_psd_table_in_cycles_or_rad_per_m_is_the_same_spectrum(tmp_path):
    from vbicheck.profiles.io import read_psd_table

    n = np.array([0.01, 0.1, 1.0, 3.0])  # cycles/m
    gd = 256e-6 * (n / 0.1) ** -2.0  # m^3 per cycles/m
    a, b = tmp_path / "n.csv", tmp_path / "om.csv"
    a.write_text("frequency [cycles/m],psd [m^3]\n"
                 + "".join(f"{p!r},{q!r}\n" for p, q in zip(n.tolist(), gd.tolist(), strict=True)))
    # per rad/m: Omega = 2 pi n, G = Gd / (2 pi), here in mm^2/(rad/m)
    b.write_text("frequency [rad/m],psd [mm^2/(rad/m)]\n" + "".join(
        f"{2 * np.pi * p!r},{q / (2 * np.pi) * 1e6!r}\n"
        for p, q in zip(n.tolist(), gd.tolist(), strict=True)))
    oa, ga = read_psd_table(a)
    ob, gb = read_psd_table(b)
    np.testing.assert_allclose(oa, 2 * np.pi * n, rtol=1e-12)
    np.testing.assert_allclose(ob, oa, rtol=1e-12)
    np.testing.assert_allclose(gb, ga, rtol=1e-12)
    np.testing.assert_allclose(ga, gd / (2 * np.pi), rtol=1e-12)


@pytest.mark.parametrize("args, named", [(["--class", "iso-Z"], "--class: 'iso-Z'"),
                                         (["--class", "iso-B", "--class-value", "middle"],
                                          "--class-value: 'middle'")])
def test_generate_names_its_own_option_for_an_unknown_class(tmp_path, args, named):
    # a tester's finding: the message named the case file's key surface.classes
    r = runner.invoke(app, ["surface", "generate", *args, "-o", str(tmp_path / "p.csv")])
    assert r.exit_code == 2 and r.stderr.count("\n") == 1, r.output
    assert r.stderr.startswith(f"error: {named}") and "surface." not in r.stderr


def test_classify_prints_the_fit_and_its_interval_to_the_same_decimals():
    # a tester's finding: "43.5" beside "28.1 - 67.36" (four significant digits each)
    r = classify(str(ROOT / "examples" / "measured-profile" / "deck.csv"))
    assert r.exit_code == 0, r.output
    row = next(ln for ln in r.stdout.splitlines() if ln.startswith("elevation"))
    value, lo, _, hi = row.split()[1:5]
    assert {len(x.split(".")[1]) for x in (value, lo, hi)} == {2}, row
