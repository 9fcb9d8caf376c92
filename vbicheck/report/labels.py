"""Label tables of the reports: the words and units printed beside the values.

Plain data (dicts and tuples of strings): the case-file keys with their labels
and units (units from the one table, :mod:`vbicheck.units`), the meaning of each
analysis setting, the figure titles and captions, the validation groups.
"""

from __future__ import annotations

from ..units import typeset, unit_of


def _si(key: str) -> str:
    """The unit of a case-file key from the one unit table (:mod:`vbicheck.units`), typeset."""
    return typeset(unit_of(key))


CASE_KEYS: dict[str, tuple[str, str]] = {
    "bridge.span": ("span L", _si("bridge.span")),
    "bridge.spans": ("spans, from the left end", _si("bridge.spans")),
    "bridge.mass_per_length": ("mass per unit length m", _si("bridge.mass_per_length")),
    "bridge.flexural_rigidity": ("flexural rigidity EI", _si("bridge.flexural_rigidity")),
    "bridge.damping_ratio": ("damping ratio ζ (every mode)", "–"),
    "bridge.modes": ("number of bending modes", "–"),
    "vehicle.model": ("model", ""),
    "vehicle.mass": ("mass", _si("vehicle.mass")),
    "vehicle.stiffness": ("stiffness", _si("vehicle.stiffness")),
    "vehicle.damping": ("damping", _si("vehicle.damping")),
    "vehicle.body_mass": ("body mass", _si("vehicle.body_mass")),
    "vehicle.axle_mass": ("axle mass", _si("vehicle.axle_mass")),
    "vehicle.pitch_inertia": ("body pitch inertia", _si("vehicle.pitch_inertia")),
    "vehicle.axle_spacing": ("axle spacing S", _si("vehicle.axle_spacing")),
    "vehicle.cg_position": ("centre of mass behind front axle a₁ (/S)", "–"),
    "vehicle.axle_masses": ("axle masses, front to rear", _si("vehicle.axle_masses")),
    "vehicle.cg_distance": ("centre of mass behind the front axle", _si("vehicle.cg_distance")),
    "vehicle.axle_positions": ("axle positions behind the front axle",
                               _si("vehicle.axle_positions")),
    "vehicle.fifth_wheel": ("fifth wheel behind the front axle", _si("vehicle.fifth_wheel")),
    "vehicle.groups": ("axles per suspension unit", "–"),
    "vehicle.group_inertia": ("walking-beam pitch inertia", _si("vehicle.group_inertia")),
    "vehicle.suspension_stiffness": ("suspension stiffness", _si("vehicle.suspension_stiffness")),
    "vehicle.suspension_damping": ("suspension damping", _si("vehicle.suspension_damping")),
    "vehicle.tyre_stiffness": ("tyre stiffness", _si("vehicle.tyre_stiffness")),
    "vehicle.tyre_damping": ("tyre damping", _si("vehicle.tyre_damping")),
    "surface.class_value": ("value taken from each class band", ""),
    "surface.band": ("spatial-frequency band Ω", _si("surface.band")),
    "surface.waviness": ("waviness w (PSD exponent)", "–"),
    "analysis.speeds": ("speeds", _si("analysis.speeds")),
    "analysis.peak_factor": ("peak factor κ", "–"),
    "analysis.axle_roughness": ("axle roughness model", ""),
    "analysis.start": ("start of the random part", ""),
    "analysis.approach_length": ("approach length", _si("analysis.approach_length")),
    "analysis.time_step": ("largest time step", _si("analysis.time_step")),
    "analysis.frequency_points": ("spatial-frequency points", "–"),
    "analysis.error_estimate": ("numerical-error estimate", ""),
    "analysis.sections": ("user sections, from the left end", "m"),
    "check.codes": ("provisions checked", ""),
    "check.effect": ("DAF compared with the allowances", ""),
}

