"""The Monte Carlo ensemble (vbicheck/core/montecarlo.py) against the same sample paths
integrated here another way.

Written against the survivors of the mutation run of core/montecarlo.py
(docs/validation.md, "Mutation testing"). The ensemble's documented generator (a seeded
``numpy.random.default_rng``, phases uniform on [0, 2 pi) drawn chunk by chunk, shape
(profiles, frequencies, samples); the profile ``r(x) = sum_k a_k cos(Omega_k x + theta_k)``
with ``a_k = sqrt(2 S(Omega_k) w_k)``, the one-sided PSD on the analysis grid) is rebuilt
here, the roughness input ``u = kt r + v ct r'`` of every axle written out, and the state
equation ``s' = A(vt) s + B_u(vt) u(t)`` (the matrices of core/coupled.py, which
tests/test_mutation_coupled.py pins against the equations of motion) integrated by
scipy's DOP853 at rtol 1e-10 between the times the axles cross the supports. The
ensemble's sigma at each sampled node must equal the root mean square of the outputs of
those paths to the RK4 error of its step (measured below). Small: a 12 m bridge, 2 modes,
a half car from 3 m before it, 64 frequencies, a few samples (the file runs in seconds).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from vbicheck.core import coupled
from vbicheck.core.bridge import Bridge
from vbicheck.core.model import Model
from vbicheck.core.montecarlo import RK4_PHASE, ensemble, model_ensemble
from vbicheck.core.settings import AnalysisSettings, analysis_grid, resolve
from vbicheck.core.surface import Roughness
from vbicheck.core.vehicle import half_car, quarter_car
from vbicheck.errors import PhysicsError

SPEED = 20.0  # [m/s]
BRIDGE = Bridge(12.0, 5.0e3, 2.0e9, damping_ratio=0.02, modes=2)
ROUGH = Roughness(band=(0.5, 6.0), waviness=2.0)
APPROACH = 3.0  # rest start this far before the bridge [m]
# a stiff tyre damper (2e4 N s/m): its v ct r' is a large part of the input
HALF_PARAMETERS = dict(
    body_mass=1.8e4, pitch_inertia=6.5e4, axle_spacing=4.0, cg_position=0.4,
    axle_masses=[700.0, 1100.0], suspension_stiffness=[4.0e5, 9.0e5],
    suspension_damping=[1.0e4, 2.5e4], tyre_stiffness=[1.5e6, 3.0e6],
    tyre_damping=[2.0e4, 3.0e4])
HALF = half_car(**HALF_PARAMETERS)
QUARTER = quarter_car(3.0e3, 400.0, 2.0e5, 6.0e3, 1.2e6, 2.0e4)
# the RK4 error of the ensemble's step (<= 0.8 rad at the highest frequency), measured
# here as a fraction of the largest sigma of an output over the positions: up to 2.6e-4
# (the support shears and reactions, whose residual flexibility carries the contact
# force's tyre term), below 1e-4 for the rest; 5e-4 is twice the largest
RTOL = 5e-4


def _settings(axles, **kw):
    return AnalysisSettings(axle_roughness=axles, start="rest", approach_length=APPROACH,
                            frequency_points=64, **kw)


def _reference(model, res, positions, thetas, t_nodes):
    """Outputs (n_out, positions, samples) of each phase sample, integrated by DOP853."""
    veh, st = model.vehicle, model.settings
    system = coupled.build_system(model.bridge, veh, SPEED, res.modes, model.effects)
    omega, w = analysis_grid(res, veh, st.axle_roughness)
    amp = np.sqrt(2.0 * model.roughness.shape(omega) * w)
    theta = np.concatenate(thetas, axis=-1)  # (profiles, K, m)
    m = theta.shape[-1]
    n = system.n_state
    offsets = np.asarray(veh.axle_offsets, dtype=float)

    def u_of(t):
        out = np.empty((veh.n_axles, m))
        for j, off in enumerate(offsets):
            p = 0 if st.axle_roughness == "same-track" else j
            ph = np.outer(SPEED * t - off, omega)[0][:, None] + theta[p]  # (K, m)
            r = (amp[:, None] * np.cos(ph)).sum(axis=0)
            dr = -(amp[:, None] * omega[:, None] * np.sin(ph)).sum(axis=0)
            out[j] = veh.tyre_stiffness[j] * r + SPEED * veh.tyre_damping[j] * dr
        return out

    def rhs(t, y):
        A, Bu, _ = coupled.state_matrices(system, np.array([SPEED * t]))
        return (A[0] @ y.reshape(n, m) + Bu[0] @ u_of(t)).ravel()

    t0, t1 = t_nodes[0], t_nodes[-1]
    # the axles cross the supports: the coefficients jump there
    cuts = sorted({t0, t1, *[(off + x) / SPEED for off in offsets
                             for x in (0.0, model.bridge.length)
                             if t0 < (off + x) / SPEED < t1]})
    y = np.zeros(n * m)
    states = {}
    for a, b in zip(cuts[:-1], cuts[1:], strict=True):
        want = [t for t in t_nodes if a <= t <= b]
        sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-10, atol=1e-16,
                        t_eval=want)
        for t, col in zip(sol.t, sol.y.T, strict=True):
            states.setdefault(round(t / 1e-9), col)
        y = sol.y[:, -1] if sol.t.size and sol.t[-1] == b else solve_ivp(
            rhs, (a, b), y, method="DOP853", rtol=1e-10, atol=1e-16).y[:, -1]
    out = np.empty((system.n_outputs, len(t_nodes), m))
    for i, t in enumerate(t_nodes):
        C, F, _ = coupled.output_matrices(system, np.array([SPEED * t]))
        out[:, i, :] = C[0] @ states[round(t / 1e-9)].reshape(n, m) + F[0] @ u_of(t)
    return system.outputs, out


def _draws(seed, model, res, n_samples, chunk):
    omega, _ = analysis_grid(res, model.vehicle, model.settings.axle_roughness)
    profiles = 1 if model.settings.axle_roughness == "same-track" else model.vehicle.n_axles
    rng = np.random.default_rng(seed)
    out, done = [], 0
    while done < n_samples:
        k = min(chunk, n_samples - done)
        out.append(rng.uniform(0.0, 2.0 * np.pi, size=(profiles, omega.size, k)))
        done += k
    return out


def _check(model, positions, n_samples, seed, chunk=250):
    res = resolve(model.bridge, model.vehicle, model.roughness, np.array([SPEED]),
                  model.settings)
    mc = model_ensemble(model, SPEED, res, positions, n_samples, seed, chunk=chunk)
    assert mc.n_samples == n_samples and mc.seed == seed
    h = mc.time_step
    t_start = -APPROACH / SPEED
    # every position sampled at the nearest node of the step grid from the start
    nodes = t_start + h * np.round((np.maximum(positions / SPEED, t_start) - t_start) / h)
    np.testing.assert_allclose(mc.positions, SPEED * nodes, rtol=0, atol=1e-9)
    t_grid = t_start + h * np.arange(int(round((nodes.max() - t_start) / h)) + 1)
    keep = sorted({int(round((t - t_start) / h)) for t in nodes})
    names, out = _reference(model, res, positions, _draws(seed, model, res, n_samples, chunk),
                            t_grid[keep])
    assert tuple(mc.outputs) == tuple(names)
    ref = np.sqrt((out**2).mean(axis=-1))  # (n_out, nodes)
    col = [keep.index(int(round((t - t_start) / h))) for t in nodes]
    ref = ref[:, col]
    for row, name in enumerate(names):
        scale = ref[row].max()
        assert scale > 0, name
        np.testing.assert_allclose(mc.sigma_of(name), ref[row], rtol=0, atol=RTOL * scale,
                                   err_msg=name)
    return mc, res


@pytest.mark.parametrize("axles", ["independent", "same-track"])
def test_half_car_ensemble_equals_the_sample_paths_integrated_apart(axles):
    # positions: before the run starts (clipped to its first node, where the state is at
    # rest and only the tyre term -u of the contact forces is random), on the bridge, at
    # its end; a user section adds two effects (the model's effects, not the defaults)
    model = Model(BRIDGE, HALF, ROUGH, _settings(axles, sections=(4.0,)))
    positions = np.array([-10.0, 2.0, 6.5, 12.0])
    mc, _ = _check(model, positions, n_samples=5, seed=11, chunk=2)
    assert mc.positions[0] == pytest.approx(-APPROACH, abs=1e-12)
    assert any("4" in name for name in mc.outputs)


def test_quarter_car_one_chunk_and_chunks_of_one():
    # chunks of one sample and one chunk of all: both the mean over all samples
    model = Model(BRIDGE, QUARTER, ROUGH, _settings("independent"))
    positions = np.array([-APPROACH, 5.0, 12.0])
    for chunk in (1, 250):
        mc, _ = _check(model, positions, n_samples=3, seed=5, chunk=chunk)
        assert mc.positions[0] == pytest.approx(-APPROACH, abs=1e-12)


LIGHT = Bridge(12.0, 3.0e2, 2.0e7, damping_ratio=0.02, modes=2)
# HALF with a light front axle on a stiff, lightly damped tyre
STIFF_HALF = half_car(**{**HALF_PARAMETERS, "axle_masses": [100.0, 1100.0],
                         "tyre_stiffness": [6.0e7, 3.0e6], "tyre_damping": [2.0e3, 3.0e4]})
STIFF_QUARTER = quarter_car(3.0e3, 100.0, 2.0e5, 6.0e3, 6.0e7, 1.0e3)
# a short bridge (mode 1 78.7 rad/s) under a quarter car on a stiff suspension (1e7 N/m)
# and a stiff tyre damper (1.1e5 N s/m): on the rigid road of the approach the damper
# holds the axle and the suspension mode is the fastest (|lambda| 138 rad/s); on the
# bridge the road gives way under the damper and that mode slows (109 rad/s with the
# axle at mid-span, 121 at 1 m): with damping the on-bridge frequencies do not interlace
# with the approach ones, and the approach system sets the step (above v Omega_max too)
SHORT = Bridge(4.0, 1.66e3, 2.7e7, damping_ratio=0.02, modes=1)
DRAGGED_QUARTER = quarter_car(1.3e3, 580.0, 1.0e7, 500.0, 2.25e6, 1.1e5)


def _highest_frequencies(bridge, veh, rough, fronts):
    """Highest |eigenvalue| of the system matrix with the front axle at each of ``fronts``
    and ``v Omega_max`` of the analysis grid, for the step test's model. [rad/s]"""
    model = Model(bridge, veh, rough, _settings("independent"))
    res = resolve(bridge, veh, rough, np.array([SPEED]), model.settings)
    system = coupled.build_system(bridge, veh, SPEED, res.modes, model.effects)
    omega, _ = analysis_grid(res, veh, "independent")
    w = [np.abs(np.linalg.eigvals(coupled.state_matrices(system, np.array([x]))[0][0])).max()
         for x in fronts]
    return w, SPEED * omega.max()


