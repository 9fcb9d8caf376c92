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
    wv, shapes = vm.mode_shapes(case.vehicle)
    fv = wv / TWO_PI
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
        "vehicle": {
            "model": case.vehicle.model,
            "dof_names": list(case.vehicle.dof_names),
            "frequencies_hz": fv.tolist(),
            "mode_shapes": shapes.T.tolist(),
            "static_axle_loads": list(ref.axle_loads),
            "axle_offsets": list(case.vehicle.axle_offsets),
            "axle_labels": list(case.vehicle.labels),
            "total_weight": float(sum(ref.axle_loads)),
        },
        "bounce_frequency_hz": bounce,
        "frequency_ratio": frequency_ratio(case.bridge, case.vehicle),
        "resolution": res.to_dict(),
    }
