"""The light commands, ``info`` and a ``run`` without a report import no heavy library.

Each command runs in a fresh interpreter (as the console script does) and reports
the modules it imported; scipy, pandas, matplotlib and WeasyPrint are the ones that
cost a quarter of a second and more to import and that these commands do not use
(issue 13). Times are measured in benchmarks/bench_startup.py, never asserted here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("scipy", "pandas", "matplotlib", "weasyprint")
EXAMPLE = str(ROOT / "examples" / "example-2-defaults.toml")
CONTINUOUS = str(ROOT / "examples" / "continuous" / "three-span-half-car.toml")

_PROBE = """
import atexit, json, os, sys
def _report():
    tops = sorted({m.split('.')[0] for m in sys.modules})
    with open(os.environ['VBICHECK_MODULES_OUT'], 'w') as f:
        json.dump(tops, f)
atexit.register(_report)
sys.argv = ['vbicheck'] + sys.argv[1:]
from vbicheck.cli import main
main()
"""


def _imported(args: list[str], tmp_path: Path) -> tuple[set[str], int]:
    out = tmp_path / "modules.json"
    env = dict(os.environ, VBICHECK_MODULES_OUT=str(out),
               PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.run([sys.executable, "-c", _PROBE, *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=300)
    return set(json.loads(out.read_text())), proc.returncode


@pytest.mark.parametrize(
    "args",
    [
        ["--help"],
        ["codes", "list"],
        ["codes", "show", "aashto-lrfd"],
        ["codes", "daf", "aashto-lrfd", "--span", "30"],
        ["schema"],
        ["init", "--output", "case.toml"],
        ["info", EXAMPLE],
        ["info", CONTINUOUS],
        ["run", EXAMPLE, "--json", "-"],
        ["run", CONTINUOUS, "--json", "-"],
    ],
    ids=lambda a: " ".join(Path(x).name if "/" in x else x for x in a),
)
def test_command_imports_no_heavy_library(args, tmp_path):
    modules, status = _imported(args, tmp_path)
    assert status in (0, 1, 3), f"vbicheck {' '.join(args)} exited {status}"
    assert "vbicheck" in modules  # the probe saw the command run
    heavy = sorted(set(HEAVY) & modules)
    assert not heavy, f"vbicheck {' '.join(args)} imported {', '.join(heavy)}"
