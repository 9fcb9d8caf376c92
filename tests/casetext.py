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
