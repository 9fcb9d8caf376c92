"""The companions and refinements of a Resolution, pinned to their documented rules
(docs/method.md, Section 5). The error-estimate tests recompute the companions from the
resolutions a result reports, so a changed rule would pass them on both sides: these pin
the rules themselves (mutation survivors in core/settings.py). Also the default
resolution, the spatial-frequency grid (base panels, the same-track split, the nodes, the
cost guard's count) and the settings' refusals (docs/validation.md, "Mutation testing")."""

from __future__ import annotations

import pytest

from vbicheck.core.settings import SUBSET_STRIDE, Resolution

RES = Resolution(modes=5, time_step=0.004, frequency_points=183, band=(0.06, 18.0),
                 max_time_step=0.0055, knot_spacing=0.7, dense_bands=((0.4, 1.6, 1.56),))


def test_the_coarse_companion_is_coarser_in_everything():
    c = RES.coarsened()
    assert c.time_step == pytest.approx(0.0055)  # 1.5 x 4 ms = 6 ms, capped at 5.5 ms
    assert Resolution(**{**RES.__dict__, "max_time_step": 1.0}).coarsened().time_step == (
        pytest.approx(0.006))
    assert c.knot_spacing == pytest.approx(1.05)
    assert c.frequency_points == 91 and c.modes == 3
    assert c.band == RES.band and c.dense_bands == RES.dense_bands
    assert c.max_time_step == RES.max_time_step and c.panel_stride == 1
    small = Resolution(modes=2, time_step=0.004, frequency_points=12, band=(0.06, 18.0))
    assert small.coarsened().frequency_points == 8 and small.coarsened().modes == 1


def test_the_mode_truncation_companion_drops_two_modes_on_a_panel_subset_only():
    m = RES.modes_companion()
    assert SUBSET_STRIDE == 4
    assert m.modes == 3 and m.panel_stride == 4
    assert (m.time_step, m.knot_spacing, m.frequency_points, m.band, m.dense_bands,
            m.max_time_step) == (RES.time_step, RES.knot_spacing, RES.frequency_points,
                                 RES.band, RES.dense_bands, RES.max_time_step)
    one = Resolution(modes=2, time_step=0.004, frequency_points=183, band=(0.06, 18.0))
    assert one.modes_companion().modes == 1


def test_the_step_companion_takes_a_longer_step_on_a_panel_subset_only():
    from vbicheck.core.settings import companion_drop

    t = RES.step_companion()
    assert t.time_step == pytest.approx(0.0055)  # 1.5 x 4 ms capped at 5.5 ms
    assert Resolution(**{**RES.__dict__, "max_time_step": 1.0}).step_companion().time_step == (
        pytest.approx(0.006))
    assert t.knot_spacing == pytest.approx(1.05) and t.panel_stride == 4
    assert (t.modes, t.frequency_points, t.band, t.dense_bands) == (
        RES.modes, RES.frequency_points, RES.band, RES.dense_bands)
    # the mode-truncation companion drops one mode per span, at least two
    assert [companion_drop(n) for n in (1, 2, 3, 5)] == [2, 2, 3, 5]
    assert RES.modes_companion(3).modes == 2 and RES.modes_companion(9).modes == 1


