"""The model of one analysis: bridge, vehicle, roughness and settings travel together."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .bridge import Effect, LoadedPart, ModalBridge, static_effect
from .settings import AnalysisSettings
from .surface import Roughness
from .vehicle import Vehicle, static_axle_loads


@dataclass(frozen=True, eq=False)
class Model:
    """What every analysis step needs: the bridge, the vehicle, the surface spectrum
    shape and the user's analysis settings (``[analysis]``, including its sections).

    Attributes
    ----------
    bridge : ModalBridge
        The bridge model.
    vehicle : Vehicle
        The vehicle.
    roughness : Roughness
        Band [rad/m] and waviness of the roughness PSD (the class enters as Sd later).
    settings : AnalysisSettings
        Peak factor, axle roughness, start, sections and accuracy overrides.
    """

    bridge: ModalBridge
    vehicle: Vehicle
    roughness: Roughness = field(default_factory=Roughness)
    settings: AnalysisSettings = field(default_factory=AnalysisSettings)

    @cached_property
    def effects(self) -> tuple[Effect, ...]:
        """The load effects analysed (see :func:`~vbicheck.core.bridge.default_effects`),
        each in its design sense; a user section takes the sense of its larger static
        extreme under this vehicle (sagging or hogging, down or up)."""
        out = []
        loads = static_axle_loads(self.vehicle)
        offsets = self.vehicle.axle_offsets
        for e in self.bridge.effects(self.settings.sections):
            if e.sense == 0.0:
                up = static_effect(self.bridge, e.oriented(1.0), loads, offsets)
                down = static_effect(self.bridge, e.oriented(-1.0), loads, offsets)
                e = e.oriented(1.0 if up >= down else -1.0)
            out.append(e)
        return tuple(out)

    @cached_property
    def loaded_parts(self) -> dict[str, LoadedPart]:
        """Effect name -> the loaded part of its influence line (start, end, length [m])
        and the most axles of this vehicle on it at once
        (:meth:`~vbicheck.core.bridge.ModalBridge.loaded_part`)."""
        offsets = self.vehicle.axle_offsets
        return {e.name: self.bridge.loaded_part(e, offsets) for e in self.effects}

    @property
    def effect_names(self) -> tuple[str, ...]:
        """Names of :attr:`effects`, in order."""
        return tuple(e.name for e in self.effects)

    def resolve(self, speeds):
        """The :class:`~vbicheck.core.settings.Resolution` for ``speeds`` [m/s]."""
        from .settings import resolve

        return resolve(self.bridge, self.vehicle, self.roughness, np.asarray(speeds), self.settings)

    def analysis_grid(self, resolution) -> tuple[np.ndarray, np.ndarray]:
        """The spatial-frequency quadrature of ``resolution`` for this vehicle and axle
        roughness, ``(nodes [rad/m], weights [rad/m])``
        (:func:`~vbicheck.core.settings.analysis_grid`), built once per grid (every
        speed's crossing, and every companion run on the same grid or a panel subset of it,
        uses the same; read-only arrays)."""
        from dataclasses import replace

        from .settings import grid_fields

        grids = self.__dict__.setdefault("_grids", {})  # per instance, like cached_property
        key = (grid_fields(resolution), resolution.panel_stride)
        if key not in grids:
            from .settings import analysis_grid, panel_subset

            if resolution.panel_stride > 1:
                full = self.analysis_grid(replace(resolution, panel_stride=1))
                nodes, weights = panel_subset(*full, resolution.panel_stride)
            else:
                nodes, weights = (np.array(a) for a in analysis_grid(
                    resolution, self.vehicle, self.settings.axle_roughness))
            nodes.flags.writeable = weights.flags.writeable = False
            grids[key] = (nodes, weights)
        return grids[key]

    @cached_property
    def _statics(self):
        from .amplification import statics

        return statics(self)

    def statics(self):
        """Static axle loads and the static reference of every effect (computed once per
        model: each refinement level and the checks use the same; do not mutate it)."""
        return self._statics

    def crossing(self, speed: float, resolution, random: bool = True, subset: int = 0):
        """One :class:`~vbicheck.core.crossing.Crossing` at ``speed`` [m/s] (``subset``:
        :func:`~vbicheck.core.crossing.crossing`)."""
        from .crossing import crossing

        return crossing(self, speed, resolution, random, subset)
