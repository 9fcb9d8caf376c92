"""Speed of the analysis engine at default accuracy: the paper's Example 2, a three-span bridge.

    python benchmarks/bench_analysis.py [--repeat 5] [--mc 400] [--startup 5]

Prints: analysis time for one speed with all five surface classes and for
three speeds (including the coarse companion run of the error estimate), the
arithmetic lower bound of that analysis (the matrix products it cannot avoid,
counted from its step, state and frequency counts, at the rate this machine's
numpy reaches for those shapes) and the ratios to it of the analysis's CPU in one process
and of both processes of the forked analysis, the CPU time of the post-processing (every
class's amplification, the companions' DAFs, the checks), the whole-process time of
``vbicheck run examples/example-2-defaults.toml --json -`` and the start-up time
of the light commands (benchmarks/bench_startup.py),
peak memory, the Monte Carlo ensemble that reaches the same accuracy
(sigma within 1 %: N = 1/(2 * 0.01^2) = 5000) with its time, as a ratio, and
the paper's half car on a bridge continuous over 25 + 35 + 25 m (three speeds,
five classes, every default load effect: 16). Times are wall clock (best of
``--repeat``) and, beside them, the CPU time of this process and of the forked child
that shares the crossings on a machine with two cores (``VBICHECK_ANALYSIS_FORK=0``
keeps them in one process), which a loaded machine inflates less. The analysis runs in
the command's environment (``vbicheck.cli`` is imported before numpy: one BLAS thread).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import resource
import statistics
import time
import tracemalloc
from pathlib import Path

# the analysis as `vbicheck run` runs it: importing vbicheck.cli sets the command's
# environment before numpy loads (one BLAS thread: OpenBLAS's idle worker thread made the
# forked analysis cost about a fifth more CPU, measured here before this import)
import vbicheck.cli  # noqa: F401

# isort: split
import numpy as np

from vbicheck.case import load_case
from vbicheck.core.crossing import time_grid
from vbicheck.core.montecarlo import ensemble
from vbicheck.core.settings import analysis_grid, companions, resolve
from vbicheck.forking import ANALYSIS_SWITCH as FORK_SWITCH
from vbicheck.workflow import analyse, case_model, run_case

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


def best_cpu_of(fn, repeat: int) -> tuple[float, float, float]:
    """Best wall-clock time of ``fn``, and the CPU time of this process and of its child
    processes (the forked child that shares the crossings, vbicheck.forking) in that
    run. [s]"""
    best = None
    for _ in range(repeat):
        t0, c0, k0 = time.perf_counter(), time.process_time(), _children_cpu()
        fn()
        run = (time.perf_counter() - t0, time.process_time() - c0, _children_cpu() - k0)
        best = run if best is None or run[0] < best[0] else best
    return best


def _children_cpu() -> float:
    t = os.times()
    return t.children_user + t.children_system


def cpu_text(cpu: float, child: float) -> str:
    return (f"{cpu + child:.3f} s CPU ({cpu:.3f} s this process + {child:.3f} s forked child)"
            if child > 0 else f"{cpu:.3f} s CPU (one process)")


def matmul_rate(n: int, cols: int, repeat: int = 3) -> float:
    """Rate [flop/s of process CPU time] of the product the propagation repeats:
    (n x n) real times (n x cols) real, one at a time as the step loop does."""
    from vbicheck.core.linalg import one_blas_thread

    rng = np.random.default_rng(0)
    E = np.linalg.qr(rng.standard_normal((64, n, n)))[0]  # orthogonal: no overflow
    S = rng.standard_normal((n + 1, n, cols))
    best = float("inf")
    with one_blas_thread():  # as the analysis runs them
        for _ in range(repeat):
            t0 = time.process_time()
            for _ in range(8):
                for k in range(64):
                    np.matmul(E[k], S[k % n], out=S[k % n + 1])
            best = min(best, time.process_time() - t0)
    return 8 * 64 * 2.0 * n * n * cols / best


def lower_bound(case) -> tuple[float, float, float, str]:
    """The arithmetic an analysis of ``case`` (every speed, and the companion runs of the
    error estimate) cannot avoid: propagating the complex state of every roughness
    frequency through every step (one real (n x n)(n x 2k) product) and forming the
    outputs (one (n_out x n)(n x 2k) product per node). Each run's products are timed at
    the rate numpy reaches for that run's own shape (a companion on a quarter of the
    panels multiplies narrower matrices, which numpy does at a lower rate). Returns
    (flop, seconds at each run's rate, seconds at the main run's rate for all,
    description)."""
    model = case_model(case)
    res = model.resolve(case.speeds)
    # the companions as the workflow runs them (the subset ones on a quarter of the panels)
    runs = ([res, *(r for _, r in companions(res, case.bridge))]
            if case.settings.error_estimate else [res])
    flops, seconds, steps_total, counts, rates = 0.0, 0.0, 0, [], {}
    n_out = len(model.effects) + case.vehicle.n_axles + 1
    for r in runs:
        n = 2 * (r.modes + case.vehicle.n_dof)
        k = analysis_grid(r, case.vehicle, case.settings.axle_roughness)[0].size
        if case.settings.axle_roughness == "independent":
            k *= case.vehicle.n_axles
        if (n, 2 * k) not in rates:
            rates[n, 2 * k] = matmul_rate(n, 2 * k)
        run_flops = 0.0
        for v in case.speeds:
            steps = time_grid(case.bridge, case.vehicle, v, r.time_step).size - 1
            run_flops += steps * 2.0 * (n * n + n_out * n) * 2 * k
            steps_total += steps
        flops += run_flops
        seconds += run_flops / rates[n, 2 * k]
        counts.append(f"{n} states x {k} frequencies at {rates[n, 2 * k] / 1e9:.1f} GFLOP/s")
        if r is res:
            main_rate = rates[n, 2 * k]
    text = (f"{steps_total} steps over {len(case.speeds)} speeds and {len(runs)} runs "
            f"({'; '.join(counts)}), {flops / 1e9:.2f} GFLOP")
    return flops, seconds, flops / main_rate, text


def postprocess_cpu(case, repeat: int) -> float:
    """Best CPU time [s] of the post-processing of ``case``'s computed crossings: every
    class's amplification, the companions' DAFs, the checks (``workflow._assemble``; the
    static reference computed before, as ``run_case`` computes it once)."""
    from vbicheck.workflow import _assemble, spectra

    model = case_model(case)
    res = model.resolve(case.speeds)
    runs = {sp: analyse(case, resolution=res, spectrum=sp) for sp in spectra(case)}
    model.statics()
    coarse = res.coarsened() if case.settings.error_estimate else None
    best = float("inf")
    for _ in range(repeat):
        c0 = time.process_time()
        _assemble(case, model, res, coarse, runs, (), time.perf_counter(), refinements=0)
        best = min(best, time.process_time() - c0)
    return best


def one_process_cpu(case, repeat: int) -> float:
    """CPU time [s] of the analysis of ``case`` in this process alone (the fork to a child
    turned off, :data:`FORK_SWITCH`), in the fastest of ``repeat`` runs (wall clock, as
    :func:`best_cpu_of`): the work the arithmetic bound is compared with, at the rate one
    process reaches; the forked analysis trades CPU for wall time."""
    before = os.environ.get(FORK_SWITCH)
    os.environ[FORK_SWITCH] = "0"
    try:
        return best_cpu_of(lambda: analyse(case), repeat)[1]
    finally:
        if before is None:
            del os.environ[FORK_SWITCH]
        else:
            os.environ[FORK_SWITCH] = before


def paired_ratios(case, repeat: int) -> tuple[list[float], list[float], tuple]:
    """The analysis's CPU over its arithmetic bound, ``repeat`` times, each bound measured
    just before its two analyses (one in this process alone, one forked: both processes'
    CPU), since the machine's speed moves by up to 2x within a minute and a ratio of
    figures taken minutes apart measures that. Returns (one-process ratios, forked ratios,
    the lower_bound of the fastest rate measured)."""
    one, forked, bounds = [], [], []

    def forked_cpu() -> float:
        _, cpu, child = best_cpu_of(lambda: analyse(case), 1)
        return cpu + child

    for k in range(repeat):
        b = lower_bound(case)
        bounds.append(b)
        # the order alternates, so that a drift within a pair favours neither
        if k % 2:
            forked.append(forked_cpu() / b[1])
            one.append(one_process_cpu(case, 1) / b[1])
        else:
            one.append(one_process_cpu(case, 1) / b[1])
            forked.append(forked_cpu() / b[1])
    return one, forked, min(bounds, key=lambda b: b[1])


def process_time_of_run(repeat: int) -> tuple[float, float]:
    """Median wall-clock and CPU time [s] of the whole ``vbicheck run CASE --json -`` process."""
    from bench_startup import time_command

    return time_command(["run", str(CASE.relative_to(ROOT)), "--json", "-"], repeat)


def continuous_benchmark(repeat: int) -> None:
    case = load_case(CONTINUOUS)
    case = dataclasses.replace(case, settings=dataclasses.replace(case.settings, sections=()))
    r = run_case(case)
    res = case_model(case).resolve(case.speeds)
    print(
        f"\nthree-span bridge {CONTINUOUS.relative_to(ROOT)} (25 + 35 + 25 m, half car, "
        f"{len(case.surfaces)} classes, {len(r.statics.effects)} effects): "
        f"{res.modes} modes, time step {res.time_step * 1e3:.2f} ms (run_case refines "
        f"{r.refinements} time(s), to {r.resolution.modes} modes and "
        f"{r.resolution.time_step * 1e3:.2f} ms)"
    )
    wall, cpu, child = best_cpu_of(lambda: analyse(case), repeat)
    print(f"analysis, three speeds with error estimate : {wall:.3f} s wall   (target <= 1 s);"
          f" {cpu_text(cpu, child)}")
    wall, cpu, child = best_cpu_of(lambda: run_case(case), repeat)
    print(f"run_case (analysis, amplification, checks) : {wall:.3f} s wall; "
          f"{cpu_text(cpu, child)}")
    print(f"post-processing (amplification, checks)     : "
          f"{postprocess_cpu(case, repeat) * 1e3:.1f} ms CPU")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument(
        "--mc", type=int, default=400, help="ensemble size actually run (time scales with N)"
    )
    ap.add_argument("--startup", type=int, default=5,
                    help="processes per start-up figure (0: none)")
    args = ap.parse_args()

    case = load_case(CASE)
    one = dataclasses.replace(case, speeds=(35.0,))
    run_case(one)  # warm-up (imports, caches)
    r = run_case(case)
    print(
        f"case: {CASE.relative_to(ROOT)} ({case.vehicle.model}, {len(case.surfaces)} classes,"
        f" {case.settings.axle_roughness}, {case.settings.start} start)"
    )
    nodes = analysis_grid(r.resolution, case.vehicle, case.settings.axle_roughness)[0].size
    print(
        f"resolution: {r.resolution.modes} modes, time step {r.resolution.time_step * 1e3:.2f} ms,"
        f" {r.resolution.frequency_points} frequency points ({nodes} nodes with the resonance"
        f" bands and the same-track split); DAF error estimate <="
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
    wall, cpu, child = best_cpu_of(lambda: analyse(case), args.repeat)
    alone = one_process_cpu(case, args.repeat)
    print(f"analysis alone (three speeds + error-estimate runs): {wall:.3f} s wall; "
          f"{cpu_text(cpu, child)}; in one process ({FORK_SWITCH}=0) {alone:.3f} s CPU")
    print(f"post-processing (every class's amplification, the companions' DAFs, checks): "
          f"{postprocess_cpu(case, args.repeat) * 1e3:.1f} ms CPU")
    alone_ratios, forked_ratios, (flops, bound, bound_main, text) = paired_ratios(
        case, args.repeat)
    print(f"arithmetic lower bound: {text} = {bound * 1e3:.1f} ms at the fastest rate "
          f"measured; each analysis against the bound measured just before it "
          f"({args.repeat} pairs): CPU in one process / bound = "
          f"{statistics.median(alone_ratios):.1f} (median; {min(alone_ratios):.1f}-"
          f"{max(alone_ratios):.1f})   (target <= 5); both processes of the forked analysis / "
          f"bound = {statistics.median(forked_ratios):.1f} ({min(forked_ratios):.1f}-"
          f"{max(forked_ratios):.1f})")
    print(f"  (the fastest runs against the fastest rate: {alone / bound:.1f} and "
          f"{(cpu + child) / bound:.1f}; with every run's products at the main run's rate, "
          f"{bound_main * 1e3:.1f} ms: {alone / bound_main:.1f} and "
          f"{(cpu + child) / bound_main:.1f})")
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
    if args.mc > 0:
        monte_carlo(case, args.mc, t1)
    continuous_benchmark(args.repeat)

    if args.startup <= 0:  # --startup 0: no process timings
        return
    wall, cpu = process_time_of_run(args.startup)
    print(f"\nwhole process `vbicheck run {CASE.relative_to(ROOT)} --json -`: {wall:.3f} s wall, "
          f"{cpu:.3f} s CPU (median of {args.startup}; target <= 0.35 s)")
    from bench_startup import report

    report(args.startup)


def monte_carlo(case, n_mc: int, t1: float) -> None:
    """Time of an ensemble of ``n_mc`` and the extrapolation to sigma within 1 %."""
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
        n_mc,
        seed=1,
    )
    t_mc = time.perf_counter() - t0
    n_needed = int(np.ceil(1 / (2 * 0.01**2)))
    t_needed = t_mc * n_needed / n_mc
    print(
        f"Monte Carlo: N = {n_mc} took {t_mc:.2f} s; sigma within 1 % needs N = {n_needed},"
        f" about {t_needed:.0f} s (linear in N) = {t_needed / t1:.0f} x the spectral analysis"
        f" of one speed"
    )


if __name__ == "__main__":
    main()
