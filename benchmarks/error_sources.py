"""How honest the DAF error estimate is, source by source (issue 13, item 2).

Not a speed benchmark: for Example 2 (three speeds), the three-span bridge and the
five-axle truck (25 m/s), every effect and surface class, it refines one source of
numerical error at a time and prints, per case, the actual error of each source, what the
estimate's parts say, and the ratio actual / estimate (1 = exact; below 1 the estimate
is safe, above 1 it understates):

* modes: six modes more (the step cut where the highest mode needs it,
  ``FAST_MODE_PHASE``, and the knots for it, ``tests/refined.py``); the estimate's part is
  the sum of the differences of the two mode-truncation companions (the runs on every
  ``SUBSET_STRIDE``-th panel with ``companion_drop`` modes fewer and as many more);
* frequency: twice the frequency points (no estimate of its own: it is inside the coarse
  companion's difference);
* step: half the step and knot spacing; the estimate's part is the time-step companion;
* all: the refined run of the tests (``tests/refined.py``: twelve modes more, twice the
  points, half the step and knots for its modes), against the reported estimate.

It also prints the companion with modes *more* alone (floored at ``ERROR_FLOOR`` like
the reported estimate), how well the difference from half the frequency points
measures the quadrature error, and two candidate estimates without the coarse companion's
double count of the mode truncation (it drops modes as the truncation companions do): the
modes-more and time-step companions alone, and the truncation and time-step companions
plus a coarse companion that keeps the modes (whose 1.5 times the step still counts the
step twice). docs/method.md section 5 has the same candidates at three speeds.
About 4 minutes on the 2-core machine::

    python benchmarks/error_sources.py
"""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from refined import refined_resolution  # noqa: E402
from test_estimates_cases import _three_span_case, _truck_case  # noqa: E402

from vbicheck.case import read_case  # noqa: E402
from vbicheck.core.amplification import amplification  # noqa: E402
from vbicheck.core.settings import SUBSET_STRIDE, companion_drop  # noqa: E402
from vbicheck.workflow import ERROR_FLOOR, case_model, run_case  # noqa: E402


def _variants(case, res) -> dict:
    """The runs that refine one source each, and the candidate's (name -> Resolution)."""
    def top(m: int) -> float:
        return float(case.bridge.frequencies(m)[-1])

    drop = companion_drop(case.bridge.n_spans)
    return {
        "modes": refined_resolution(case, res, modes=6, step=1.0, points=1, knots=1.0),
        "freq": dataclasses.replace(res, frequency_points=2 * res.frequency_points),
        "half": dataclasses.replace(res, frequency_points=max(8, res.frequency_points // 2)),
        "step": dataclasses.replace(res, time_step=res.time_step / 2,
                                    knot_spacing=res.knot_spacing / 2),
        "all": refined_resolution(case, res),
        "subset": dataclasses.replace(res, panel_stride=SUBSET_STRIDE),
        # the coarse companion without its mode drop (a candidate, not the workflow's)
        "nodrop": dataclasses.replace(res.coarsened(), modes=res.modes),
        # the workflow's companion with modes more (settings.companions)
        "plus": res.more_modes_companion(
            drop, top(res.modes + drop), float(case.bridge.wavenumbers(res.modes + drop)[-1])),
    }


def study(case) -> dict[str, np.ndarray]:
    """Per effect, class and speed: the actual errors and the estimate's parts [-]."""
    model = case_model(case)
    ref = model.statics()
    r = run_case(case, max_refinements=0)
    variants = _variants(case, r.resolution)
    cols: dict[str, list[float]] = {k: [] for k in (
        "daf", "estimate", "est_modes", "est_step", "est_coarse", "modes", "freq", "step",
        "all", "plus", "plus_diff", "half", "nodrop")}
    for speed in case.speeds:
        crs = {k: model.crossing(speed, v) for k, v in variants.items()}
        for s in case.surfaces:
            row = r.row(speed, s.label)
            daf = {k: amplification(cr, ref, s.coefficient, case.settings.peak_factor).effects
                   for k, cr in crs.items()}
            for name, e in row.effects.items():
                parts = (e.error_modes or 0.0) + (e.error_step or 0.0)
                cols["daf"].append(e.daf)
                cols["estimate"].append(e.error)
                cols["est_modes"].append(e.error_modes or 0.0)
                cols["est_step"].append(e.error_step or 0.0)
                cols["est_coarse"].append(max(e.error - parts, 0.0))
                for k in ("modes", "freq", "step", "all", "half", "nodrop"):
                    cols[k].append(abs(e.daf - daf[k][name].daf))
                plus = abs(daf["subset"][name].daf - daf["plus"][name].daf)
                cols["plus_diff"].append(plus)
                cols["plus"].append(max(plus, ERROR_FLOOR * e.daf))
    return {k: np.array(v) for k, v in cols.items()}


def _ratio_text(actual: np.ndarray, estimate: np.ndarray) -> str:
    q = actual / np.maximum(estimate, 1e-30)
    within = np.mean((q >= 1 / 3) & (q <= 3))
    return (f"actual/estimate median {np.median(q):.2f}, 10-90 % {np.percentile(q, 10):.2f}"
            f"-{np.percentile(q, 90):.2f}, max {q.max():.2f}; within 3x: {within:.0%}")


def main() -> None:
    cases = {
        "Example 2 (15, 25, 35 m/s)": read_case(ROOT / "examples" / "example-2-defaults.toml"),
        "three spans 25 + 35 + 25 m (25 m/s)": _three_span_case(),
        "five-axle truck, 40 m (25 m/s)": _truck_case(),
    }
    for label, case in cases.items():
        c = study(case)
        print(f"{label}: {c['daf'].size} DAFs")
        print(f"  actual error, median (max): modes {np.median(c['modes']):.1e} "
              f"({c['modes'].max():.1e}), frequency {np.median(c['freq']):.1e} "
              f"({c['freq'].max():.1e}), step {np.median(c['step']):.1e} "
              f"({c['step'].max():.1e}), all {np.median(c['all']):.1e} ({c['all'].max():.1e})")
        print(f"  estimate's parts, median: coarse companion {np.median(c['est_coarse']):.1e}, "
              f"modes {np.median(c['est_modes']):.1e}, step {np.median(c['est_step']):.1e}")
        print(f"  reported estimate vs all : {_ratio_text(c['all'], c['estimate'])}")
        print(f"  modes companions vs modes: {_ratio_text(c['modes'], c['est_modes'])}")
        print(f"  step companion vs step   : {_ratio_text(c['step'], c['est_step'])}")
        print(f"  modes more alone vs modes: {_ratio_text(c['modes'], c['plus'])}")
        print(f"  half the points vs freq  : {_ratio_text(c['freq'], c['half'])}")
        # candidates without the coarse companion's double count (floored once, as reported)
        floor = ERROR_FLOOR * c["daf"]
        plus_step = np.maximum(c["plus_diff"] + c["est_step"], floor)
        print(f"  modes more + step vs all : {_ratio_text(c['all'], plus_step)}")
        kept = np.maximum(c["nodrop"] + c["est_modes"] + c["est_step"], floor)
        print(f"  coarse keeping the modes + modes + step vs all: {_ratio_text(c['all'], kept)}")


if __name__ == "__main__":
    main()
