"""Derived properties of a case (``vbicheck info``, the report's inputs page)."""

from __future__ import annotations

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


def vehicle_modes(vehicle: vm.Vehicle) -> dict:
    """Model, degrees of freedom, natural frequencies [Hz] and mode shapes (one row per
    mode, in the frequencies' order), axle offsets [m] and labels of the vehicle;
    ``body_mode``: the 1-based mode the frequency ratio takes
    (:func:`vbicheck.core.vehicle.body_mode`), or None; ``dominant_dofs``: per mode, the
    DOF holding the largest share of its kinetic energy."""
    wv, shapes = vm.mode_shapes(vehicle)
    k = vm.body_mode(vehicle)
    # each mode's DOF with the largest share of its kinetic energy (by amplitude, a light
    # axle outweighed the body of a body mode)
    energy = shapes * (np.asarray(vehicle.mass, dtype=float) @ shapes) if wv.size else shapes
    return {
        "model": vehicle.model,
        "dof_names": list(vehicle.dof_names),
        "frequencies_hz": (wv / TWO_PI).tolist(),
        "mode_shapes": shapes.T.tolist(),
        "axle_offsets": list(vehicle.axle_offsets),
        "axle_labels": list(vehicle.labels),
        "body_mode": None if k is None else k + 1,
        "dominant_dofs": [vehicle.dof_names[int(i)] for i in np.argmax(energy, axis=0)]
        if wv.size else [],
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
    bounce = bounce_frequency_hz(case.vehicle)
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
        "vehicle": {**vehicle_modes(case.vehicle),
                    "static_axle_loads": list(ref.axle_loads),
                    "total_weight": float(sum(ref.axle_loads))},
        "bounce_frequency_hz": bounce,
        "frequency_ratio": frequency_ratio(case.bridge, case.vehicle),
        "resolution": res.to_dict(),
    }
