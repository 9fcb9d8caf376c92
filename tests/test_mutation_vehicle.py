"""The vehicle models (vbicheck/core/vehicle.py) against their equations of motion, hand
statics and closed-form frequencies and damping ratios.

Written against the survivors of ``benchmarks/mutation.sh core 'vbicheck.core.vehicle.*'``
(docs/validation.md, "Mutation testing"). Each model's matrices are compared with the
ones derived here from the kinetic and potential energy of its masses and springs
(DOFs downward from the unloaded position), its static axle loads with hand statics,
its frequencies with the roots of the characteristic polynomial and its damping ratios
with a proportionally damped system, whose modal ratios are ``alpha w / 2``. The values
of front and rear differ everywhere, so that a swapped index shows.
"""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core import vehicle as vm
from vbicheck.errors import PhysicsError

G = 9.81  # [m/s^2], the module's stated value (the paper's 196.2 kN per 20 t axle)

# matrices are sums and products of a few inputs: 1e-12 relative is round-off (observed
# 1e-16) and far below any change a wrong term makes (at least 1e-3 of an entry here)
RTOL = 1e-12
# eigenvalue solvers: a few hundred operations on entries up to 1e7, a relative 1e-9 on
# a frequency is round-off (observed 1e-14); the stated accuracy is 1e-4 on a DAF
RTOL_EIG = 1e-9

HALF = dict(
    body_mass=18000.0, pitch_inertia=65000.0, axle_spacing=4.0, cg_position=0.4,
    axle_masses=[700.0, 1100.0], suspension_stiffness=[4.0e5, 9.0e5],
    suspension_damping=[1.0e4, 2.5e4], tyre_stiffness=[1.5e6, 3.0e6],
    tyre_damping=[1.0e3, 3.0e3])


def _half(**over):
    return vm.half_car(**{**HALF, **over})


def _quarter_roots(mb, ma, ks, kt):
    """Natural frequencies [rad/s] of a quarter car: the roots in w^2 of
    det(K - w^2 M) = mb ma w^4 - (ks ma + (ks + kt) mb) w^2 + ks kt = 0."""
    b = ks * ma + (ks + kt) * mb
    disc = np.sqrt(b * b - 4.0 * mb * ma * ks * kt)
    return np.sqrt([(b - disc) / (2 * mb * ma), (b + disc) / (2 * mb * ma)])


# ---------------------------------------------------------------------- sprung mass


def test_sprung_mass_is_one_mass_on_the_tyre_spring():
    m, k, c = 5.0e3, 3.0e5, 2.0e3
    v = vm.sprung_mass(m, k, c)
    assert v.model == "sprung-mass"
    np.testing.assert_array_equal(v.mass, [[m]])
    # the spring and damper are the tyre's: nothing is left for the suspension
    np.testing.assert_array_equal(v.damping, np.zeros((1, 1)))
    np.testing.assert_array_equal(v.stiffness, np.zeros((1, 1)))
    np.testing.assert_allclose(v.gravity_loads, [m * G], rtol=RTOL)
    assert v.contact_dofs == (0,) and v.tyre_stiffness == (k,) and v.tyre_damping == (c,)
    assert v.axle_offsets == (0.0,) and v.n_axles == 1 and v.n_dof == 1 and v.length == 0.0
    np.testing.assert_array_equal(v.body_point, [1.0])
    assert v.dof_names == ("mass",) and v.labels == ("axle",)
    assert v.parameters == {"mass": m, "stiffness": k, "damping": c}
    assert v.fixed_loads is None and v.contact is None and v.members == ()
    # closed forms: static load m g, w = sqrt(k / m), zeta = c / (2 sqrt(k m))
    np.testing.assert_allclose(vm.static_axle_loads(v), [m * G], rtol=RTOL)
    np.testing.assert_allclose(vm.static_state(v), [m * G / k], rtol=RTOL)
    np.testing.assert_allclose(vm.natural_frequencies(v), [np.sqrt(k / m)], rtol=RTOL_EIG)
    zeta = c / (2.0 * np.sqrt(k * m))
    np.testing.assert_allclose(vm.damping_ratios(v), [zeta, zeta], rtol=RTOL_EIG)
    w, z = vm.modal_damping(v)
    np.testing.assert_allclose(w, [np.sqrt(k / m)], rtol=RTOL_EIG)
    np.testing.assert_allclose(z, [zeta], rtol=RTOL_EIG)
    assert vm.bounce_frequency(v) == pytest.approx(np.sqrt(k / m), rel=RTOL_EIG)