def test_the_companions_measure_the_truncation_from_both_sides_on_every_bridge():
    import math
    from types import SimpleNamespace

    import numpy as np

    from vbicheck.core.settings import FAST_MODE_PHASE, KNOT_PHASE, companions
    from vbicheck.limits import MAX_MODES

    def bridge(n_spans, modes=None):  # frequencies [rad/s] rising with the mode number,
        # wavenumbers [rad/m] with it
        return SimpleNamespace(n_spans=n_spans, modes=modes,
                               frequencies=lambda n: 100.0 * np.arange(1, n + 1) ** 2,
                               wavenumbers=lambda n: 0.1 * np.arange(1, n + 1))

    # a simple span drops and adds two modes (companion_drop), the steps cut for mode 7
    simple = dict(companions(RES, bridge(1)))
    assert list(simple) == ["coarse", "modes", "more", "step"]
    assert (simple["modes"].modes, simple["more"].modes) == (3, 7)
    assert simple["more"].time_step == pytest.approx(FAST_MODE_PHASE / 4900.0)
    assert [k for k, _ in companions(RES, bridge(1), coarse=False)] == ["modes", "more", "step"]
    kinds = dict(companions(RES, bridge(3)))
    assert list(kinds) == ["coarse", "modes", "more", "step"]
    more, fewer = kinds["more"], kinds["modes"]
    assert (fewer.modes, more.modes, more.panel_stride) == (2, 8, SUBSET_STRIDE)
    # the step cut for the highest added mode (6400 rad/s x 4 ms = 25.6 rad > 2.5), the
    # knots for its wavenumber (0.8 rad/m x 0.7 m = 0.56 rad > 0.3), nothing else changed
    assert more.time_step == pytest.approx(FAST_MODE_PHASE / 6400.0)
    assert more.max_time_step == pytest.approx(0.95 * math.pi / 6400.0)
    assert more.knot_spacing == pytest.approx(KNOT_PHASE / 0.8)
    assert simple["more"].knot_spacing == pytest.approx(KNOT_PHASE / 0.7)
    assert (more.frequency_points, more.band, more.dense_bands) == (
        RES.frequency_points, RES.band, RES.dense_bands)
    slow = dict(companions(RES, SimpleNamespace(
        n_spans=2, modes=None, frequencies=lambda n: np.full(n, 1.0),
        wavenumbers=lambda n: np.full(n, 0.01))))["more"]
    # no cut where the added modes are slow and long: the run's step and knots
    assert slow.time_step == RES.time_step and slow.knot_spacing == RES.knot_spacing
    # knots_for: only ever closer, and a wavenumber of 0 changes nothing
    assert RES.knots_for(0.0) == RES and RES.knots_for(0.01) == RES
    assert RES.knots_for(1.0).knot_spacing == pytest.approx(KNOT_PHASE / 1.0)
    # a bridge that fixes its modes: the truncation is part of the model
    assert [k for k, _ in companions(RES, bridge(3, modes=5))] == ["coarse", "step"]
    top = Resolution(**{**RES.__dict__, "modes": MAX_MODES - 1})
    assert "more" not in dict(companions(top, bridge(3)))
    assert "more" not in dict(companions(top, bridge(1)))
    edge = Resolution(**{**RES.__dict__, "modes": MAX_MODES - 2})
    assert dict(companions(edge, bridge(1)))["more"].modes == MAX_MODES


def test_step_for_cuts_the_step_and_its_cap_for_a_faster_highest_mode():
    import math

    from vbicheck.core.settings import FAST_MODE_PHASE

    f = RES.refined().step_for(6400.0)
    assert f.time_step == pytest.approx(FAST_MODE_PHASE / 6400.0)
    assert f.max_time_step == pytest.approx(0.95 * math.pi / 6400.0)
    assert (f.modes, f.frequency_points, f.knot_spacing) == (7, 366, pytest.approx(0.7 / 1.5))
    slow = RES.refined().step_for(1.0)  # a slow mode: nothing cut
    assert slow == RES.refined()
    assert RES.step_for(0.0) == RES


def test_a_refinement_is_the_inverse_of_the_coarse_companion():
    f = RES.refined()
    assert f.time_step == pytest.approx(0.004 / 1.5)
    assert f.knot_spacing == pytest.approx(0.7 / 1.5)
    assert f.frequency_points == 366 and f.modes == 7
    assert f.band == RES.band and f.dense_bands == RES.dense_bands
    assert f.max_time_step == RES.max_time_step and f.panel_stride == 1
    assert RES.refined(add_modes=False).modes == 5
    back = f.coarsened()
    assert back.frequency_points == RES.frequency_points and back.modes == RES.modes
    assert back.time_step == pytest.approx(RES.time_step)


