"""Calibration of the cost guard: estimated against measured time and memory.

    python benchmarks/bench_cost_guard.py [--repeat 2] [--quick] [--fit]

For a spread of sizes (bridge modes, speeds, frequency points, same-track or
independent axles) of the paper's Example 2 it runs the analysis of one
speed (the crossing and, as in every case, its coarser companion run) and
prints the guard's estimate (:func:`vbicheck.case.cost.estimate_cost`)
against the best of ``--repeat`` wall times and the tracemalloc peak, with
their ratios. ``--fit`` refits the per-crossing constants of
:mod:`vbicheck.case.cost` (non-negative least squares on relative errors)
from single crossings. Measured times depend on the machine and its load:
run it on an idle machine before changing the constants. The analysis runs in the
command's environment (``vbicheck.cli`` is imported before numpy: one BLAS thread), as the
guard's estimates are of `vbicheck run`'s analysis.
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import tracemalloc
from pathlib import Path

import vbicheck.cli  # noqa: F401  (the command's environment, before numpy)

# isort: split
import numpy as np

from vbicheck.case import cost, load_case
from vbicheck.core.crossing import analyse_crossing
from vbicheck.core.settings import analysis_grid, resolve
from vbicheck.workflow import analyse

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "example-2-defaults.toml"
#: (modes, speed [m/s], frequency points, axle roughness)
SIZES = [
    (3, 35.0, 64, "same-track"),
    (5, 25.0, 183, "same-track"),
    (5, 10.0, 183, "independent"),
    (9, 35.0, 183, "same-track"),
    (9, 15.0, 64, "independent"),
    (15, 35.0, 64, "same-track"),
    (5, 10.0, 500, "same-track"),
]
QUICK = SIZES[:3]


def _case(modes: int, speed: float, points: int, axles: str):
    case = load_case(CASE)
    settings = dataclasses.replace(case.settings, frequency_points=points, axle_roughness=axles)
    return dataclasses.replace(case, bridge=dataclasses.replace(case.bridge, modes=modes),
                               speeds=(speed,), settings=settings,
                               surfaces=tuple(s for s in case.surfaces if s.label == "good"))


def _best(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def _peak(fn) -> float:
    tracemalloc.start()
    try:
        fn()
        return float(tracemalloc.get_traced_memory()[1])
    finally:
        tracemalloc.stop()


def compare(sizes, repeat: int) -> None:
    print(f"{'modes':>5} {'v m/s':>6} {'points':>6} {'axles':>11} {'steps':>6} | "
          f"{'est s':>7} {'meas s':>7} {'ratio':>5} | {'est MB':>7} {'meas MB':>7} {'ratio':>5}")
    for size in sizes:
        case = _case(*size)
        est = cost.estimate_cost(case.bridge, case.vehicle, case.roughness, case.speeds,
                                 case.settings)
        seconds = _best(lambda c=case: analyse(c), repeat)
        peak = _peak(lambda c=case: analyse(c))
        print(f"{size[0]:5d} {size[1]:6.0f} {size[2]:6d} {size[3]:>11} {est.total_steps:6d} | "
              f"{est.seconds:7.2f} {seconds:7.2f} {est.seconds / seconds:5.2f} | "
              f"{est.memory / 1e6:7.1f} {peak / 1e6:7.1f} {est.memory / peak:5.2f}")


def fit(sizes, repeat: int) -> None:
    from scipy.optimize import nnls

    tf, tm, ts, ms = [], [], [], []
    for modes, speed, points, axles in sizes:
        case = _case(modes, speed, points, axles)
        res = resolve(case.bridge, case.vehicle, case.roughness, np.asarray(case.speeds),
                      case.settings)
        k = cost.step_count(case.bridge, case.vehicle, speed, res.time_step)
        n = 2 * (res.modes + case.vehicle.n_dof)
        inputs = 1 if axles == "same-track" else case.vehicle.n_axles
        c = analysis_grid(res, case.vehicle, axles)[0].size * inputs

        def run(case=case, res=res, speed=speed):
            return analyse_crossing(case.bridge, case.vehicle, case.roughness, speed,
                                    case.settings, res)

        ts.append(_best(run, repeat))
        ms.append(_peak(run))
        tf.append([k * n**3, k * n**2 * c])
        tm.append([k * n**2, cost.BLOCK * n * c])
    for name, x, y in (("time [s]", tf, ts), ("memory [bytes]", tm, ms)):
        x, y = np.asarray(x, float), np.asarray(y, float)
        coef, _ = nnls(x / y[:, None], np.ones_like(y))
        ratio = (x @ coef) / y
        print(f"{name}: constants {', '.join(f'{v:.3g}' for v in coef)}; "
              f"fit / measured {ratio.min():.2f} .. {ratio.max():.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="three small sizes only")
    ap.add_argument("--fit", action="store_true", help="refit the per-crossing constants")
    args = ap.parse_args()
    sizes = QUICK if args.quick else SIZES
    if args.fit:
        fit(sizes, args.repeat)
    compare(sizes, args.repeat)


if __name__ == "__main__":
    main()
