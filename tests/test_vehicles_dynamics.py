"""Crossings of the heavy-vehicle models: Monte Carlo against spectral sigma for a
five-axle articulated truck, both axle-roughness options for every model, and a convoy
whose vehicles are never on the bridge together."""

from __future__ import annotations

from statistics import NormalDist

import numpy as np
import pytest
from pydantic import TypeAdapter

from vbicheck.core import vehicle as vm
from vbicheck.core.amplification import amplification, statics
from vbicheck.core.bridge import Bridge
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.montecarlo import ensemble
from vbicheck.core.settings import AnalysisSettings, resolve
from vbicheck.core.surface import Roughness
from vbicheck.vehicles import library, registry

ROUGH = Roughness(band=(0.06, 18.0), waviness=2.0)
#: the paper's 40 m bridge with three modes (enough for the mid-span response; keeps the
#: ensemble affordable)
BRIDGE = Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                damping_ratio=0.02, modes=3)


def library_vehicle(pid: str) -> vm.Vehicle:
    table = TypeAdapter(registry.VehicleModel).validate_python(library.preset(pid).table)
    return registry.build_vehicle(table)


@pytest.mark.slow
@pytest.mark.parametrize("axles", ["same-track", "independent"])
def test_five_axle_articulated_monte_carlo(axles):
    # VBI-2D's 2A3 tractor-semitrailer; random part from rest 20 m before the bridge (the
    # ensemble's run-in is then 20 m, not the many e-folds of its lightly damped modes);
    # both sides use the same 183-point frequency grid (the profiles' cosines), which keeps
    # the ensemble affordable
    v = library_vehicle("cantero-2a3")
    assert v.n_axles == 5 and v.model == "tractor-semitrailer"
    st = AnalysisSettings(axle_roughness=axles, start="rest", approach_length=20.0,
                          frequency_points=183)
    res = resolve(BRIDGE, v, ROUGH, np.array([25.0]), st)
    cr = analyse_crossing(BRIDGE, v, ROUGH, 25.0, st, res)
    positions = np.array([0.5, 1.0]) * BRIDGE.span
    mc = ensemble(BRIDGE, v, ROUGH, 25.0, st, res, positions, n_samples=150, seed=20261215)
    n_out = cr.variance.shape[0]  # the bridge's effects, 5 axle forces, body acceleration
    assert n_out >= 8
    # standard errors of a sigma (1/sqrt(2N)) for a family-wise 1 % false alarm over the
    # 2 n_out points (Bonferroni: z = 3.5 for 24 points). Three standard errors per point
    # failed by chance at one point (2.9-3.0 SE with this seed at N = 150, 1.02 at N = 600
    # with another seed) when the time step changed the ensemble's realisations.
    z = NormalDist().inv_cdf(1.0 - 0.01 / (2 * 2 * n_out))
    band = z * mc.relative_standard_error
    checked = 0
    for row in range(n_out):
        for k, x in enumerate(positions):
            spectral = np.sqrt(np.interp(x, cr.front, cr.variance[row]))
            if spectral == 0.0:
                continue
            ratio = mc.sigma[row, k] / spectral
            assert abs(ratio - 1.0) <= band, (axles, row, x, ratio, band)
            checked += 1
    assert checked == 2 * n_out  # every output has a random response at both positions


def _models() -> list[tuple[str, vm.Vehicle]]:
    out = [(pid, library_vehicle(pid)) for pid in
           ("paper-quarter-car", "vbi2d-sprung-mass-5750", "paper-half-car", "vbi2d-e01-2axle",
            "cantero-2a3", "cantero-2a3-g113")]
    out.append(("convoy", vm.convoy([out[2][1], out[3][1]], [8.0])))
    return out


@pytest.mark.parametrize("name, vehicle", _models(), ids=[n for n, _ in _models()])
def test_same_track_and_independent_axles(name, vehicle):
    # a coarse random part (64 frequency points): only the options' relation is checked
    sigma = {}
    for axles in ("same-track", "independent"):
        st = AnalysisSettings(axle_roughness=axles, frequency_points=64)
        res = resolve(BRIDGE, vehicle, ROUGH, np.array([30.0]), st)
        cr = analyse_crossing(BRIDGE, vehicle, ROUGH, 30.0, st, res)
        assert np.all(np.isfinite(cr.variance)) and np.all(cr.variance >= -1e-30)
        assert np.all(cr.variance[:, -1] > 0.0)  # every output random at the end
        sigma[axles] = cr.variance
    diff = np.max(np.abs(sigma["same-track"] - sigma["independent"])) / np.max(
        sigma["independent"][0])
    if vehicle.n_axles == 1:
        # one axle: one profile either way (identical to round-off)
        np.testing.assert_allclose(sigma["same-track"], sigma["independent"], rtol=1e-10,
                                   atol=1e-12 * np.abs(sigma["independent"]).max())
    else:
        # correlated (same track) and uncorrelated axles give different variances
        assert diff > 1e-3, diff


