"""Building blocks of the case schema: the strict base model and the bounded numbers."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Annotated, Any

from pydantic import Field

# the strict base and the bounded vehicle numbers live with the vehicle models (which the
# case schema imports); re-exported here for the rest of the schema
from ..vehicles.fields import AxleMass, Damping, Inertia, Mass, Stiffness, Strict
from .messages import show

__all__ = ["AxleMass", "Damping", "Inertia", "Mass", "NonNegativeFloat", "PositiveFloat",
           "Ratio", "Stiffness", "Strict", "no_duplicates"]


PositiveFloat = Annotated[float, Field(gt=0, allow_inf_nan=False)]
NonNegativeFloat = Annotated[float, Field(ge=0, allow_inf_nan=False)]
Ratio = Annotated[float, Field(ge=0, lt=1, allow_inf_nan=False)]


def no_duplicates(values: Sequence[Any], what: str) -> None:
    """Raise ``ValueError("[i]: VALUE: appears twice ...")`` at the first repeated value."""
    seen: set = set()
    for i, v in enumerate(values):
        if v in seen:
            raise ValueError(f"[{i}]: {show(v)}: appears twice; give each {what} once")
        seen.add(v)