@pytest.mark.parametrize("bridge, veh, rough", [
    (BRIDGE, HALF, ROUGH),                 # bridge mode 2 (173 rad/s) highest
    (BRIDGE, QUARTER, Roughness(band=(0.5, 30.0), waviness=2.0)),  # v Omega_max 600 rad/s
    (LIGHT, STIFF_HALF, ROUGH),            # a stiff tyre on a light bridge: the highest
    (LIGHT, STIFF_QUARTER, ROUGH),         # frequency moves 1-4 % along the span
    (SHORT, DRAGGED_QUARTER, ROUGH),       # the approach system's 138 rad/s highest
])
def test_the_step_resolves_the_highest_frequency_and_no_more(bridge, veh, rough):
    # the RK4 step: the largest that divides the run into whole steps with at most
    # RK4_PHASE rad per step at the highest frequency in play (the system with the
    # vehicle anywhere on the approach or on the bridge, its front axle at mid-span; the
    # roughness, v Omega_max) and no longer than the resolution's
    model = Model(bridge, veh, rough, _settings("independent"))
    res = resolve(bridge, veh, rough, np.array([SPEED]), model.settings)
    res = dataclasses.replace(res, time_step=1.0)
    mc = model_ensemble(model, SPEED, res, np.array([12.0]), 1, 1)
    # before the bridge (all axles off: one matrix), the front axle at mid-span
    w, w_rough = _highest_frequencies(bridge, veh, rough, (-50.0, bridge.length / 2))
    w.append(w_rough)
    t_run = (APPROACH + 12.0) / SPEED
    n = int(np.ceil(t_run * max(w) / RK4_PHASE))
    assert mc.time_step == pytest.approx(t_run / n, rel=1e-12)
    # a finer resolution step wins
    res2 = dataclasses.replace(res, time_step=0.5 * RK4_PHASE / max(w))
    mc2 = model_ensemble(model, SPEED, res2, np.array([12.0]), 1, 1)
    assert mc2.time_step == pytest.approx(t_run / np.ceil(t_run / res2.time_step), rel=1e-12)


