"""Dynamics on continuous bridges: a moving force against a direct time integration,
convergence of every effect with modes and elements, the one-span limit, and the
effect that governs.

The direct integration is written here, independent of vbicheck: the same
Euler-Bernoulli beam as Hermite-cubic finite elements (own assembly), the moving
force as its consistent nodal load, the damping matrix that gives every mode of
that model the same damping ratio, Newmark's average-acceleration method over all
degrees of freedom (no modal truncation), moments recovered from the element end
forces.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vbicheck.core.amplification import amplification
from vbicheck.core.bridge import ContinuousBridge
from vbicheck.core.model import Model
from vbicheck.core.settings import AnalysisSettings
from vbicheck.core.vehicle import moving_forces

M, EI = 12000.0, 1.275e11  # kg/m, N m^2


class DirectBeam:
    """A beam on pinned supports as finite elements, integrated directly (Newmark)."""

    def __init__(self, spans, elements_per_span):
        self.spans = spans
        self.ne = elements_per_span
        self.h = [s / elements_per_span for s in spans]
        self.x = np.concatenate([[0.0]] + [
            sum(spans[:j]) + self.h[j] * np.arange(1, elements_per_span + 1)
            for j in range(len(spans))
        ])
        n_el = elements_per_span * len(spans)
        ndof = 2 * (n_el + 1)
        self.K = np.zeros((ndof, ndof))
        self.M = np.zeros((ndof, ndof))
        self.elements = []
        for e in range(n_el):
            h = self.h[e // elements_per_span]
            k = EI / h**3 * np.array([
                [12, 6 * h, -12, 6 * h], [6 * h, 4 * h**2, -6 * h, 2 * h**2],
                [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h**2, -6 * h, 4 * h**2]])
            m = M * h / 420 * np.array([
                [156, 22 * h, 54, -13 * h], [22 * h, 4 * h**2, 13 * h, -3 * h**2],
                [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h**2, -22 * h, 4 * h**2]])
            d = slice(2 * e, 2 * e + 4)
            self.K[d, d] += k
            self.M[d, d] += m
            self.elements.append((d, k, m))
        support_nodes = [j * elements_per_span for j in range(len(spans) + 1)]
        self.free = np.setdiff1d(np.arange(ndof), [2 * n for n in support_nodes])

    def element_load(self, xf, p):
        """The loaded element and the consistent load of a downward force p at xf on it."""
        if not 0.0 <= xf <= self.x[-1]:
            return 0, np.zeros(4)
        e = min(int(np.searchsorted(self.x, xf, side="right")) - 1, self.x.size - 2)
        h = self.x[e + 1] - self.x[e]
        s = (xf - self.x[e]) / h
        return e, p * np.array([1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3),
                                3 * s**2 - 2 * s**3, h * (-(s**2) + s**3)])

    def load(self, xf, p):
        """Consistent nodal load vector of a downward force p at xf (zero off the beam)."""
        f = np.zeros(self.K.shape[0])
        e, fe = self.element_load(xf, p)
        f[2 * e : 2 * e + 4] = fe
        return f

    def hogging(self, node, d, a, xf, p):
        """Hogging moment at ``node`` from the end forces of the element to its left
        (its own share of the load only; its damping forces are left out, 2 % of these)."""
        dofs, k, m = self.elements[node - 1]
        e, fe = self.element_load(xf, p)
        end = k @ d[dofs] + m @ a[dofs] - (fe if e == node - 1 else 0.0)
        return end[3]  # the end moment on the element's right end is EI w'' = -M_sagging

    def run(self, p, speed, dt, zeta):
        """Newmark (beta 1/4, gamma 1/2) from rest while the force crosses; damping ratio
        ``zeta`` in every mode, C = M V diag(2 zeta w) V^T M with V the M-orthonormal modes."""
        from scipy.linalg import eigh

        fr = self.free
        K, Mm = self.K[np.ix_(fr, fr)], self.M[np.ix_(fr, fr)]
        w2, V = eigh(K, Mm)
        C = Mm @ V @ np.diag(2 * zeta * np.sqrt(w2)) @ V.T @ Mm
        keff_inv = np.linalg.inv(K + 4.0 / dt**2 * Mm + 2.0 / dt * C)
        n = self.K.shape[0]
        d, v, a = np.zeros(n), np.zeros(n), np.zeros(n)
        steps = int(np.ceil(self.x[-1] / speed / dt))
        t = dt * np.arange(steps + 1)
        mid = [self.ne // 2 + j * self.ne for j in range(len(self.spans))]
        out = {"w": np.zeros((len(mid), t.size)), "hog": np.zeros(t.size)}
        f = self.load(0.0, p)
        a[fr] = np.linalg.solve(Mm, f[fr] - K @ d[fr])
        for i in range(1, t.size):
            f = self.load(speed * t[i], p)
            rhs = (f[fr] + Mm @ (4 / dt**2 * d[fr] + 4 / dt * v[fr] + a[fr])
                   + C @ (2 / dt * d[fr] + v[fr]))
            dn = np.zeros(n)
            dn[fr] = keff_inv @ rhs
            an = 4 / dt**2 * (dn - d) - 4 / dt * v - a
            v = v + dt / 2 * (a + an)
            d, a = dn, an
            out["w"][:, i] = d[2 * np.array(mid)]
            out["hog"][i] = self.hogging(self.ne, d, a, speed * t[i], p)
        return t, out


def test_direct_beam_sign_convention_static():
    # the independent model's hogging moment equals the three-moment value statically
    beam = DirectBeam((30.0, 30.0), 40)
    for a in (12.0, 29.8, 30.2):  # also with the load on either element at the support
        f = beam.load(a, 1.0)
        d = np.zeros(beam.K.shape[0])
        fr = beam.free
        d[fr] = np.linalg.solve(beam.K[np.ix_(fr, fr)], f[fr])
        b = min(a, 60.0 - a)
        assert beam.hogging(40, d, np.zeros_like(d), a, 1.0) == pytest.approx(
            b * (30.0**2 - b**2) / (4 * 30.0**2), rel=1e-9)


def test_moving_force_on_two_spans_against_direct_newmark_integration():
    # 100 kN at 60 m/s over 2 x 30 m (alpha = v / (2 f1 L) = 0.18), 2 % damping in every mode
    spans, p, speed = (30.0, 30.0), 100e3, 60.0
    t, direct = DirectBeam(spans, 40).run(p, speed, dt=5e-4, zeta=0.02)
    # the direct model is converged: 80 and 160 elements, or half the step, change these
    # histories by < 1e-4 of their peaks (deflection) and 2e-4 (support moment)
    references = (("deflection:span-1", direct["w"][0]), ("deflection:span-2", direct["w"][1]),
                  ("moment:support-2", direct["hog"]))
    for modes, history_tol in ((10, 5e-3), (None, None)):
        bridge = ContinuousBridge(spans, M, EI, damping_ratio=0.02, modes=modes)
        model = Model(bridge, moving_forces([p]), settings=AnalysisSettings(error_estimate=False))
        cr = model.crossing(speed, model.resolve([speed]), random=False)
        for name, ref in references:
            ours = np.interp(t, cr.time, cr.history(name))
            scale = np.abs(ref).max()
            # peaks: observed <= 2e-4 with 10 modes, 2.7e-3 (support moment) with the
            # default 3 modes of a moving force
            assert np.abs(ours).max() == pytest.approx(scale, rel=5e-3), (modes, name)
            if history_tol:
                # the whole history to 0.5 % of the peak (observed 1.8e-4 for the
                # deflections, 3.3e-3 for the support moment, whose early ringing is
                # carried by the higher modes)
                err = np.abs(ours - ref).max() / scale
                assert err < history_tol, (name, err)


def _effects_daf(model, speed, res, sd=2e-6):
    ref = model.statics()
    a = amplification(model.crossing(speed, res), ref, sd, 1.0)
    return {k: e.daf for k, e in a.effects.items()}


@pytest.fixture(scope="module")
def three_span(examples_dir):
    from vbicheck.case import load_case

    case = load_case(examples_dir / "example-2-defaults.toml")
    bridge = ContinuousBridge((25.0, 35.0, 25.0), M, EI, 0.02)
    return Model(bridge, case.vehicle, case.roughness,
                 dataclasses.replace(case.settings, error_estimate=False))


def test_every_effect_converges_with_modes_and_elements(three_span):
    # 25 + 35 + 25 m, the paper's half car at 35 m/s on a good surface: the default
    # resolution (8 modes) against 8 more modes (with the time step that goes with them)
    # and against a mesh of 160 elements per span
    model, speed = three_span, 35.0
    res = model.resolve([speed])
    base = _effects_daf(model, speed, res)

    def variant(**kw):
        m = Model(dataclasses.replace(model.bridge, **kw), model.vehicle, model.roughness,
                  model.settings)
        return _effects_daf(m, speed, m.resolve([speed]))

    more, finer = variant(modes=res.modes + 8), variant(elements_per_span=160)
    for name, daf in base.items():
        kind, place = name.split(":")
        # modes: 0.1 % for deflections and moments (observed <= 9.3e-4, the hogging
        # moments); 0.25 % for shears (observed 1.7e-3); 0.8 % for the reactions over
        # interior supports (observed 6.4e-3: the jump of the shear there carries the
        # dynamic part of modes above the wheel-hop range)
        tol = {"deflection": 1e-3, "moment": 1e-3, "shear": 2.5e-3, "reaction": 2.5e-3}[kind]
        if kind == "reaction" and place not in ("support-1", "support-4"):
            tol = 8e-3
        assert more[name] == pytest.approx(daf, rel=tol), name
        # elements: observed <= 5e-6 for every effect
        assert finer[name] == pytest.approx(daf, rel=2e-5), name


def test_one_span_finite_element_model_is_the_closed_form(examples_dir):
    from vbicheck.case import load_case

    case = load_case(examples_dir / "example-2-defaults.toml")
    simple = Model(case.bridge, case.vehicle, case.roughness, case.settings)
    one = Model(ContinuousBridge((40.0,), M, EI, 0.02), case.vehicle, case.roughness,
                case.settings)
    res = simple.resolve([35.0])
    a, b = _effects_daf(simple, 35.0, res), _effects_daf(one, 35.0, res)
    assert a.keys() == b.keys()
    for name in a:
        # the closed-form and the finite-element modes (errors <= 7e-6 in the fifth
        # mode): deflection and moment to 1e-6, shear and reaction to 5e-6
        tol = 1e-6 if name.startswith(("deflection", "moment")) else 5e-6
        assert b[name] == pytest.approx(a[name], rel=tol), name


def test_a_continuous_bridge_where_the_hogging_moment_governs(three_span):
    # Two 40 m spans, the paper's half car at 15 m/s on a good surface: the support
    # moment, fed by the random loads on both spans, amplifies most of all effects
    # (1.156 against 1.132 for the next, the reaction under it).
    model = three_span
    m = Model(ContinuousBridge((40.0, 40.0), M, EI, 0.02), model.vehicle, model.roughness,
              model.settings)
    dafs = _effects_daf(m, 15.0, m.resolve([15.0]), sd=2e-6)
    ranked = sorted(dafs, key=dafs.get, reverse=True)
    assert ranked[0] == "moment:support-2", dafs
    assert dafs[ranked[0]] > 1.01 * dafs[ranked[1]]


SHORT_END_SPAN = """
[bridge]
spans = [10.0, 60.0]
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
[vehicle]
preset = "paper-half-car"
[surface]
classes = ["smooth"]
[analysis]
speeds = [2.0]
sections = [5.0]
"""


def test_a_short_end_span_crawl_gives_dafs_of_one_in_each_effects_sense():
    """A crawl over a smooth deck is quasi-static: every DAF is 1 (an exploratory tester's
    case). Mid-span of the 10 m end span sags at most 739.4 kN m under the two 196.2 kN
    axles but hogs 1939 kN m (M_B / 2, M_B = 3879 kN m with both axles on the 60 m span):
    the DAF of ``moment:span-1`` (sagging) once took the hogging extreme, 1939 / 739.4 =
    2.623, and failed every code; the same point as a section is hogging (its larger static
    extreme) with its own DAF of 1."""
    from vbicheck.case import parse_case
    from vbicheck.workflow import run_case

    res = run_case(parse_case(SHORT_END_SPAN, "short-end-span"))
    effects = res.rows[0].effects
    # the crawl's dynamic increment and the sampling of a kinked influence line's peak:
    # a regression pin, not a bound: observed within 7.2e-4 of 1, 1e-3 leaves that a third
    # more and is far below the defect's 2.623
    for name, e in effects.items():
        assert e.daf == pytest.approx(1.0, abs=1e-3), name
    sag, hog = effects["moment:span-1"], effects["moment:x=5"]
    assert sag.static == pytest.approx(739.39e3, rel=1e-4)
    assert hog.static == pytest.approx(1939.4e3, rel=1e-4)
    assert sag.max_deterministic == pytest.approx(sag.static, rel=2e-3)
    # the end support's uplift (M_B / 10 = 388 kN) is not its downward reaction (350 kN)
    assert effects["reaction:support-1"].max_deterministic == pytest.approx(350.47e3, rel=2e-3)
    # the opposite senses that are the larger are named: the support's uplift; not span 1's
    # hogging, which the section at its mid-span computes
    assert res.statics.opposite["reaction:support-1"] == pytest.approx(387.89e3, rel=1e-4)
    assert res.statics.opposite["moment:span-1"] == pytest.approx(1939.4e3, rel=1e-4)
    named = [w.split(":")[0] + ":" + w.split(":")[1] for w in res.warnings if "extreme" in w]
    assert named == ["shear:support-1", "reaction:support-1"]
    no_section = parse_case(SHORT_END_SPAN.replace("sections = [5.0]\n", ""), "no-section")
    from vbicheck.workflow import case_model, opposite_sense_warnings

    model = case_model(no_section)
    text = opposite_sense_warnings(model, model.statics())
    assert any(w.startswith("moment:span-1: its hogging extreme") and
               "add 5 to analysis.sections" in w for w in text), text
    # a simple span: no opposite sense exceeds
    simple = parse_case(SHORT_END_SPAN.replace("spans = [10.0, 60.0]", "span = 30.0"), "simple")
    assert case_model(simple).statics().opposite == {}
