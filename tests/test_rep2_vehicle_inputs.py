"""The Vehicle inputs of the report (Section 2): one row per case-file key at any depth,
keyed as the case file names them, with units; a library vehicle traced by id, source and
confidence mark; nothing the user gave marked "default"."""

from __future__ import annotations

import dataclasses
import html

import pytest

from vbicheck.case import load_case
from vbicheck.properties import case_properties
from vbicheck.report.case_context import _vehicle_rows
from vbicheck.report.context import ReportEnvironment, build_context
from vbicheck.report.render import render_html
from vbicheck.vehicles.library import presets

HEAD = """title = "t"
[bridge]
span = 40.0
mass_per_length = 12000.0
flexural_rigidity = 1.275e11
[surface]
classes = ["good"]
[analysis]
speeds = [25.0]
[check]
codes = ["aashto-lrfd"]
"""
TRUCK = """[vehicle]
model = "rigid-truck"
body_mass = 20000.0
pitch_inertia = 80000.0
cg_distance = 3.6
axle_positions = [0.0, 4.2, 5.5]
axle_masses = [700.0, 1100.0, 1100.0]
suspension_stiffness = [4.0e5, 1.0e6, 1.0e6]
suspension_damping = [1.0e4, 2.0e4, 2.0e4]
tyre_stiffness = [1.75e6, 3.5e6, 3.5e6]
tyre_damping = [0.0, 0.0, 0.0]
"""
PRESET = '[vehicle]\npreset = "cantero-2a3"\n'
CONVOY = """[[vehicles]]
preset = "vbi2d-e01-2axle"
[[vehicles]]
preset = "cantero-2a3"
gap = 12.0
repeat = 2
"""


def _case(tmp_path, vehicle: str, name: str = "c.toml"):
    path = tmp_path / name
    path.write_text(HEAD + vehicle, encoding="utf-8")
    return load_case(path)


def _rows(tmp_path, vehicle: str) -> dict[str, dict[str, str]]:
    case = _case(tmp_path, vehicle)
    return {r["key"]: r for r in _vehicle_rows(case.document, case.vehicle)}


def _flat_keys(table, prefix):
    for k, v in table.items():
        if isinstance(v, dict):
            yield from _flat_keys(v, f"{prefix}.{k}")
        else:
            yield f"{prefix}.{k}"


def test_tractor_semitrailer_one_row_per_nested_key_with_unit(tmp_path):
    rows = _rows(tmp_path, PRESET.replace('preset = "cantero-2a3"',
                                          'model = "tractor-semitrailer"')
                 + _tables(presets()["cantero-2a3"].table))
    assert rows["vehicle.tractor.body_mass"]["value"] == "4500"
    assert rows["vehicle.tractor.body_mass"]["unit"] == "kg"
    assert rows["vehicle.trailer.pitch_inertia"]["unit"] == "kg·m²"
    assert rows["vehicle.trailer.axle_positions"]["unit"] == "m"
    assert rows["vehicle.tractor.fifth_wheel"]["unit"] == "m"
    assert "vehicle.tractor" not in rows and "vehicle.trailer" not in rows
    assert not any("{" in r["value"] for r in rows.values())  # no dict printed raw
    assert {r["source"] for r in rows.values()} == {"case file"}
    # each body's positions from its own datum: the tractor's from its (the vehicle's)
    # front axle, the trailer's from the trailer's front end (they read "behind the front
    # axle", beside an axles table measured from it: a tester's finding)
    assert (rows["vehicle.tractor.fifth_wheel"]["label"]
            == "tractor: fifth wheel behind the front axle")
    for key in ("axle_positions", "fifth_wheel", "cg_distance"):
        label = rows[f"vehicle.trailer.{key}"]["label"]
        assert label.startswith("trailer: ") and "behind the trailer's front end" in label
    assert rows["vehicle.trailer.fifth_wheel"]["label"].startswith("trailer: kingpin")


def _tables(table) -> str:
    """TOML of a preset's nested tables (tractor, trailer) under [vehicle.*]."""
    out = []
    for name, sub in table.items():
        if isinstance(sub, dict):
            out.append(f"[vehicle.{name}]")
            out += [f"{k} = {v!r}" for k, v in sub.items()]
    return "\n".join(out) + "\n"


