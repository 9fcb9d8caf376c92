"""Derived properties of a case (``vbicheck info``, the report's inputs page)."""

from __future__ import annotations

import os

import numpy as np

from .case import Case
from .core import bridge as bm
from .core import vehicle as vm

TWO_PI = 2.0 * np.pi


def bounce_frequency_hz(vehicle: vm.Vehicle) -> float:
    """The vehicle's body-bounce frequency on a rigid road (see
    :func:`vbicheck.core.vehicle.bounce_frequency`). [Hz]"""
    return vm.bounce_frequency(vehicle) / TWO_PI


def frequency_ratio(bridge: bm.Bridge, vehicle: vm.Vehicle) -> float:
    """Vehicle-to-bridge frequency ratio: body-bounce frequency over the bridge's
    fundamental frequency (the paper's Section 5.2 parameter). [-]

    Parameters
    ----------
    bridge : Bridge
        The bridge; its first bending frequency is the denominator.
    vehicle : Vehicle
        The vehicle; its body-bounce frequency is the numerator.
    """
    return bounce_frequency_hz(vehicle) / (float(bm.natural_frequencies(bridge, 1)[0]) / TWO_PI)


def mass_blocks(vehicle: vm.Vehicle) -> list[list[int]]:
    """The vehicle's DOFs grouped by mass coupling (DOFs linked by off-diagonal mass terms),
    with no mass term to another group; in DOF order. A body whose mass matrix couples its
    bounce and pitch (the paper's half car, articulated bodies) is one group; one with a
    diagonal mass matrix (some library models) gives a group per DOF, named "body bounce",
    "body pitch" by :func:`vehicle_modes` (the bounce the frequency ratio takes is
    :func:`vbicheck.core.vehicle.body_mode`'s, by its effective mass in a heave)."""
    m = np.asarray(vehicle.mass, dtype=float)
    group = list(range(m.shape[0]))

    def root(i: int) -> int:
        while group[i] != i:
            i = group[i]
        return i

    for i, j in zip(*np.nonzero(m), strict=True):
        group[root(int(i))] = root(int(j))
    blocks: dict[int, list[int]] = {}
    for i in range(m.shape[0]):
        blocks.setdefault(root(i), []).append(i)
    return sorted(blocks.values())


def _block_name(names: list[str]) -> str:
    """A group of DOFs by name: the DOF's own for one, else the words they share
    ("body front", "body rear": "body"), else their distinct first words ("tractor bounce",
    "tractor pitch", "trailer pitch": "tractor and trailer"), after a shared vehicle
    number ("3: ")."""
    if len(names) == 1:
        return names[0]
    words = [n.split() for n in names]
    common = os.path.commonprefix(words)  # the leading words all share
    if common and not common[-1].endswith(":"):
        return " ".join(common)
    firsts = list(dict.fromkeys(w[len(common)] for w in words if len(w) > len(common)))
    return " ".join(common + [" and ".join(firsts)])


#: Another body mode with at least this fraction of the body-bounce mode's share of a heave
#: is named beside it (``vehicle_modes``, the report, ``info``): the bounce is then mixed
#: with a pitch and the frequency ratio's mode a close call. [-]
BOUNCE_TIE = 0.8


def bounce_text(modes: dict) -> str:
    """Which vehicle mode the frequency ratio takes, from :func:`vehicle_modes`'s dict:
    "mode 1, 1.411 Hz (tractor and trailer), 79 % of a heave", and any mode close to it
    ("; mode 1, 2.108 Hz (body bounce), 36 % as well: bounce and pitch mixed"); "" without
    a body mode."""
    k = modes.get("body_mode")
    if not isinstance(k, int):
        return ""
    f, share, part = (modes["frequencies_hz"], modes["heave_shares"], modes["dominant_parts"])

    def one(j: int) -> str:
        name = f" ({part[j - 1]})" if part and part[j - 1] else ""
        return f"mode {j}, {f[j - 1]:.3f} Hz{name}, {100 * share[j - 1]:.0f} %"

    close = modes.get("also_bounce") or []
    return (one(k) + " of a heave"
            + "".join(f"; {one(j)} as well" for j in close)
            + (": bounce and pitch mixed" if close else ""))