def test_the_json_of_a_resolution_names_every_setting():
    d = RES.to_dict()
    assert d == {"modes": 5, "time_step": 0.004, "frequency_points": 183,
                 "band": [0.06, 18.0], "knot_spacing": 0.7,
                 "dense_bands": [[0.4, 1.6, 1.56]]}
    assert RES.modes_companion().to_dict()["panel_stride"] == 4
    # every subset stride is stated, not only the companions' 4
    assert Resolution(**{**RES.__dict__, "panel_stride": 2}).to_dict()["panel_stride"] == 2


@pytest.mark.parametrize("points", [3, 8, 96, 183, 1000])
@pytest.mark.parametrize("offset", [0.0, 1.0, 2.0, 12.8])
@pytest.mark.parametrize("dense", [(), ((0.2, 0.7, 3.0),), ((0.5, 2.5, 1.6), (7.0, 18.0, 1.56))])
def test_the_cost_guards_node_count_is_the_grids(points, offset, dense):
    # the cost guard counts the nodes without building the split panels; the count must be
    # the grid's own, node for node (and a quarter of the panels for the subset companion);
    # 3 points: one panel; a 1 m offset splits the widest panels of 8 points (17 rad/m)
    from vbicheck.case.cost import _subset_size
    from vbicheck.core.settings import frequency_grid, panel_subset, quadrature_size

    nodes, weights = frequency_grid((0.06, 18.0), points, offset, dense=dense)
    assert quadrature_size((0.06, 18.0), points, offset, dense=dense) == nodes.size
    if offset == 0.0:  # the defaults: no offset, four nodes a panel
        assert quadrature_size((0.06, 18.0), points, dense=dense) == nodes.size
    assert nodes.size % 4 == 0 and weights.sum() == pytest.approx(17.94, rel=1e-12)
    sub, w = panel_subset(nodes, weights, 4)
    assert _subset_size(nodes.size, 4) == sub.size
    assert w.sum() == pytest.approx(4 * weights.reshape(-1, 4)[::4].sum(), rel=1e-12)


def test_analysis_settings_refuse_each_bound_exactly_at_its_edge():
    # the library's own checks (a case file meets pydantic's first; a Python caller meets
    # these): every bound accepted at its edge and refused just beyond, with the field named
    from vbicheck.core.settings import AnalysisSettings
    from vbicheck.errors import InputError
    from vbicheck.limits import FEWEST_FREQUENCY_POINTS, MAX_FREQUENCY_POINTS

    ok = [dict(peak_factor=0.0), dict(peak_factor=10.0), dict(approach_length=0.0),
          dict(approach_length=1e4), dict(time_step=1e-6), dict(time_step=0.1),
          dict(frequency_points=FEWEST_FREQUENCY_POINTS),
          dict(frequency_points=MAX_FREQUENCY_POINTS), dict(axle_roughness="independent"),
          dict(start="rest"), dict(sections=(12.5, 40))]
    for kw in ok:
        AnalysisSettings(**kw)
    assert AnalysisSettings(sections=(12, 40)).sections == (12.0, 40.0)
    assert isinstance(AnalysisSettings(sections=[3]).sections, tuple)
    bad = [("peak_factor", -1e-9), ("peak_factor", 10.000001), ("peak_factor", float("nan")),
           ("approach_length", -1e-9), ("approach_length", 10000.01),
           ("approach_length", float("inf")), ("time_step", 9.99e-7), ("time_step", 0.1001),
           ("time_step", float("nan")), ("frequency_points", FEWEST_FREQUENCY_POINTS - 1),
           ("frequency_points", MAX_FREQUENCY_POINTS + 1), ("axle_roughness", "same"),
           ("start", "moving"), ("sections", (12.5, 12.5))]
    for field, value in bad:
        with pytest.raises(InputError, match=f"analysis.{field}"):
            AnalysisSettings(**{field: value})