def test_the_approach_system_can_be_the_fastest():
    # the step case above where the vehicle on the approach's rigid road has the highest
    # frequency in play: 13 % above it anywhere on the bridge the step's positions look at
    # (mid-span; 1 m, where a vehicle of length 0 would be were its approach position
    # taken on the bridge) and above v Omega_max; a margin far beyond round-off (1e-12),
    # so leaving the approach system out of the step or taking it on the bridge gives
    # another number of steps (130 against 114) in the step test
    (w_app, w_mid, w_1m), w_rough = _highest_frequencies(
        SHORT, DRAGGED_QUARTER, ROUGH, (-1.0 - DRAGGED_QUARTER.length, SHORT.length / 2, 1.0))
    assert DRAGGED_QUARTER.length == 0.0
    assert w_app > 1.1 * max(w_mid, w_1m, w_rough)
    # the approach's fastest mode is the vehicle's (the bridge alone: 78.7 rad/s), so
    # it is excited during the run-in, not only a free bridge mode at rest
    assert w_app > 1.5 * SHORT.frequencies(1).max()


def test_a_run_of_399_steps_ends_on_a_block_boundary():
    # the integration runs in blocks of 400 steps: a run of 399 steps (t_nodes 400)
    model = Model(BRIDGE, QUARTER, ROUGH, _settings("independent"))
    res = resolve(BRIDGE, QUARTER, ROUGH, np.array([SPEED]), model.settings)
    t_run = (APPROACH + 6.0) / SPEED
    res = dataclasses.replace(res, time_step=t_run / 398.5)
    mc = model_ensemble(model, SPEED, res, np.array([6.0]), 2, 3)
    assert mc.time_step == pytest.approx(t_run / 399, rel=1e-12)
    assert np.all(mc.sigma > 0)


