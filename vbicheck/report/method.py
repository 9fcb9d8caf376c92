"""The method text that depends on what was run, generated from the result (pure).

The report, the README and the JSON must never disagree about the numerics,
so no sentence about them is written by hand: the modes, time step and
frequency points are those of ``result.resolution``, and the companion run
of the error estimate is described from ``result.coarse_resolution`` (its
actual modes, step and points, and their ratios to the main run).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..limits import ERROR_FLOOR
from .numbers import fixed, general, sci

#: how a setting the case file leaves out is chosen (docs/method.md section 5), as Section 2
#: and the Method section both say it
CHOSEN = {"modes": "chosen from the physics", "time step": "chosen from the physics",
          "frequency points": "chosen from the band and the modes' damping"}


def _given(doc: Mapping[str, Any], key: str) -> bool:
    section = doc.get("analysis") if isinstance(doc, Mapping) else None
    return isinstance(section, Mapping) and section.get(key) is not None


def resolution_text(result: Any) -> dict[str, str]:
    """Sentences on the main run's modes, step and frequency points, and where each came from.

    Returns ``modes``, ``time_step``, ``frequency_points`` (value with unit) and
    ``origin`` (one sentence).
    """
    res = result.resolution
    c = result.case
    doc = c.document if isinstance(c.document, Mapping) else {}
    bridge_doc = doc.get("bridge") if isinstance(doc, Mapping) else None
    # [bridge] modes or a damping_ratio list of one ratio per mode (case.bridge.modes)
    modes_given = c.bridge.modes is not None or (
        isinstance(bridge_doc, Mapping) and bridge_doc.get("modes") is not None)
    origin = []
    for what, given in (("modes", modes_given), ("time step", _given(doc, "time_step")),
                        ("frequency points", _given(doc, "frequency_points"))):
        origin.append(f"{what} {'from the case file' if given else CHOSEN[what]}")
    return {
        "modes": str(res.modes),
        "time_step": f"{fixed(res.time_step, 2, scale=1e3)} ms",
        "frequency_points": str(res.frequency_points),
        "band": f"{general(res.band[0], 4)}–{general(res.band[1], 4)} rad/m",
        "origin": "; ".join(origin),
    }


def error_estimate_text(result: Any) -> str:
    """How the numerical-error estimate was obtained, from the companion run actually made.

    ``"… repeated with 3 modes (2 fewer), a 5.94 ms step (1.19 times the 4.97 ms step) and
    91 frequency points (0.50 times the 183) …"``, or the sentence that no estimate was made.
    """
    res = result.resolution
    cr = getattr(result, "coarse_resolution", None)
    if cr is None:
        return ("No numerical-error estimate was made (analysis.error_estimate = false): "
                "no companion run.")
    parts = []
    fewer = res.modes - cr.modes
    parts.append(f"{cr.modes} mode{'s' if cr.modes != 1 else ''}"
                 + (f" ({fewer} fewer)" if fewer > 0 else " (the same)" if fewer == 0 else
                    f" ({-fewer} more)"))
    if res.time_step > 0:
        ratio = cr.time_step / res.time_step
        parts.append(f"a {fixed(cr.time_step, 2, scale=1e3)} ms step ("
                     + ("the same" if abs(ratio - 1) < 5e-3 else
                        f"{fixed(ratio, 2)} times the {fixed(res.time_step, 2, scale=1e3)} ms "
                        "step") + ")")
    if res.frequency_points > 0:
        ratio = cr.frequency_points / res.frequency_points
        parts.append(f"{cr.frequency_points} frequency points ("
                     + ("the same" if cr.frequency_points == res.frequency_points else
                        f"{fixed(ratio, 2)} times the {res.frequency_points}") + ")")
    listing = ", ".join(parts[:-1]) + " and " + parts[-1] if len(parts) > 1 else parts[0]
    refined = int(getattr(result, "refinements", 0) or 0)
    why = ""
    if refined:
        why = (f" A check's margin lay within the first run's error estimate, so the analysis "
               f"was refined {refined} time{'s' if refined > 1 else ''} (each time twice the "
               "frequency points, the step divided by 1.5 or shorter where the highest mode "
               "needs it, and two more modes unless the case fixes them); the run before the "
               "last refinement is the companion.")
    from ..core.settings import companion_drop, companions

    # the companions the workflow ran (settings.companions), not a restatement of its rule
    ran = dict(companions(res, result.case.bridge, coarse=False))
    drop = companion_drop(result.case.bridge.n_spans)
    sides = [side for kind, side in (("modes", "fewer"), ("more", "more")) if kind in ran]
    if sides:
        truncation = (f"{drop} modes " + f" and {drop} ".join(sides)
                      + (", the two differences added" if len(sides) > 1 else ""))
        modes = (f" For every DAF the mode truncation ({truncation}) and the time step (1.5 "
                 "times it) are also each measured alone, on every fourth frequency panel "
                 "against the same panels of the main run, and added, so that the sources of "
                 "error cannot cancel.")
    else:
        modes = (" For every DAF the time step is also measured alone (1.5 times it, on every "
                 "fourth frequency panel against the same panels of the main run) and added, "
                 "so that the sources of error cannot cancel.")
    return (f"The analysis was repeated with {listing}; the difference of every DAF and DLC "
            "from the main run is reported as its numerical-error estimate (absolute, in "
            f"units of the factor; never below {sci(ERROR_FLOOR, 1)} of the DAF)." + modes
            + why)


def _nodes_text(result: Any) -> str:
    """The quadrature nodes actually evaluated, when the resonance bands or the same-track
    split add to the frequency points."""
    from ..core.settings import analysis_grid

    res, c = result.resolution, result.case
    nodes = analysis_grid(res, c.vehicle, c.settings.axle_roughness)[0].size
    if nodes == res.frequency_points:
        return ""
    bands = len(res.dense_bands)
    return (f", {nodes} quadrature nodes with "
            + (f"{bands} denser band{'s' if bands != 1 else ''} where a lightly damped mode "
               "resonates" if bands else "")
            + (" and " if bands and c.settings.axle_roughness == "same-track" else "")
            + ("panels split for the axles' phase" if c.settings.axle_roughness == "same-track"
               else ""))


def method_context(result: Any) -> dict[str, Any]:
    """The generated parts of the Method section."""
    c = result.case
    st = c.settings
    spans = tuple(getattr(result, "spans", None) or ())
    n_spans = len(spans) if spans else 1
    res = resolution_text(result)
    v = c.vehicle
    return {
        # the case's own vehicle (it named the sprung mass, quarter car and half car whatever
        # the case held, a tractor-semitrailer or a convoy too)
        "vehicle": (f"{v.model.replace('-', ' ')}, {v.n_dof} degree{'s' if v.n_dof != 1 else ''}"
                    f" of freedom and {v.n_axles} axle{'s' if v.n_axles != 1 else ''}"),
        "peak_factor": general(st.peak_factor, 3),
        "band": f"{general(c.roughness.band[0], 4)}–{general(c.roughness.band[1], 4)}",
        "waviness": general(c.roughness.waviness, 3),
        "axle_roughness": st.axle_roughness,
        "start": st.start,
        "continuous": n_spans > 1,
        "spans": ", ".join(general(s, 4) for s in spans) if spans else general(c.bridge.span, 4),
        "n_spans": n_spans,
        "resolution": res,
        "accuracy": (f"The analysis used {res['modes']} bridge modes, a largest time step of "
                     f"{res['time_step']} and {res['frequency_points']} spatial-frequency "
                     f"points over {res['band']} ({res['origin']}; Section 2)"
                     f"{_nodes_text(result)}. "
                     + error_estimate_text(result)),
    }


__all__ = ["CHOSEN", "error_estimate_text", "method_context", "resolution_text"]