def test_sprung_mass_accepts_zero_damping_and_refuses_the_rest():
    v = vm.sprung_mass(1000.0, 4e5, 0.0)
    np.testing.assert_allclose(vm.damping_ratios(v), [0.0, 0.0], atol=1e-12)
    w, z = vm.modal_damping(v)
    np.testing.assert_allclose(w, [20.0], rtol=RTOL_EIG)
    np.testing.assert_allclose(z, [0.0], atol=1e-12)
    bad = [("mass", 0.0), ("mass", -1.0), ("mass", np.nan), ("mass", np.inf),
           ("stiffness", 0.0), ("stiffness", np.inf), ("damping", -1.0),
           ("damping", np.nan), ("damping", np.inf)]
    good = {"mass": 1000.0, "stiffness": 4e5, "damping": 10.0}
    for name, value in bad:
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}: .* must be a finite number >"):
            vm.sprung_mass(**{**good, name: value})


def test_an_overdamped_sprung_mass_has_ratio_one_and_no_oscillating_mode():
    # c = 4 sqrt(k m) > 2 sqrt(k m): two real eigenvalues, each counted with ratio 1
    m, k = 1000.0, 4e5
    v = vm.sprung_mass(m, k, 4.0 * np.sqrt(k * m))
    np.testing.assert_allclose(vm.damping_ratios(v), [1.0, 1.0], rtol=RTOL_EIG)
    w, z = vm.modal_damping(v)
    assert w.size == 0 and z.size == 0
    # critical damping exactly: ratio 1 (a double real root, to round-off)
    v = vm.sprung_mass(m, k, 2.0 * np.sqrt(k * m))
    np.testing.assert_allclose(vm.damping_ratios(v), [1.0, 1.0], rtol=1e-6)  # double root


# ---------------------------------------------------------------------- quarter car


def test_quarter_car_matrices_are_its_equations_of_motion():
    mb, ma, ks, cs, kt, ct = 3.0e3, 400.0, 2.0e5, 6.0e3, 1.2e6, 800.0
    v = vm.quarter_car(mb, ma, ks, cs, kt, ct)
    assert v.model == "quarter-car"
    # mb yb'' + cs (yb' - ya') + ks (yb - ya) = mb g
    # ma ya'' + cs (ya' - yb') + ks (ya - yb) + [tyre on ya] = ma g
    np.testing.assert_allclose(v.mass, [[mb, 0.0], [0.0, ma]], rtol=RTOL)
    np.testing.assert_allclose(v.damping, [[cs, -cs], [-cs, cs]], rtol=RTOL)
    np.testing.assert_allclose(v.stiffness, [[ks, -ks], [-ks, ks]], rtol=RTOL)
    np.testing.assert_allclose(v.gravity_loads, [mb * G, ma * G], rtol=RTOL)
    assert v.contact_dofs == (1,) and v.tyre_stiffness == (kt,) and v.tyre_damping == (ct,)
    assert v.axle_offsets == (0.0,) and v.dof_names == ("body", "axle")
    assert v.labels == ("axle",)
    np.testing.assert_array_equal(v.body_point, [1.0, 0.0])
    assert v.parameters == {"body_mass": mb, "axle_mass": ma, "suspension_stiffness": ks,
                            "suspension_damping": cs, "tyre_stiffness": kt,
                            "tyre_damping": ct}
    np.testing.assert_array_equal(vm.contact_matrix(v), [[0.0, 1.0]])
    c, k = vm.rigid_road_matrices(v)
    np.testing.assert_allclose(c, [[cs, -cs], [-cs, cs + ct]], rtol=RTOL)
    np.testing.assert_allclose(k, [[ks, -ks], [-ks, ks + kt]], rtol=RTOL)
    # statics: the tyre carries both masses, the suspension the body
    ya = (mb + ma) * G / kt
    np.testing.assert_allclose(vm.static_state(v), [ya + mb * G / ks, ya], rtol=RTOL)
    np.testing.assert_allclose(vm.static_axle_loads(v), [(mb + ma) * G], rtol=RTOL)
    np.testing.assert_allclose(vm.natural_frequencies(v), _quarter_roots(mb, ma, ks, kt),
                               rtol=RTOL_EIG)
    # the lower mode moves the body (mb >> ma): the bounce frequency
    assert vm.bounce_frequency(v) == pytest.approx(_quarter_roots(mb, ma, ks, kt)[0],
                                                   rel=RTOL_EIG)


