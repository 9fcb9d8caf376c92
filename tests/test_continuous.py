"""Continuous beams: closed forms for frequencies and influence lines, mesh convergence.

Independent references written here: the exact transcendental solution of a beam
continuous over pinned supports (four constants per span, w = 0 at every support,
slope and moment continuous over the interior ones), the three-moment equation,
and the simply supported closed forms of :class:`vbicheck.core.bridge.Bridge`.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from vbicheck.core.bridge import Bridge, ContinuousBridge, Effect

M, EI = 12000.0, 1.275e11  # the paper's bridge section (kg/m, N m^2)


def exact_frequencies(spans, n_modes, m=M, ei=EI):
    """Roots of the exact characteristic determinant of a beam continuous over pinned supports.

    ``m``, ``ei``: one value or one per span. In span j, with beta_j = (w^2 m_j / EI_j)^1/4,
    w = A sin(b x) + B cos(b x) + C exp(-b x) + D exp(-b (L_j - x))
    (local x from its left support; decaying exponentials keep the matrix well conditioned).
    Rows: w = 0 at both ends of every span, w'' = 0 at the two ends, w' and EI w''
    continuous over each interior support. A root is where the smallest singular
    value vanishes. Returns circular frequencies [rad/s].
    """
    n = len(spans)
    m = np.broadcast_to(np.asarray(m, dtype=float), (n,))
    ei = np.broadcast_to(np.asarray(ei, dtype=float), (n,))

    def matrix(w):
        beta = (w**2 * m / ei) ** 0.25
        a = np.zeros((4 * n, 4 * n))
        r = 0

        def basis(j, x, d):
            b, L = beta[j], spans[j]
            s, co, e1, e2 = np.sin(b * x), np.cos(b * x), np.exp(-b * x), np.exp(-b * (L - x))
            values = {0: (s, co, e1, e2), 1: (co, -s, -e1, e2), 2: (-s, -co, e1, e2)}[d]
            return np.array(values) * b**d * (ei[j] if d == 2 else 1.0)

        for j in range(n):
            a[r, 4 * j : 4 * j + 4] = basis(j, 0.0, 0)
            a[r + 1, 4 * j : 4 * j + 4] = basis(j, spans[j], 0)
            r += 2
        a[r, 0:4] = basis(0, 0.0, 2)
        a[r + 1, 4 * (n - 1) : 4 * n] = basis(n - 1, spans[-1], 2)
        r += 2
        for j in range(n - 1):
            for d in (1, 2):
                a[r, 4 * j : 4 * j + 4] = basis(j, spans[j], d)
                a[r, 4 * (j + 1) : 4 * (j + 2)] = -basis(j + 1, 0.0, d)
                r += 1
        # rows of similar size: divide each by its largest entry
        return a / np.abs(a).max(axis=1, keepdims=True)

    def smin(w):
        sv = np.linalg.svd(matrix(w), compute_uv=False)
        return sv[-1] / sv[0]

    b_max = 1.5 * np.pi * (n_modes + n) / sum(spans)
    w_max = b_max**2 * np.sqrt(float(np.min(ei / m)))
    grid = np.linspace(0.02 * w_max / n_modes, w_max, 8000)
    values = np.array([smin(w) for w in grid])
    roots = []
    for k in range(1, grid.size - 1):
        if values[k] <= values[k - 1] and values[k] <= values[k + 1]:
            res = minimize_scalar(smin, bounds=(grid[k - 1], grid[k + 1]), method="bounded",
                                  options={"xatol": 1e-12 * w_max})
            if res.fun < 1e-7:
                roots.append(res.x)
        if len(roots) == n_modes:
            break
    return np.array(roots)


def test_two_equal_spans_first_two_frequencies():
    # Mode 1: each span vibrates as a simple span (antisymmetric); mode 2: each span as a
    # clamped-pinned beam, tan(l) = tanh(l), l = 3.9266, so f2/f1 = (l/pi)^2 = 1.5622.
    L = 30.0
    w = ContinuousBridge((L, L), M, EI).frequencies(2)
    w_simple = Bridge(L, M, EI).frequencies(1)[0]
    lam = brentq(lambda x: np.tan(x) - np.tanh(x), 3.5, 4.5)
    # tolerance: the finite-element error of these modes is below 1e-7 on the default mesh
    assert w[0] == pytest.approx(w_simple, rel=1e-6)
    assert w[1] / w[0] == pytest.approx((lam / np.pi) ** 2, rel=1e-6)
    assert w[1] / w[0] == pytest.approx(1.5622, abs=5e-5)


def test_three_span_symmetric_frequencies_against_the_exact_solution():
    spans = (30.0, 40.0, 30.0)
    exact = exact_frequencies(spans, 8)
    fe = ContinuousBridge(spans, M, EI).frequencies(8)
    # finite-element error observed: 2e-8 (mode 1) to 4.3e-6 (mode 8) on the default mesh
    np.testing.assert_allclose(fe, exact, rtol=1e-5)
    np.testing.assert_allclose(fe[:3], exact[:3], rtol=3e-7)


def test_stiffness_and_mass_per_span_against_the_exact_solution():
    spans = (25.0, 35.0, 25.0)
    m, ei = (M, 1.3 * M, M), (EI, 2.0 * EI, EI)
    exact = exact_frequencies(spans, 6, m, ei)
    fe = ContinuousBridge(spans, m, ei).frequencies(6)
    np.testing.assert_allclose(fe, exact, rtol=6e-6)  # observed <= 2.5e-6


def test_mesh_convergence_of_frequencies_shapes_and_curvatures():
    spans = (25.0, 35.0, 25.0)
    modes = 10
    default = ContinuousBridge(spans, M, EI)
    fine = ContinuousBridge(spans, M, EI, elements_per_span=400)
    # the default mesh against one of 400 elements per span (observed: frequencies within
    # 3e-6, mode shapes 6e-6 of their maximum, every effect coefficient (curvature, its
    # derivative, the reactions) within 7e-6 of the largest, 1e-8 for mode 1)
    np.testing.assert_allclose(default.frequencies(modes), fine.frequencies(modes), rtol=1e-5)
    x = np.linspace(0.0, 85.0, 171)
    scale = np.abs(fine.shapes(x, modes)).max(axis=0)
    err = np.abs(default.shapes(x, modes) - fine.shapes(x, modes)).max(axis=0) / scale
    assert err.max() < 2e-5, err
    for e in default.effects():
        a, b = default.coefficients(e, modes), fine.coefficients(e, modes)
        np.testing.assert_allclose(a, b, atol=2e-5 * np.abs(b).max(), err_msg=e.name)
        assert abs(a[0] - b[0]) < 1e-7 * np.abs(b).max(), e.name


def test_the_sparse_eigensolver_gives_the_dense_ones_modes():
    # above DENSE_DOFS unknowns the modes come from ARPACK (its fixed starting vector, that
    # keeps them the same to the last bit after other ARPACK work in the process, is
    # tested on one span by test_mutation_bridge.py, in the mutation run's bridge subset)
    from vbicheck.core.bridge import continuous

    spans, mesh = (25.0, 35.0, 25.0), (120, 160, 120)
    assert 2 * sum(mesh) > continuous.DENSE_DOFS
    sparse = continuous._solve(spans, (M,) * 3, (EI,) * 3, mesh, 8)
    dense = continuous._solve(spans, (M,) * 3, (EI,) * 3, (60, 80, 60), 8)
    assert 2 * sum((60, 80, 60)) < continuous.DENSE_DOFS
    # (the two meshes' frequencies differ by 2e-8 to 3e-7, the finite-element error)
    np.testing.assert_allclose(sparse.omega, dense.omega, rtol=1e-6)


def test_two_span_hogging_influence_line_three_moment_equation():
    # equal spans, unit load at a in span 1: M_B = -a (L^2 - a^2) / (4 L^2) (sagging positive)
    L = 30.0
    b = ContinuousBridge((L, L), M, EI)
    e = next(x for x in b.effects() if x.name == "moment:support-2")
    a = np.linspace(0.0, L, 31)
    hogging = a * (L**2 - a**2) / (4 * L**2)
    np.testing.assert_allclose(b.influence(e, a), hogging, rtol=1e-12, atol=1e-14)
    # by symmetry the same for a load in span 2
    np.testing.assert_allclose(b.influence(e, 2 * L - a), hogging, rtol=1e-12, atol=1e-14)


def test_unequal_spans_three_moment_and_statics():
    # spans L1, L2, load P = 1 at a in span 1: 2 M_B (L1 + L2) = -a b (L1 + a) / L1
    L1, L2 = 25.0, 35.0
    br = ContinuousBridge((L1, L2), M, EI)
    a = np.linspace(1.0, 24.0, 9)
    mb = -a * (L1 - a) * (L1 + a) / (L1 * 2 * (L1 + L2))
    names = {e.name: e for e in br.effects()}
    np.testing.assert_allclose(br.influence(names["moment:support-2"], a), -mb, rtol=1e-12)
    # reactions: equilibrium of forces and of moments about the left end for loads anywhere
    x = np.linspace(0.0, L1 + L2, 121)
    r = np.stack([br.influence(names[f"reaction:support-{k}"], x) for k in (1, 2, 3)])
    np.testing.assert_allclose(r.sum(axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(r[1] * L1 + r[2] * (L1 + L2), x, atol=1e-10)
    # the left reaction is the left span's support moment over its span plus the simple share
    np.testing.assert_allclose(br.influence(names["reaction:support-1"], a), (L1 - a) / L1
                               + mb / L1, rtol=1e-12)


def test_modal_flexibility_converges_to_the_exact_influence_line():
    # sum_i c_i phi_i(x) / w_i^2 over many modes is the static influence line of the
    # finite-element model; it must approach the exact line (deflection like 1/N^3)
    br = ContinuousBridge((25.0, 35.0, 25.0), M, EI)
    n = 40
    x = np.linspace(0.0, 85.0, 86)
    phi = br.shapes(x, n)
    w2 = br.frequencies(n) ** 2
    for e in br.effects():
        if e.kind != "deflection":
            continue
        series = phi @ (br.coefficients(e, n) * br.modal_mass_inverse(n) / w2)
        exact = br.influence(e, x)
        np.testing.assert_allclose(series, exact, atol=2e-4 * np.abs(exact).max(), err_msg=e.name)


def test_default_effects_and_names():
    br = ContinuousBridge((25.0, 35.0, 25.0), M, EI)
    names = [e.name for e in br.effects((12.5, 40.0))]
    assert names == [
        "deflection:span-1", "moment:span-1", "deflection:span-2", "moment:span-2",
        "deflection:span-3", "moment:span-3", "moment:support-2", "moment:support-3",
        "shear:support-1", "shear:support-2", "shear:support-3", "shear:support-4",
        "reaction:support-1", "reaction:support-2", "reaction:support-3", "reaction:support-4",
        "deflection:x=12.5", "moment:x=12.5", "deflection:x=40", "moment:x=40",
    ]
    # shear over an interior support is taken on the face of the longer span
    faces = {e.name: (e.span, e.side) for e in br.effects()}
    assert faces["shear:support-2"] == (1, 1) and faces["shear:support-3"] == (1, -1)
    assert isinstance(br.effects()[0], Effect)


def test_one_span_continuous_model_is_the_simple_beam():
    simple = Bridge(40.0, M, EI)
    one = ContinuousBridge((40.0,), M, EI)
    # frequencies: observed 3e-6 for mode 5 on the default mesh, 5e-9 for mode 1
    np.testing.assert_allclose(one.frequencies(5), simple.frequencies(5), rtol=5e-6)
    x = np.linspace(0.0, 40.0, 17)
    for e in simple.effects((10.0,)):
        e = e.oriented(e.sense or 1.0)
        np.testing.assert_allclose(one.influence(e, x), simple.influence(e, x), rtol=1e-12,
                                   atol=1e-15)
