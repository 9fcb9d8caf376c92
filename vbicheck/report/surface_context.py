"""The Surface section of the report: measured profiles and PSD tables of a case.

A pure function of the case's records (``Case.profiles``, ``Case.surface_files``,
``Case.surfaces``): the fit of each profile with its confidence interval, its
ISO 8608 and bridge class, the IRI per segment and overall, and the name and
SHA-256 of every referenced file. Cases without such files get ``{"show": False}``
and the section is not rendered at all.
"""

from __future__ import annotations

import math
from typing import Any

from .numbers import NA, fixed, general, sci

#: Above this reduced chi-square the fit's interval is widened (docs/profiles.md).
WIDENED_CHI2 = 2.0
ROLE_TEXT = {"profile": "measured profile", "psd": "PSD table"}


def _gd(x: Any) -> str:
    """``Gd(n0)`` [m^3] in units of 1e-6 m^3 (the ISO 8608 tables' unit)."""
    return general(float(x) * 1e6, 3) if x is not None else NA


def _channel(rec: dict[str, Any], tag: str) -> dict[str, Any]:
    lo, hi = rec["gd_n0_interval"]
    wlo, whi = rec["waviness_interval"]
    fixed_fit = rec.get("fixed_waviness_fit") or {}
    chi2 = rec.get("reduced_chi2")
    return {
        "name": rec["channel"],
        "fit_row": f"{tag} fit",
        "gd_n0": _gd(rec["gd_n0"]),
        "gd_n0_interval": f"{_gd(lo)} – {_gd(hi)}",
        "waviness": fixed(rec["waviness"], 2),
        "waviness_interval": f"{fixed(wlo, 2)} – {fixed(whi, 2)}",
        "confidence": f"{general(100 * rec.get('confidence', 0.95), 3)} %",
        "sd_omega0": sci(rec["sd_omega0"], 3),
        "iso_class": rec["iso_class"],
        "bridge_class": rec["bridge_class"],
        "iri": fixed(rec["iri"], 2),
        "widened": chi2 is not None and math.isfinite(chi2) and chi2 > WIDENED_CHI2,
        "reduced_chi2": general(chi2, 3) if chi2 is not None else NA,
        "fixed_waviness": general(fixed_fit.get("waviness"), 3),
        "fixed_gd_n0": _gd(fixed_fit.get("gd_n0")),
        "fixed_sd_omega0": sci(fixed_fit.get("sd_omega0"), 3),
    }


def _iri_table(channels: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows start, end, one IRI per channel [m/km]; the last row is the whole profile."""
    first = channels[0]["segments"]
    rows = [{"span": f"{general(s['start'], 5)} – {general(s['end'], 5)}",
             "cells": [fixed(ch["segments"][i]["iri"], 2) if i < len(ch["segments"]) else NA
                        for ch in channels], "overall": False}
            for i, s in enumerate(first)]
    rows.append({"span": "whole profile", "cells": [fixed(ch["iri"], 2) for ch in channels],
                 "overall": True})
    return rows


def _profile(rec: dict[str, Any], surfaces: list[tuple[str, float]]) -> dict[str, Any]:
    name = str(rec["name"])
    lo, hi = rec["band"]
    welch = rec.get("welch") or {}
    channels = list(rec.get("channels") or [])
    tags = (name,) if len(channels) == 1 else tuple(f"{name}:{c['channel']}" for c in channels)
    rows = [label for label, _ in surfaces if label.rsplit(" ", 1)[0] in tags]
    segment = channels[0]["segments"][0] if channels and channels[0]["segments"] else None
    return {
        "name": name,
        "length": general(rec["length"], 5),
        "spacing": general(rec["spacing"] * 1e3, 4),
        "band": f"{general(lo, 3)} – {general(hi, 3)}",
        "wavelengths": f"{general(1 / hi, 3)} – {general(1 / lo, 3)}",
        "welch": (f"{general(welch.get('segment_length'), 4)} m Hann segments × "
                  f"{welch.get('segments', NA)}, {general(welch.get('dof'), 3)} degrees of "
                  "freedom per line") if welch else NA,
        "moving_average": (f"{general(rec['iri_moving_average'] * 1e3, 3)} mm moving average"
                           if rec.get("iri_moving_average") else "no moving average"),
        "segment": general(segment["end"] - segment["start"], 4) if segment else NA,
        "channels": [_channel(c, t) for c, t in zip(channels, tags, strict=True)],
        "channel_names": [c["channel"] for c in channels],
        "iri_rows": _iri_table(channels),
        "surfaces": rows,
    }


def surface_context(result: Any) -> dict[str, Any]:
    """The Surface section's context (``show`` False without profile or PSD files)."""
    c = result.case
    files = tuple(getattr(c, "surface_files", ()) or ())
    if not files:
        return {"show": False}
    surfaces = [(s.label, s.coefficient) for s in c.surfaces]
    tables = []
    for f in files:
        if f.role != "psd":
            continue
        sd = next((v for label, v in surfaces if label == f"{f.name} psd"), None)
        tables.append({"name": f.name, "surface": f"{f.name} psd", "sd_omega0": sci(sd, 3)})
    return {
        "show": True,
        "files": [{"name": f.name, "role": ROLE_TEXT.get(f.role, f.role), "sha256": f.sha256}
                  for f in files],
        "profiles": [_profile(r, surfaces) for r in getattr(c, "profiles", ()) or ()],
        "tables": tables,
        "waviness": general(c.roughness.waviness, 3),
    }