def test_the_analysis_grid_splits_for_same_track_only_and_takes_the_panel_subset():
    import numpy as np

    from vbicheck.core import vehicle as vm
    from vbicheck.core.settings import analysis_grid, frequency_grid, panel_subset

    truck = vm.half_car(body_mass=30000.0, pitch_inertia=1.5e5, axle_spacing=6.0,
                        cg_position=0.4, axle_masses=(800.0, 1200.0),
                        suspension_stiffness=(8e5, 1.2e6), suspension_damping=(2e4, 3e4),
                        tyre_stiffness=(3e6, 4e6), tyre_damping=(1e3, 1e3))
    assert truck.length == pytest.approx(6.0)
    same = analysis_grid(RES, truck, "same-track")
    indep = analysis_grid(RES, truck, "independent")
    for got, offset in ((same, 6.0), (indep, 0.0)):
        want = frequency_grid(RES.band, RES.frequency_points, offset, dense=RES.dense_bands)
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])
    assert same[0].size > indep[0].size  # the split adds panels
    sub = analysis_grid(RES.modes_companion(), truck, "same-track")
    np.testing.assert_array_equal(sub[0], same[0].reshape(-1, 4)[::4].ravel())
    np.testing.assert_array_equal(sub[1], 4 * same[1].reshape(-1, 4)[::4].ravel())
    # independent axles: no split even where a panel is wider than pi / 1 m (16 points:
    # the top panel is 13.7 rad/m wide)
    few = Resolution(modes=5, time_step=0.004, frequency_points=16, band=(0.06, 18.0))
    got, want = analysis_grid(few, truck, "independent"), frequency_grid(few.band, 16, 0.0)
    assert got[0].size == 16
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])
    nodes, weights = np.arange(24.0), np.ones(24)
    n1, w1 = panel_subset(nodes, weights, 1)
    assert n1 is nodes and w1 is weights
    n3, w3 = panel_subset(nodes, weights, 3)
    np.testing.assert_array_equal(n3, [0, 1, 2, 3, 12, 13, 14, 15])
    np.testing.assert_array_equal(w3, 3.0)


def test_the_default_resolution_of_example_2_follows_its_rules():
    # resolve() by hand for the paper's 40 m bridge and half car at 15-35 m/s: 5 modes (the
    # highest 80 Hz >= 2.5 x the 24 Hz wheel hop), the step the smaller of bridge mode 1 at
    # 0.12 rad and mode 5 at 2.5 rad per step (the latter here; the 3.2 Hz body mode at
    # 0.24 rad would allow 12 ms),
    # the knots 0.3 rad of mode 5's half waves apart (a distance: the same at every
    # speed), 183 points over ln(300) e-folds, one band per bridge mode (2 % damping: 2 /
    # zeta = 100 per e-fold) after the vehicle's (its modes of 3.4 % and more: 2 / zeta per e-fold
    # where that exceeds the base's 32.1, the body bounce alone)
    from pathlib import Path

    import numpy as np

    from vbicheck.case import load_case
    from vbicheck.core import vehicle as vm
    from vbicheck.core.settings import resonance_bands
    from vbicheck.workflow import case_model

    case = load_case(Path(__file__).parents[1] / "examples" / "example-2-defaults.toml")
    res = case_model(case).resolve(case.speeds)
    w = case.bridge.frequencies(5)
    assert res.modes == 5 and w[-1] >= 2.5 * vm.natural_frequencies(case.vehicle).max()
    assert res.time_step == pytest.approx(min(0.12 / w[0], 2.5 / w[-1]), rel=1e-12)
    assert 2.5 / w[-1] < 0.12 / w[0]
    assert res.max_time_step == pytest.approx(0.95 * np.pi / w[-1], rel=1e-12)
    assert res.knot_spacing == pytest.approx(0.3 / (5 * np.pi / 40.0), rel=1e-12)
    assert res.frequency_points == 183 and res.band == (0.06, 18.0)
    base = 183 / np.log(300.0)
    own = resonance_bands(case.vehicle, np.asarray(case.speeds), (0.06, 18.0), base)
    assert len(own) == 1 and res.dense_bands[:1] == own
    assert own[0][2] == pytest.approx(2.0 / vm.modal_damping(case.vehicle)[1].min() / base,
                                      rel=1e-12)
    assert len(res.dense_bands) == 6
    for (lo, hi, ratio), wi in zip(res.dense_bands[1:], w, strict=True):
        m = np.exp(0.1 + 5 * 0.02)
        assert lo == pytest.approx(max(0.06, wi / 35.0 / m), rel=1e-12)
        assert hi == pytest.approx(min(18.0, wi / 15.0 * m), rel=1e-12)
        assert ratio == pytest.approx(100.0 / base, rel=1e-12)


