"""Property-based: the case loader sees random documents and only ever returns a valid
:class:`~vbicheck.case.Case` or raises a one-line :class:`~vbicheck.errors.CaseFileError`.

Three sources of documents: random TOML-able tables, mutations of a valid case (a value
replaced, a key dropped or added, a table replaced), and random bytes or text.
"""

from __future__ import annotations

import copy
import json
import math
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from vbicheck.case import Case, parse_case
from vbicheck.errors import CaseFileError, ProvisionError

ROOT = Path(__file__).resolve().parents[1]
VALID = tomllib.loads((ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8"))
SOURCE = "fuzz.toml"

# --- a small TOML writer (every key quoted, so any key text is representable) ---------


def _string(text: str) -> str:
    # a TOML basic string: JSON's escapes are TOML's, but astral characters must stay
    # literal (JSON would write UTF-16 surrogate pairs) and DEL must be escaped
    return json.dumps(text, ensure_ascii=False).replace("\x7f", "\\u007f")


def _key(k: str) -> str:
    return _string(k)


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(type(v))


def to_toml(doc: dict, prefix: str = "") -> str:
    lines = [f"{_key(k)} = {_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for k, v in doc.items():
        if isinstance(v, dict):
            name = f"{prefix}.{_key(k)}" if prefix else _key(k)
            lines.append(f"\n[{name}]")
            lines.append(to_toml(v, name))
    return "\n".join(lines)


def test_writer_round_trips_the_example():
    assert tomllib.loads(to_toml(VALID)) == VALID


# --- strategies ---------------------------------------------------------------------

KEYS = sorted({"title", "bridge", "vehicle", "surface", "analysis", "check", "span", "model",
               "mass_per_length", "flexural_rigidity", "damping_ratio", "modes", "classes",
               "speeds", "speeds_kmh", "band", "codes", "effect", "body_mass", "axle_masses",
               "tyre_stiffness", "roughness_coefficients", "time_step", "frequency_points"})
keys = st.sampled_from(KEYS) | st.text(min_size=1, max_size=12)
scalars = (st.booleans() | st.integers(min_value=-10**12, max_value=10**12)
           | st.floats(allow_nan=True, allow_infinity=True) | st.text(max_size=20)
           | st.sampled_from(["half-car", "quarter-car", "sprung-mass", "good", "poor",
                              "aashto-lrfd", "independent", "rest", "moment"]))
# TOML arrays may mix types (TOML 1.0), and hold inline tables
values = st.recursive(scalars, lambda inner: st.lists(inner, max_size=6)
                      | st.dictionaries(keys, inner, max_size=5), max_leaves=20)
documents = st.dictionaries(keys, values | st.dictionaries(keys, values, max_size=8),
                            max_size=7)


def _check(text: str | bytes) -> None:
    try:
        case = parse_case(text, SOURCE)
    except CaseFileError as exc:
        msg = str(exc)
        assert msg.startswith(f"{SOURCE}: ") and len(msg) > len(SOURCE) + 3
        assert "\n" not in msg and "Traceback" not in msg
    except ProvisionError:  # a broken shipped provision file: not the case's fault
        raise
    else:
        assert isinstance(case, Case)
        assert case.surfaces and case.speeds and all(v > 0 for v in case.speeds)


FUZZ = settings(max_examples=150, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


# numpy warnings would be a second line on stderr: every one is an error here
pytestmark = pytest.mark.filterwarnings("error")


@FUZZ
@given(documents)
def test_random_documents(doc):
    _check(to_toml(doc))


PATHS = [(t, k) for t, table in VALID.items() if isinstance(table, dict) for k in table] + [
    (None, k) for k in VALID]


@st.composite
def mutations(draw):
    doc = copy.deepcopy(VALID)
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        table, key = draw(st.sampled_from(PATHS))
        target = doc if table is None else doc.get(table)
        if not isinstance(target, dict):
            continue
        action = draw(st.sampled_from(["replace", "drop", "add", "scale", "element"]))
        if action == "replace":
            target[key] = draw(values)
        elif action == "drop":
            target.pop(key, None)
        elif action == "add":
            target[draw(keys)] = draw(values)
        elif action == "scale" and isinstance(target.get(key), int | float) \
                and not isinstance(target.get(key), bool):
            target[key] = target[key] * draw(st.sampled_from([-1, 0, 1e-300, 1e-6, 1e-3, 1e3,
                                                             1e6, 1e12, 1e300, math.inf]))
        elif action == "element" and isinstance(target.get(key), list) and target[key]:
            i = draw(st.integers(min_value=0, max_value=len(target[key]) - 1))
            target[key][i] = draw(scalars)
    return doc


@FUZZ
@given(mutations())
def test_mutations_of_a_valid_case(doc):
    _check(to_toml(doc))


@settings(max_examples=100, deadline=None)
@given(st.binary(max_size=300) | st.text(max_size=300))
def test_random_bytes_and_text(data):
    _check(data)


def test_the_valid_case_itself_loads():
    assert isinstance(parse_case(to_toml(VALID), SOURCE), Case)
