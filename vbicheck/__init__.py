"""vbicheck: does a design code's dynamic allowance cover the dynamic load of traffic?

Python API (for notebooks)::

    from vbicheck import load_case, run_case
    result = run_case(load_case("examples/paper-example-2.toml"))
    result.summary_frame()          # pandas DataFrame, one row per speed x surface
    result.history_frame(35.0, "good")

Units are SI throughout (m, s, kg, N, rad); see the README glossary.
"""

__version__ = "0.1.0"

__all__ = ["__version__", "load_case", "parse_case", "run_case"]


def __getattr__(name: str):
    if name in ("load_case", "parse_case"):
        from . import case

        return getattr(case, name)
    if name == "run_case":
        from .workflow import run_case

        return run_case
    raise AttributeError(name)
