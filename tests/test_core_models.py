"""Core models: vehicle matrices and modes, roughness conventions, import hygiene."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from vbicheck.core import surface as sf
from vbicheck.core import vehicle as vm
from vbicheck.errors import InputError, PhysicsError

PAPER_HALF_CAR = dict(
    body_mass=36000.0,
    pitch_inertia=144000.0,
    axle_spacing=2.0,
    cg_position=0.5,
    axle_masses=[2000.0, 2000.0],
    suspension_stiffness=[9e6, 9e6],
    suspension_damping=[7.2e4, 7.2e4],
    tyre_stiffness=[3.6e7, 3.6e7],
    tyre_damping=[7.2e4, 7.2e4],
)


def test_half_car_modes_match_the_paper():
    # method notes Section 3 / paper Fig. 10: pitch 10, bounce 20, wheel hop 150 rad/s
    w = vm.natural_frequencies(vm.half_car(**PAPER_HALF_CAR))
    np.testing.assert_allclose(w, [10.0, 20.0, 150.0, 150.0], rtol=0.01)


def test_half_car_mass_matrix_is_the_corrected_eq_2():
    # method notes Section 2: M_alpha = [[m a2^2 + I/S^2, m a1 a2 - I/S^2], [..., m a1^2 + I/S^2]]
    v = vm.half_car(**{**PAPER_HALF_CAR, "cg_position": 0.3})
    m, i_s2, a1, a2 = 36000.0, 144000.0 / 4.0, 0.3, 0.7
    np.testing.assert_allclose(
        v.mass[:2, :2],
        [[m * a2**2 + i_s2, m * a1 * a2 - i_s2], [m * a1 * a2 - i_s2, m * a1**2 + i_s2]],
    )


def test_static_axle_loads():
    # f_g of Eq. (3): front (m_v a2 + m1) g, rear (m_v a1 + m2) g; 196.2 kN each for the paper
    np.testing.assert_allclose(vm.static_axle_loads(vm.half_car(**PAPER_HALF_CAR)), [196.2e3] * 2)
    v = vm.half_car(**{**PAPER_HALF_CAR, "cg_position": 0.25})
    np.testing.assert_allclose(
        vm.static_axle_loads(v), [(36000 * 0.75 + 2000) * 9.81, (36000 * 0.25 + 2000) * 9.81]
    )
    q = vm.quarter_car(36000, 4000, 1.8e7, 1.44e5, 7.2e7, 1.44e5)
    np.testing.assert_allclose(vm.static_axle_loads(q), [392.4e3])


def test_sprung_mass_frequency():
    v = vm.sprung_mass(1000.0, 4e5, 0.0)
    assert vm.natural_frequencies(v)[0] == pytest.approx(20.0)


def test_vehicle_rejects_non_physical_values():
    with pytest.raises(PhysicsError, match="body_mass"):
        vm.quarter_car(-1, 4000, 1.8e7, 1.44e5, 7.2e7, 1.44e5)
    with pytest.raises(PhysicsError, match=r"axle_masses.*2 values"):
        vm.half_car(**{**PAPER_HALF_CAR, "axle_masses": [1.0]})


def test_iso_conversion_between_cycles_and_radians():
    # ISO 8608: Phi(Omega0) = Gd(n0) * 2 pi n0^2 = Gd(n0) / 15.92 for w = 2 (reference Section 10)
    assert sf.iso_to_angular(16e-6) == pytest.approx(16e-6 * 2 * np.pi * 0.01)
    assert sf.class_coefficient("iso-A", "mean") == pytest.approx(16e-6 / 15.915, rel=1e-3)
    assert sf.class_coefficient("iso-C", "upper") == pytest.approx(512e-6 / 15.915, rel=1e-3)
    # the same variance whichever way the PSD is written: int G(n) dn = int Phi(Omega) dOmega
    n = np.linspace(0.011, 2.83, 200001)
    gd = 64e-6 * (n / 0.1) ** -2
    om = 2 * np.pi * n
    phi = sf.psd(om, sf.iso_to_angular(64e-6))
    assert np.trapezoid(gd, n) == pytest.approx(np.trapezoid(phi, om), rel=1e-9)


def test_paper_class_values():
    # Table 1 upper limits (method notes Section 1): 0.5, 2, 8, 32 e-6 m^3
    assert [sf.class_coefficient(c) for c in ("very-good", "good", "average", "poor")] == [
        0.5e-6,
        2e-6,
        8e-6,
        32e-6,
    ]
    assert sf.class_coefficient("good", "lower") == 0.5e-6
    assert sf.class_coefficient("good", "mean") == pytest.approx(1e-6)
    assert sf.class_coefficient("smooth") == 0.0
    with pytest.raises(InputError, match="not a known class"):
        sf.class_coefficient("bumpy")


def test_profile_variance_of_sampled_profiles():
    # a sum of cosines from the one-sided PSD has variance int G dOmega over the band
    from vbicheck.core.settings import frequency_grid

    rough = sf.Roughness()
    om, w = frequency_grid(rough.band, 400)
    assert (sf.psd(om, 1.0) * w).sum() == pytest.approx(sf.profile_variance(1.0, rough), rel=1e-6)
    rng = np.random.default_rng(3)
    r, _ = sf.sample_profiles(np.array([0.0, 13.0]), om, w, 2.0, 20000, rng)
    assert r.var() == pytest.approx(
        sf.profile_variance(1.0, rough), rel=0.03
    )  # 3 SE of 20000 samples


def test_core_imports_no_presentation_library():
    code = (
        "import sys, vbicheck.core.crossing, vbicheck.core.montecarlo, vbicheck.core.amplification;"
        "bad = [m for m in ('typer', 'click', 'jinja2', 'weasyprint', 'matplotlib', 'pandas')"
        " if m in sys.modules]; print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


def test_the_model_builds_each_quadrature_once_and_it_is_the_settings_grid():
    import dataclasses

    from vbicheck.core.bridge import Bridge
    from vbicheck.core.model import Model
    from vbicheck.core.settings import AnalysisSettings, analysis_grid

    for axles in ("same-track", "independent"):
        model = Model(Bridge(40.0, 12000.0, 1.275e11, 0.02), vm.half_car(**PAPER_HALF_CAR),
                      settings=AnalysisSettings(axle_roughness=axles))
        res = model.resolve([15.0, 35.0])
        nodes, weights = model.analysis_grid(res)
        ref = analysis_grid(res, model.vehicle, axles)
        assert np.array_equal(nodes, ref[0]) and np.array_equal(weights, ref[1])
        assert not nodes.flags.writeable and not weights.flags.writeable
        assert model.analysis_grid(res)[0] is nodes  # the same arrays for every speed
        # a panel subset has its own grid
        sub = dataclasses.replace(res, panel_stride=4)
        got, want = model.analysis_grid(sub), analysis_grid(sub, model.vehicle, axles)
        assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])
        assert got[0].size < nodes.size and not got[0].flags.writeable
        # a run that differs in the step or modes only (the time-step and mode-truncation
        # companions) shares the grid; another number of points has its own
        step = res.step_companion()
        assert model.analysis_grid(dataclasses.replace(step, panel_stride=1))[0] is nodes
        assert model.analysis_grid(step)[0] is model.analysis_grid(res.modes_companion())[0]
        coarse = res.coarsened()
        assert np.array_equal(model.analysis_grid(coarse)[0],
                              analysis_grid(coarse, model.vehicle, axles)[0])
        assert model.analysis_grid(coarse)[0].size < nodes.size


def test_the_grid_cache_key_holds_every_field_the_grid_depends_on():
    # the model shares a grid between resolutions with equal grid_fields: each other field
    # of a Resolution must leave settings.analysis_grid unchanged, and each of those fields
    # must change it (else the key would be wider than it need be, or a shared grid wrong)
    import dataclasses

    from vbicheck.core.bridge import Bridge
    from vbicheck.core.model import Model
    from vbicheck.core.settings import Resolution, analysis_grid, grid_fields

    veh = vm.half_car(**PAPER_HALF_CAR)
    res = Model(Bridge(40.0, 12000.0, 1.275e11, 0.02), veh).resolve([15.0, 35.0])
    assert res.dense_bands  # the default resolves lightly damped modes: a band to change
    base = analysis_grid(res, veh, "same-track")
    other = {"modes": res.modes + 3, "time_step": res.time_step / 3,
             "max_time_step": res.time_step / 2, "knot_spacing": 2 * res.knot_spacing + 1.0,
             "frequency_points": res.frequency_points + 40, "band": (0.05, 20.0),
             "dense_bands": (), "panel_stride": 1}
    assert set(other) == {f.name for f in dataclasses.fields(Resolution)}
    for name, value in other.items():
        if name == "panel_stride":  # part of the model's key beside grid_fields
            continue
        changed = dataclasses.replace(res, **{name: value})
        grid = analysis_grid(changed, veh, "same-track")
        assert np.array_equal(grid[0], base[0]) == (grid_fields(changed) == grid_fields(res)), name
