"""Issue 14 items 1-6: numerics the verdict must respect, reproduced through the CLI.

Each case is the paper's Example 2 with one hostile change; the property test draws random
valid cases and holds two promises: no check is ``covered`` while its margin is within its
error estimate, and no NaN or infinity reaches the JSON.
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from vbicheck.cli import app

runner = CliRunner()
ROOT = Path(__file__).parents[2]
EXAMPLE = (ROOT / "examples" / "example-2-defaults.toml").read_text(encoding="utf-8")


def _set(text: str, key: str, value: str) -> str:
    """``key = value`` in place of the first line assigning ``key`` (or appended to its table)."""
    new, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, count=1, flags=re.M)
    assert n == 1, key
    return new


def _run(tmp_path: Path, text: str, *args: str):
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return runner.invoke(app, ["run", str(path), "--json", "-", "--quiet", *args])


def test_item1_undamped_case_needing_a_steady_state_is_refused(tmp_path: Path) -> None:
    text = EXAMPLE
    for key in ("damping_ratio", ):
        text = _set(text, key, "0.0")
    text = _set(text, "suspension_damping", "[0.0, 0.0]")
    text = _set(text, "tyre_damping", "[0.0, 0.0]")
    res = _run(tmp_path, text)
    assert res.exit_code == 2
    assert "start" in res.output and "rest" in res.output  # names the fix
    assert len(res.output.strip().splitlines()) == 1 and "Traceback" not in res.output


def test_item1_a_margin_within_the_error_is_refined_or_incomplete(tmp_path: Path) -> None:
    # paper Example 2 deflection DAF at 35 m/s, average: 1.801 against SIA 160's 1.8
    text = (ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8")
    text = _set(text, "classes", '["average"]')
    text = _set(text, "speeds", "[35.0]")
    text = _set(text, "codes", '["sia160"]')
    res = _run(tmp_path, text)
    data = json.loads(res.stdout)
    (c,) = data["checks"]
    if c["verdict"] in ("covered", "exceeded"):
        assert abs(c["margin"]) > c["error"]  # decided beyond the accuracy only
        assert data["settings"]["refinements"] >= 1
    else:
        assert c["verdict"] == "incomplete" and res.exit_code == 3


def test_item2_too_coarse_a_frequency_grid_is_refused(tmp_path: Path) -> None:
    text = EXAMPLE.replace('start = "stationary"', 'start = "stationary"\nfrequency_points = 8')
    res = _run(tmp_path, text)
    assert res.exit_code == 2 and "frequency_points" in res.output


def test_item3_a_deck_far_too_light_for_the_vehicle_is_refused(tmp_path: Path) -> None:
    text = _set(EXAMPLE, "mass_per_length", "54.0")
    res = _run(tmp_path, text)
    assert res.exit_code == 2 and "mass_per_length" in res.output
    assert len(res.output.strip().splitlines()) == 1


def test_item5_nothing_requested_is_incomplete_and_never_passes(tmp_path: Path) -> None:
    res = _run(tmp_path, _set(EXAMPLE, "codes", "[]"))
    assert res.exit_code == 3 and json.loads(res.stdout)["verdict"] == "incomplete"


def test_item6_a_provision_segment_narrower_than_any_sampling_is_refused(tmp_path: Path) -> None:
    src = next((ROOT / "codes" / "sia160").rglob("sia160.toml")).read_text(encoding="utf-8")
    folder = tmp_path / "mine" / "1"
    folder.mkdir(parents=True)
    narrow = re.sub(r'^id = "sia160"', 'id = "narrow"', src, flags=re.M)
    narrow = re.sub(r"\[rule\][\s\S]*?(?=\n\[(?!rule)|\Z)",
                    '[rule]\nform = "piecewise"\n[[rule.segments]]\nto = 3.20005\n'
                    'form = "constant"\nvalue = 1.8\n[[rule.segments]]\nto = 3.2002\n'
                    'form = "constant"\nvalue = 1000.0\n[[rule.segments]]\n'
                    'form = "constant"\nvalue = 1.4\n', narrow, count=1)
    (folder / "narrow.toml").write_text(narrow, encoding="utf-8")
    res = runner.invoke(app, ["codes", "daf", "narrow", "--frequency", "3.2001",
                              "--codes-dir", str(tmp_path / "mine")])
    assert res.exit_code == 2
    assert "1000" not in res.stdout


# --- the property: no verdict beyond the accuracy, no non-finite number ----------------

def _finite(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(_finite(v) for v in obj.values())
    if isinstance(obj, list):
        return all(_finite(v) for v in obj)
    return True


@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(span=st.sampled_from([20.0, 30.0, 40.0]),
       speed=st.sampled_from([10.0, 20.0, 30.0]),
       surface=st.sampled_from(["very-good", "good", "average"]),
       damping=st.sampled_from([0.01, 0.02, 0.05]),
       effect=st.sampled_from(["auto", "deflection", "both"]))
def test_property_no_covered_check_within_its_error_and_no_nan(
        tmp_path: Path, span: float, speed: float, surface: str, damping: float,
        effect: str) -> None:
    text = _set(EXAMPLE, "span", f"{span}")
    text = _set(text, "damping_ratio", f"{damping}")
    text = _set(text, "classes", f'["{surface}"]')
    text = _set(text, "speeds", f"[{speed}]")
    text = _set(text, "effect", f'"{effect}"')
    res = _run(tmp_path, text)
    assert res.exit_code in (0, 1, 3), res.output
    raw = res.stdout
    assert "NaN" not in raw and "Infinity" not in raw
    data = json.loads(raw)
    assert _finite(data)
    for c in data["checks"]:
        if c["verdict"] in ("covered", "exceeded") and c["error"] is not None:
            assert abs(c["margin"]) > c["error"], c
