"""The two small rules behind a reported accuracy: the floor of the DAF error estimate and
the family-wise agreement band of ``vbicheck verify``."""

from __future__ import annotations

from statistics import NormalDist

import pytest

from vbicheck.verification import FAMILY_FALSE_ALARM, band_standard_errors
from vbicheck.workflow import ERROR_FLOOR, daf_error


def test_the_daf_error_is_the_companion_difference_never_below_the_floor():
    assert ERROR_FLOOR == 2e-4
    assert daf_error(1.40, 1.39) == pytest.approx(0.01)
    assert daf_error(1.40, 1.40) == pytest.approx(2.8e-4)  # the companion agreed exactly
    assert daf_error(1.40, 1.40 + 2e-4) == pytest.approx(2.8e-4)
    assert daf_error(1.40, 1.40 + 3e-4) == pytest.approx(3e-4)
    # the parts measured alone are added, and the floor is relative to the DAF's size
    assert daf_error(1.40, 1.40 + 1e-4, 1e-4, 2e-4) == pytest.approx(4e-4)
    assert daf_error(-0.5, -0.5) == pytest.approx(1e-4)


def test_the_verify_band_keeps_a_family_wise_false_alarm_of_one_percent():
    assert FAMILY_FALSE_ALARM == 0.01
    # never narrower than three standard errors
    assert band_standard_errors(0) == band_standard_errors(1) == 3.0
    for n in (24, 32, 57, 200):
        z = band_standard_errors(n)
        assert z == pytest.approx(NormalDist().inv_cdf(1 - 0.01 / (2 * n)), rel=1e-12)
        # the chance that any of n independent standard normals leaves the band
        assert 1 - (1 - 2 * (1 - NormalDist().cdf(z))) ** n == pytest.approx(0.01, rel=0.01)
    assert band_standard_errors(24) == pytest.approx(3.53, abs=0.01)
    assert band_standard_errors(57) == pytest.approx(3.75, abs=0.01)