def test_a_trucks_axle_modes_below_four_bridge_frequencies_set_its_step():
    # the VBI-2D 2A3 truck on the paper's bridge: its highest mode, below 4 f1 (12.1 Hz,
    # 76 rad/s, against 4 x 20.1 rad/s) sampled at 0.24 rad per step sets the step
    # (3.15 ms), below bridge mode 1 at 0.12 rad (6 ms) and mode 4 at 2.5 rad (3.5 ms)
    import numpy as np
    from pydantic import TypeAdapter

    from vbicheck.core import vehicle as vm
    from vbicheck.core.bridge import Bridge
    from vbicheck.core.settings import AnalysisSettings, resolve
    from vbicheck.core.surface import Roughness
    from vbicheck.vehicles import library, registry

    table = TypeAdapter(registry.VehicleModel).validate_python(
        library.preset("cantero-2a3").table)
    truck = registry.build_vehicle(table)
    bridge = Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                    damping_ratio=0.02)
    res = resolve(bridge, truck, Roughness(), np.array([15.0, 25.0, 35.0]), AnalysisSettings())
    w = bridge.frequencies(res.modes)
    wv = vm.natural_frequencies(truck)
    below = wv[wv < 4 * w[0]].max()
    assert below == pytest.approx(2 * np.pi * 12.13, rel=2e-3) and below == wv.max()
    assert res.time_step == pytest.approx(0.24 / below, rel=1e-12)
    assert 0.24 / below < min(0.12 / w[0], 2.5 / w[-1])


def _paper_bridge():
    from vbicheck.core.bridge import Bridge

    return Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                  damping_ratio=0.02)


def _sprung(w: float, zeta: float = 0.1, mass: float = 2000.0):
    """A sprung mass of circular frequency ``w`` [rad/s] and damping ratio ``zeta``."""
    from vbicheck.core import vehicle as vm

    return vm.sprung_mass(mass, mass * w * w, 2 * zeta * mass * w)


def test_each_resonance_band_follows_its_formula():
    # _resonances by hand: 2/zeta points per e-fold (at most 400) where that exceeds the
    # base density, over [w/v_max, w/v_min] widened by exp(0.1 + 5 zeta), clipped to the band
    import numpy as np

    from vbicheck.core.settings import _resonances

    band, base = (0.06, 18.0), 32.0
    v = np.array([10.0, 20.0])
    (a, b, r), = _resonances([10.0], [0.01], v, band, base)
    m = np.exp(0.1 + 5 * 0.01)
    assert (a, b, r) == pytest.approx((10.0 / 20.0 / m, 10.0 / 10.0 * m, 200.0 / 32.0),
                                      rel=1e-12)
    # clipped at both ends, capped at 400 per e-fold
    (a, b, r), = _resonances([0.5, ], [1e-4], np.array([1.0, 40.0]), (0.06, 0.3), base)
    assert (a, b, r) == pytest.approx((0.06, 0.3, 400.0 / 32.0), rel=1e-12)
    # exactly the base density: no band (the grid has it already)
    assert _resonances([10.0], [2.0 / 32.0], v, band, base) == ()
    # a slow mode (below 1 rad/s) still gets its band; a zero frequency none
    (a, b, _), = _resonances([0.9], [0.01], np.array([2.0, 5.0]), band, base)
    assert a == pytest.approx(0.9 / 5.0 / m, rel=1e-12) and b == pytest.approx(0.9 / 2.0 * m)
    assert _resonances([0.0], [0.01], v, band, base) == ()
    # a heavily damped mode is skipped, the lightly damped one after it is not
    bands = _resonances([10.0, 30.0], [0.2, 0.01], v, band, base)
    assert len(bands) == 1 and bands[0][0] == pytest.approx(30.0 / 20.0 / m, rel=1e-12)
    # entirely outside the PSD band: none
    assert _resonances([10.0], [0.01], v, (2.0, 18.0), base) == ()