AXLE_ROUGHNESS_TEXT = {
    "same-track": "same-track: the rear axle runs in the front axle's wheel path and sees its "
                  "profile delayed by the axle offset (one input with phases e^(−iΩd))",
    "independent": "independent: front and rear profiles statistically independent "
                   "(the paper, Appendix A, Eq. A.2); the variances of the axles add",
}
START_TEXT = {
    "stationary": "stationary: the vehicle enters the bridge in its steady random response on the "
                  "rigid approach road (exact, no start-up transient)",
    "rest": "rest: the random part starts from rest {approach} m before the bridge "
            "(the paper, Section 4.1.2); part of the start-up transient may remain",
}
CLASS_VALUE_TEXT = {
    "upper": "upper limit of each class band (the paper's choice, Section 4.1.2)",
    "mean": "geometric mean of each class band (the ISO 8608 convention)",
    "lower": "lower limit of each class band",
}
EFFECT_TEXT = {
    "auto": "the DAF of each load effect the provision covers (auto)",
    "deflection": "mid-span deflection DAF (the paper's comparison)",
    "moment": "mid-span bending-moment DAF",
    "both": "both the deflection and the bending-moment DAF",
}
VERDICT_TEXT = {"covered": "covered", "exceeded": "exceeded"}

#: Confirmation statuses that need no remark in the summary.
CONFIRMED = {"confirmed", "code text", "confirmed in the code text", "c2"}


#: Every report figure, in report order.
FIGURE_KEYS = ("bridge_elevation", "deterministic_deflection", "rms_deflection", "axle_forces",
               "daf_speed", "code_allowances", "mode_shapes", "effect_daf_speed", "surface_psd")
#: Most mode shapes drawn (the first ones; the caption says when there are more).
MAX_SHAPES = 12
#: The figures only a bridge with the load-effect section gets.
EFFECT_FIGURES = ("bridge_elevation", "mode_shapes", "effect_daf_speed")


FIGURE_TEXT: dict[str, tuple[str, str]] = {
    "surface_psd": (
        "Displacement PSD of the measured profiles",
        "One-sided displacement PSD Gd(n) per cycles/m of each profile file against spatial "
        "frequency n (Welch estimate of the detrended slope: faint line; its 1/12-octave "
        "averages: markers), the ISO 8608 power law fitted over the fit band (solid line, the "
        "first wheel path's in black; its 95 % interval in the legend) and the ISO 8608 class "
        "limits A–H for w = 2 (grey, lettered at the right). Drawn from the files as the "
        "analysis read them (same SHA-256, table below)."),
    "bridge_elevation": (
        "The bridge in elevation",
        "Spans ({spans}) between pinned supports numbered from the left end; a tick marks "
        "every section where a load effect is taken (δ deflection, M bending moment, V shear, "
        "R reaction; S = support)."),
    "mode_shapes": (
        "Mode shapes of the modes used",
        "The bending modes of the bridge model used in the analysis ({modes} modes{more}), "
        "each scaled to a largest magnitude of 1, with its natural frequency; dotted lines "
        "are the supports."),
    "effect_daf_speed": (
        "DAF of every load effect against speed",
        "DAF = max(deterministic + {kappa}·σ) / static (in the effect's sense) of every "
        "computed load effect, one panel per kind, on the roughest surface class without "
        "lift-off ({valid_surface})."),
    "deterministic_deflection": (
        "Deterministic mid-span deflection along the crossing",
        "Mid-span deflection due to the vehicle weight alone (smooth surface), divided by the "
        "maximum static deflection δst = {dst} mm, against the position of the front axle x "
        "divided by the span L = {span} m, one line per speed. The dotted line is the static "
        "maximum."),
    "rms_deflection": (
        "RMS mid-span deflection along the crossing",
        "Standard deviation σ of the random mid-span deflection due to the surface roughness, "
        "divided by δst = {dst} mm, against front-axle position x / L, one panel per speed and "
        "one line per rough surface class (one-sided PSD per rad/m, band {band} rad/m)."),
    "axle_forces": (
        "Axle forces along the crossing",
        "Contact force of each axle divided by its static load, at the highest speed "
        "({speed} m/s), against the axle's own position on the span / L: the deterministic "
        "force (black) and, for every rough surface class, deterministic + {kappa}·σ (solid) "
        "and − {kappa}·σ (dashed); one panel per axle, titled with its static load. The DLC "
        "is the maximum of the upper curve; a lower curve below the red zero line means "
        "lift-off."),
    "daf_speed": (
        "DAF against speed per surface class",
        "DAF of the effect with the least margin ({effect}) = "
        "max(deterministic + {kappa}·σ) / static against vehicle speed, "
        "one line per surface class (compare the paper's Fig. 11), with the allowance of every "
        "checked provision at this bridge (one colour per provision, as in the allowances "
        "figure; named at the right). Hollow "
        "markers are results with lift-off, outside the model's validity: shown, never "
        "governing."),
    "code_allowances": (
        "Code allowances against bridge fundamental frequency",
        "Dynamic allowance of each checked provision (as an amplification factor, 1 + "
        "increment) against the bridge fundamental frequency, drawn only over each provision's "
        "valid range and named at its right end; where two allowances coincide they are drawn "
        "with alternating dashes of both colours. The markers at this bridge's fundamental "
        "frequency f1 = {f1} Hz (side by side about it, one class after another) are its "
        "largest valid DAF ({effect}) per surface class "
        "(over the speeds), named with the class in the legend, and in hollow grey the "
        "larger DAF of a result with lift-off, outside the model's validity, where a class "
        "has one (compare the paper's Fig. 17). A bar of a provision's "
        "colour at f1 is the allowance its checks of that effect use where it is not the "
        "curve's value there (a rule for the effect: a higher mode's frequency, or a length "
        "on a continuous bridge)."),
}