def test_ensemble_passes_its_chunk_and_progress():
    calls = []
    st = _settings("independent")
    res = resolve(BRIDGE, QUARTER, ROUGH, np.array([SPEED]), st)
    a = ensemble(BRIDGE, QUARTER, ROUGH, SPEED, st, res, np.array([5.0]), 3, 2, chunk=1,
                 progress=lambda d, n: calls.append((d, n)))
    assert calls == [(1, 3), (2, 3), (3, 3)]
    b = model_ensemble(Model(BRIDGE, QUARTER, ROUGH, st), SPEED, res, np.array([5.0]), 3, 2,
                       chunk=1)
    np.testing.assert_array_equal(a.sigma, b.sigma)
    # the default chunk is 250 samples: 251 samples draw two chunks
    calls.clear()
    ensemble(BRIDGE, QUARTER, ROUGH, SPEED, st, res, np.array([1.0 - APPROACH]), 251, 2,
             progress=lambda d, n: calls.append((d, n)))
    assert calls == [(250, 251), (251, 251)]
    calls.clear()
    model_ensemble(Model(BRIDGE, QUARTER, ROUGH, st), SPEED, res, np.array([1.0 - APPROACH]),
                   251, 2, progress=lambda d, n: calls.append((d, n)))
    assert calls == [(250, 251), (251, 251)]


@pytest.mark.parametrize("last", [-APPROACH, -10.0])
def test_positions_all_at_or_before_the_start_are_refused(last):
    # the run starts APPROACH before the bridge (rest start) and ends at the largest
    # position: at the start it has no steps (it divided by zero), before it a negative
    # number of them (it returned sigma 0 at positions never reached); `vbicheck verify`
    # cannot ask for either (its positions are fractions of the bridge's length)
    model = Model(BRIDGE, QUARTER, ROUGH, _settings("independent"))
    res = resolve(BRIDGE, QUARTER, ROUGH, np.array([SPEED]), model.settings)
    with pytest.raises(PhysicsError) as err:
        model_ensemble(model, SPEED, res, np.array([-20.0, last]), 2, 1)
    assert str(err.value) == (f"positions: largest {last!r} m must be past the start of "
                              f"the run at {-APPROACH!r} m")
    # one step past the start is a run of one step (the step of a longer run is at most
    # the target step, so a run that long needs one)
    h = model_ensemble(model, SPEED, res, np.array([5.0]), 1, 1).time_step
    mc = model_ensemble(model, SPEED, res, np.array([-20.0, -APPROACH + SPEED * h]), 2, 1)
    assert mc.time_step == pytest.approx(h, rel=1e-12)
    np.testing.assert_allclose(mc.positions, [-APPROACH, -APPROACH + SPEED * h], atol=1e-12)


@pytest.mark.parametrize("positions, n, message", [
    ([], 2, "positions: [] must be one or more finite front-axle positions [m]"),
    ([5.0, float("nan")], 2, "positions: [5.0, nan] must be one or more finite front-axle "
                             "positions [m]"),
    ([5.0], 0, "n_samples: 0 must be a whole number of at least 1"),
    ([5.0], 2.5, "n_samples: 2.5 must be a whole number of at least 1"),
])
def test_no_position_or_no_sample_is_refused_by_name(positions, n, message):
    # the library call (`vbicheck verify` asks for neither): an empty array failed inside
    # numpy ("zero-size array to reduction operation"), no sample divided by zero
    model = Model(BRIDGE, QUARTER, ROUGH, _settings("independent"))
    res = resolve(BRIDGE, QUARTER, ROUGH, np.array([SPEED]), model.settings)
    with pytest.raises(PhysicsError) as err:
        model_ensemble(model, SPEED, res, np.array(positions), n, 1)
    assert str(err.value) == message