def test_quarter_car_refuses_non_physical_values_by_name():
    good = dict(body_mass=3e3, axle_mass=400.0, suspension_stiffness=2e5,
                suspension_damping=6e3, tyre_stiffness=1.2e6, tyre_damping=800.0)
    for name in good:
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}: -1\.0 must"):
            vm.quarter_car(**{**good, name: -1.0})
    for name in ("suspension_damping", "tyre_damping"):
        v = vm.quarter_car(**{**good, name: 0.0})
        assert v.parameters[name] == 0.0


def test_proportionally_damped_quarter_car_has_ratios_alpha_w_over_2():
    # C = alpha K (suspension and tyre): each undamped mode keeps its shape and
    # zeta_i = alpha w_i / 2 (Rayleigh damping with the mass term 0)
    mb, ma, ks, kt, alpha = 3.0e3, 400.0, 2.0e5, 1.2e6, 2.0e-3
    v = vm.quarter_car(mb, ma, ks, alpha * ks, kt, alpha * kt)
    w = _quarter_roots(mb, ma, ks, kt)
    zeta = alpha * w / 2.0
    assert np.all(zeta < 1)  # both modes oscillate
    np.testing.assert_allclose(vm.damping_ratios(v), np.repeat(zeta, 2), rtol=1e-8)
    wn, zn = vm.modal_damping(v)
    np.testing.assert_allclose(wn, w, rtol=1e-8)  # |lam| is the undamped frequency
    np.testing.assert_allclose(zn, zeta, rtol=1e-8)
    # the wheel-hop mode overdamped (alpha w2 / 2 > 1 > alpha w1 / 2): one oscillating
    # mode, and the two real eigenvalues count as ratio 1
    alpha = 2.5 / w[1] + 0.0 * w[0]
    assert alpha * w[0] / 2 < 1 < alpha * w[1] / 2
    v = vm.quarter_car(mb, ma, ks, alpha * ks, kt, alpha * kt)
    wn, zn = vm.modal_damping(v)
    np.testing.assert_allclose(wn, w[:1], rtol=1e-8)
    np.testing.assert_allclose(zn, [alpha * w[0] / 2], rtol=1e-8)
    np.testing.assert_allclose(vm.damping_ratios(v), [alpha * w[0] / 2] * 2 + [1.0, 1.0],
                               rtol=1e-8)


# ---------------------------------------------------------------------- half car


def test_half_car_matrices_are_its_equations_of_motion():
    v = _half()
    m, inertia, s, a1 = 18000.0, 65000.0, 4.0, 0.4
    a2 = 1.0 - a1
    (m1, m2), (ks1, ks2), (cs1, cs2) = HALF["axle_masses"], HALF["suspension_stiffness"], \
        HALF["suspension_damping"]
    # body: centre-of-mass displacement yc = a2 y1 + a1 y2, pitch theta = (y2 - y1) / S;
    # kinetic energy m yc'^2 / 2 + I theta'^2 / 2 gives M = m b b^T + (I / S^2) d d^T
    b, d = np.array([a2, a1]), np.array([-1.0, 1.0])
    body = m * np.outer(b, b) + inertia / s**2 * np.outer(d, d)
    mass = np.zeros((4, 4))
    mass[:2, :2] = body
    mass[2, 2], mass[3, 3] = m1, m2
    np.testing.assert_allclose(v.mass, mass, rtol=RTOL)
    # suspension i between body point i and axle i (DOFs 0-2 and 1-3)
    def springs(k1, k2):
        out = np.zeros((4, 4))
        out[0, 0] = out[2, 2] = k1
        out[0, 2] = out[2, 0] = -k1
        out[1, 1] = out[3, 3] = k2
        out[1, 3] = out[3, 1] = -k2
        return out
    np.testing.assert_allclose(v.stiffness, springs(ks1, ks2), rtol=RTOL)
    np.testing.assert_allclose(v.damping, springs(cs1, cs2), rtol=RTOL)
    # the weight m g at the centre of mass does work m g (a2 dy1 + a1 dy2)
    np.testing.assert_allclose(v.gravity_loads, [m * a2 * G, m * a1 * G, m1 * G, m2 * G],
                               rtol=RTOL)
    assert v.contact_dofs == (2, 3)
    assert v.tyre_stiffness == (1.5e6, 3.0e6) and v.tyre_damping == (1.0e3, 3.0e3)
    assert v.axle_offsets == (0.0, s) and v.length == s and v.n_axles == 2 and v.n_dof == 4
    np.testing.assert_allclose(v.body_point, [a2, a1, 0.0, 0.0], rtol=RTOL)
    assert v.dof_names == ("body front", "body rear", "front axle", "rear axle")
    assert v.labels == ("front", "rear") and v.model == "half-car"
    assert v.parameters == {**HALF, "suspension_stiffness": [4.0e5, 9.0e5]}
    np.testing.assert_array_equal(vm.contact_matrix(v), [[0, 0, 1, 0], [0, 0, 0, 1]])
    c, k = vm.rigid_road_matrices(v)
    np.testing.assert_allclose(c, springs(cs1, cs2) + np.diag([0, 0, 1.0e3, 3.0e3]), rtol=RTOL)
    np.testing.assert_allclose(k, springs(ks1, ks2) + np.diag([0, 0, 1.5e6, 3.0e6]), rtol=RTOL)