#: The crossing figures of a continuous bridge: positions along the whole bridge in metres
#: with the supports marked (instead of x / L of one span); "mid-span" is that of span 1.
CONTINUOUS_FIGURE_TEXT: dict[str, tuple[str, str]] = {
    "deterministic_deflection": (
        "Deterministic mid-span deflection along the crossing",
        "Deflection at mid-span of span 1 due to the vehicle weight alone (smooth surface), "
        "divided by its maximum static deflection δst = {dst} mm, against the position of "
        "the front axle x along the bridge ({spans}, {length} m long; dotted lines "
        "S1–S{n_supports}: the supports), one line per speed. The dotted horizontal line is "
        "the static maximum."),
    "rms_deflection": (
        "RMS mid-span deflection along the crossing",
        "Standard deviation σ of the random deflection at mid-span of span 1 due to the surface "
        "roughness, divided by δst = {dst} mm, against front-axle position x along the bridge "
        "(dotted lines S1–S{n_supports}: the supports), one panel per speed and one line per "
        "rough surface class (one-sided PSD per rad/m, band {band} rad/m)."),
    "axle_forces": (
        "Axle forces along the crossing",
        "Contact force of each axle divided by its static load, at the highest speed "
        "({speed} m/s), against the axle's own position x along the bridge (dotted lines "
        "S1–S{n_supports}: the supports): the deterministic force (black) and, for every rough "
        "surface class, deterministic + {kappa}·σ (solid) and − {kappa}·σ (dashed); one panel "
        "per axle, titled with its static load. The DLC is the maximum of the upper curve; a "
        "lower curve below the red zero line means lift-off."),
}


VALIDATION_GROUPS: dict[str, tuple[str, str]] = {
    "closed form": (
        "Closed forms",
        "Exact solutions the numerics must reproduce to discretisation accuracy: beam "
        "frequencies, static deflections and moments, and the moving constant force "
        "(Frýba's modal series)."),
    "paper": (
        "The paper's published numbers",
        "Values printed in the reference paper (method notes, Section 3). The paper prints two "
        "or three digits and reads several values off its own figures, so the tolerance is "
        "±3 % or ±0.02, whichever is larger. A documented deviation is a published number this "
        "implementation does not reproduce, with the reason."),
    "invariant": (
        "Invariants",
        "Properties every correct result has: σ ∝ √Sd, a smooth surface gives σ = 0, a "
        "crawling vehicle gives DAF → 1."),
    "Monte Carlo": (
        "Monte Carlo agreement",
        "The spectral σ against the standard deviation of a seeded ensemble of time-domain "
        "runs over random profiles from the same one-sided PSD; the tolerance is z standard "
        "errors of a standard deviation, z/√(2N), z = 3 or the quantile that keeps a false "
        "alarm over all the points compared at 1 %."),
}
STATUS_TEXT = {"pass": "pass", "fail": "FAIL", "documented deviation": "documented deviation"}

