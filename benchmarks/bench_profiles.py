"""Time to classify a 1 km profile sampled every 25 mm (40 001 samples).

    python benchmarks/bench_profiles.py [--repeat N] [--check]

A seeded ISO 8608 class-C profile (``vbicheck surface generate``'s generator) is
written to a CSV file once (not timed). Then, per repetition: reading the CSV,
the Welch PSD, the power-law fit with its interval, the classes and the IRI per
100 m segment (all of ``vbicheck surface classify`` except printing), and the
same without the file. Budget: 1 s for the classification from the file;
``--check`` exits 1 when the median exceeds it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

BUDGET = 1.0  # s, read + classify a 1 km profile at 25 mm


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="repetitions (default 5)")
    parser.add_argument("--check", action="store_true", help="exit 1 over the budget")
    args = parser.parse_args()

    import numpy as np

    from vbicheck.core import surface as sf
    from vbicheck.profiles.classify import classify
    from vbicheck.profiles.io import read_profile, write_csv

    t = time.perf_counter()
    sd = sf.class_coefficient("iso-C", "mean")
    x, z = sf.synthetic_profile(1000.0, 0.025, sd, sf.PowerLaw(2.0),
                                (2 * np.pi * 0.0025, 2 * np.pi * 10.0), seed=1)
    gen = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "profile-1km.csv"
        write_csv(path, x, z)
        classify(read_profile(path))  # warm-up: scipy imports
        full, core = [], []
        for _ in range(args.repeat):
            t = time.perf_counter()
            prof = read_profile(path)
            t1 = time.perf_counter()
            res = classify(prof, segment=100.0)
            t2 = time.perf_counter()
            full.append(t2 - t)
            core.append(t2 - t1)
    ch = res.channels[0]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"profile: 1000 m at 0.025 m ({x.size} samples), iso-C, seed 1; generated in {gen:.2f} s")
    print(f"result: Gd(n0) = {ch.fit.gd_n0 * 1e6:.1f}e-6 m^3 (class {ch.iso_class}), "
          f"w = {ch.fit.waviness:.2f}, IRI = {ch.iri.overall:.2f} m/km, "
          f"{len(ch.iri.values)} segments")
    med = statistics.median(full)
    print(f"classify from CSV: median {med:.3f} s, min {min(full):.3f} s "
          f"(of which PSD + fit + IRI: median {statistics.median(core):.3f} s); "
          f"budget {BUDGET:.1f} s; load average {load:.1f}")
    if args.check and med > BUDGET:
        print(f"over budget: {med:.3f} s > {BUDGET:.1f} s", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
