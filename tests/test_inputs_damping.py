"""``[bridge] damping_ratio`` as a list (inputs item 4): a list of one is the scalar (every
mode, modes chosen from the physics, the mode-truncation estimate made); a list of n >= 2
fixes modes = n exactly as ``[bridge] modes = n`` does."""

from __future__ import annotations

import numpy as np
import pytest
from casetext import sprung_mass_case

from vbicheck.case import parse_case
from vbicheck.core.settings import resolve
from vbicheck.errors import CaseFileError


def _case(bridge: str):
    return parse_case(sprung_mass_case(bridge=bridge), "dr.toml", codes_dirs=None)


def _modes(case) -> int:
    return resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                   case.settings).modes


def test_a_list_of_one_is_the_scalar():
    scalar, listed = _case("damping_ratio = 0.02"), _case("damping_ratio = [0.02]")
    assert listed.bridge.damping_ratio == 0.02 and listed.bridge.modes is None
    assert _modes(listed) == _modes(scalar) == 3  # not 1: the default rule chooses
    assert np.array_equal(listed.bridge.damping_ratios(5), np.full(5, 0.02))


def test_a_list_of_n_needs_modes_n_said_in_the_case_file():
    # n ratios fixed n modes without a word and left the truncation unestimated: on
    # Example 2 two measured ratios gave 2 modes and a pass where 5 modes fail (found by
    # a user test); the case file now has to say modes = n
    with pytest.raises(CaseFileError) as err:
        _case("damping_ratio = [0.02, 0.03]")
    assert str(err.value).endswith(
        "bridge.damping_ratio: 2 values fix the number of modes at 2, whose truncation is "
        "then not estimated: give modes = 2 too, or a single ratio for every mode")
    # with modes = 2: the workflow runs no mode-truncation companion and the report says
    # the number of modes comes from the case file
    case = _case("damping_ratio = [0.02, 0.03]\nmodes = 2")
    assert case.bridge.modes == 2 and _modes(case) == 2
    assert tuple(case.bridge.damping_ratios(2)) == (0.02, 0.03)
    with pytest.raises(CaseFileError, match="damping_ratio: 2 values: give one ratio per "
                                            "mode"):
        _case("damping_ratio = [0.02, 0.03]\nmodes = 3")


def test_list_of_one_keeps_the_mode_truncation_estimate():
    """The workflow's truncation companion runs only when case.bridge.modes is None."""
    from vbicheck.core.settings import companion_drop

    case = _case("damping_ratio = [0.02]")
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                  case.settings)
    assert case.bridge.modes is None
    assert res.modes_companion(companion_drop(case.bridge.n_spans)).modes < res.modes


def test_report_says_modes_from_the_case_file_for_a_list_of_n():
    from types import SimpleNamespace

    from vbicheck.report.method import resolution_text

    case = _case("damping_ratio = [0.02, 0.03]\nmodes = 2")
    res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                  case.settings)
    text = resolution_text(SimpleNamespace(resolution=res, case=case))
    assert "modes from the case file" in text["origin"]
