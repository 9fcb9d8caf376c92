"""Start-up time of the light commands (and of a run without a report), as a user times them.

    python benchmarks/bench_startup.py [--repeat 7]

Each command runs ``--repeat`` times as its own process (the console script's code
path); the median wall-clock time and the median CPU time
(user + system of the child, which a loaded machine inflates less) are printed
against the targets of issue 13: 0.25 s for ``--help``, ``codes list|show|daf``,
``schema`` and ``init``; 0.3 s for ``info``; 0.35 s for ``run ... --json -``.

Each command first runs once untimed with bytecode writing allowed (an installed package
has its ``.pyc`` files; a checkout under ``PYTHONDONTWRITEBYTECODE=1`` would otherwise
compile every vbicheck module in every timed run). The floors follow: an empty
interpreter, ``import typer``, typer plus pydantic's ``BaseModel`` (what ``codes``, whose
provisions are pydantic models, and ``info`` and ``run``, whose case and vehicle models are,
stand on; ``--help``, ``schema`` and ``init`` import no pydantic since typer is held below
0.29, which coerces every parameter through a pydantic ``TypeAdapter``), and
``import numpy`` (what ``info`` and ``run`` cannot do without). The floors are taken in the
command's environment, which ``vbicheck.cli`` sets for itself before numpy loads and this
script imports it for (one BLAS thread: ``import numpy`` costs about 0.13 s more CPU with
OpenBLAS's default threads, which the command never starts).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import vbicheck.cli  # noqa: F401  (the command's environment, for the floors)

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = "examples/example-2-defaults.toml"

#: what the console script runs
LAUNCH = "import sys; from vbicheck.cli import main; main()"

#: (label, arguments, target [s])
COMMANDS = (
    ("--help", ["--help"], 0.25),
    ("codes list", ["codes", "list"], 0.25),
    ("codes show", ["codes", "show", "aashto-lrfd"], 0.25),
    ("codes daf", ["codes", "daf", "aashto-lrfd", "--span", "30"], 0.25),
    ("schema", ["schema"], 0.25),
    ("init", ["init", "--output", "{tmp}/case.toml"], 0.25),
    ("info", ["info", EXAMPLE], 0.30),
    ("run --json", ["run", EXAMPLE, "--json", "-"], 0.35),
)


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def installed_env(**extra: str) -> dict[str, str]:
    """This process's environment for a timed child process, with bytecode writing allowed
    (as an installation has its ``.pyc`` files), plus ``extra``."""
    env = dict(os.environ, **extra)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def time_command(args: list[str], repeat: int) -> tuple[float, float]:
    """Median wall-clock and median CPU time [s] of ``vbicheck args`` as a new process."""
    env = installed_env(PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    walls, cpus = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(repeat + 1):  # the first run (untimed) writes the bytecode
            argv = [a.replace("{tmp}", tmp) for a in args]
            target = Path(tmp) / "case.toml"
            if target.exists():
                target.unlink()
            c0, t0 = _child_cpu(), time.perf_counter()
            subprocess.run([sys.executable, "-c", LAUNCH, *argv], cwd=ROOT, env=env,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
            if k:
                walls.append(time.perf_counter() - t0)
                cpus.append(_child_cpu() - c0)
    return statistics.median(walls), statistics.median(cpus)


#: (label, code): what every command stands on
FLOORS = (
    ("python -c pass", "pass"),
    ("import typer", "import typer"),
    ("typer + pydantic BaseModel", "import typer\nfrom pydantic import BaseModel"),
    ("import numpy", "import numpy"),
)


def time_code(code: str, repeat: int) -> tuple[float, float]:
    """Median wall-clock and CPU time [s] of ``python -c code`` as a new process."""
    walls, cpus = [], []
    for _ in range(repeat):
        c0, t0 = _child_cpu(), time.perf_counter()
        subprocess.run([sys.executable, "-c", code], check=True)
        walls.append(time.perf_counter() - t0)
        cpus.append(_child_cpu() - c0)
    return statistics.median(walls), statistics.median(cpus)


def report(repeat: int) -> list[tuple[str, float, float, float]]:
    """Time every command of :data:`COMMANDS`; print and return (label, wall, cpu, target)."""
    rows = []
    print(f"start-up, median of {repeat} processes (wall s / CPU s, target):")
    for label, args, target in COMMANDS:
        wall, cpu = time_command(args, repeat)
        mark = "ok" if min(wall, cpu) <= target else "over"
        print(f"  vbicheck {label:<20} {wall:6.3f} s wall  {cpu:6.3f} s CPU   "
              f"(target <= {target:.2f} s: {mark})")
        rows.append((label, wall, cpu, target))
    print("floors (the same, median of the same count):")
    for label, code in FLOORS:
        wall, cpu = time_code(code, repeat)
        print(f"  {label:<29} {wall:6.3f} s wall  {cpu:6.3f} s CPU")
    print(f"  (machine load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)")
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    report(ap.parse_args().repeat)


if __name__ == "__main__":
    main()
