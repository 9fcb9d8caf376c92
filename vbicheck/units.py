"""The SI unit of every case-file key, in one table.

Messages ("must be > 0 [N/m]"), the JSON Schema and the report read the unit
of a key from here. Units are plain ASCII (``N m^2``); :func:`typeset` gives
the form printed in reports (``N·m²``).
"""

from __future__ import annotations

import re

#: SI unit of each case-file key (the last part of its dotted name), ASCII.
UNITS: dict[str, str] = {
    "span": "m", "spans": "m", "mass_per_length": "kg/m", "flexural_rigidity": "N m^2",
    "mass": "kg", "body_mass": "kg", "axle_mass": "kg", "axle_masses": "kg",
    "pitch_inertia": "kg m^2", "group_inertia": "kg m^2", "axle_spacing": "m",
    "cg_distance": "m", "axle_positions": "m", "fifth_wheel": "m", "gap": "m",
    "stiffness": "N/m", "suspension_stiffness": "N/m", "tyre_stiffness": "N/m",
    "damping": "N s/m", "suspension_damping": "N s/m", "tyre_damping": "N s/m",
    "roughness_coefficients": "m^3", "band": "rad/m", "speeds": "m/s", "speeds_kmh": "km/h",
    "approach_length": "m", "time_step": "s",
}

_INDEX = re.compile(r"\[\d+\]$")


def key_of(where: str) -> str:
    """The key of a dotted location without its list index: ``vehicle.tyre_stiffness[1]``
    gives ``tyre_stiffness``."""
    return _INDEX.sub("", where.rsplit(".", 1)[-1])


def unit_of(where: str) -> str:
    """The SI unit of the key at a dotted location, or ``""`` when it has none."""
    return UNITS.get(key_of(where), "")


_TYPESET = (("^2", "²"), ("^3", "³"), (" ", "·"))


def typeset(unit: str) -> str:
    """A unit as printed in reports: ``N m^2`` gives ``N·m²``, ``N s/m`` gives ``N·s/m``."""
    for a, b in _TYPESET:
        unit = unit.replace(a, b)
    return unit


def speed_text(v: float, kmh: bool, *, unit: bool = True) -> str:
    """A speed [m/s] as messages print it: ``"25 m/s"``, or with km/h beside it for a case
    that gave ``speeds_kmh`` (``kmh``): ``"33.33 m/s (120 km/h)"``; without ``unit`` the
    m/s left out (a table cell under a "speed [m/s]" head): ``"33.33 (120 km/h)"``. Four
    significant digits either way (a speed of 60 km/h given in m/s: "16.67 m/s", not
    "16.6667 m/s")."""
    ms = " m/s" if unit else ""
    return f"{v:.4g}{ms} ({v * 3.6:.4g} km/h)" if kmh else f"{v:.4g}{ms}"

