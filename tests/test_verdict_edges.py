"""The verdict at its edges: allowances that fall below their printed value by
round-off, a DAF 1e-6 above an allowance, and provision bounds at exact values
(inclusive and exclusive ends of the valid range, status ranges at their edges,
piecewise segment ends, caps), all through :func:`vbicheck.compare.run_checks`.

A DAF equal to an allowance in its printed digits is covered (``vbicheck.compare``
compares with an absolute tolerance of 1e-9 for exactly this), and a DAF 1e-6
above is exceeded: 1e-6 is a thousand times below the 0.1 % accuracy target of a
DAF and a thousand times above the round-off of any allowance (~1e-16), so a
tolerance that grew to the 1e-3 class, or vanished, fails here.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from vbicheck.compare import overall_verdict, run_checks

ABOVE = 1e-6


def _check(code: str, daf: float, *, f1_hz: float = 3.2, span: float = 40.0, n_axles: int = 2,
           codes_dirs=()):
    # an exact stand-in DAF: its error estimate is zero (a row without one never passes)
    row = SimpleNamespace(speed=35.0, surface="good", daf=daf, daf_moment=daf,
                          error={"daf": 0.0, "daf_moment": 0.0})
    (c,) = run_checks([row], provision_ids=[code], f1_hz=f1_hz, effect="auto",
                      span=span, n_axles=n_axles, codes_dirs=codes_dirs)
    return c


# ------------------------------------------------------------ round-off allowances

ROUND_OFF = [
    # (code, bridge, printed allowance, the float the provision gives)
    # irc6-rc: 1 + 4.5 / (6 + L) at L = 6.5 m is 1 + 0.36
    ("irc6-rc", {"span": 6.5}, 1.36, 1.3599999999999999),
    # sia160: linear 1.8 -> 1.4 between 4 and 5 Hz, at 4.9 Hz 1.44
    ("sia160", {"f1_hz": 4.9}, 1.44, 1.4399999999999997),
    # aashto-lrfd: 1 + 33 / 100 (exact in binary: the case that cannot fail on round-off)
    ("aashto-lrfd", {}, 1.33, 1.33),
]


@pytest.mark.parametrize("code, bridge, printed, value", ROUND_OFF, ids=[r[0] for r in ROUND_OFF])
def test_a_daf_equal_to_the_printed_allowance_is_covered(code, bridge, printed, value):
    c = _check(code, printed, **bridge)
    assert c.allowance == value  # the premise: below the printed digits for irc6-rc, sia160
    assert c.verdict == "covered", (c.allowance, c.daf)
    assert overall_verdict([c]) == "pass"


@pytest.mark.parametrize("code, bridge, printed, value", ROUND_OFF, ids=[r[0] for r in ROUND_OFF])
def test_a_daf_1e6_above_the_allowance_is_exceeded(code, bridge, printed, value):
    c = _check(code, printed + ABOVE, **bridge)
    assert c.verdict == "exceeded", (c.allowance, c.daf)
    assert c.margin == pytest.approx(-ABOVE, abs=1e-12)
    assert overall_verdict([c]) == "fail"
    assert _check(code, printed - ABOVE, **bridge).verdict == "covered"


# --------------------------------------------------------------------------- caps


@pytest.mark.parametrize(
    "code, span, allowance",
    [
        ("irc6-rc", 3.0, 1.5),  # 4.5 / (6 + 3) = 0.5: the cap reached exactly
        ("irc6-rc", 2.0, 1.5),  # 4.5 / 8 = 0.5625, capped at 0.5
        ("aashto-standard", 10.0, 1.3),  # 50 / (32.8 ft + 125) = 0.317, capped at 0.30
    ],
)
def test_caps_hold_at_and_beyond_the_cap(code, span, allowance):
    c = _check(code, allowance, span=span)
    assert c.allowance == pytest.approx(allowance, abs=1e-15)
    assert c.verdict == "covered"
    assert _check(code, allowance + ABOVE, span=span).verdict == "exceeded"


# ------------------------------------------------------------------ valid ranges


def test_sia160_valid_range_starts_at_2_hz_inclusive():
    at = _check("sia160", 1.0, f1_hz=2.0)
    assert (at.allowance, at.verdict) == (1.8, "covered")
    below = _check("sia160", 1.0, f1_hz=2.0 * (1 - 1e-12))
    assert below.verdict == "not applicable" and below.allowance is None
    assert "outside the valid range" in below.reason


def _edge_provision(tmp_path: Path, valid: str) -> Path:
    """sia160 under another id with the valid range replaced by ``valid``."""
    src = Path(__file__).parents[1] / "codes" / "sia160" / "1989" / "sia160.toml"
    text = src.read_text(encoding="utf-8").replace('id = "sia160"', 'id = "edge"')
    start = text.index("[valid]")
    end = text.index("[rule]")
    text = text[:start] + "[valid]\n" + valid + "\n\n" + text[end:]
    folder = tmp_path / "edge" / "1"
    folder.mkdir(parents=True)
    (folder / "edge.toml").write_text(text, encoding="utf-8")
    return tmp_path


@pytest.mark.parametrize("inclusive", [True, False])
def test_max_inclusive_decides_the_upper_end(tmp_path, inclusive):
    dirs = [_edge_provision(tmp_path, f"min = 2.0\nmax = 5.0\nmax_inclusive = "
                                      f"{str(inclusive).lower()}")]
    at = _check("edge", 1.0, f1_hz=5.0, codes_dirs=dirs)
    if inclusive:
        assert (at.allowance, at.verdict) == (1.4, "covered")
    else:
        assert at.verdict == "not applicable" and at.allowance is None
    inside = _check("edge", 1.0, f1_hz=5.0 * (1 - 1e-12), codes_dirs=dirs)
    assert inside.verdict == "covered" and inside.allowance == pytest.approx(1.4, abs=1e-9)
    assert _check("edge", 1.0, f1_hz=5.0 * (1 + 1e-12), codes_dirs=dirs).verdict == (
        "not applicable")


@pytest.mark.parametrize("inclusive", [True, False])
def test_min_inclusive_decides_the_lower_end(tmp_path, inclusive):
    dirs = [_edge_provision(tmp_path, f"min = 2.0\nmax = inf\nmin_inclusive = "
                                      f"{str(inclusive).lower()}")]
    at = _check("edge", 1.0, f1_hz=2.0, codes_dirs=dirs)
    assert at.verdict == ("covered" if inclusive else "not applicable")
    assert _check("edge", 1.0, f1_hz=2.0 * (1 + 1e-12), codes_dirs=dirs).verdict == "covered"


# ---------------------------------------------------------------- status ranges


@pytest.mark.parametrize(
    "f1, status, allowance",
    [
        (4.0, "secondary source", 1.8),  # the status range is 4 < f < 5, open at both ends
        (4.0 * (1 + 1e-12), "unconfirmed", 1.8),
        (4.5, "unconfirmed", 1.6),
        (5.0 * (1 - 1e-12), "unconfirmed", 1.4),
        (5.0, "secondary source", 1.4),
    ],
)
def test_sia160_status_range_edges(f1, status, allowance):
    c = _check("sia160", 1.0, f1_hz=f1)
    assert c.status == status
    assert c.allowance == pytest.approx(allowance, abs=1e-9)
    assert ("4 and 5 Hz" in c.reason) == (status == "unconfirmed")


# ----------------------------------------------------------- piecewise segment ends


@pytest.mark.parametrize(
    "f1, allowance",
    [
        (1.5 * (1 - 1e-12), 1.05),  # constant 0.05 below 1.5 Hz (include_to = false)
        (1.5, 1.0 - 0.0157 + 0.1767 * 0.4054651081081644),  # ln 1.5: the logarithmic part
        (14.0, 1.0 - 0.0157 + 0.1767 * 2.6390573296152584),  # ln 14, included in the log part
        (14.0 * (1 + 1e-12), 1.45),
    ],
)
def test_jtg_d60_segment_ends(f1, allowance):
    c = _check("jtg-d60", 1.0, f1_hz=f1)
    assert c.allowance == pytest.approx(allowance, abs=1e-9)


# ------------------------------------------- margins within the error estimate (issue 8)


@pytest.mark.parametrize("effect, key", [("deflection", "daf"), ("moment", "daf_moment")])
def test_a_margin_within_the_error_estimate_does_not_decide(effect, key):
    # aashto-lrfd 1.33 against 1.335: exceeded by 0.005, which a numerical error of 0.01
    # cannot confirm (incomplete); with an error of 0.001 it is exceeded
    def verdict(error):
        row = SimpleNamespace(speed=35.0, surface="good", daf=1.335, daf_moment=1.335,
                              error={key: error})
        (c,) = run_checks([row], provision_ids=["aashto-lrfd"], effect=effect, f1_hz=3.2,
                          span=40.0, n_axles=2)
        assert c.error == pytest.approx(error)
        return c.verdict

    assert verdict(0.01) == "incomplete"
    assert verdict(0.001) == "exceeded"


# ------------------------------------------------------------- what a check reports


def test_the_check_reports_its_verdict_values_and_edition():
    c = _check("aashto-lrfd", 1.4)
    d = c.to_dict()
    assert (d["code"], d["verdict"], d["allowance"], d["daf"]) == ("aashto-lrfd", "exceeded",
                                                                  1.33, 1.4)
    assert d["margin"] == pytest.approx(1.33 - 1.4, abs=1e-15)
    assert _check("aashto-lrfd", 1.2).to_dict()["verdict"] == "covered"
    assert c.edition and c.edition in c.citation


@pytest.mark.parametrize(
    "f1, span",
    [(0.0, 40.0), (-3.2, 40.0), (float("inf"), 40.0), (3.2, 0.0), (3.2, -40.0),
     (3.2, float("nan")), (3.2, float("inf"))],
)
def test_bad_bridge_values_are_input_errors(f1, span):
    from vbicheck.errors import InputError

    with pytest.raises(InputError):
        _check("aashto-lrfd", 1.2, f1_hz=f1, span=span)


def test_small_positive_bridge_values_are_accepted():
    assert _check("aashto-lrfd", 1.2, f1_hz=0.5, span=0.5).verdict == "covered"


def test_an_unknown_id_names_the_field():
    from vbicheck.errors import ProvisionError

    with pytest.raises(ProvisionError, match=r"^check\.codes: "):
        _check("no-such-code", 1.2)
