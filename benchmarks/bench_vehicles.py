"""Speed of the analysis for a five-axle tractor-semitrailer on the paper's 40 m bridge.

    python benchmarks/bench_vehicles.py [--repeat 3] [--preset cantero-2a3]

The case is the paper's Example 2 bridge with vbicheck's defaults (same-track axles,
stationary start, modes from the frequencies in play), three speeds (15, 25, 35 m/s)
and the five classes of the paper's Table 1, the vehicle a library preset (default
the VBI-2D 2A3 truck, 8 DOF). Prints the resolution, the analysis time (every speed, and
the companion runs of the error estimate; target at most 0.6 s) as wall clock and
CPU (this process and the forked child that shares the crossings), without the
companions, and the whole ``run_case`` with the automatic
refinements it takes when a check's margin lies within the error estimate.
"""

from __future__ import annotations

import argparse
import dataclasses

from bench_analysis import best_cpu_of, cpu_text  # run as a script: benchmarks/ is on the path

from vbicheck.case import parse_case
from vbicheck.core.settings import analysis_grid
from vbicheck.workflow import analyse, run_case

CASE = """
title = "Five-axle tractor-semitrailer on the paper's 40 m bridge"
[bridge]
span = 40.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
damping_ratio = 0.02
[vehicle]
preset = "{preset}"
[surface]
classes = ["smooth", "very-good", "good", "average", "poor"]
[analysis]
speeds = [15.0, 25.0, 35.0]
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--preset", default="cantero-2a3", help="library vehicle id")
    args = ap.parse_args()

    case = parse_case(CASE.format(preset=args.preset), f"bench ({args.preset})")
    r = run_case(case, max_refinements=0)  # warm-up (imports, caches)
    v = case.vehicle
    res = r.resolution
    nodes = analysis_grid(res, v, case.settings.axle_roughness)[0].size
    print(f"vehicle: {args.preset} ({v.model}, {v.n_axles} axles, {v.n_dof} DOF), "
          f"{len(case.surfaces)} classes, {len(case.speeds)} speeds, "
          f"{case.settings.axle_roughness}, {case.settings.start} start")
    print(f"resolution: {res.modes} modes, time step {res.time_step * 1e3:.2f} ms, "
          f"{res.frequency_points} frequency points ({nodes} nodes with {len(res.dense_bands)} "
          f"resonance bands); DAF error estimate <= {max(x.error['daf'] for x in r.rows):.1e}")
    wall, cpu, child = best_cpu_of(lambda: analyse(case), args.repeat)
    print(f"analysis, three speeds, five classes, with error estimate : {wall:.3f} s wall"
          f"   (target <= 0.6 s); {cpu_text(cpu, child)}")
    no_err = dataclasses.replace(
        case, settings=dataclasses.replace(case.settings, error_estimate=False))
    wall, cpu, child = best_cpu_of(lambda: analyse(no_err), args.repeat)
    print(f"analysis without the error-estimate run                  : {wall:.3f} s wall; "
          f"{cpu_text(cpu, child)}")
    full = []
    wall, cpu, child = best_cpu_of(lambda: full.append(run_case(case)), 1)
    print(f"run_case with its automatic refinements ({full[0].refinements})           : "
          f"{wall:.3f} s wall; {cpu_text(cpu, child)}")

if __name__ == "__main__":
    main()