def test_half_car_static_axle_loads_are_the_lever_rule():
    # hand statics: the body weight splits a2 : a1 onto the front and rear axles
    for a1 in (0.0, 0.3, 0.4, 1.0):
        v = _half(cg_position=a1)
        m, (m1, m2) = 18000.0, HALF["axle_masses"]
        np.testing.assert_allclose(vm.static_axle_loads(v),
                                   [(m * (1 - a1) + m1) * G, (m * a1 + m2) * G], rtol=RTOL)
        # each tyre compressed by its load, each suspension by the body's share
        y = vm.static_state(v)
        np.testing.assert_allclose(y[2:], [(m * (1 - a1) + m1) * G / 1.5e6,
                                           (m * a1 + m2) * G / 3.0e6], rtol=RTOL)
        np.testing.assert_allclose(y[:2] - y[2:], [m * (1 - a1) * G / 4.0e5,
                                                   m * a1 * G / 9.0e5], rtol=1e-10,
                                   atol=1e-15)  # a difference of ~0.1 m: 1e-15 m round-off


def test_half_car_with_inertia_m_a1_a2_s2_is_two_quarter_cars():
    # I = m a1 a2 S^2 makes the body mass matrix diag(m a2, m a1) (m a1 a2 - I/S^2 = 0):
    # two independent quarter cars with body masses m a2 (front) and m a1 (rear)
    m, s, a1 = 18000.0, 4.0, 0.4
    a2 = 1 - a1
    v = _half(pitch_inertia=m * a1 * a2 * s**2)
    np.testing.assert_allclose(v.mass[:2, :2], np.diag([m * a2, m * a1]), atol=1e-9 * m)
    front = _quarter_roots(m * a2, 700.0, 4.0e5, 1.5e6)
    rear = _quarter_roots(m * a1, 1100.0, 9.0e5, 3.0e6)
    np.testing.assert_allclose(vm.natural_frequencies(v), np.sort(np.r_[front, rear]),
                               rtol=RTOL_EIG)
    w, shapes = vm.mode_shapes(v)
    np.testing.assert_allclose(w, np.sort(np.r_[front, rear]), rtol=RTOL_EIG)
    # shapes: K phi = w^2 M phi, each column's largest entry +-1
    _, k = vm.rigid_road_matrices(v)
    np.testing.assert_allclose(k @ shapes, v.mass @ shapes * w**2, rtol=1e-8,
                               atol=1e-8 * np.abs(k).max())
    np.testing.assert_allclose(np.abs(shapes).max(axis=0), np.ones(4), rtol=RTOL)
    # the bounce frequency: the mode of the largest effective mass in a heave of the
    # vehicle, the heavier quarter car's body mode (front: 10.8 + 0.7 t against 7.2 + 1.1 t;
    # the rule before took the highest mode mostly in the body, the stiffer rear's)
    assert vm.bounce_frequency(v) == pytest.approx(front[0], rel=RTOL_EIG)
    # the heave shape: all four DOFs (body front, body rear, two axles) lift by 1 m
    np.testing.assert_allclose(vm.heave_shape(v), [1.0, 1.0, 1.0, 1.0], rtol=1e-12)
    # proportional damping C = alpha K on both: ratios alpha w / 2 per mode
    alpha = 1.0e-3
    v = _half(pitch_inertia=m * a1 * a2 * s**2,
              suspension_damping=[alpha * 4.0e5, alpha * 9.0e5],
              tyre_damping=[alpha * 1.5e6, alpha * 3.0e6])
    w = np.sort(np.r_[front, rear])
    wn, zn = vm.modal_damping(v)
    np.testing.assert_allclose(wn, w, rtol=1e-8)
    np.testing.assert_allclose(zn, alpha * w / 2, rtol=1e-8)
    np.testing.assert_allclose(vm.damping_ratios(v), np.repeat(alpha * w / 2, 2), rtol=1e-8)


