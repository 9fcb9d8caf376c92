"""The light commands, ``info`` and a ``run`` without a report import no heavy library.

Each command runs in a fresh interpreter (as the console script does) and reports
the modules it imported; scipy, pandas, matplotlib and WeasyPrint are the ones that
cost a quarter of a second and more to import and that these commands do not use
(issue 13). The light commands (``--help``, ``codes list|show|daf``, ``schema``,
``init``) do not import numpy either (0.16 s on the 2-core machine of the README), nor
pydantic (the provisions are msgspec Structs; ``schema`` prints the generated file
shipped in the package, which a test here keeps equal to the models'; ``init`` reads
its text from :mod:`vbicheck.vehicles.templates`; typer is held below 0.29, which would
import pydantic for every command's parameters). Times are measured in
benchmarks/bench_startup.py, never asserted here.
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
#: what the light commands do not import besides (numpy; the case and vehicle schema)
LIGHT_FREE = ("numpy", "vbicheck.case", "vbicheck.core", "vbicheck.vehicles.registry")
EXAMPLE = str(ROOT / "examples" / "example-2-defaults.toml")
CONTINUOUS = str(ROOT / "examples" / "continuous" / "three-span-half-car.toml")

_PROBE = """
import atexit, json, os, sys
def _report():
    # packages imported (a submodule's package is imported before it; the stand-in for
    # pydantic's plugin loader, put in sys.modules, imports no pydantic)
    tops = sorted({m for m in sys.modules if '.' not in m} | {m for m in sys.modules
                                                            if m.startswith('vbicheck.')
                                                            or m in ('numpy.ma',
                                                                     'importlib.metadata')})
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
    # pydantic's plugin loader imports it (about 20 ms) to find no plugins, which vbicheck
    # disables (cli._NoPydanticPlugins stands for the loader)
    assert "importlib.metadata" not in modules


@pytest.mark.parametrize("args", [["info", EXAMPLE], ["run", EXAMPLE, "--json", "-"],
                                  ["info", CONTINUOUS], ["run", CONTINUOUS, "--json", "-"]],
                         ids=["info", "run --json", "info continuous", "run continuous"])
def test_an_analysis_does_not_import_numpy_ma(args, tmp_path):
    # np.unique (and np.setdiff1d through it) imports numpy.ma (20-35 ms on the README's
    # machine); the core uses vbicheck.core.linalg.sorted_unique / unique_groups and masks
    modules, status = _imported(args, tmp_path)
    assert status in (0, 1, 3) and "vbicheck.core" in modules
    assert "numpy.ma" not in modules


#: what reads, classifies and fits a measured profile or a PSD table
PROFILE_MODULES = ("vbicheck.core.profile", "vbicheck.core.iri", "vbicheck.profiles.classify",
                   "vbicheck.profiles.io")


@pytest.mark.parametrize("args", [["info", EXAMPLE], ["run", EXAMPLE, "--json", "-"]],
                         ids=["info", "run --json"])
def test_a_case_without_measured_surfaces_loads_no_profile_reader(args, tmp_path):
    # Example 2 names no profile or PSD file: the readers, the PSD estimator and the fits
    # (5.9 ms of imports, median of 10 processes: docs/performance.md) are loaded only by
    # a case that does
    modules, status = _imported(args, tmp_path)
    assert status in (0, 1, 3) and "vbicheck.profiles.surfaces" in modules
    found = sorted(m for m in PROFILE_MODULES if m in modules)
    assert not found, f"vbicheck {' '.join(args)} imported {', '.join(found)}"


LIGHT = [
    ["--help"],
    ["codes", "list"],
    ["codes", "show", "aashto-lrfd"],
    ["codes", "daf", "aashto-lrfd", "--span", "30"],
    ["codes", "daf", "aashto-standard", "--span", "30", "--span", "40", "--effect",
     "moment:support-2"],
    ["schema"],
    ["init", "--output", "case.toml"],
    ["init", "--vehicle", "tractor-semitrailer"],
]


@pytest.mark.parametrize("args", LIGHT, ids=" ".join)
def test_light_command_imports_no_numpy(args, tmp_path):
    modules, status = _imported(args, tmp_path)
    assert status == 0, f"vbicheck {' '.join(args)} exited {status}"
    assert "vbicheck" in modules
    free = LIGHT_FREE + ("pydantic", "pydantic_core")
    found = sorted(m for m in free if m in modules)
    assert not found, f"vbicheck {' '.join(args)} imported {', '.join(found)}"