def test_given_frequency_points_give_one_log_spacing_without_bands():
    import numpy as np

    from vbicheck.core.settings import AnalysisSettings, resolve
    from vbicheck.core.surface import Roughness

    truck = _sprung(2 * np.pi * 1.2, zeta=0.01)  # would get a dense band by default
    v = np.array([15.0, 35.0])
    default = resolve(_paper_bridge(), truck, Roughness(), v, AnalysisSettings())
    assert default.dense_bands
    fixed = resolve(_paper_bridge(), truck, Roughness(), v,
                    AnalysisSettings(frequency_points=200))
    assert fixed.frequency_points == 200 and fixed.dense_bands == ()


def test_a_lightly_damped_vehicle_gets_its_bands_at_the_case_speeds():
    # the default grid's vehicle bands are resonance_bands at the case's speeds and the base
    # density (183 points over ln(300) e-folds), then the bridge's own
    import numpy as np

    from vbicheck.core import vehicle as vm
    from vbicheck.core.settings import AnalysisSettings, _resonances, resolve, resonance_bands
    from vbicheck.core.surface import Roughness

    truck = _sprung(2 * np.pi * 1.2, zeta=0.01)
    v = np.array([15.0, 25.0])
    res = resolve(_paper_bridge(), truck, Roughness(), v, AnalysisSettings())
    base = 183 / np.log(300.0)
    own = resonance_bands(truck, v, (0.06, 18.0), base)
    assert own == _resonances(*vm.modal_damping(truck), v, (0.06, 18.0), base)
    (a, b, r), = own
    w, zeta = (x[0] for x in vm.modal_damping(truck))
    m = np.exp(0.1 + 5 * zeta)
    assert (a, b, r) == pytest.approx((w / 25.0 / m, w / 15.0 * m, 2 / zeta / base), rel=1e-9)
    assert res.dense_bands[: len(own)] == own


def test_bridge_mode_1_sets_the_step_when_it_is_the_fastest_slow_motion():
    # a sprung mass at 4.5 f1 (not a slow motion: only modes below 4 f1 are) on the paper's
    # bridge at 10-20 m/s: 4 modes (f4 = 16 f1 >= 2.5 x 4.5 f1), mode 4 passes under the axle
    # at k4 v = 6.3 rad/s < w1 = 20.1 rad/s, and mode 4's 2.5 rad cap (0.156 / w1) is above
    # 0.12 / w1: the step is bridge mode 1 sampled at 0.12 rad
    import numpy as np

    from vbicheck.core.settings import AnalysisSettings, resolve
    from vbicheck.core.surface import Roughness

    bridge = _paper_bridge()
    w1 = float(bridge.frequencies(1)[0])
    res = resolve(bridge, _sprung(4.5 * w1), Roughness(), np.array([10.0, 20.0]),
                  AnalysisSettings())
    assert res.modes == 4
    assert res.time_step == pytest.approx(0.12 / w1, rel=1e-12)