def test_paper_half_car_bounce_frequency_is_20_rad_s():
    # the paper, Section 5.2: 20 rad/s (3.18 Hz) for Example 2's half car (pitch 10,
    # wheel hop 150: the bounce is the mode carrying most of a heave, not the highest mode)
    v = vm.half_car(body_mass=36000.0, pitch_inertia=144000.0, axle_spacing=2.0,
                    cg_position=0.5, axle_masses=[2000.0, 2000.0],
                    suspension_stiffness=[9e6, 9e6], suspension_damping=[7.2e4, 7.2e4],
                    tyre_stiffness=[3.6e7, 3.6e7], tyre_damping=[7.2e4, 7.2e4])
    assert vm.bounce_frequency(v) == pytest.approx(20.0, rel=0.01)  # the paper's 2 digits


def test_half_car_refuses_bad_values_by_name():
    with pytest.raises(PhysicsError, match=r"vehicle\.cg_position: -0\.1 must be in \[0, 1\]"):
        _half(cg_position=-0.1)
    for a1 in (1.01, np.nan, np.inf):
        with pytest.raises(PhysicsError, match=r"vehicle\.cg_position"):
            _half(cg_position=a1)
    for name in ("body_mass", "pitch_inertia", "axle_spacing"):
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}: 0\.0 must"):
            _half(**{name: 0.0})
    for name in ("axle_masses", "suspension_stiffness", "tyre_stiffness"):
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}\[1\]: 0\.0 must"):
            _half(**{name: [1.0, 0.0]})
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}: \[1\.0\] must have 2"):
            _half(**{name: [1.0]})
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}: .* must have 2 values"):
            _half(**{name: [1.0, 2.0, 3.0]})
    for name in ("suspension_damping", "tyre_damping"):
        with pytest.raises(PhysicsError, match=rf"vehicle\.{name}\[0\]: -1\.0 must"):
            _half(**{name: [-1.0, 1.0]})
        assert _half(**{name: [0.0, 0.0]}).parameters[name] == [0.0, 0.0]


# ---------------------------------------------------------------------- moving forces


def test_moving_forces_are_constant_loads_without_dofs():
    v = vm.moving_forces([1.2e5, 8.0e4], [0.0, 5.0])
    assert v.model == "moving-force" and v.n_dof == 0 and v.n_axles == 2
    assert v.fixed_loads == (1.2e5, 8.0e4) and v.axle_offsets == (0.0, 5.0) and v.length == 5.0
    assert v.contact_dofs == (-1, -1) and v.tyre_stiffness == (0.0, 0.0)
    assert v.tyre_damping == (0.0, 0.0) and v.dof_names == ()
    assert v.labels == ("axle 1", "axle 2")
    assert v.parameters == {"loads": [1.2e5, 8.0e4], "offsets": [0.0, 5.0]}
    assert v.mass.shape == v.damping.shape == v.stiffness.shape == (0, 0)
    assert v.gravity_loads.shape == v.body_point.shape == (0,)
    np.testing.assert_array_equal(vm.static_axle_loads(v), [1.2e5, 8.0e4])
    assert vm.contact_matrix(v).shape == (2, 0)
    assert vm.static_state(v).shape == (0,)
    assert vm.natural_frequencies(v).shape == (0,)
    assert vm.damping_ratios(v).shape == (0,)
    w, z = vm.modal_damping(v)
    assert w.shape == z.shape == (0,)
    w, shapes = vm.mode_shapes(v)
    assert w.shape == (0,) and shapes.shape == (0, 0)
    assert vm.bounce_frequency(v) == 0.0
    # one load at the front axle without offsets
    v = vm.moving_forces([5e4])
    assert v.axle_offsets == (0.0,) and v.fixed_loads == (5e4,)
    with pytest.raises(PhysicsError, match=r"^vehicle\.offsets: one offset per load is needed$"):
        vm.moving_forces([1e5, 1e5], [0.0])
    for bad in (0.0, -1.0, np.nan):
        with pytest.raises(PhysicsError, match=r"vehicle\.loads\[1\]: .* must be a finite"):
            vm.moving_forces([1e5, bad], [0.0, 3.0])


