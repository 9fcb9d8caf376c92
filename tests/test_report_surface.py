"""The report's Surface section: measured profiles (PSD figure, fit, classes, IRI, hashes)."""

from __future__ import annotations

import hashlib
import re
import shutil

import pytest

from vbicheck.case import load_case
from vbicheck.profiles.classify import LEVEL, classify
from vbicheck.profiles.io import read_profile
from vbicheck.report import build_report_context
from vbicheck.report.profile_figures import profile_classifications
from vbicheck.report.render import render_html
from vbicheck.workflow import run_case

DATE = "2026-12-15"


@pytest.fixture(scope="module")
def profile_case(tmp_path_factory, examples_dir):
    """The bundled measured-profile example, copied so that a test may alter its file."""
    folder = tmp_path_factory.mktemp("measured-profile")
    for f in (examples_dir / "measured-profile").iterdir():
        shutil.copy(f, folder / f.name)
    return folder, run_case(load_case(folder / "measured-profile.toml"))


@pytest.fixture(scope="module")
def profile_html(profile_case):
    _, result = profile_case
    return render_html(build_report_context(result, date=DATE))


def _section(html: str) -> str:
    m = re.search(r'<section id="surface".*?</section>', html, re.S)
    assert m, "no Surface section"
    return m.group(0)


def test_profile_case_has_the_surface_section_with_fit_classes_iri_and_hashes(profile_case,
                                                                                profile_html):
    folder, _ = profile_case
    sec = _section(profile_html)
    # the PSD figure is drawn inline in the section, numbered first
    assert 'id="fig-surface-psd"' in sec and "<svg" in sec and "Figure 1." in sec
    # expected values from the profile module directly (not from the report's context)
    cls = classify(read_profile(folder / "deck.csv"), (0.011, 2.83), segment=100.0)
    (ch,) = cls.channels
    lo, hi = ch.fit.interval(LEVEL)
    wlo, whi = ch.fit.waviness_interval(LEVEL)
    row = re.search(r'<tr class="surface-channel">(.*?)</tr>', sec, re.S).group(1)
    cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
    assert cells[1] == f"{ch.fit.gd_n0 * 1e6:.3g}"                   # Gd(n0) [1e-6 m^3]
    assert cells[2] == f"{lo * 1e6:.3g} – {hi * 1e6:.3g}"             # its 95 % interval
    assert cells[3] == f"{ch.fit.waviness:.2f}"
    assert cells[4] == f"{wlo:.2f} – {whi:.2f}"
    assert cells[6] == ch.iso_class == "B"        # generated for ISO class B
    assert cells[7] == ch.bridge_class
    assert cells[8] == f"{ch.iri.overall:.2f}"
    iri = re.search(r'<table class="results surface-iri".*?</table>', sec, re.S).group(0)
    values = re.findall(r'<td class="num">([0-9.]+)</td>', iri)
    assert values == [f"{v:.2f}" for v in ch.iri.values] + [f"{ch.iri.overall:.2f}"]
    assert len(ch.iri.values) == 2  # 200 m in 100 m segments
    sha = hashlib.sha256((folder / "deck.csv").read_bytes()).hexdigest()
    assert f'<code class="hash">{sha}</code>' in sec
    # the audit trail says its hash covers the profile
    assert "SHA-256 of the case file and of deck.csv" in profile_html


def test_case_without_profiles_has_no_surface_section(example2_result):
    html = render_html(build_report_context(example2_result, date=DATE, figures=[]))
    assert 'id="surface"' not in html and "surface-fit" not in html
    assert "Surface: measured" not in html
    assert "<th>SHA-256 of the case file</th>" in html


def test_a_profile_changed_since_the_analysis_is_not_drawn(profile_case, tmp_path):
    folder, result = profile_case
    ((name, cls),) = profile_classifications(result)
    assert name == "deck.csv" and not isinstance(cls, str)
    path = folder / "deck.csv"
    original = path.read_bytes()
    try:
        path.write_bytes(original + b"200.05,0.0\n")
        ((_, why),) = profile_classifications(result)
        assert why == "the file has changed since the analysis"
    finally:
        path.write_bytes(original)