def test_convoy_beyond_the_bridge_gives_the_single_vehicle_daf():
    # two identical half cars 200 m apart (clear gap, longer than the 40 m bridge): never on
    # the bridge together; with 5 % damping the bridge has come to rest (exp(-0.05 * 20
    # rad/s * 200 m / 35 m/s) = 0.3 %) when the second one enters
    bridge = Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                    damping_ratio=0.05, modes=3)
    half = library_vehicle("paper-half-car")
    pair = vm.convoy([half, half], [200.0])
    st = AnalysisSettings(axle_roughness="independent")
    res = resolve(bridge, pair, ROUGH, np.array([35.0]), st)
    one = analyse_crossing(bridge, half, ROUGH, 35.0, st, res)
    two = analyse_crossing(bridge, pair, ROUGH, 35.0, st, res)
    ref1, ref2 = statics(bridge, half), statics(bridge, pair)
    # the static reference of the whole convoy: one vehicle at a time
    assert ref2.deflection == pytest.approx(ref1.deflection, rel=1e-12)
    assert ref2.axle_loads == pytest.approx(ref1.axle_loads * 2, rel=1e-12)
    # until the second vehicle enters, the convoy's histories are the single vehicle's
    n = one.time.size
    np.testing.assert_array_equal(two.time[:n], one.time)
    for row in (0, 1, 2, 3):
        scale = np.abs(one.deterministic[row]).max()
        assert np.max(np.abs(two.deterministic[row, :n] - one.deterministic[row])) <= 1e-10 * scale
        np.testing.assert_allclose(two.variance[row, :n], one.variance[row], rtol=1e-9,
                                   atol=1e-12 * one.variance[row].max())
    for sd in (0.0, 2e-6, 8e-6, 32e-6):
        a = amplification(one, ref1, sd, 1.0)
        b = amplification(two, ref2, sd, 1.0)
        # what is left of the first crossing's free vibration when the second vehicle
        # crosses (observed: DAF up to 6e-5, the second's DLC up to 1.3e-4 apart)
        assert b.daf == pytest.approx(a.daf, abs=3e-4)
        assert b.dlc[:2] == pytest.approx(a.dlc, rel=1e-9)  # the lead vehicle: exact
        assert b.dlc[2:] == pytest.approx(a.dlc, abs=3e-4)  # the second: a bridge at rest


@pytest.mark.slow
def test_frequency_grid_resolves_a_lightly_damped_truck():
    # the VBI-2D 2A3 truck's body modes are damped about 1 % of critical: its resonances
    # in the spatial frequency are 2 % wide, so the default grid takes 2/zeta points per
    # e-fold (193; four nodes across the half-power band) over the band each resonance
    # sweeps at the case's speeds, and the base 32 elsewhere. A coarse time step (4 ms)
    # keeps it affordable: only the frequency grid is compared.
    from vbicheck.core.settings import analysis_grid

    v = library_vehicle("cantero-2a3")
    assert vm.damping_ratios(v).min() == pytest.approx(0.0104, abs=1e-4)
    sigma, nodes = {}, {}
    for name, npts in (("default", None), ("uniform-183", 183), ("uniform-1102", 1102)):
        st = AnalysisSettings(time_step=0.004, frequency_points=npts)
        res = resolve(BRIDGE, v, ROUGH, np.array([25.0]), st)
        nodes[name] = analysis_grid(res, v, st.axle_roughness)[0].size
        sigma[name] = np.sqrt(
            analyse_crossing(BRIDGE, v, ROUGH, 25.0, st, res).variance.max(axis=1))
    # dense bands: the two body modes (1.41 and 1.59 Hz, 193 and 171 per e-fold) and the 5.2 Hz
    # pitch mode of the truck (70 per e-fold), and the three bridge modes (2 %: 100 per
    # e-fold; the base is 183 points over ln(300) e-folds, 32.1 per e-fold)
    bands = resolve(BRIDGE, v, ROUGH, np.array([25.0]), AnalysisSettings()).dense_bands
    assert len(bands) == 6 and max(r for _, _, r in bands) == pytest.approx(193 / 32, rel=0.01)
    base = 183 / np.log(18.0 / 0.06)
    assert sum(r == pytest.approx(100 / base) for _, _, r in bands) == 3
    # fewer nodes than the old uniform 96 per e-fold (551 points, 700 nodes; 564 here,
    # 440 with two nodes across each half-power band before December 22)
    assert nodes["default"] < 0.85 * 700
    # the default against the uniform 1102 points: every output's max sigma within 0.03 %
    # (observed 0.006 %; 0.08 % with two nodes across each band, before December 22);
    # the uniform 32 per e-fold was 9 % off in the deflection
    np.testing.assert_allclose(sigma["default"], sigma["uniform-1102"], rtol=3e-4)
    assert sigma["uniform-183"][0] / sigma["uniform-1102"][0] - 1 > 0.05
