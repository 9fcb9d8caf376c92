"""Case-file text shared by tests: the smallest realistic case (a sprung mass of 40 t on
a simply supported 40 m span, one speed, one class, one provision), with its tables open
for extra lines."""

from __future__ import annotations


def sprung_mass_case(*, title: str = "base", bridge: str = "",
                     surface: str = 'classes = ["good"]', analysis: str = "",
                     codes: str = '["aashto-lrfd"]') -> str:
    """The case's TOML: ``bridge``, ``surface`` and ``analysis`` are lines added to their
    tables (``surface`` replaces the class list), ``codes`` the provisions to check."""
    return f"""title = "{title}"
[bridge]
span = 40.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
{bridge}
[vehicle]
model = "sprung-mass"
mass = 40000.0
stiffness = 1.42e7
damping = 4.8e4
[surface]
{surface}
[analysis]
speeds = [25.0]
{analysis}
[check]
codes = {codes}
"""


#: a case around a vehicle table: the 40 m bridge of 12 t/m, one speed and class, a rest
#: start (so that an undamped template loads), SIA 160 checked
VEHICLE_HEAD = """
title = "test"
[bridge]
span = 40.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
damping_ratio = 0.02
"""
VEHICLE_TAIL = """
[surface]
classes = ["good"]
[analysis]
speeds = [25.0]
start = "rest"
[check]
codes = ["sia160"]
"""


def vehicle_case(vehicle: str, tail: str = VEHICLE_TAIL) -> str:
    """A case's TOML around the vehicle table(s) ``vehicle``."""
    return VEHICLE_HEAD + vehicle + "\n" + tail


def set_key(text: str, key: str, value: str, count: int = 1) -> str:
    """``text`` with the first ``count`` lines ``key = ...`` set to ``key = value``
    (asserted to be there)."""
    import re

    out, n = re.subn(rf"(?m)^{re.escape(key)}\s*=\s*[^#\n]*", f"{key} = {value}", text,
                     count=count)
    assert n == count, key
    return out


def refusal(text: str) -> str:
    """The one-line message with which loading the case ``text`` is refused (without its
    source prefix)."""
    import pytest

    from vbicheck.case import parse_case
    from vbicheck.errors import CaseFileError

    with pytest.raises(CaseFileError) as info:
        parse_case(text, "sub.toml", codes_dirs=None)
    msg = str(info.value)
    assert "\n" not in msg and msg.startswith("sub.toml: ")
    return msg.removeprefix("sub.toml: ")
