"""Result objects between the analysis and its presentation.

:func:`vbicheck.workflow.run_case` returns a :class:`CaseResult`; the CLI,
the JSON/CSV writers and the report format it and never recompute.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .case.objects import provenance
from .core.amplification import Amplification, EffectResult, Statics
from .core.crossing import Crossing
from .core.settings import Resolution

#: Which load effects every analysis computes (stated in the JSON results and docs/bridges.md).
EFFECT_SET = (
    "every span's mid-span deflection and sagging moment, every interior support's hogging "
    "moment, shear and reaction at every support, and deflection and moment at each "
    "[analysis] section"
)

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd

    from .case import Case
    from .compare import Check



@dataclass(frozen=True, kw_only=True)
class ResultRow(Amplification):
    """Amplification for one speed and one surface.

    The fields of :class:`~vbicheck.core.amplification.Amplification` (DAFs,
    DLCs, maxima, lift-off), plus the attributes below. ``effects`` maps every
    effect name (``deflection:span-1``, ``moment:support-2``, ...) to its
    :class:`~vbicheck.core.amplification.EffectResult` (daf, static,
    max_deterministic, max_rms and the error estimate of its daf).

    Attributes
    ----------
    speed : float
        Vehicle speed. [m/s]
    surface : str
        Surface label.
    roughness_coefficient : float
        Roughness coefficient Sd(Omega0). [m^3]
    error : dict
        Estimated numerical error (absolute) of daf, daf_moment and dlc.
    """

    speed: float
    surface: str
    roughness_coefficient: float
    error: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_amplification(
        cls,
        a: Amplification,
        *,
        speed: float,
        surface: str,
        roughness_coefficient: float,
        error: dict[str, Any],
    ) -> ResultRow:
        values = {f.name: getattr(a, f.name) for f in fields(Amplification)}
        return cls(
            **values,
            speed=float(speed),
            surface=surface,
            roughness_coefficient=float(roughness_coefficient),
            error=error,
        )

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "speed": self.speed,
            "surface": self.surface,
            "roughness_coefficient": self.roughness_coefficient,
        }
        for f in fields(Amplification):
            if f.name == "effects":
                continue
            v = getattr(self, f.name)
            d[f.name] = list(v) if isinstance(v, tuple) else v
        d["error"] = self.error
        d["effects"] = {name: e.to_dict() for name, e in self.effects.items()}
        return d

    def effect(self, name: str) -> EffectResult:
        """The result of effect ``name``."""
        try:
            return self.effects[name]
        except KeyError:
            raise KeyError(f"no effect {name!r}; effects are {', '.join(self.effects)}") from None


@dataclass(frozen=True, eq=False)
class CaseResult:
    """Everything computed for one case.

    Attributes
    ----------
    case : Case
        The validated input.
    bridge_frequencies : tuple of float
        Bridge natural frequencies. [Hz]
    vehicle_frequencies : tuple of float
        Vehicle natural frequencies on a rigid road. [Hz]
    statics : Statics
        Static axle loads [N], max static mid-span deflection [m] and moment [N m]
        of span 1, and the static reference of every effect.
    resolution : Resolution
        Numerical settings used.
    coarse_resolution : Resolution or None
        Numerical settings of the error estimate.
    rows : tuple of ResultRow
        One per speed x surface (speed-major order).
    crossings : dict of float to Crossing
        The histories per speed (random part per unit Sd).
    checks : tuple of Check
        One per provision x speed x surface (x effect).
    verdict : str
        "pass" | "fail" | "incomplete" (:func:`vbicheck.compare.overall_verdict`).
    warnings : tuple of str
        Lift-off and similar validity notes, and those of ``provision_notes``.
    provision_notes : tuple of str
        The warnings (each also in ``warnings``) about the requested provisions
        themselves: superseded editions, values and per-effect allowances to verify
        before signing, which the report says beside each provision's verdict.
    timings : dict of str to float
        Wall-clock seconds of the analysis steps. [s]
    codes_dirs : tuple of Path
        Extra provision folders the checks used (``--codes-dir``).
    refinements : int
        How often the analysis was repeated finer because a margin lay within
        the error estimate (``resolution`` is then the finest run).
    spectrum_crossings : dict of str to dict of float to Crossing
        For surfaces with their own spectrum shape (a measured or tabulated PSD),
        their crossings per speed, by surface label.
    loaded_parts : dict of str to LoadedPart
        Per effect, the loaded part of its influence line (start, end, length [m]) and
        the most axles of the vehicle on it at once [-]
        (:attr:`vbicheck.core.model.Model.loaded_parts`).
    """

    case: Case
    bridge_frequencies: tuple[float, ...]
    vehicle_frequencies: tuple[float, ...]
    statics: Statics
    resolution: Resolution
    coarse_resolution: Resolution | None
    rows: tuple[ResultRow, ...]
    crossings: dict[float, Crossing]
    checks: tuple[Check, ...]
    verdict: str
    warnings: tuple[str, ...] = ()
    provision_notes: tuple[str, ...] = ()
    timings: dict[str, float] = field(default_factory=dict)
    codes_dirs: tuple[Path, ...] = ()
    refinements: int = 0
    spectrum_crossings: dict[str, dict[float, Crossing]] = field(default_factory=dict)
    loaded_parts: dict[str, Any] = field(default_factory=dict)

    def crossing_for(self, speed: float, surface: str | None = None) -> Crossing:
        """The crossing at ``speed`` [m/s], one of the case's speeds, whose random part
        belongs to ``surface`` (its own spectrum shape if it has one, else the case's power
        law). A speed or surface the case does not have is a :class:`KeyError` (as
        :meth:`row`; the nearest speed was returned without a word)."""
        labels = [s.label for s in self.case.surfaces]
        if surface is not None and surface not in labels:
            raise KeyError(f"no surface {surface!r}; the case's are {', '.join(labels)}")
        table = self.spectrum_crossings.get(surface, self.crossings) if surface else self.crossings
        for v in table:
            if np.isclose(v, speed):
                return table[v]
        raise KeyError(f"no crossing at {speed!r} m/s; the case's speeds are "
                       f"{', '.join(f'{v:g}' for v in table)} m/s")

    @property
    def spans(self) -> tuple[float, ...]:
        """Span lengths, left to right. [m]"""
        return tuple(self.case.bridge.spans)

    @property
    def supports(self) -> tuple[float, ...]:
        """Support positions from the left end. [m]"""
        return tuple(float(x) for x in self.case.bridge.supports)

    @property
    def effect_statics(self) -> dict[str, float]:
        """Effect name -> static reference value (m, N m or N)."""
        return dict(self.statics.effects)

    @property
    def frequency_ratio(self) -> float:
        """Vehicle body-bounce to bridge fundamental frequency ratio (paper Section 5.2). [-]"""
        from .properties import frequency_ratio

        return frequency_ratio(self.case.bridge, self.case.vehicle)

    def row(self, speed: float, surface: str) -> ResultRow:
        """The result row of one speed [m/s] and surface label."""
        for r in self.rows:
            if np.isclose(r.speed, speed) and r.surface == surface:
                return r
        raise KeyError(f"no result for speed {speed} and surface {surface!r}")

    @property
    def verdict_reasons(self) -> list[str]:
        """Why the verdict is not "pass" although nothing failed (empty otherwise)."""
        from .compare import incomplete_reasons

        return incomplete_reasons(self.checks, self.case.check.codes,
                                  self.case.speeds_in_kmh)

    def governing_dicts(self) -> list[dict[str, Any]]:
        """The governing check of each provision (valid rows only) and the rows excluded."""
        from .compare import governing

        out = []
        for code, g in governing(self.checks).items():
            out.append({
                "code": code,
                "verdict": g.verdict,
                "check": g.check.to_dict() if g.check is not None else None,
                "reason": g.reason,
                # effects it covers that check.effect left uncompared ("" when none)
                "unchecked": g.unchecked,
                "excluded": [{"speed": c.speed, "surface": c.surface, "effect": c.effect,
                              "verdict": str(c.verdict), "reason": c.reason}
                             for c in g.not_compared],
            })
        return out

    def _resolution_dict(self, res) -> dict:
        """``res.to_dict()`` and ``frequency_nodes``: the quadrature nodes the random part
        evaluates (the resonance bands and the same-track split included)."""
        from .core.settings import analysis_grid

        nodes = analysis_grid(res, self.case.vehicle, self.case.settings.axle_roughness)[0]
        return {**res.to_dict(), "frequency_nodes": int(nodes.size)}

    def to_json_dict(self) -> dict[str, Any]:
        """The JSON results of the public interface (section 3), plus the settings used."""
        c = self.case
        return {
            **provenance(c),
            "bridge": {
                "span": c.bridge.span,
                "spans": list(self.spans),
                "supports": list(self.supports),
                "frequencies_hz": list(self.bridge_frequencies),
                "static_midspan_deflection": self.statics.deflection,
                "static_midspan_moment": self.statics.moment,
                "effects": self.effect_statics,
                "loaded_parts": {name: {"start": p.start, "end": p.end, "length": p.length,
                                        "axles": p.axles}
                                 for name, p in self.loaded_parts.items()},
                "effect_units": dict(self.statics.units),
                "effect_set": EFFECT_SET,
                "sections": list(c.settings.sections),
            },
            "vehicle": {
                "model": c.vehicle.model,
                "frequencies_hz": list(self.vehicle_frequencies),
                "static_axle_loads": list(self.statics.axle_loads),
                "axle_offsets": list(c.vehicle.axle_offsets),
                "axle_labels": list(c.vehicle.labels),
            },
            "settings": {
                "peak_factor": c.settings.peak_factor,
                "axle_roughness": c.settings.axle_roughness,
                "start": c.settings.start,
                "approach_length": c.settings.approach_length,
                "class_value": c.class_value,
                "band": list(c.roughness.band),
                "waviness": c.roughness.waviness,
                **self._resolution_dict(self.resolution),
                "refinements": self.refinements,
                "error_estimate_from": (
                    self._resolution_dict(self.coarse_resolution)
                    if self.coarse_resolution else None
                ),
            },
            "results": [r.to_dict() for r in self.rows],
            "checks": [ch.to_dict() for ch in self.checks],
            "verdict": self.verdict,
            "verdict_reasons": self.verdict_reasons,
            "governing": self.governing_dicts(),
            "warnings": list(self.warnings),
            **({"surface_files": [f.to_dict() for f in c.surface_files],
                "profiles": list(c.profiles)} if c.surface_files else {}),
        }

    def summary_frame(self) -> pd.DataFrame:
        """One row per speed x surface: DAFs, DLCs, maxima, error estimates (SI units),
        then one ``daf <effect>`` column per load effect."""
        import pandas as pd

        records = []
        for r in self.rows:
            rec: dict[str, Any] = {
                "speed": r.speed,
                "surface": r.surface,
                "roughness_coefficient": r.roughness_coefficient,
                "daf": r.daf,
                "daf_moment": r.daf_moment,
            }
            for j, d in enumerate(r.dlc):
                rec[f"dlc_{j + 1}"] = d
            rec.update(
                max_deterministic_deflection=r.max_deterministic_deflection,
                max_rms_deflection=r.max_rms_deflection,
                max_deterministic_moment=r.max_deterministic_moment,
                max_rms_moment=r.max_rms_moment,
            )
            for j, p in enumerate(r.max_rms_axle_force):
                rec[f"max_rms_axle_force_{j + 1}"] = p
            rec["max_rms_body_acceleration"] = r.max_rms_body_acceleration
            rec["lift_off"] = r.lift_off
            rec["error_daf"] = r.error.get("daf")
            rec["error_daf_moment"] = r.error.get("daf_moment")
            for name, e in r.effects.items():
                rec[f"daf {name}"] = e.daf
            records.append(rec)
        return pd.DataFrame.from_records(records)

    def history_frame(self, speed: float, surface: str | None = None) -> pd.DataFrame:
        """Time histories of one crossing: deterministic values and, for a
        surface, the RMS (sigma) of each output. Columns in SI units."""
        import pandas as pd

        cr = self.crossing_for(speed, surface)  # a KeyError for a speed or surface not run
        sd = 0.0
        if surface is not None:
            sd = next(s.coefficient for s in self.case.surfaces if s.label == surface)
        data: dict[str, Any] = {
            "time": cr.time,
            "front_position": cr.front,
            "deflection": cr.deflection,
            "rms_deflection": cr.sigma("deflection:span-1", sd),
            "moment": cr.moment,
            "rms_moment": cr.sigma("moment:span-1", sd),
        }
        for j in range(cr.n_axles):
            name = f"force:axle-{j + 1}"
            data[f"axle_force_{j + 1}"] = cr.history(name)
            data[f"rms_axle_force_{j + 1}"] = cr.sigma(name, sd)
        data["body_acceleration"] = cr.body_acceleration
        data["rms_body_acceleration"] = cr.sigma("acceleration:body", sd)
        for name in self.statics.effects:
            data[name] = cr.history(name)
            data[f"rms {name}"] = cr.sigma(name, sd)
        return pd.DataFrame(data)