def test_rigid_truck_units_and_axle_labels_by_count(tmp_path):
    rows = _rows(tmp_path, TRUCK)
    assert rows["vehicle.cg_distance"]["unit"] == "m"
    assert rows["vehicle.axle_positions"]["unit"] == "m"
    assert rows["vehicle.axle_masses"]["label"] == "axle masses, front to rear"
    assert all("(front, rear)" not in r["label"] for r in rows.values())
    for key, r in rows.items():  # every number has its unit (– when dimensionless)
        if key != "vehicle.model":
            assert r["unit"], key
    assert {r["source"] for r in rows.values()} == {"case file"}


def test_preset_id_source_and_mark_and_values_from_preset(tmp_path):
    p = presets()["cantero-2a3"]
    rows = _rows(tmp_path, PRESET)
    assert rows["vehicle.preset"]["value"] == "cantero-2a3"
    assert rows["vehicle.preset"]["source"] == "case file"
    note = rows["vehicle.preset"]["note"]
    assert p.data.source.citation in note and f"[{p.data.source.mark}]" in note
    assert p.data.source.status in note
    for key in _flat_keys(p.table, "vehicle"):
        assert rows[key]["source"] == "from preset cantero-2a3", key
    assert not any(r["source"] == "default" for r in rows.values())


def test_preset_value_overridden_is_case_file(tmp_path):
    rows = _rows(tmp_path, PRESET + "[vehicle.trailer]\nbody_mass = 30000.0\n")
    assert rows["vehicle.trailer.body_mass"]["source"] == "case file"
    assert rows["vehicle.trailer.body_mass"]["value"] == "30000"
    assert rows["vehicle.tractor.body_mass"]["source"] == "from preset cantero-2a3"


def test_convoy_rows_per_member_with_gap_and_repeat(tmp_path):
    rows = _rows(tmp_path, CONVOY)
    assert "vehicle.vehicles" not in rows and "vehicle.model" not in rows
    assert rows["vehicles[0].preset"]["value"] == "vbi2d-e01-2axle"
    assert rows["vehicles[1].preset"]["value"] == "cantero-2a3"
    assert rows["vehicles[0].body_mass"]["source"] == "from preset vbi2d-e01-2axle"
    assert rows["vehicles[1].trailer.body_mass"]["unit"] == "kg"
    assert rows["vehicles[1].gap"]["value"] == "12" and rows["vehicles[1].gap"]["unit"] == "m"
    assert rows["vehicles[1].gap"]["source"] == "case file"
    assert rows["vehicles[1].repeat"]["value"] == "2"
    assert rows["vehicles[1].repeat"]["source"] == "case file"
    assert rows["vehicles"]["note"].startswith("3 vehicles after repeat")
    # nothing the user gave is "default": only vehicles[0].repeat, which it did not give
    assert [k for k, r in rows.items() if r["source"] == "default"] == ["vehicles[0].repeat"]
    assert not any("{" in r["value"] for r in rows.values())


@pytest.fixture(scope="module")
def convoy_html(example2_result, tmp_path_factory):
    """The rendered report of a convoy case's inputs (the analysis is Example 2's: Section 2
    reads only the case)."""
    case = _case(tmp_path_factory.mktemp("cv"), CONVOY)
    result = dataclasses.replace(example2_result, case=case)
    ctx = build_context(result, case_properties(case),
                        environment=ReportEnvironment(date="2024-05-31"))
    text = render_html(ctx).replace("<wbr>", "")  # key parts joined
    return ctx, html.unescape(text)


def test_convoy_html_names_presets_and_member_keys(convoy_html):
    ctx, page = convoy_html
    assert "vbi2d-e01-2axle" in ctx["summary"]["vehicle"] and "cantero-2a3" in page
    assert "vehicles[1].trailer.body_mass" in page
    assert "from preset cantero-2a3" in page
    assert "vehicle.vehicles" not in page and "{'" not in page
    p = presets()["cantero-2a3"]
    assert f"[{p.data.source.mark}]" in page and p.data.source.citation in page


def test_audit_trail_lists_each_library_vehicle(convoy_html):
    ctx, page = convoy_html
    ids = [v["id"] for v in ctx["audit"]["library_vehicles"]]
    assert ids == ["vbi2d-e01-2axle", "cantero-2a3"]
    for pid in ids:
        src = presets()[pid].data.source
        v = next(v for v in ctx["audit"]["library_vehicles"] if v["id"] == pid)
        assert (v["status"], v["mark"], v["citation"]) == (src.status, src.mark, src.citation)
    assert page.count('class="library-vehicle"') == 2