def test_contact_matrix_takes_the_given_matrix_or_picks_the_contact_dofs():
    v = _half()
    walking = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.5, 0.5]])
    w = vm.Vehicle(**{**v.__dict__, "contact": walking})
    np.testing.assert_array_equal(vm.contact_matrix(w), walking)
    _, k = vm.rigid_road_matrices(w)
    np.testing.assert_allclose(k, v.stiffness + walking.T @ np.diag([1.5e6, 3.0e6]) @ walking,
                               rtol=RTOL)
    # a -1 contact DOF (a force, no tyre) leaves its row empty
    mixed = vm.Vehicle(**{**v.__dict__, "contact_dofs": (-1, 3)})
    np.testing.assert_array_equal(vm.contact_matrix(mixed), [[0, 0, 0, 0], [0, 0, 0, 1]])
    # labels fall back to "axle j" unless one is given per axle
    odd = vm.Vehicle(**{**v.__dict__, "axle_labels": ("only one",)})
    assert odd.labels == ("axle 1", "axle 2")


# ---------------------------------------------------------------------- convoys


def test_convoy_of_dynamic_vehicles_is_block_diagonal():
    a, b = _half(), vm.quarter_car(3.0e3, 400.0, 2.0e5, 6.0e3, 1.2e6, 800.0)
    c = vm.sprung_mass(5.0e3, 3.0e5, 2.0e3)
    v = vm.convoy([a, b, c], [10.0, 7.5])
    assert v.model == "convoy" and v.members == (a, b, c) and v.n_dof == 7 and v.n_axles == 4
    # b's front axle 10 m behind a's rear axle (at 4 m), c's 7.5 m behind b's (one axle)
    assert v.axle_offsets == (0.0, 4.0, 14.0, 21.5) and v.length == 21.5
    assert v.parameters["starts"] == [0.0, 14.0, 21.5] and v.parameters["gaps"] == [10.0, 7.5]
    assert v.parameters["vehicles"] == [{"model": x.model, **x.parameters} for x in (a, b, c)]
    assert v.labels == ("1: front", "1: rear", "2: axle", "3: axle")
    assert v.dof_names == ("1: body front", "1: body rear", "1: front axle", "1: rear axle",
                           "2: body", "2: axle", "3: mass")
    for name in ("mass", "damping", "stiffness"):
        want = np.zeros((7, 7))
        want[:4, :4], want[4:6, 4:6], want[6:, 6:] = (getattr(x, name) for x in (a, b, c))
        np.testing.assert_array_equal(getattr(v, name), want)
    np.testing.assert_array_equal(v.gravity_loads, np.r_[a.gravity_loads, b.gravity_loads,
                                                         c.gravity_loads])
    assert v.contact_dofs == (2, 3, 5, 6)
    assert v.tyre_stiffness == a.tyre_stiffness + b.tyre_stiffness + c.tyre_stiffness
    assert v.tyre_damping == a.tyre_damping + b.tyre_damping + c.tyre_damping
    # the body acceleration is the lead vehicle's
    np.testing.assert_array_equal(v.body_point, np.r_[a.body_point, 0.0, 0.0, 0.0])
    t = np.zeros((4, 7))
    t[0, 2] = t[1, 3] = t[2, 5] = t[3, 6] = 1.0
    np.testing.assert_array_equal(vm.contact_matrix(v), t)
    # the vehicles do not interact: statics and modes are those of each
    np.testing.assert_allclose(vm.static_axle_loads(v), np.r_[vm.static_axle_loads(a),
                               vm.static_axle_loads(b), vm.static_axle_loads(c)], rtol=RTOL)
    np.testing.assert_allclose(vm.natural_frequencies(v), np.sort(np.r_[
        vm.natural_frequencies(a), vm.natural_frequencies(b), vm.natural_frequencies(c)]),
        rtol=RTOL_EIG)