def test_shipped_schema_is_the_models_schema():
    """``vbicheck schema`` prints the shipped file: it must be what the models generate."""
    from vbicheck.case.schema import json_schema_text
    from vbicheck.resources import case_schema_file

    shipped = case_schema_file().read_text(encoding="utf-8")
    assert shipped == json_schema_text(), (
        f"{case_schema_file()} is not the case models' JSON Schema: regenerate it with "
        "`python -m vbicheck.case`")


def test_init_texts_are_the_registry_models():
    """The init templates read without the registry are those of the registry's models."""
    from vbicheck.vehicles import registry, templates

    assert templates.MODELS == registry.VEHICLE_MODELS
    for name, module in registry.MODULES.items():
        assert templates.template(name) == module.TEMPLATE
        assert templates.title(name).startswith(module.TITLE)


def test_pure_python_interpolation_is_numpy_interp_bit_for_bit():
    """The provisions' table rule interpolates without numpy (``codes ...`` imports none):
    the same arithmetic as ``numpy.interp`` gives the same bits, ends held, inside and at
    the points, flat and steep segments (exact equality: no tolerance is needed)."""
    import math

    import numpy as np

    from vbicheck.provisions.rules import interp

    rng = np.random.default_rng(13)
    for trial in range(400):
        xs = np.unique(rng.uniform(-50.0, 50.0, int(rng.integers(2, 9))))
        if len(xs) < 2:
            continue
        ys = rng.uniform(-3.0, 3.0, len(xs))
        if trial % 4 == 0:
            ys[1] = ys[0]
        xl, yl = xs.tolist(), ys.tolist()
        for x in [*rng.uniform(-60.0, 60.0, 16).tolist(), *xl, math.inf, -math.inf]:
            assert interp(x, xl, yl) == float(np.interp(x, xl, yl)), (x, xl, yl)
    assert math.isnan(interp(math.nan, [0.0, 1.0], [1.0, 2.0]))
    assert interp(0.5, [0.0, 1.0, math.inf], [1.0, 2.0, 2.0]) == 1.5


def test_review_with_summary_imports_no_heavy_library(tmp_path):
    """``review`` in one process (as each worker runs it) with the CSV summary and JUnit:
    the summary is written with the csv module, no pandas; no scipy, matplotlib or
    WeasyPrint without --reports."""
    folder = tmp_path / "subs"
    folder.mkdir()
    (folder / "a.toml").write_text(Path(EXAMPLE).read_text(encoding="utf-8"), encoding="utf-8")
    modules, status = _imported(["review", str(folder), "--workers", "1", "--summary",
                                 str(tmp_path / "s.csv"), "--junit", str(tmp_path / "j.xml"),
                                 "--quiet"], tmp_path)
    assert status in (0, 1), f"review exited {status}"
    assert (tmp_path / "s.csv").read_text(encoding="utf-8").startswith("submission")
    heavy = sorted(set(HEAVY) & modules)
    assert not heavy, f"vbicheck review imported {', '.join(heavy)}"


def test_a_command_line_builds_only_the_command_it_invokes():
    """typer builds every command's parameters (25-30 ms of each start): ``main`` hands it
    an app holding only the command invoked. Every command is found so, keeps its help
    text, and without a command or with an unknown one the whole app answers."""
    import typer.main
    from typer.testing import CliRunner

    from vbicheck.cli import app, app_for

    names = [c.name or typer.main.get_command_name(c.callback.__name__)
             for c in app.registered_commands] + [g.name for g in app.registered_groups]
    assert {"run", "review", "info", "init", "schema", "codes", "vehicles"} <= set(names)
    runner = CliRunner()
    for name in names:
        one = app_for([name, "--help"])
        assert one is not app
        assert list(typer.main.get_command(one).commands) == [name]
        full = runner.invoke(app, [name, "--help"])
        assert full.exit_code == 0 and runner.invoke(one, [name, "--help"]).stdout == full.stdout
    for args in ([], ["--help"], ["--version"], ["rn"], ["-x", "run"]):
        assert app_for(args) is app
