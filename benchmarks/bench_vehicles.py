"""Speed of the analysis for a five-axle tractor-semitrailer on the paper's 40 m bridge.

    python benchmarks/bench_vehicles.py [--repeat 3] [--preset cantero-2a3]

The case is the paper's Example 2 bridge with vbicheck's defaults (same-track axles,
stationary start, modes from the frequencies in play), three speeds (15, 25, 35 m/s)
and the five classes of the paper's Table 1, the vehicle a library preset (default
the VBI-2D 2A3 truck, 8 DOF). Prints the resolution and the analysis time with and
without the coarse companion run of the error estimate (target: at most 0.6 s).
"""

from __future__ import annotations

import argparse
import dataclasses

from bench_analysis import best_of  # run as a script: benchmarks/ is on the path

from vbicheck.case import parse_case
from vbicheck.workflow import run_case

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
    r = run_case(case)  # warm-up (imports, caches)
    v = case.vehicle
    print(f"vehicle: {args.preset} ({v.model}, {v.n_axles} axles, {v.n_dof} DOF), "
          f"{len(case.surfaces)} classes, {len(case.speeds)} speeds, "
          f"{case.settings.axle_roughness}, {case.settings.start} start")
    print(f"resolution: {r.resolution.modes} modes, time step "
          f"{r.resolution.time_step * 1e3:.2f} ms, {r.resolution.frequency_points} "
          f"frequency points; DAF error estimate <= {max(x.error['daf'] for x in r.rows):.1e}")
    t3 = best_of(lambda: run_case(case), args.repeat)
    no_err = dataclasses.replace(
        case, settings=dataclasses.replace(case.settings, error_estimate=False))
    t3n = best_of(lambda: run_case(no_err), args.repeat)
    print(f"three speeds, five classes, with error estimate : {t3:.3f} s   (target <= 0.6 s)")
    print(f"three speeds without the error-estimate run    : {t3n:.3f} s")


if __name__ == "__main__":
    main()
