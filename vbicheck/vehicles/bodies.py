"""The keys of one rigid body with its axles, shared by the rigid truck, the tractor
and the semitrailer tables (validated by :func:`vbicheck.core.trucks.body`)."""

from __future__ import annotations

from typing import ClassVar

from pydantic import Field, model_validator

from ..core import trucks
from ..core.vehicle import Vehicle
from ..errors import PhysicsError
from .fields import (
    AxleMasses,
    Dampings,
    GroupInertias,
    Groups,
    Inertia,
    Mass,
    Position,
    Positions,
    Stiffnesses,
    Strict,
)

BODY_KEYS = ("body_mass", "pitch_inertia", "cg_distance", "axle_positions", "axle_masses",
             "suspension_stiffness", "suspension_damping", "tyre_stiffness", "tyre_damping",
             "groups", "group_inertia", "fifth_wheel")


class BodyKeys(Strict):
    """One bouncing and pitching body on one suspension per axle (or walking-beam group)."""

    role: ClassVar[str] = "rigid"
    body_mass: Mass = Field(description="Sprung mass of the body [kg]")
    pitch_inertia: Inertia = Field(description="Pitch inertia about its centre of mass [kg m^2]")
    cg_distance: Position = Field(description="Centre of mass behind the front axle [m]")
    axle_positions: Positions = Field(
        description="Axles behind the front axle, first 0.0, increasing [m]")
    axle_masses: AxleMasses = Field(description="One per axle, front first [kg]")
    suspension_stiffness: Stiffnesses = Field(description="One per axle [N/m]")
    suspension_damping: Dampings = Field(description="One per axle [N s/m]")
    tyre_stiffness: Stiffnesses = Field(description="One per axle [N/m]")
    tyre_damping: Dampings = Field(description="One per axle [N s/m]")
    groups: Groups | None = Field(
        None, description="Axles per suspension unit, front first, e.g. [1, 2]: a unit of "
                          "two or three axles is a walking beam on one suspension (default: "
                          "every axle on its own)")
    group_inertia: GroupInertias | None = Field(
        None, description="Pitch inertia of each walking beam [kg m^2] (default: its axle "
                          "masses at their distances from the pivot)")

    @model_validator(mode="after")
    def _consistent(self):
        try:
            trucks.body(**self.body_keys(), where="", role=self.role)
        except PhysicsError as exc:
            raise ValueError(str(exc)) from None
        return self

    def body_keys(self) -> dict:
        """The keys of :func:`vbicheck.core.trucks.body` (omitted optional keys left out)."""
        data = self.model_dump(exclude_none=True)
        return {k: data[k] for k in BODY_KEYS if k in data}


def scaled_body(keys: dict, factor: float) -> dict:
    """A body's keys with every length times ``factor`` and every pitch inertia times
    ``factor^2``: the equations of motion in (bounce, factor x pitch) are unchanged, so are
    the natural frequencies and the static axle loads (the rule of the paper's Section 5.3,
    which scales the half car's pitch inertia with the axle spacing squared)."""
    out = dict(keys)
    for k in ("cg_distance", "fifth_wheel"):
        if k in out and out[k] is not None:
            out[k] = float(out[k]) * factor
    out["axle_positions"] = [float(x) * factor for x in out["axle_positions"]]
    out["pitch_inertia"] = float(out["pitch_inertia"]) * factor**2
    if out.get("group_inertia") is not None:
        out["group_inertia"] = [float(x) * factor**2 for x in out["group_inertia"]]
    return out


def length_factor(vehicle: Vehicle, spacing: float) -> float:
    """``spacing`` over the vehicle's front-to-last-axle length. [-]"""
    return float(spacing) / vehicle.length
