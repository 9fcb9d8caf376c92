"""The report's template context: a pure function of the result.

:func:`build_context` turns a :class:`~vbicheck.results.CaseResult` (plus the
derived properties of :func:`vbicheck.properties.case_properties`, the
provision metadata, the library versions, the date and the rendered figures)
into plain dicts, lists and strings: every number is rounded and given its
unit here, every check carries its citation, and the templates only place
what they are given. Nothing here recomputes the analysis, reads a file,
looks at the clock or the environment.

Strings from the case file are returned as ordinary ``str`` and escaped by
the template engine (autoescape); only the SVG of the figures that vbicheck
drew itself is marked safe (:class:`markupsafe.Markup`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from pathlib import PurePath
from typing import Any

from markupsafe import Markup

from .. import __version__
from ..limits import ERROR_FLOOR
from ..properties import bounce_text
from ..units import key_of, typeset, unit_of
from ..verdicts import CheckVerdict
from .bridge_context import effect_context, has_effect_section, spans_of
from .labels import (
    AXLE_ROUGHNESS_TEXT,
    CASE_KEYS,
    CLASS_VALUE_TEXT,
    CONTINUOUS_FIGURE_TEXT,
    EFFECT_FIGURES,
    EFFECT_TEXT,
    FIGURE_KEYS,
    FIGURE_TEXT,
    MAX_SHAPES,
    START_TEXT,
)
from .method import CHOSEN, error_estimate_text, method_context
from .numbers import NA, error_text, fixed, general, sci, speed_label
from .project import document_control
from .records import (
    FigureInput,
    ProvisionInfo,
    ReportEnvironment,
    roughest_valid_surface,
    speeds_in_kmh,
)
from .surface_context import surface_context
from .verdict_context import (
    check_groups,
    check_matrix,
    check_rows,
    compared_effect,
    effect_label,
    provision_rows,
    verdict_context,
    weaker_checks,
)


def _doc_get(doc: Mapping[str, Any], dotted: str) -> Any:
    cur: Any = doc
    for part in dotted.split("."):
        if not isinstance(cur, Mapping) or part not in cur:
            return None
        cur = cur[part]
    return cur


def _value_text(value: Any) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int | float):
        return general(value, 6)
    if isinstance(value, list | tuple):
        return ", ".join(_value_text(v) for v in value)
    if value is None:
        return NA
    return str(value)


def _input_row(doc: Mapping[str, Any], key: str, value: Any, *, note: str = "") -> dict[str, str]:
    label, unit = CASE_KEYS.get(key, (key.split(".")[-1].replace("_", " "), ""))
    given = _doc_get(doc, key) is not None
    return {"key": key, "label": label, "value": _value_text(value), "unit": unit,
            "source": "case file" if given else "default", "note": note}


#: Per-axle keys: a list of them is labelled "front to rear" (never "front, rear").
_PER_AXLE = frozenset({"axle_positions", "suspension_stiffness", "suspension_damping",
                       "tyre_stiffness", "tyre_damping", "axle_masses", "groups",
                       "group_inertia"})


def _vehicle_label(key: str, value: Any) -> tuple[str, str]:
    """Label and unit of a vehicle key at any depth (``vehicles[1].trailer.body_mass``):
    the label of its last part, the unit from the one unit table (:mod:`vbicheck.units`);
    a number without a unit is dimensionless (``–``)."""
    name = key_of(key)
    label, unit = CASE_KEYS.get(f"vehicle.{name}", (name.replace("_", " "), ""))
    if ".trailer." in f".{key}":
        # a semitrailer's positions are measured behind its own front end (the kingpin at
        # trailer.fifth_wheel behind it), not behind the vehicle's front axle: the axles
        # table, measured from the front axle, gave other numbers (a tester's finding)
        label = label.replace("behind the front axle", "behind the trailer's front end")
        if name == "fifth_wheel":  # the trailer's half of it: its kingpin
            label = "kingpin (fifth wheel) behind the trailer's front end"
    unit = unit or typeset(unit_of(name))
    numbers = value if isinstance(value, list | tuple) else [value]
    if not unit and numbers and all(isinstance(v, int | float) and not isinstance(v, bool)
                                    for v in numbers):
        unit = "–"
    if name in _PER_AXLE and isinstance(value, list | tuple) and len(value) > 1:
        label = label.split(" (")[0].split(",")[0] + ", front to rear"
    return label, unit


def _preset_of(table: Mapping[str, Any]) -> Any:
    """The library vehicle a vehicle table names (``preset = "ID"``), or None."""
    pid = table.get("preset")
    if not isinstance(pid, str):
        return None
    try:
        from ..vehicles.library import presets
    except ImportError:  # pragma: no cover
        return None
    return presets().get(pid)


def _preset_note(p: Any) -> str:
    """What a checker needs to trace a library vehicle: its name, source and mark."""
    src = p.data.source
    return f"library vehicle “{p.data.name}”; source: {src.citation}; {src.status} [{src.mark}]"


def _table_rows(prefix: str, given: Mapping[str, Any], values: Mapping[str, Any],
                preset: Any, from_preset: Mapping[str, Any], part: str = ""
                ) -> list[dict[str, str]]:
    """One row per key of a vehicle table, nested tables (``tractor``, ``trailer``) key by
    key: "case file" for what the case file gave, "from preset ID" for what it took from
    the library vehicle it names (the value the preset has), "default" otherwise."""
    rows = []
    for name, value in values.items():
        key = f"{prefix}.{name}"
        sub = given.get(name) if isinstance(given, Mapping) else None
        lib = from_preset.get(name) if isinstance(from_preset, Mapping) else None
        if isinstance(value, Mapping):
            rows += _table_rows(key, sub if isinstance(sub, Mapping) else {}, value, preset,
                                lib if isinstance(lib, Mapping) else {}, f"{name}: ")
            continue
        label, unit = _vehicle_label(key, value)
        if sub is None:
            source = "default"
        elif preset is not None and lib is not None and lib == sub:
            source = f"from preset {preset.id}"
        else:
            source = "case file"
        rows.append({"key": key, "label": part + label, "value": _value_text(value),
                     "unit": unit, "source": source, "note": ""})
    return rows


def _member_rows(prefix: str, table: Mapping[str, Any], model: str,
                 params: Mapping[str, Any]) -> list[dict[str, str]]:
    """The rows of one vehicle table: its preset (id, source, mark), model and keys."""
    p = _preset_of(table)
    lib = p.table if p is not None else {}
    rows = []
    if p is not None:
        rows.append({"key": f"{prefix}.preset", "label": "library vehicle (preset)",
                     "value": p.id, "unit": "", "source": "case file",
                     "note": _preset_note(p)})
    rows += _table_rows(prefix, table, {"model": model}, p, lib)
    rows += _table_rows(prefix, table, {k: v for k, v in params.items() if k != "model"},
                        p, lib)
    return rows


def _preset_ids(doc: Mapping[str, Any]) -> list[str]:
    """The library-vehicle ids the case file names, in order (``[vehicle]`` or each
    ``[[vehicles]]`` member)."""
    tables = [doc.get("vehicle")] + list(doc.get("vehicles") or []) \
        if isinstance(doc.get("vehicles") or [], list) else [doc.get("vehicle")]
    ids = [t.get("preset") for t in tables if isinstance(t, Mapping)]
    return list(dict.fromkeys(i for i in ids if isinstance(i, str)))


def _library_vehicles(doc: Mapping[str, Any]) -> list[dict[str, str]]:
    """The library vehicles the case names, for the audit trail: id, name, citation,
    status and mark."""
    out = []
    for pid in _preset_ids(doc):
        p = _preset_of({"preset": pid})
        if p is not None:
            src = p.data.source
            out.append({"id": p.id, "name": p.data.name, "citation": src.citation,
                        "status": src.status, "mark": src.mark})
    return out


def _vehicle_rows(doc: Mapping[str, Any], vehicle: Any) -> list[dict[str, str]]:
    """The Vehicle inputs, keyed as the case file names them: ``vehicle.…`` for one vehicle,
    ``vehicles[i].…`` (with ``gap`` and ``repeat``) per member of a convoy."""
    params = getattr(vehicle, "parameters", {}) or {}
    members = doc.get("vehicles")
    if vehicle.model != "convoy" or not isinstance(members, list):
        table = doc.get("vehicle") if isinstance(doc.get("vehicle"), Mapping) else {}
        return _member_rows("vehicle", table, vehicle.model, params)
    resolved = list(params.get("vehicles") or [])
    rows = [{"key": "vehicles", "label": "convoy members in the case file",
             "value": str(len(members)), "unit": "–", "source": "case file",
             "note": f"{len(resolved)} vehicles after repeat, front first"}]
    first = 0
    for i, m in enumerate(members):
        m = m if isinstance(m, Mapping) else {}
        member = resolved[first] if first < len(resolved) else {}
        model = str(m.get("model", member.get("model", "")))
        prefix = f"vehicles[{i}]"
        rows += _member_rows(prefix, m, model, member)
        repeat = m.get("repeat", 1)
        if m.get("gap") is not None:
            rows.append({"key": f"{prefix}.gap", "label": "clear gap to the vehicle ahead",
                         "value": _value_text(m["gap"]), "unit": typeset(unit_of("gap")),
                         "source": "case file", "note": "rear axle ahead to front axle"})
        rows.append({"key": f"{prefix}.repeat", "label": "copies of this vehicle",
                     "value": _value_text(repeat), "unit": "–",
                     "source": "case file" if "repeat" in m else "default",
                     "note": "each gap behind the one ahead" if repeat != 1 else ""})
        first += repeat if isinstance(repeat, int) else 1
    return rows


def _bridge_line(result: Any) -> str:
    """The bridge in one line: supports and spans, f1 and the static deflection (of each
    span of a continuous bridge, as its effect is named)."""
    b = result.case.bridge
    f1 = f"f1 = {fixed(result.bridge_frequencies[0], 2)} Hz"
    if b.n_spans == 1:
        return (f"simply supported, span {general(b.span, 4)} m, {f1}, "
                f"δst = {fixed(result.statics.deflection, 3, scale=1e3)} mm")
    spans = " + ".join(general(x, 4) for x in b.spans)
    defl = [f"{fixed(result.statics.effects[f'deflection:span-{k}'], 3, scale=1e3)}"
            for k in range(1, b.n_spans + 1)
            if f"deflection:span-{k}" in result.statics.effects]
    line = f"continuous over {b.n_spans} spans, {spans} = {general(b.length, 4)} m, {f1}"
    return line + (f", δst per span = {' / '.join(defl)} mm" if defl else "")


def _short(text: str, limit: int = 90) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _inputs(result: Any, props: Mapping[str, Any]) -> list[dict[str, Any]]:
    c = result.case
    doc = c.document if isinstance(c.document, Mapping) else {}
    b = c.bridge
    res = result.resolution
    bridge_rows = [
        _input_row(doc, "bridge.span", b.span) if b.n_spans == 1
        else _input_row(doc, "bridge.spans", list(b.spans),
                        note=f"supports at {', '.join(general(x, 4) for x in b.supports)} m"),
        _input_row(doc, "bridge.mass_per_length", b.mass_per_length),
        _input_row(doc, "bridge.flexural_rigidity", b.flexural_rigidity),
        _input_row(doc, "bridge.damping_ratio", b.damping_ratio),
        _input_row(doc, "bridge.modes", res.modes,
                   note="" if b.modes is not None else "chosen from the frequencies in play"),
    ]
    vehicle_rows = _vehicle_rows(doc, c.vehicle)
    surface_rows = []
    for s in c.surfaces:
        surface_rows.append({"key": "surface", "label": f"surface “{s.label}”: Sd(Ω₀)",
                             "value": sci(s.coefficient, 3), "unit": "m³",
                             "source": "case file", "note": "smooth: no random part"
                             if s.coefficient == 0 else ""})
    surface_rows += [
        _input_row(doc, "surface.class_value", c.class_value,
                   note=CLASS_VALUE_TEXT.get(c.class_value, "")),
        _input_row(doc, "surface.band", list(c.roughness.band)),
        _input_row(doc, "surface.waviness", c.roughness.waviness),
    ]
    st = c.settings
    speeds_key = "analysis.speeds"
    speeds_row = _input_row(doc, speeds_key, list(c.speeds))
    if _doc_get(doc, "analysis.speeds_kmh") is not None:
        speeds_row["source"] = "case file (km/h)"
    speeds_row["value"] = ", ".join(general(v, 5) for v in c.speeds)
    analysis_rows = [
        speeds_row,
        _input_row(doc, "analysis.peak_factor", st.peak_factor),
        _input_row(doc, "analysis.axle_roughness", st.axle_roughness),
        _input_row(doc, "analysis.start", st.start),
        _input_row(doc, "analysis.approach_length", st.approach_length,
                   note="" if st.start == "rest" else "not used with start = stationary"),
        _input_row(doc, "analysis.time_step", res.time_step,
                   note="" if st.time_step is not None else CHOSEN["time step"]),
        _input_row(doc, "analysis.frequency_points", res.frequency_points,
                   note="" if st.frequency_points is not None else CHOSEN["frequency points"]),
        _input_row(doc, "analysis.error_estimate", st.error_estimate),
    ]
    analysis_rows[5]["value"] = general(res.time_step, 4)
    if st.sections:
        analysis_rows.append(_input_row(doc, "analysis.sections", list(st.sections),
                                        note="deflection and moment computed there too"))
    check_inputs = [
        _input_row(doc, "check.codes", list(c.check.codes)),
        _input_row(doc, "check.effect", c.check.effect),
    ]
    return [
        {"title": "Bridge", "rows": bridge_rows},
        {"title": "Vehicle", "rows": vehicle_rows},
        {"title": "Surface", "rows": surface_rows},
        {"title": "Analysis", "rows": analysis_rows},
        {"title": "Check", "rows": check_inputs},
    ]


def _settings(result: Any, props: Mapping[str, Any]) -> list[dict[str, str]]:
    c = result.case
    st = c.settings
    res = result.resolution
    fb = props.get("bridge", {}).get("frequencies_hz") or list(result.bridge_frequencies)
    lo, hi = c.roughness.band
    out = [
        {"name": "axle roughness", "value": st.axle_roughness,
         "meaning": AXLE_ROUGHNESS_TEXT.get(st.axle_roughness, st.axle_roughness)},
        {"name": "start of the random part", "value": st.start,
         "meaning": START_TEXT.get(st.start, st.start).format(
             approach=general(st.approach_length, 4))},
        {"name": "peak factor κ", "value": general(st.peak_factor, 3),
         "meaning": f"DAF = max over time of (deterministic + {general(st.peak_factor, 3)}·σ) "
                    "/ static, both in the effect's sense; σ is the standard deviation of the "
                    "random part"},
        {"name": "class values", "value": c.class_value,
         "meaning": CLASS_VALUE_TEXT.get(c.class_value, c.class_value)},
        {"name": "band", "value": f"{general(lo, 4)} – {general(hi, 4)} rad/m",
         "meaning": "the roughness variance is integrated over this band of angular spatial "
                    f"frequency only (wavelengths {general(2 * math.pi / hi, 3)} m to "
                    f"{general(2 * math.pi / lo, 4)} m)"},
        {"name": "modes", "value": str(res.modes),
         "meaning": f"bridge bending modes in the model, up to {fixed(fb[-1], 1)} Hz"
         if fb else "bridge bending modes in the model"},
        {"name": "time step", "value": f"{fixed(res.time_step, 2, scale=1e3)} ms",
         "meaning": "largest step of the exponential integrator; step boundaries fall on the "
                    "instants an axle enters or leaves the span"},
        {"name": "frequency points", "value": str(res.frequency_points),
         "meaning": "quadrature points of the spectral integral over the band (Gauss-Legendre "
                    "on log-spaced panels)"},
    ]
    out.append({"name": "numerical error",
                "value": "estimated" if result.coarse_resolution is not None else "not estimated",
                "meaning": error_estimate_text(result)})
    return out


def _axle_dofs(vehicle: Any) -> dict[str, str]:
    """The name of each degree of freedom a tyre acts on directly (an axle's unsprung mass,
    a walking-beam group's bounce or pitch) -> the axles it carries, numbered as the Axles
    table and Figure 4 number them (1-based, front first, through a convoy): "axle 4",
    "axles 3–5". A vehicle (or convoy member) with no more degrees of freedom than axles,
    such as a sprung mass, has none: its DOFs are its body, not axles."""
    from ..core.vehicle import contact_matrix

    out: dict[str, str] = {}
    dof0 = axle0 = 0
    for member in getattr(vehicle, "members", ()) or (vehicle,):
        n_dof, n_axles = len(member.dof_names), member.n_axles
        if n_dof > n_axles:
            t = contact_matrix(member)
            for d in range(n_dof):
                axles = [axle0 + j + 1 for j in range(n_axles) if t[j, d] != 0]
                if axles:
                    out[vehicle.dof_names[dof0 + d]] = _axles_text(axles)
        dof0, axle0 = dof0 + n_dof, axle0 + n_axles
    return out


def _mode_part(dominant: str, axle_of: Mapping[str, str]) -> str:
    """The part a vehicle mode's energy is mostly in, with the axles it carries as the Axles
    table numbers them (:func:`_axle_dofs`): "trailer axle 2 (axle 4)"; not where the name
    gives those numbers already ("tractor axle 1", "tractor group 2-3 bounce" on axles
    2–3; a convoy's vehicle number, "2: ", is not an axle's)."""
    where = axle_of.get(dominant, "")
    if not where or _axle_numbers(dominant.split(": ")[-1]) == _axle_numbers(where):
        return dominant
    return f"{dominant} ({where})"


def _axle_numbers(text: str) -> set[int]:
    """The whole numbers in ``text``, a range "2-3" or "2–3" as each number in it."""
    out: set[int] = set()
    for lo, hi in re.findall(r"(\d+)(?:\s*[-–]\s*(\d+))?", text):
        out.update(range(int(lo), int(hi or lo) + 1))
    return out


def _axles_text(axles: list[int]) -> str:
    """``[4]`` -> "axle 4", ``[3, 4, 5]`` -> "axles 3–5", ``[2, 4]`` -> "axles 2, 4"."""
    if len(axles) == 1:
        return f"axle\u00a0{axles[0]}"
    if axles == list(range(axles[0], axles[-1] + 1)):
        return f"axles\u00a0{axles[0]}–{axles[-1]}"
    return "axles\u00a0" + ", ".join(map(str, axles))


def _derived(result: Any, props: Mapping[str, Any]) -> dict[str, Any]:
    pb = props.get("bridge", {})
    pv = props.get("vehicle", {})
    freqs = pb.get("frequencies_hz") or list(result.bridge_frequencies)
    damping = pb.get("damping_ratios") or [None] * len(freqs)
    bridge_modes = [{"mode": str(i + 1), "f": fixed(f, 3), "omega": fixed(2 * math.pi * f, 2),
                     "zeta": fixed(z, 3)}
                    for i, (f, z) in enumerate(zip(freqs, damping, strict=False))]
    vf = pv.get("frequencies_hz") or list(result.vehicle_frequencies)
    vehicle_modes = []
    by_energy = pv.get("dominant_parts") or []  # properties.vehicle_modes
    axle_of = _axle_dofs(result.case.vehicle)
    for i, f in enumerate(vf):
        dominant = _mode_part(str(by_energy[i]) if i < len(by_energy) else NA, axle_of)
        vehicle_modes.append({"mode": str(i + 1), "f": fixed(f, 3),
                              "omega": fixed(2 * math.pi * f, 2), "dominant": dominant})
    offsets = list(pv.get("axle_offsets") or result.case.vehicle.axle_offsets)
    labels = list(pv.get("axle_labels") or result.case.vehicle.labels)
    loads = list(result.statics.axle_loads)
    axles = [{"axle": str(j + 1), "label": labels[j] if j < len(labels) else "",
              "offset": fixed(d, 2), "load": fixed(p, 2, scale=1e-3)}
             for j, (d, p) in enumerate(zip(offsets, loads, strict=False))]
    ratio = props.get("frequency_ratio", None)
    # which vehicle mode the ratio takes (the body bounce: of the modes mostly in the bodies,
    # the one carrying most of a heave of the vehicle, core.vehicle.body_mode), named as
    # the vehicle-modes table names it, with any mode as close (properties.bounce_text)
    body = ""
    k = pv.get("body_mode")
    if ratio is not None and isinstance(k, int) and 1 <= k <= len(vehicle_modes):
        named = [m["dominant"] if m["dominant"] != NA else "" for m in vehicle_modes]
        body = bounce_text({**pv, "dominant_parts": named})
    return {
        "body_mode": body,
        "bridge_modes": bridge_modes,
        "vehicle_modes": vehicle_modes,
        "axles": axles,
        "total_weight": fixed(sum(loads), 2, scale=1e-3),
        "static_deflection": fixed(result.statics.deflection, 3, scale=1e3),
        "static_moment": fixed(result.statics.moment, 1, scale=1e-3),
        "frequency_ratio": fixed(ratio, 3) if ratio is not None else NA,
        "f1": fixed(freqs[0], 3) if freqs else NA,
    }


def _analysis_warnings(result: Any) -> list[str]:
    """The result's warnings without those about the provisions themselves, which page 1
    shows beside each provision's verdict: told apart by what made them (the workflow
    records them as ``provision_notes`` where it makes them), not by how they read. A
    result without that record keeps every warning here (none is hidden)."""
    beside = set(getattr(result, "provision_notes", ()))
    return [w for w in result.warnings if w not in beside]


def _results(result: Any, *, kmh: bool = False) -> dict[str, Any]:
    rows = []
    n_axles = max((len(r.dlc) for r in result.rows), default=0)
    continuous = len(spans_of(result)) > 1  # positions in metres along the whole bridge
    for r in result.rows:
        err = r.error or {}
        dlc_err = err.get("dlc") or []
        rows.append({
            "speed": general(r.speed, 4),
            "speed_kmh": fixed(r.speed * 3.6, 0) if kmh else "",
            "surface": r.surface,
            "sd": sci(r.roughness_coefficient, 2),
            "daf": fixed(r.daf, 3),
            "daf_error": error_text(err.get("daf")),
            "daf_moment": fixed(r.daf_moment, 3),
            "daf_moment_error": error_text(err.get("daf_moment")),
            "dlc": [fixed(d, 3) for d in r.dlc],
            "dlc_error": error_text(max(dlc_err)) if dlc_err else NA,
            "max_det_deflection": fixed(r.max_deterministic_deflection, 3, scale=1e3),
            "max_rms_deflection": fixed(r.max_rms_deflection, 3, scale=1e3),
            "position_max_rms": (fixed(r.position_of_max_rms_deflection, 1) if continuous else
                                 fixed(r.position_of_max_rms_deflection / result.case.bridge.span,
                                       2)) if r.max_rms_deflection > 0 else NA,
            "max_det_moment": fixed(r.max_deterministic_moment, 1, scale=1e-3),
            "max_rms_moment": fixed(r.max_rms_moment, 1, scale=1e-3),
            "max_rms_axle_force": [fixed(p, 2, scale=1e-3) for p in r.max_rms_axle_force],
            "max_rms_body_acceleration": fixed(r.max_rms_body_acceleration, 3),
            "min_contact_force": [fixed(p, 1, scale=1e-3) for p in r.min_contact_force],
            "lift_off": bool(r.lift_off),
        })
    # the largest DAF compared with an allowance in a valid row, with its effect; without
    # checks the largest mid-span deflection DAF of the valid rows (a lift-off row's DAF,
    # or one of an effect not compared, is never the case's "largest DAF")
    compared = [c for c in result.checks if c.allowance is not None
                and c.verdict != CheckVerdict.INVALID]
    valid = [r for r in result.rows if not r.lift_off]
    n_spans = len(spans_of(result))
    if compared:
        top = max(compared, key=lambda c: c.daf)
        max_daf, max_at = top.daf, (top.speed, top.surface,
                                    effect_label(str(top.effect), n_spans))
    elif valid:
        top_row = max(valid, key=lambda r: r.daf)
        max_daf, max_at = top_row.daf, (top_row.speed, top_row.surface,
                                        effect_label("deflection:span-1", n_spans))
    else:
        max_daf, max_at = None, None
    return {
        "n_axles": n_axles,
        "axle_numbers": [str(j + 1) for j in range(n_axles)],
        # more than three axles: their DLCs and forces in one cell each (nine columns of
        # them broke every header into letters)
        "axles_in_one": n_axles > 3,
        "span_note": " span 1" if continuous else "",
        "rows": rows,
        "max_daf": fixed(max_daf, 3) if max_at else NA,
        "max_daf_at": (f"{speed_label(max_at[0], kmh)}, {max_at[1]}, {max_at[2]}"
                       if max_at else NA),
        "kmh": kmh,
        "position_head": "at x [m]" if continuous else "at x/L",
        "position_note": ("the front-axle position x from the left end" if continuous
                          else "the front-axle position divided by the span L"),
        "error_estimated": result.coarse_resolution is not None,
        "error_floor": sci(ERROR_FLOOR, 1),
        "warnings": _analysis_warnings(result),
    }


def figure_keys(result: Any, *, has_curves: bool) -> list[str]:
    """The figures a result gets, in order: the RMS figure needs a rough surface, the
    code-allowance figure at least one provision curve, the elevation, mode shapes and DAF
    per effect a bridge with the load-effect section, the PSD of measured profiles a case
    with ``[surface] profiles``."""
    rough = any(s.coefficient > 0 for s in result.case.surfaces)
    effects = has_effect_section(result)
    # the PSD of measured profiles opens the list: it is drawn in Section 2 (Surface)
    surface = ["surface_psd"] if getattr(result.case, "profiles", ()) else []
    return surface + [k for k in FIGURE_KEYS
                      if k != "surface_psd"
                      and not (k == "rms_deflection" and not rough)
                      and not (k == "code_allowances" and not has_curves)
                      and not (k in EFFECT_FIGURES and not effects)]


def _figures(result: Any, figures: Sequence[FigureInput]) -> list[dict[str, Any]]:
    c = result.case
    values = {
        "dst": fixed(result.statics.deflection, 3, scale=1e3),
        "span": general(c.bridge.span, 4),
        "band": f"{general(c.roughness.band[0], 4)}–{general(c.roughness.band[1], 4)}",
        "speed": general(max(c.speeds), 4),
        "kappa": general(c.settings.peak_factor, 3),
        "f1": fixed(result.bridge_frequencies[0], 2),
        "effect": effect_label(compared_effect(result), len(spans_of(result))),
        "spans": " + ".join(general(x, 4) for x in spans_of(result)) + " m",
        "modes": str(min(result.resolution.modes, MAX_SHAPES)),
        "more": f" of {result.resolution.modes}" if result.resolution.modes > MAX_SHAPES
        else "",
        "valid_surface": roughest_valid_surface(result) or NA,
        "length": general(sum(spans_of(result)), 4),
        "n_supports": str(len(spans_of(result)) + 1),
    }
    text = ({**FIGURE_TEXT, **CONTINUOUS_FIGURE_TEXT} if len(spans_of(result)) > 1
            else FIGURE_TEXT)
    out = []
    for n, fig in enumerate(figures, start=1):
        title, caption = text.get(fig.key, (fig.key.replace("_", " "), ""))
        out.append({"key": fig.key, "number": n, "id": f"fig-{fig.key.replace('_', '-')}",
                    "title": title, "caption": caption.format(**values),
                    "svg": Markup(fig.svg), "src": None})
    return out


def _audit(result: Any, provisions: Sequence[ProvisionInfo],
           env: ReportEnvironment, verdict: str) -> dict[str, Any]:
    c = result.case
    seed = getattr(result, "seed", None)
    versions = [{"name": k, "version": v} for k, v in env.versions.items()]
    return {
        "vbicheck_version": __version__,
        "case_file": PurePath(c.source).name if c.source else NA,
        "sha256": c.sha256,
        "surface_files": [f.name for f in getattr(c, "surface_files", ()) or ()],
        "library_vehicles": _library_vehicles(
            c.document if isinstance(c.document, Mapping) else {}),
        "seed": str(seed) if seed is not None else
        "none (the spectral method uses no random numbers)",
        "provisions": provision_rows(c.check.codes, provisions),
        "versions": versions,
        "date": env.date,
        "verdict": verdict,
    }


def build_context(result: Any, properties: Mapping[str, Any], *,
                  environment: ReportEnvironment,
                  provisions: Sequence[ProvisionInfo] = (),
                  figures: Sequence[FigureInput] = ()) -> dict[str, Any]:
    """The whole template context of the design-check report.

    Parameters
    ----------
    result : CaseResult
        The :class:`~vbicheck.results.CaseResult` to report (never recomputed).
    properties : mapping
        :func:`vbicheck.properties.case_properties` of ``result.case``.
    environment : ReportEnvironment
        The date to print and the library versions.
    provisions : sequence of ProvisionInfo
        Metadata of the checked provisions (edition, clause, status, source).
    figures : sequence of FigureInput
        The rendered figures in report order.

    Returns
    -------
    dict
        Plain data: strings already rounded and with their units, lists of row dicts,
        and the figures' SVG as :class:`markupsafe.Markup`.
    """
    c = result.case
    source_name = PurePath(c.source).name if c.source else "case"
    title = c.title.strip() if c.title and c.title.strip() else source_name
    pv = properties.get("vehicle", {})
    loads = list(result.statics.axle_loads)
    n_axles = len(loads)
    kmh = speeds_in_kmh(c)
    weaker = weaker_checks(result, provisions)
    verdict = verdict_context(result, provisions, kmh=kmh, weaker=weaker)
    checks = check_rows(result, provisions, kmh=kmh)
    bridge_line = _bridge_line(result)
    pids = _preset_ids(c.document if isinstance(c.document, Mapping) else {})
    model = f"{c.vehicle.model} (preset {', '.join(pids)})" if pids else c.vehicle.model
    vehicle_line = (f"{model}, {n_axles} axle{'s' if n_axles != 1 else ''}, "
                    f"{fixed(sum(loads), 1, scale=1e-3)} kN")
    if pv.get("frequencies_hz"):
        vehicle_line += ", modes " + ", ".join(fixed(f, 2) for f in pv["frequencies_hz"]) + " Hz"
    surfaces_line = ", ".join(f"{s.label} ({sci(s.coefficient, 2)} m³)" if s.coefficient else
                              s.label for s in c.surfaces)
    results = _results(result, kmh=kmh)
    return {
        "title": title,
        "header_title": _short(title, 70),
        "date": environment.date,
        "vbicheck_version": __version__,
        "verdict": verdict["verdict"],
        "verdict_line": verdict["verdict_line"],
        "governing": verdict["governing"],
        "excluded": verdict["excluded"],
        "incomplete_reasons": verdict["incomplete_reasons"],
        "verify": verdict["verify"],
        "control": document_control(c, report_date=environment.date),
        "summary": {
            "bridge": bridge_line,
            "vehicle": vehicle_line,
            "surfaces": surfaces_line,
            "speeds": ", ".join(speed_label(v, kmh=True) for v in c.speeds),
            "effect": EFFECT_TEXT.get(c.check.effect, c.check.effect),
            "peak_factor": general(c.settings.peak_factor, 3),
            "max_daf": results["max_daf"],
            "max_daf_at": results["max_daf_at"],
            "n_warnings": len(results["warnings"]),
        },
        "inputs": _inputs(result, properties),
        "settings": _settings(result, properties),
        "derived": _derived(result, properties),
        "results": results,
        "figures": _figures(result, figures),
        "checks": checks,
        "check_groups": check_groups(checks, provisions, weaker),
        "check_matrix": check_matrix(checks),
        "effects": effect_context(result),
        "surface": surface_context(result),
        "method": method_context(result),
        "audit": _audit(result, provisions, environment, verdict["verdict"]),
    }

