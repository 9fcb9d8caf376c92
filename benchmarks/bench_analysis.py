"""Speed of the analysis engine at default accuracy: the paper's Example 2, a three-span bridge.

    python benchmarks/bench_analysis.py [--repeat 5] [--mc 400]

Prints: analysis time for one speed with all five surface classes and for
three speeds (including the coarse companion run of the error estimate),
peak memory, the Monte Carlo ensemble that reaches the same accuracy
(sigma within 1 %: N = 1/(2 * 0.01^2) = 5000) with its time, as a ratio, and
the paper's half car on a bridge continuous over 25 + 35 + 25 m (three speeds,
five classes, every default load effect: 16). Times are wall clock (best of
``--repeat``) and, beside them, the process CPU time, which a loaded machine
inflates less.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import resource
import time
import tracemalloc
from pathlib import Path

import numpy as np

from vbicheck.case import load_case
from vbicheck.core.montecarlo import ensemble
from vbicheck.core.settings import resolve
from vbicheck.workflow import run_case

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "examples" / "example-2-defaults.toml"
CONTINUOUS = ROOT / "examples" / "continuous" / "three-span-half-car.toml"


def best_of(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def best_cpu_of(fn, repeat: int) -> tuple[float, float]:
    """Best wall-clock and best process CPU time of ``fn``'s analysis part. [s]"""
    wall, cpu = [], []
    for _ in range(repeat):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
    return min(wall), min(cpu)


def continuous_benchmark(repeat: int) -> None:
    from vbicheck.workflow import analyse

    case = load_case(CONTINUOUS)
    case = dataclasses.replace(case, settings=dataclasses.replace(case.settings, sections=()))
    r = run_case(case)
    print(
        f"\nthree-span bridge {CONTINUOUS.relative_to(ROOT)} (25 + 35 + 25 m, half car, "
        f"{len(case.surfaces)} classes, {len(r.statics.effects)} effects): "
        f"{r.resolution.modes} modes, time step {r.resolution.time_step * 1e3:.2f} ms"
    )
    wall, cpu = best_cpu_of(lambda: analyse(case), repeat)
    print(f"analysis, three speeds with error estimate : {wall:.3f} s wall, {cpu:.3f} s CPU"
          f"   (target <= 1 s)")
    wall, cpu = best_cpu_of(lambda: run_case(case), repeat)
    print(f"run_case (analysis, amplification, checks) : {wall:.3f} s wall, {cpu:.3f} s CPU")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--mc", type=int, default=400, help="ensemble size actually run (time scales with N)"
    )
    args = ap.parse_args()

    case = load_case(CASE)
    one = dataclasses.replace(case, speeds=(35.0,))
    run_case(one)  # warm-up (imports, caches)
    r = run_case(case)
    print(
        f"case: {CASE.relative_to(ROOT)} ({case.vehicle.model}, {len(case.surfaces)} classes,"
        f" {case.settings.axle_roughness}, {case.settings.start} start)"
    )
    print(
        f"resolution: {r.resolution.modes} modes, time step {r.resolution.time_step * 1e3:.2f} ms,"
        f" {r.resolution.frequency_points} frequency points; DAF error estimate <="
        f" {max(row.error['daf'] for row in r.rows):.1e}"
    )
    t1 = best_of(lambda: run_case(one), args.repeat)
    t3 = best_of(lambda: run_case(case), args.repeat)
    no_err = dataclasses.replace(
        case, settings=dataclasses.replace(case.settings, error_estimate=False)
    )
    t3n = best_of(lambda: run_case(no_err), args.repeat)
    print(f"one speed (35 m/s), 5 classes, with error estimate : {t1:.3f} s   (target <= 0.2 s)")
    print(f"three speeds (15, 25, 35 m/s), with error estimate : {t3:.3f} s   (target <= 0.6 s)")
    print(f"three speeds without the error-estimate run       : {t3n:.3f} s")
    print(f"(machine load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")

    tracemalloc.start()
    run_case(case)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(
        f"peak memory of the analysis (tracemalloc): {peak / 2**20:.1f} MB;"
        f" process peak RSS incl. imports: {rss:.0f} MB   (target < 500 MB)"
    )

    # Monte Carlo: the ensemble that gives sigma within 1 % (one standard error)
    res = resolve(case.bridge, case.vehicle, case.roughness, np.array([35.0]), case.settings)
    t0 = time.perf_counter()
    ensemble(
        case.bridge,
        case.vehicle,
        case.roughness,
        35.0,
        case.settings,
        res,
        np.array([20.0, 40.0]),
        args.mc,
        seed=1,
    )
    t_mc = time.perf_counter() - t0
    n_needed = int(np.ceil(1 / (2 * 0.01**2)))
    t_needed = t_mc * n_needed / args.mc
    print(
        f"Monte Carlo: N = {args.mc} took {t_mc:.2f} s; sigma within 1 % needs N = {n_needed},"
        f" about {t_needed:.0f} s (linear in N) = {t_needed / t1:.0f} x the spectral analysis"
        f" of one speed"
    )
    continuous_benchmark(args.repeat)


if __name__ == "__main__":
    main()