def test_only_vehicle_modes_below_four_bridge_frequencies_set_the_step():
    # two sprung masses in a convoy (uncoupled on a rigid road): 2.2 f1 and 4.5 f1; the
    # slow one sets the step at 0.24 rad (0.109 / w1, below bridge mode 1's 0.12 / w1 and
    # mode 4's cap 0.156 / w1), the one above 4 f1 does not
    import numpy as np

    from vbicheck.core import vehicle as vm
    from vbicheck.core.settings import AnalysisSettings, resolve
    from vbicheck.core.surface import Roughness

    bridge = _paper_bridge()
    w1 = float(bridge.frequencies(1)[0])
    pair = vm.convoy([_sprung(2.2 * w1), _sprung(4.5 * w1)], [5.0])
    wv = vm.natural_frequencies(pair)
    assert wv == pytest.approx([2.2 * w1, 4.5 * w1], rel=1e-12)
    res = resolve(bridge, pair, Roughness(), np.array([10.0, 20.0]), AnalysisSettings())
    assert res.modes == 4
    assert res.time_step == pytest.approx(0.24 / wv[0], rel=1e-12)


def _points_between(ua: float, ub: float, dense) -> float:
    """The integral of the grid's relative density over ``log Omega`` in [ua, ub]: the
    densest ratio of the ``dense`` bands that hold a point, 1 outside them (independent of
    the code: split at every band end inside, the ratio taken at each piece's middle)."""
    import numpy as np

    cuts = sorted({ua, ub, *[float(np.log(x)) for a, b, _ in dense for x in (a, b)
                             if ua < np.log(x) < ub]})
    total = 0.0
    for p, q in zip(cuts[:-1], cuts[1:], strict=True):
        m = 0.5 * (p + q)
        total += max([1.0] + [r for a, b, r in dense if np.log(a) < m < np.log(b)]) * (q - p)
    return total


@pytest.mark.parametrize("dense", [(), ((0.5, 1.5, 3.0),), ((0.3, 1.0, 2.0), (0.6, 2.0, 5.0)),
                                   ((0.01, 0.1, 2.0), (9.0, 40.0, 1.5))])
@pytest.mark.parametrize(("points", "order"), [(183, 4), (96, 3), (8, 4), (3, 4)])
def test_each_base_panel_holds_the_same_share_of_the_points(dense, points, order):
    # _base_edges: the log band [u0, u1] carries points / (u1 - u0) points per unit of
    # log Omega times the densest band's ratio (1 outside, overlapping bands the larger,
    # bands clipped to the PSD band); the panels are the fewest of at most `order` points
    # each (at least one) and hold equal shares; the ends are the band's to the last bit
    import numpy as np

    from vbicheck.core.settings import _base_edges

    lo, hi = 0.06, 18.0
    u0, u1 = np.log(lo), np.log(hi)
    edges = _base_edges((lo, hi), points, order, dense)
    assert edges[0] == lo and edges[-1] == hi and np.all(np.diff(edges) > 0)
    total = points / (u1 - u0) * _points_between(u0, u1, dense)
    n = max(1, int(np.ceil(total / order)))
    assert edges.size == n + 1
    share = [points / (u1 - u0) * _points_between(a, b, dense)
             for a, b in zip(np.log(edges[:-1]), np.log(edges[1:]), strict=True)]
    # rounding only (the shares are sums of a few log differences of O(1))
    assert share == pytest.approx(np.full(n, total / n), rel=1e-9)


@pytest.mark.parametrize(("offset", "points"), [(1.0, 8), (2.0, 183), (12.8, 8), (12.8, 183)])
@pytest.mark.parametrize("dense", [(), ((0.5, 1.5, 3.0),)])
def test_same_track_panels_split_each_base_panel_into_equal_parts(offset, points, dense):
    # panel_edges: each base panel [a, b] cut into ceil((b - a) / cap) equal parts, cap =
    # pi / offset (half a period of exp(-i Omega S)); no offset: the base panels themselves
    import numpy as np

    from vbicheck.core.settings import _base_edges, panel_edges

    band = (0.06, 18.0)
    base = _base_edges(band, points, 4, dense)
    np.testing.assert_array_equal(panel_edges(band, points, 0.0, 4, dense), base)
    split = panel_edges(band, points, offset, 4, dense)
    cap = np.pi / offset
    parts = np.ceil(np.diff(base) / cap).astype(int)
    assert split.size == parts.sum() + 1 and parts.max() > 1  # some panel is split
    assert split[0] == band[0] and np.all(np.isin(base, split))
    start = 0
    for a, b, k in zip(base[:-1], base[1:], parts, strict=True):
        piece = split[start:start + k + 1]
        assert piece[0] == a and piece[-1] == b
        np.testing.assert_allclose(np.diff(piece), (b - a) / k, rtol=1e-12)
        start += k
    assert np.diff(split).max() <= cap * (1 + 1e-12)


