"""Heavy-vehicle models of :mod:`vbicheck.core.trucks` against independent checks.

* natural frequencies against an eigen-analysis written here from the energies
  of the bodies, axles and springs (numerical Hessians of the quadratic forms,
  the pin as a constraint removed by a null-space basis), not the model's matrices;
* static axle loads against hand statics (lever rule where determinate, the
  2x2 stiffness solution of a rigid body on three springs where not);
* the VEqMon2D validation vehicle's published natural frequencies;
* the two-axle rigid truck against the half car in every output of a crossing.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import eigh, null_space

from vbicheck.core import trucks as tr
from vbicheck.core import vehicle as vm
from vbicheck.core.bridge import Bridge
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.settings import AnalysisSettings, resolve
from vbicheck.core.surface import Roughness
from vbicheck.errors import PhysicsError

G = vm.GRAVITY
PAPER_BRIDGE = Bridge(span=40.0, mass_per_length=12000.0, flexural_rigidity=1.275e11,
                      damping_ratio=0.02, modes=5)


def _hessian(energy, n: int) -> np.ndarray:
    """Matrix of a quadratic form from its values (exact up to round-off)."""
    e = np.eye(n)
    h = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            h[i, j] = (energy(e[i] + e[j]) - energy(e[i] - e[j]) - energy(e[j] - e[i])
                       + energy(-e[i] - e[j])) / 4.0
    return h


def _frequencies(kinetic, potential, n: int, constraint: np.ndarray | None = None) -> np.ndarray:
    """Undamped frequencies [Hz] from the kinetic and potential energy (per unit velocity /
    displacement vectors), optionally with linear constraints ``constraint @ q = 0``."""
    m, k = _hessian(kinetic, n), _hessian(potential, n)
    if constraint is not None:
        basis = null_space(np.atleast_2d(constraint))
        m, k = basis.T @ m @ basis, basis.T @ k @ basis
    return np.sqrt(eigh(k, m, eigvals_only=True)) / (2 * np.pi)


# --- VEqMon2D validation vehicle (reference: D. Cantero, VEqMon2D, SoftwareX 19 (2022),
# DOI 10.1016/j.softx.2022.101103; numbers from A02_Validation_Vehicle_3A3_2_G_1_2_3_1_1.m)
# Geometry as published: a = front distance (CG to front end / articulation), b = back
# distance, d = suspension relative to its body's CG (+ rearward), e = tyre relative to
# its group centre. Body 3 is a towed trailer with no vertical connection.
VEQ = {"mB": [5000, 30000, 20000], "IB": [4000, 20000, 10000], "kS": [0.5e6, 2e6, 3e6, 1e6, 1e6],
       "cS": [1e3, 2e3, 3e3, 1e3, 1e3], "mG": [750, 1500, 2250, 750, 750],
       "IG": [0, 200, 300, 0, 0], "kT": [1.75e6] + [3.5e6] * 7, "a": [0, 6, 4], "b": [2, 5],
       "d": [-1, 3, 2, -2.5, 2.5], "e": [0, -1, 1, -1.2, 0, 1.2, 0, 0],
       "group_of_tyre": [0, 1, 1, 2, 2, 2, 3, 4], "body_of_group": [0, 0, 1, 2, 2]}
#: natural frequencies stated in the A02 header (Abaqus modal analysis) [Hz]
VEQ_PUBLISHED = [1.4010, 1.5923, 1.9731, 4.8321, 7.3248, 8.8112, 12.351, 12.367, 12.661,
                 13.422, 29.174, 29.775]


def _veq_energy_frequencies() -> np.ndarray:
    """The VEqMon2D vehicle from its published geometry: q = [zB1, thB1, zB2, thB2, zB3,
    thB3, zG1..zG5, thG1..thG5], pin zB2 - a2 thB2 = zB1 + b1 thB1."""
    p = VEQ
    n = 16

    def kinetic(q):
        zb, tb, zg, tg = q[0:6:2], q[1:6:2], q[6:11], q[11:16]
        return 0.5 * (np.dot(p["mB"], zb**2) + np.dot(p["IB"], tb**2)
                      + np.dot(p["mG"], zg**2) + np.dot(p["IG"], tg**2))

    def potential(q):
        zb, tb, zg, tg = q[0:6:2], q[1:6:2], q[6:11], q[11:16]
        v = 0.0
        for g in range(5):
            bi = p["body_of_group"][g]
            v += 0.5 * p["kS"][g] * (zg[g] - zb[bi] - p["d"][g] * tb[bi]) ** 2
        for k in range(8):
            g = p["group_of_tyre"][k]
            v += 0.5 * p["kT"][k] * (zg[g] + p["e"][k] * tg[g]) ** 2
        return v

    rows = [np.zeros(n) for _ in range(3)]
    rows[0][[0, 1, 2, 3]] = [1.0, p["b"][0], -1.0, p["a"][1]]  # the pin
    rows[1][11] = 1.0  # single axles have no rotation
    rows[2][14] = 1.0
    extra = np.zeros(n)
    extra[15] = 1.0
    return _frequencies(kinetic, potential, n, np.vstack(rows + [extra]))


def veqmon_vehicle() -> vm.Vehicle:
    """The same vehicle in vbicheck's keys: positions behind the steer axle (tractor CG
    1 m behind it, fifth wheel 2 m further back) and behind the kingpin (trailer)."""
    tractor = dict(body_mass=5000.0, pitch_inertia=4000.0, cg_distance=1.0, fifth_wheel=3.0,
                   axle_positions=[0.0, 3.0, 5.0], axle_masses=[750.0] * 3,
                   suspension_stiffness=[0.5e6, 1e6, 1e6], suspension_damping=[1e3] * 3,
                   tyre_stiffness=[1.75e6, 3.5e6, 3.5e6], tyre_damping=[1e4] * 3,
                   groups=[1, 2], group_inertia=[200.0])
    trailer = dict(body_mass=30000.0, pitch_inertia=20000.0, cg_distance=6.0, fifth_wheel=0.0,
                   axle_positions=[6.8, 8.0, 9.2], axle_masses=[750.0] * 3,
                   suspension_stiffness=[1e6] * 3, suspension_damping=[1e3] * 3,
                   tyre_stiffness=[3.5e6] * 3, tyre_damping=[1e4] * 3, groups=[3],
                   group_inertia=[300.0])
    towed = tr.rigid_truck(20000.0, 10000.0, 2.5, [0.0, 5.0], [750.0] * 2, [1e6] * 2,
                           [1e3] * 2, [3.5e6] * 2, [1e4] * 2)
    # towed trailer front axle at 15.5 m: 3.3 m clear behind the tridem's last axle (12.2 m)
    return vm.convoy([tr.tractor_semitrailer(tractor, trailer), towed], [3.3])


def _printed_digits(x: float) -> float:
    """Half a unit in the last printed digit of a 5-significant-figure value."""
    return 0.5 * 10.0 ** (np.floor(np.log10(abs(x))) - 4)


def test_veqmon2d_published_frequencies():
    f = vm.natural_frequencies(veqmon_vehicle()) / (2 * np.pi)
    # every frequency rounds to the published one (5 significant figures)
    for fi, pub in zip(f, VEQ_PUBLISHED, strict=True):
        assert abs(fi - pub) <= _printed_digits(pub) * 1.0001, (fi, pub)


def test_veqmon2d_energy_eigenanalysis():
    # independent of both the published numbers and the model's matrices
    f_model = vm.natural_frequencies(veqmon_vehicle()) / (2 * np.pi)
    np.testing.assert_allclose(f_model, _veq_energy_frequencies(), rtol=1e-11)


def test_veqmon2d_static_loads_hand_statics():
    loads = vm.static_axle_loads(veqmon_vehicle()) / G
    # trailer: CG 6 m and its one tridem suspension 8 m behind the kingpin;
    # moments about the kingpin: R3 * 8 = 30000 * 6
    r3 = 30000.0 * 6.0 / 8.0
    king = 30000.0 - r3
    # tractor: steer at 0, tandem centre at 4, body CG at 1, kingpin at 3; moments about 4
    r1 = (5000.0 * 3.0 + king * 1.0) / 4.0
    r2 = 5000.0 + king - r1
    hand = [r1 + 750, (r2 + 1500) / 2, (r2 + 1500) / 2] + [(r3 + 2250) / 3] * 3 + [10750.0] * 2
    np.testing.assert_allclose(loads, hand, rtol=1e-12)
    total = 5000 + 30000 + 20000 + 750 * 8
    assert loads.sum() == pytest.approx(total, rel=1e-13)


def _rigid3():
    return dict(body_mass=18000.0, pitch_inertia=90000.0, cg_distance=3.2,
                axle_positions=[0.0, 4.2, 5.5], axle_masses=[700.0, 1000.0, 900.0],
                suspension_stiffness=[4.0e5, 1.0e6, 8.0e5], suspension_damping=[1e4] * 3,
                tyre_stiffness=[1.75e6, 3.5e6, 3.0e6], tyre_damping=[0.0] * 3)


def test_rigid_three_axle_static_loads_stiffness_solution():
    p = _rigid3()
    loads = vm.static_axle_loads(tr.rigid_truck(**p))
    # hand: suspension and tyre in series, k = ks kt / (ks + kt); the axle's own weight
    # pre-compresses its tyre by m_a g / kt, so the suspension force is
    # F = k (z + d t - m_a g / kt); the body's bounce z and pitch t from vertical and
    # moment equilibrium about the centre of mass
    ks, kt = np.array(p["suspension_stiffness"]), np.array(p["tyre_stiffness"])
    k = ks * kt / (ks + kt)
    ma = np.array(p["axle_masses"]) * G
    d = np.array(p["axle_positions"]) - p["cg_distance"]
    a = np.array([[k.sum(), (k * d).sum()], [(k * d).sum(), (k * d * d).sum()]])
    pre = k * ma / kt
    z, t = np.linalg.solve(a, [p["body_mass"] * G + pre.sum(), (pre * d).sum()])
    hand = k * (z + d * t) - pre + ma
    np.testing.assert_allclose(loads, hand, rtol=1e-12)
    total = (p["body_mass"] + sum(p["axle_masses"])) * G
    assert loads.sum() == pytest.approx(total, rel=1e-13)
    # statically indeterminate: the split depends on the stiffnesses
    p2 = dict(p, suspension_stiffness=[4.0e5, 1.0e6, 4.0e6])
    assert not np.allclose(vm.static_axle_loads(tr.rigid_truck(**p2)), loads, rtol=1e-3)


def _rigid_energy_frequencies(p, groups=None, group_inertia=None) -> np.ndarray:
    """Rigid body (bounce z, pitch t about the CG) on units of axles: q = [z, t, units...]."""
    x = np.array(p["axle_positions"])
    groups = groups or [1] * len(x)
    units, k0 = [], 0
    for n in groups:
        units.append(list(range(k0, k0 + n)))
        k0 += n
    n_dof = 2 + sum(2 if len(u) > 1 else 1 for u in units)

    def split(q):
        out, i = [], 2
        for u in units:
            if len(u) > 1:
                out.append((q[i], q[i + 1]))
                i += 2
            else:
                out.append((q[i], 0.0))
                i += 1
        return out

    def kinetic(q):
        e = p["body_mass"] * q[0] ** 2 + p["pitch_inertia"] * q[1] ** 2
        gi = iter(group_inertia or [])
        for u, (z, t) in zip(units, split(q), strict=True):
            e += sum(p["axle_masses"][j] for j in u) * z**2
            if len(u) > 1:
                e += next(gi) * t**2
        return 0.5 * e

    def potential(q):
        e = 0.0
        for u, (z, t) in zip(units, split(q), strict=True):
            c = x[u].mean()
            ks = sum(p["suspension_stiffness"][j] for j in u)
            e += ks * (z - q[0] - (c - p["cg_distance"]) * q[1]) ** 2
            for j in u:
                e += p["tyre_stiffness"][j] * (z + (x[j] - c) * t) ** 2
        return 0.5 * e

    return _frequencies(kinetic, potential, n_dof)


@pytest.mark.parametrize("n_axles", [2, 3, 4, 5, 6])
def test_rigid_truck_frequencies_energy(n_axles):
    x = [0.0, 3.8, 5.1, 6.4, 9.0, 10.3][:n_axles]
    p = dict(body_mass=20000.0 + 1000 * n_axles, pitch_inertia=60000.0 * n_axles,
             cg_distance=0.45 * x[-1], axle_positions=x,
             axle_masses=[600.0 + 100 * j for j in range(n_axles)],
             suspension_stiffness=[5e5 + 1e5 * j for j in range(n_axles)],
             suspension_damping=[1e4] * n_axles,
             tyre_stiffness=[1.75e6 + 2e5 * j for j in range(n_axles)],
             tyre_damping=[1e3] * n_axles)
    f = vm.natural_frequencies(tr.rigid_truck(**p)) / (2 * np.pi)
    np.testing.assert_allclose(f, _rigid_energy_frequencies(p), rtol=1e-11)


def test_walking_beam_tandem_frequencies_and_equal_sharing():
    p = _rigid3()
    v = tr.rigid_truck(**p, groups=[1, 2], group_inertia=[150.0])
    f = vm.natural_frequencies(v) / (2 * np.pi)
    np.testing.assert_allclose(f, _rigid_energy_frequencies(p, [1, 2], [150.0]), rtol=1e-11)
    # a pivoted beam splits its load by the lever rule about the pivot: with equal tyres
    # at equal distances, equally
    q = dict(p, tyre_stiffness=[1.75e6, 3.5e6, 3.5e6])
    loads = vm.static_axle_loads(tr.rigid_truck(**q, groups=[1, 2], group_inertia=[150.0]))
    assert loads[1] == pytest.approx(loads[2], rel=1e-12)
    # ... and the group as a whole by the lever rule of the body about its pivot
    pivot = (4.2 + 5.5) / 2
    front = 18000.0 * (pivot - 3.2) / pivot
    assert loads[0] / G == pytest.approx(front + 700.0, rel=1e-12)


def test_tractor_semitrailer_independent_tridem_energy():
    # VBI-2D default 2A3 truck (A01_VBI_input_and_run.m, commit 17571da; all axles independent)
    v = cantero_2a3()
    f = vm.natural_frequencies(v) / (2 * np.pi)
    # energies in the published geometry: dj relative to each body's CG; b1 = 2.15; a2 = 6.15
    mb, ib = [4500, 31450], [4604, 16302]
    d = [-0.5, 2.5, 1.8, 2.9, 4.0]
    body_of = [0, 0, 1, 1, 1]
    ks = [4e5, 1e6, 7.5e5, 7.5e5, 7.5e5]
    ma = [700, 1100, 750, 750, 750]
    kt = [1.75e6, 3.5e6, 3.5e6, 3.5e6, 3.5e6]

    def kinetic(q):
        return 0.5 * (mb[0] * q[0] ** 2 + ib[0] * q[1] ** 2 + mb[1] * q[2] ** 2
                      + ib[1] * q[3] ** 2 + np.dot(ma, q[4:] ** 2))

    def potential(q):
        e = 0.0
        for j in range(5):
            b = body_of[j]
            e += ks[j] * (q[4 + j] - q[2 * b] - d[j] * q[2 * b + 1]) ** 2 + kt[j] * q[4 + j] ** 2
        return 0.5 * e

    pin = np.zeros(9)
    pin[[0, 1, 2, 3]] = [1.0, 2.15, -1.0, 6.15]
    np.testing.assert_allclose(f, _frequencies(kinetic, potential, 9, pin), rtol=1e-11)
    # the reference's values derived from the source matrices (vehicle-models note, 3.5, [D])
    np.testing.assert_allclose(f, [1.411, 1.589, 5.235, 8.851, 10.535, 11.981, 11.982, 12.127],
                               atol=6e-4)
    np.testing.assert_allclose(vm.static_axle_loads(v) / 1e3,
                               [55.16, 105.28, 78.25, 77.32, 76.39], atol=6e-3)


def cantero_2a3() -> vm.Vehicle:
    """VBI-2D 2A3 in vbicheck's keys (tractor CG 0.5 m behind the steer axle, fifth wheel
    2.15 m behind the CG; trailer measured from the kingpin, CG 6.15 m behind it)."""
    tractor = dict(body_mass=4500.0, pitch_inertia=4604.0, cg_distance=0.5, fifth_wheel=2.65,
                   axle_positions=[0.0, 3.0], axle_masses=[700.0, 1100.0],
                   suspension_stiffness=[4e5, 1e6], suspension_damping=[1e3, 1e3],
                   tyre_stiffness=[1.75e6, 3.5e6], tyre_damping=[1e4, 1e4])
    trailer = dict(body_mass=31450.0, pitch_inertia=16302.0, cg_distance=6.15,
                   fifth_wheel=0.0, axle_positions=[7.95, 9.05, 10.15],
                   axle_masses=[750.0] * 3, suspension_stiffness=[7.5e5] * 3,
                   suspension_damping=[1e3] * 3, tyre_stiffness=[3.5e6] * 3,
                   tyre_damping=[1e4] * 3)
    return tr.tractor_semitrailer(tractor, trailer)


def test_articulated_static_loads_sum_and_pin():
    v = cantero_2a3()
    loads = vm.static_axle_loads(v)
    total = (4500 + 31450 + 700 + 1100 + 750 * 3) * G
    assert loads.sum() == pytest.approx(total, rel=1e-13)
    assert v.axle_offsets == pytest.approx((0.0, 3.0, 10.6, 11.7, 12.8), abs=1e-12)
    assert v.labels == ("steer", "drive", "trailer 1", "trailer 2", "trailer 3")


def test_two_axle_rigid_truck_equals_half_car_in_every_output():
    half = vm.half_car(36000.0, 144000.0, 2.0, 0.4, [2000.0, 2500.0], [9e6, 8e6], [7.2e4, 6e4],
                       [3.6e7, 3.2e7], [7.2e4, 5e4])
    rigid = tr.rigid_truck(36000.0, 144000.0, 0.8, [0.0, 2.0], [2000.0, 2500.0], [9e6, 8e6],
                           [7.2e4, 6e4], [3.6e7, 3.2e7], [7.2e4, 5e4])
    np.testing.assert_allclose(vm.natural_frequencies(rigid), vm.natural_frequencies(half),
                               rtol=1e-13)
    np.testing.assert_allclose(vm.static_axle_loads(rigid), vm.static_axle_loads(half),
                               rtol=1e-14)
    assert vm.bounce_frequency(rigid) == pytest.approx(vm.bounce_frequency(half), rel=1e-13)
    rough = Roughness(band=(0.06, 18.0), waviness=2.0)
    for axles in ("same-track", "independent"):
        st = AnalysisSettings(axle_roughness=axles)
        res = resolve(PAPER_BRIDGE, half, rough, np.array([25.0]), st)
        a = analyse_crossing(PAPER_BRIDGE, half, rough, 25.0, st, res)
        b = analyse_crossing(PAPER_BRIDGE, rigid, rough, 25.0, st, res)
        np.testing.assert_array_equal(a.time, b.time)
        # every output row (deflection, moment, axle forces, body acceleration), both
        # parts, to round-off of the row's own size (observed about 1e-13)
        for row in range(a.deterministic.shape[0]):
            for x, y in ((a.deterministic[row], b.deterministic[row]),
                         (a.variance[row], b.variance[row])):
                assert np.max(np.abs(x - y)) <= 1e-11 * np.max(np.abs(x)), (axles, row)


@pytest.mark.parametrize("key, value, words", [
    ("axle_masses", [700.0, 900.0], ("2 values", "axle_positions has 3")),
    ("axle_positions", [0.0, 4.2, 4.2], ("axle_positions[2]", "greater than")),
    ("axle_positions", [0.5, 4.2, 5.5], ("axle_positions[0]", "must be 0")),
    ("groups", [1, 1], ("groups", "add up to the 3 axles")),
])
def test_rigid_truck_bad_input(key, value, words):
    with pytest.raises(PhysicsError) as exc:
        tr.rigid_truck(**dict(_rigid3(), **{key: value}))
    assert all(w in str(exc.value) for w in words), str(exc.value)


def test_fifth_wheel_outside_the_body():
    v = cantero_2a3()
    tractor, trailer = dict(v.parameters["tractor"]), dict(v.parameters["trailer"])
    with pytest.raises(PhysicsError, match="tractor.fifth_wheel: 3.5: outside the tractor"):
        tr.tractor_semitrailer(dict(tractor, fifth_wheel=3.5), trailer)
    with pytest.raises(PhysicsError, match="trailer.fifth_wheel: 8: outside the trailer"):
        tr.tractor_semitrailer(tractor, dict(trailer, fifth_wheel=8.0))


def test_convoy_block_diagonal_offsets_and_labels():
    a = tr.rigid_truck(**_rigid3())
    b = vm.half_car(36000.0, 144000.0, 2.0, 0.5, [2000.0] * 2, [9e6] * 2, [7.2e4] * 2,
                    [3.6e7] * 2, [7.2e4] * 2)
    c = vm.convoy([a, b], [10.0])
    assert c.axle_offsets == pytest.approx((0.0, 4.2, 5.5, 15.5, 17.5))
    assert c.labels == ("1: front", "1: axle 2", "1: axle 3", "2: front", "2: rear")
    np.testing.assert_allclose(
        np.sort(vm.natural_frequencies(c)),
        np.sort(np.concatenate([vm.natural_frequencies(a), vm.natural_frequencies(b)])),
        rtol=1e-12)
    np.testing.assert_allclose(vm.static_axle_loads(c), np.concatenate(
        [vm.static_axle_loads(a), vm.static_axle_loads(b)]), rtol=1e-13)
    with pytest.raises(PhysicsError, match="1 gaps for 3 vehicles"):
        vm.convoy([a, b, a], [5.0])


def test_the_bounce_mode_takes_the_largest_share_of_the_heave_and_the_shares_add_up():
    # effective masses (phi' M h)^2 / (phi' M phi) of M-orthogonal modes add up to h' M h,
    # the mass in a heave of the whole vehicle (h: the static lift of every DOF when the
    # road rises by 1 m under every tyre); the bounce mode has the largest
    from vbicheck.case import parse_case

    bounce = {}
    for preset in ("paper-half-car", "cantero-2a3", "veqmon2d-3a3", "tsukuba-n10t-halfcar"):
        text = ('[bridge]\nspan = 30.0\nmass_per_length = 12000.0\nflexural_rigidity = 1e11\n'
                f'[vehicle]\npreset = "{preset}"\n[surface]\nclasses = ["good"]\n'
                '[analysis]\nstart = "rest"\n')
        v = parse_case(text, preset).vehicle
        w, shapes = vm.mode_shapes(v)
        m = np.asarray(v.mass)
        h = vm.heave_shape(v)
        eff = (shapes.T @ m @ h) ** 2 / np.einsum("ik,ij,jk->k", shapes, m, shapes)
        assert eff.sum() == pytest.approx(h @ m @ h, rel=1e-9), preset  # (complete modes)
        # the function's shares are these effective masses over h' M h, so they add up to 1
        shares, in_body = vm.heave_shares(v)
        # (atol: a share that is zero to round-off, 5e-27, differs relatively)
        np.testing.assert_allclose(shares, eff / (h @ m @ h), rtol=1e-12, atol=1e-15)
        assert shares.sum() == pytest.approx(1.0, rel=1e-9)
        k = vm.body_mode(v)
        assert in_body[k] and shares[k] == shares[in_body].max()
        assert vm.bounce_frequency(v) == w[k]
        # every static lift of a vehicle standing on its tyres is a rigid heave: the axles
        # and the bodies' points rise by 1 m (the contact points exactly)
        np.testing.assert_allclose(vm.contact_matrix(v) @ h, np.ones(v.n_axles), rtol=1e-9)
        bounce[preset] = vm.bounce_frequency(v) / (2 * np.pi)
    # the paper's half car keeps its 20 rad/s bounce (the paper, Section 5.2); the trucks'
    # is tractor and trailer heaving together (1.41 and 1.59 Hz), not a tractor pitch (5.24
    # and 7.32 Hz). The trucks' figures are vbicheck's own (no source publishes a bounce
    # frequency for these models): pins of the rule, to 0.01 Hz, which the invariants above
    # check
    assert bounce["paper-half-car"] * 2 * np.pi == pytest.approx(20.0, rel=0.01)
    assert bounce["cantero-2a3"] == pytest.approx(1.41, abs=0.01)
    assert bounce["veqmon2d-3a3"] == pytest.approx(1.59, abs=0.01)
    assert bounce["tsukuba-n10t-halfcar"] == pytest.approx(1.32, abs=0.01)  # not its 2.03


def test_an_axle_heavier_than_its_body_does_not_make_its_hop_the_bounce():
    # a 1 t body on a 1.5 t axle: the axle-hop mode (4.2 Hz, its energy almost all in the
    # axle) carries more of a heave than the body mode (0.99 Hz); the bounce is the body's
    q = vm.quarter_car(1000.0, 1500.0, 4.0e4, 1.0e3, 1.0e6, 0.0)
    w, shapes = vm.mode_shapes(q)
    h = vm.heave_shape(q)
    eff = (shapes.T @ q.mass @ h) ** 2 / np.einsum("ik,ij,jk->k", shapes, q.mass, shapes)
    assert eff[1] > eff[0]  # the hop would win on the heave alone
    assert vm.body_mode(q) == 0 and vm.bounce_frequency(q) == w[0]
    from test_mutation_vehicle import _quarter_roots  # the two-mass closed form

    assert w[0] == pytest.approx(_quarter_roots(1000.0, 1500.0, 4.0e4, 1.0e6)[0], rel=1e-9)