def test_convoy_of_moving_forces_joins_the_loads():
    a = vm.moving_forces([1.0e5, 2.0e5], [0.0, 3.0])
    b = vm.moving_forces([5.0e4])
    v = vm.convoy([a, b], [6.0])
    assert v.model == "convoy" and v.members == (a, b) and v.n_dof == 0
    assert v.fixed_loads == (1.0e5, 2.0e5, 5.0e4) and v.axle_offsets == (0.0, 3.0, 9.0)
    assert v.labels == ("1: axle 1", "1: axle 2", "2: axle 1")
    assert v.parameters["starts"] == [0.0, 9.0]
    np.testing.assert_array_equal(vm.static_axle_loads(v), [1.0e5, 2.0e5, 5.0e4])


def test_convoy_refuses_bad_gaps_and_mixtures_and_passes_one_vehicle_through():
    a, f = _half(), vm.moving_forces([1e5])
    assert vm.convoy([a], []) is a
    with pytest.raises(PhysicsError, match=r"^vehicles: give at least one vehicle$"):
        vm.convoy([], [])
    with pytest.raises(PhysicsError, match=r"vehicles\.gap: 0 gaps for 2 vehicles"):
        vm.convoy([a, a], [])
    with pytest.raises(PhysicsError, match=r"vehicles\.gap: 2 gaps for 2 vehicles"):
        vm.convoy([a, a], [1.0, 2.0])
    for gap in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(PhysicsError, match=r"vehicles\[2\]\.gap: .* must be a finite"):
            vm.convoy([a, a, a], [5.0, gap])
    for pair in ([a, f], [f, a]):
        with pytest.raises(PhysicsError, match=r"^vehicles: a convoy cannot mix moving forces "
                                               r"with vehicle models$"):
            vm.convoy(pair, [5.0])


def test_convoy_keeps_a_members_own_contact_matrix_and_any_positive_gap():
    # a member whose rear tyre follows two DOFs (a walking beam: y3/2 + y4/2): the convoy's
    # contact matrix must be that member's, not the one its contact DOFs pick
    a = _half()
    walking = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.5, 0.5]])
    beam = vm.Vehicle(**{**a.__dict__, "contact": walking})
    q = vm.quarter_car(3.0e3, 400.0, 2.0e5, 6.0e3, 1.2e6, 800.0)
    v = vm.convoy([q, beam], [0.5])  # a gap below 1 m is a gap (> 0 is the rule)
    assert v.axle_offsets == (0.0, 0.5, 4.5)
    t = np.zeros((3, 6))
    t[0, 1] = 1.0
    t[1:, 2:] = walking
    np.testing.assert_array_equal(vm.contact_matrix(v), t)
    # statics of each member alone: the walking-beam member's loads are its own
    np.testing.assert_allclose(vm.static_axle_loads(v), np.r_[vm.static_axle_loads(q),
                               vm.static_axle_loads(beam)], rtol=RTOL)


def test_a_free_dof_gives_zero_frequency_and_no_warning():
    # a DOF on no spring (a rigid-body mode, w = 0): its eigenvalues 0 give zeta = 0/0,
    # which is dropped without a RuntimeWarning; the sprung DOF keeps its closed forms
    m, k, c = 1000.0, 4e5, 2000.0
    s = vm.sprung_mass(m, k, c)
    free = vm.Vehicle(**{**s.__dict__, "mass": np.diag([m, 50.0]), "damping": np.zeros((2, 2)),
                         "stiffness": np.zeros((2, 2)), "gravity_loads": np.array([m * G, 0.0]),
                         "body_point": np.array([1.0, 0.0]), "dof_names": ("mass", "free")})
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        np.testing.assert_allclose(vm.natural_frequencies(free), [0.0, np.sqrt(k / m)],
                                   rtol=RTOL_EIG, atol=1e-9)  # 0 to round-off of 20 rad/s
        zeta = c / (2 * np.sqrt(k * m))
        np.testing.assert_allclose(vm.damping_ratios(free), [zeta, zeta], rtol=RTOL_EIG)
        w, z = vm.modal_damping(free)
        np.testing.assert_allclose(w, [np.sqrt(k / m)], rtol=RTOL_EIG)
        np.testing.assert_allclose(z, [zeta], rtol=RTOL_EIG)