def test_the_grids_defaults_are_one_log_spacing_of_four_point_panels():
    # panel_edges and frequency_grid without an offset or order: ceil(points / 4) log-spaced
    # panels, unsplit, four Gauss-Legendre nodes each
    import numpy as np

    from vbicheck.core.settings import frequency_grid, panel_edges

    edges = panel_edges((0.06, 18.0), 183)
    np.testing.assert_allclose(edges, np.geomspace(0.06, 18.0, 47), rtol=1e-12)
    # two panels, 1.0 and 17 rad/m wide: any offset would split the second
    np.testing.assert_allclose(panel_edges((0.06, 18.0), 8), [0.06, np.sqrt(1.08), 18.0],
                               rtol=1e-12)
    assert frequency_grid((0.06, 18.0), 8)[0].size == 8
    nodes, weights = frequency_grid((0.06, 18.0), 183)
    assert nodes.size == weights.size == 184
    x, w = np.polynomial.legendre.leggauss(4)
    a, b = edges[:-1, None], edges[1:, None]
    np.testing.assert_allclose(nodes, (0.5 * (b - a) * x + 0.5 * (a + b)).ravel(), rtol=1e-12)
    np.testing.assert_allclose(weights, (0.5 * (b - a) * w).ravel(), rtol=1e-12)


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_the_grid_is_gauss_legendre_of_its_order_on_every_panel(order):
    # `order` nodes per panel, inside it, weights summing to its width, and exact for
    # polynomials of degree 2 order - 1 on each panel (not of degree 2 order: the error
    # term of Gauss-Legendre); the panels those of panel_edges
    import numpy as np

    from vbicheck.core.settings import frequency_grid, panel_edges

    band, dense = (0.06, 18.0), ((0.5, 1.5, 3.0),)
    edges = panel_edges(band, 40, 2.0, order, dense)
    nodes, weights = frequency_grid(band, 40, 2.0, order, dense)
    assert nodes.size == weights.size == order * (edges.size - 1)
    x = nodes.reshape(-1, order)
    w = weights.reshape(-1, order)
    a, b = edges[:-1], edges[1:]
    assert np.all((x > a[:, None]) & (x < b[:, None]))
    np.testing.assert_allclose(w.sum(axis=1), b - a, rtol=1e-12)
    deg = 2 * order - 1
    for d, exact in ((deg, True), (deg + 1, False)):
        got = np.sum(w * (x - a[:, None]) ** d, axis=1) / ((b - a) ** (d + 1) / (d + 1))
        if exact:  # rounding only
            np.testing.assert_allclose(got, 1.0, rtol=1e-10)
        else:  # the error term, 1 - got = 2.8e-2 (2 nodes) to 1.6e-5 (5 nodes)
            assert np.all(got < 1 - 1e-5)


def test_a_refused_choice_lists_the_allowed_ones_in_one_line():
    # the one-line message of bad input names the field, the value and what is allowed
    from vbicheck.core.settings import AnalysisSettings
    from vbicheck.errors import InputError

    with pytest.raises(InputError) as e:
        AnalysisSettings(axle_roughness="same")
    assert str(e.value) == "analysis.axle_roughness: 'same' is not one of same-track, independent"
    with pytest.raises(InputError) as e:
        AnalysisSettings(start="moving")
    assert str(e.value) == "analysis.start: 'moving' is not one of stationary, rest"