def vehicle_modes(vehicle: vm.Vehicle) -> dict:
    """Model, degrees of freedom, natural frequencies [Hz] and mode shapes (one row per
    mode, in the frequencies' order), axle offsets [m] and labels of the vehicle;
    ``body_mode``: the 1-based mode the frequency ratio takes
    (:func:`vbicheck.core.vehicle.body_mode`), or None; ``heave_shares``: per mode, its
    share of a heave of the whole vehicle [-] (:func:`vbicheck.core.vehicle.heave_shares`);
    ``also_bounce``: the 1-based other modes mostly in the bodies with at least
    :data:`BOUNCE_TIE` of the body mode's share (bounce and pitch mixed: the choice is
    close); ``dominant_parts``: per mode, the body or axle (:func:`mass_blocks`) holding
    the largest part of its kinetic energy."""
    wv, shapes = vm.mode_shapes(vehicle)
    shares, in_body = vm.heave_shares(vehicle)
    k = vm.bounce_index(shares, in_body)  # vm.body_mode, without its modes again
    close = ([] if k is None else
             [j + 1 for j in range(wv.size)
              if j != k and in_body[j] and shares[j] >= BOUNCE_TIE * shares[k]])
    m = np.asarray(vehicle.mass, dtype=float)
    blocks = mass_blocks(vehicle)
    # kinetic energy per body or axle, phi_b' M_bb phi_b: well defined, as no mass term
    # couples two of them (per DOF it is not, where a body's DOFs are mass-coupled; by
    # amplitude, metres and radians were compared and a light axle outweighed a body)
    energy = np.array([np.einsum("ik,ij,jk->k", shapes[b], m[np.ix_(b, b)], shapes[b])
                       for b in blocks]) if wv.size else np.zeros((0, 0))
    names = [_block_name([vehicle.dof_names[i] for i in b]) for b in blocks]
    return {
        "model": vehicle.model,
        "dof_names": list(vehicle.dof_names),
        "frequencies_hz": (wv / TWO_PI).tolist(),
        "mode_shapes": shapes.T.tolist(),
        "axle_offsets": list(vehicle.axle_offsets),
        "axle_labels": list(vehicle.labels),
        "body_mode": None if k is None else k + 1,
        "heave_shares": shares.tolist(),
        "also_bounce": close,
        "dominant_parts": [names[int(i)] for i in np.argmax(energy, axis=0)] if wv.size else [],
    }


def case_properties(case: Case) -> dict:
    """Bridge frequencies [Hz], damping, spans and supports [m], the static value of every
    load effect (m, N m or N; mid-span of span 1 as ``static_midspan_*``) and the sections
    whose moment is hogging, vehicle frequencies [Hz] and mode shapes, static axle loads
    [N], frequency ratio [-]."""
    from .workflow import case_model, hogging_sections

    model = case_model(case)
    res = model.resolve(case.speeds)
    ref = model.statics()
    fb = bm.natural_frequencies(case.bridge, res.modes) / TWO_PI
    modes = vehicle_modes(case.vehicle)
    # bounce_frequency_hz and frequency_ratio from the modes just computed (each of those
    # functions would compute them again)
    k = modes["body_mode"]
    bounce = modes["frequencies_hz"][k - 1] if k is not None else 0.0
    return {
        "bridge": {
            "span": case.bridge.span,
            "spans": list(case.bridge.spans),
            "supports": [float(x) for x in case.bridge.supports],
            "description": case.bridge.describe(),
            "modes": res.modes,
            "frequencies_hz": fb.tolist(),
            "damping_ratios": bm.damping_ratios(case.bridge, res.modes).tolist(),
            "static_midspan_deflection": ref.deflection,
            "static_midspan_moment": ref.moment,
            "effects": dict(ref.effects),
            "effect_units": dict(ref.units),
            # a section whose moment's larger static extreme is hogging: a provision takes
            # it by its negative-moment rule (BridgeQuantities.hogging_sections)
            "hogging_sections": sorted(hogging_sections(model)),
        },
        "vehicle": {**modes,
                    "static_axle_loads": list(ref.axle_loads),
                    "total_weight": float(sum(ref.axle_loads))},
        "bounce_frequency_hz": bounce,
        "frequency_ratio": bounce / float(fb[0]),
        "resolution": res.to_dict(),
    }