def test_a_rigid_body_mode_has_frequency_zero_not_nan():
    # two masses joined by a spring and on no tyre, beside a sprung mass: a rigid-body
    # mode whose w^2 the eigensolver returns as 0 to round-off, of either sign (which
    # depends on the numbers and the LAPACK build, so many are tried); its frequency is 0
    s = vm.sprung_mass(1000.0, 4e5, 0.0)
    for k2 in (1e3, 3e5, 7.7e6, 1.3e7, 2e8):
        for m2 in (3.0, 50.0, 700.0, 1234.5):
            v = vm.Vehicle(**{**s.__dict__, "mass": np.diag([1000.0, m2, 2 * m2]),
                              "damping": np.zeros((3, 3)),
                              "stiffness": k2 * np.array([[0, 0, 0], [0, 1, -1], [0, -1, 1.0]]),
                              "gravity_loads": np.array([1000.0 * G, 0.0, 0.0]),
                              "body_point": np.array([1.0, 0.0, 0.0]),
                              "dof_names": ("mass", "a", "b")})
            w = vm.natural_frequencies(v)
            assert np.all(np.isfinite(w)), (k2, m2, w)
            np.testing.assert_array_equal(vm.mode_shapes(v)[0], w)  # the same solver
            # w^2 = 0 to round-off of k2 / m2 (1e-16 relative, times 1e3): sqrt below 1e-3
            assert w[0] < 1e-3 * np.sqrt(k2 / m2)
            np.testing.assert_allclose(np.sort(w[1:]), np.sort(
                [20.0, np.sqrt(k2 * 1.5 / m2)]), rtol=RTOL_EIG)  # k2 (1/m2 + 1/(2 m2))


def test_a_slow_oscillating_mode_is_a_mode():
    # a soft suspension, w = 0.8 rad/s, lightly damped: one oscillating mode
    m, k = 1000.0, 640.0
    c = 0.1 * 2.0 * np.sqrt(k * m)  # zeta = 0.1
    w, z = vm.modal_damping(vm.sprung_mass(m, k, c))
    np.testing.assert_allclose(w, [0.8], rtol=RTOL_EIG)
    np.testing.assert_allclose(z, [0.1], rtol=RTOL_EIG)


def test_mode_shapes_of_a_coupled_half_car_and_slow_modes():
    # the pitch-coupled half car (I != m a1 a2 S^2): each column solves K phi = w^2 M phi
    # with the frequencies of natural_frequencies, its largest entry +-1 (max-normalised,
    # as the report plots them)
    # (the second: a large pitch inertia and the centre of mass near the front axle; in the
    # first, each column's largest entry happens to equal its row's, so a normalisation by
    # rows would pass there)
    for v in (_half(), _half(pitch_inertia=5.0e5, cg_position=0.1)):
        w, shapes = vm.mode_shapes(v)
        np.testing.assert_allclose(w, vm.natural_frequencies(v), rtol=RTOL_EIG)
        _, k = vm.rigid_road_matrices(v)
        np.testing.assert_allclose(k @ shapes, v.mass @ shapes * w**2, rtol=1e-8,
                                   atol=1e-8 * np.abs(k).max())  # eigensolver round-off
        np.testing.assert_allclose(np.abs(shapes).max(axis=0), np.ones(4), rtol=RTOL)
    # a mode below 1 rad/s keeps its frequency: a soft sprung mass (0.8 rad/s) and a soft
    # quarter car whose body bounce is the lower closed-form root (about 0.7 rad/s)
    w, shapes = vm.mode_shapes(vm.sprung_mass(1000.0, 640.0, 10.0))
    np.testing.assert_allclose(w, [0.8], rtol=RTOL_EIG)
    np.testing.assert_allclose(shapes, [[1.0]], rtol=RTOL)
    q = vm.quarter_car(1000.0, 100.0, 500.0, 0.0, 1.0e6, 0.0)
    bounce = _quarter_roots(1000.0, 100.0, 500.0, 1.0e6)[0]
    assert bounce < 1.0
    assert vm.bounce_frequency(q) == pytest.approx(bounce, rel=RTOL_EIG)
    np.testing.assert_allclose(vm.mode_shapes(q)[0], _quarter_roots(1000.0, 100.0, 500.0,
                                                                    1.0e6), rtol=RTOL_EIG)
