"""The library of published vehicles (``vehicles/``) and ``vbicheck vehicles list|show``."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from pydantic import TypeAdapter
from typer.testing import CliRunner

from vbicheck.cli import app
from vbicheck.core import vehicle as vm
from vbicheck.errors import InputError
from vbicheck.vehicles import library, registry

ROOT = Path(__file__).resolve().parents[1]


def build(table):
    return registry.build_vehicle(TypeAdapter(registry.VehicleModel).validate_python(table))


def test_the_library_holds_what_the_brief_asks():
    p = library.presets()
    axles = {pid: build(x.table).n_axles for pid, x in p.items()}
    models = {pid: x.model for pid, x in p.items()}
    assert {"paper-quarter-car", "paper-half-car"} <= set(p)
    # two-axle rigid, five-axle and six-axle articulated trucks (no three- or four-axle
    # truck with published numbers was found: vehicles/README.md says what was searched)
    assert any(models[k] == "rigid-truck" and axles[k] == 2 for k in p)
    assert any(models[k] == "tractor-semitrailer" and axles[k] == 5 for k in p)
    assert any(models[k] == "tractor-semitrailer" and axles[k] == 6 for k in p)


def test_the_docs_say_which_truck_sizes_the_library_lacks():
    # the docs state that no three- or four-axle truck is shipped; a file that adds one
    # must also change that statement (and the search record in vehicles/README.md)
    trucks = {build(x.table).n_axles for x in library.presets().values()
              if x.model in ("rigid-truck", "tractor-semitrailer")}
    docs = (ROOT / "docs" / "vehicles.md").read_text(encoding="utf-8")
    readme = (ROOT / "vehicles" / "README.md").read_text(encoding="utf-8")
    says_none = ("It has no three- or four-axle truck" in docs
                 and "## Three- and four-axle trucks: searched for, none shipped" in readme)
    assert says_none == (not trucks & {3, 4}), sorted(trucks)


def _round(x: float, decimals: int | None, significant: int | None) -> float:
    if significant is not None:
        decimals = significant - 1 - math.floor(math.log10(abs(x)))
    return round(x, decimals)


@pytest.mark.parametrize("pid", sorted(library.presets()))
def test_every_preset_reproduces_its_stated_values(pid):
    p = library.presets()[pid]
    v = build(p.table)
    assert p.data.source.citation and p.data.source.values_from
    assert p.data.source.mark in library.STATUS_MARKS[p.data.source.status]
    e = p.data.expected
    if e is None:
        return
    if e.frequencies_hz is not None:
        f = vm.natural_frequencies(v) / (2 * np.pi)
        # every frequency rounds to the value in the file (its printed precision)
        got = [_round(x, e.frequency_decimals, e.frequency_significant) for x in f]
        assert got == pytest.approx(e.frequencies_hz, abs=1e-12), (pid, f)
    if e.static_axle_loads_kn is not None:
        loads = vm.static_axle_loads(v) / 1e3
        assert [round(x, e.load_decimals) for x in loads] == pytest.approx(
            e.static_axle_loads_kn, abs=1e-12), (pid, loads)


def test_the_files_point_at_nothing_outside_the_repository():
    for path in (ROOT / "vehicles").glob("*"):
        text = path.read_text(encoding="utf-8")
        for bad in ("shared/", "/work", "reference/", ".md"):
            if path.name == "README.md" and bad == ".md":
                continue
            assert bad not in text, (path.name, bad)


def test_preset_with_overrides():
    table = library.expand({"preset": "cantero-2a3", "trailer": {"body_mass": 25000.0}})
    assert table["model"] == "tractor-semitrailer" and table["preset"] == "cantero-2a3"
    assert table["trailer"]["body_mass"] == 25000.0
    assert table["trailer"]["pitch_inertia"] == 16302.0  # the rest of the table kept
    v = build(table)
    assert vm.static_axle_loads(v).sum() == pytest.approx(
        (4500 + 25000 + 700 + 1100 + 3 * 750) * vm.GRAVITY, rel=1e-13)
    with pytest.raises(InputError, match="vehicle.preset: 'nope': not a library vehicle; "
                                         "use one of cantero-2a3-g113"):
        library.expand({"preset": "nope"})
    with pytest.raises(InputError, match="vehicle.model: 'half-car': preset 'cantero-2a3' is "
                                         "a tractor-semitrailer"):
        library.expand({"preset": "cantero-2a3", "model": "half-car"})


@pytest.mark.parametrize("change, words", [
    (("mark", '"C2"'), "source.mark: 'C2': does not fit status 'secondary source'"),
    (("id", '"other"'), "id: 'other': must be the file name"),
])
def test_a_broken_library_file_is_one_line(tmp_path, change, words):
    text = (ROOT / "vehicles" / "vbi2d-e01-2axle.toml").read_text(encoding="utf-8")
    key, value = change
    lines = [f"{key} = {value}" if ln.split(" = ")[0] == key else ln
             for ln in text.splitlines()]
    path = tmp_path / "vbi2d-e01-2axle.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(InputError) as exc:
        library.read_preset(path)
    assert words in str(exc.value) and "\n" not in str(exc.value)


def _cli(*args):
    return CliRunner().invoke(app, list(args))


def test_vehicles_list_and_show():
    out = _cli("vehicles", "list", "--json")
    assert out.exit_code == 0, out.output
    rows = json.loads(out.stdout)
    assert {r["id"] for r in rows} == set(library.presets())
    # the mass from the static loads without their round-off (5750 kg read 5.7 t)
    assert {r["id"]: r["total_mass"] for r in rows}["vbi2d-sprung-mass-5750"] == 5750.0
    listing = _cli("vehicles", "list").stdout
    assert " 5.8 " in next(ln for ln in listing.splitlines() if "sprung-mass-5750" in ln)
    show = _cli("vehicles", "show", "veqmon2d-3a3")
    assert show.exit_code == 0
    assert "SoftwareX 19 (2022)" in show.stdout and "secondary source [C1]" in show.stdout
    assert 'preset = "veqmon2d-3a3"' in show.stdout
    bad = _cli("vehicles", "show", "nope")
    assert bad.exit_code == 2 and len(bad.stderr.strip().splitlines()) == 1
    assert "not a library vehicle" in bad.stderr
