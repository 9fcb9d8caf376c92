"""``vbicheck init`` writes a commented template that loads and runs; ``vbicheck schema``
prints the JSON Schema of case files."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest
from typer.testing import CliRunner

from vbicheck.case import VEHICLE_MODELS, json_schema, load_case
from vbicheck.cli import app

ROOT = Path(__file__).resolve().parents[1]
runner = CliRunner()


@pytest.mark.parametrize("model", VEHICLE_MODELS)
def test_init_writes_a_commented_template_that_loads(model, tmp_path):
    target = tmp_path / "case.toml"
    res = runner.invoke(app, ["init", "--vehicle", model, "--output", str(target)])
    assert res.exit_code == 0, res.output
    text = target.read_text(encoding="utf-8")
    assert text.count("#") > 20  # commented
    assert f'model = "{model}"' in text
    case = load_case(target)
    assert case.vehicle.model == model
    # as written it warns of none of its own settings (every template set approach_length
    # beside its stationary start, and the run warned of it: a tester's finding)
    from vbicheck.workflow import setting_warnings

    assert setting_warnings(case) == []
    assert [s.label for s in case.surfaces] == ["smooth", "very-good", "good", "average", "poor"]
    info = runner.invoke(app, ["info", str(target)])
    assert info.exit_code == 0, info.output


def test_init_template_runs(tmp_path):
    target = tmp_path / "case.toml"
    assert runner.invoke(app, ["init", "-o", str(target)]).exit_code == 0
    res = runner.invoke(app, ["run", str(target), "-q"])
    # the default template (the paper's half car, every class from smooth to poor) fails:
    # the poor surface exceeds AASHTO LRFD's 1.33, so the exit status is exactly 1
    assert res.exit_code == 1, res.output
    assert "verdict: fail" in res.stdout


def test_init_to_stdout_and_no_overwrite(tmp_path, monkeypatch):
    res = runner.invoke(app, ["init", "--vehicle", "quarter-car"])
    assert res.exit_code == 0
    assert tomllib.loads(res.stdout)["vehicle"]["model"] == "quarter-car"
    # "-o -" is standard output, as for schema (it wrote a file named "-")
    monkeypatch.chdir(tmp_path)
    dash = runner.invoke(app, ["init", "--vehicle", "quarter-car", "-o", "-"])
    assert dash.exit_code == 0 and dash.stdout == res.stdout and not (tmp_path / "-").exists()
    # the sprung mass's damping comment is what its numbers give: 4.8e4 / (2 sqrt(k m))
    sprung = tomllib.loads(runner.invoke(app, ["init", "--vehicle", "sprung-mass"]).stdout)
    v = sprung["vehicle"]
    assert 0.03 < v["damping"] / (2 * (v["stiffness"] * v["mass"]) ** 0.5) < 0.035
    assert "about 3 % of critical" in runner.invoke(app, ["init", "--vehicle",
                                                          "sprung-mass"]).stdout
    target = tmp_path / "case.toml"
    target.write_text("mine", encoding="utf-8")
    res = runner.invoke(app, ["init", "-o", str(target)])
    assert res.exit_code == 2 and "the file exists" in res.stderr
    assert target.read_text(encoding="utf-8") == "mine"
    assert runner.invoke(app, ["init", "-o", str(target), "--force"]).exit_code == 0
    assert load_case(target).vehicle.model == "half-car"


def test_init_unknown_vehicle_is_a_clean_error():
    res = runner.invoke(app, ["init", "--vehicle", "full-car"])
    assert res.exit_code == 2
    assert res.stderr == ("error: --vehicle: 'full-car': not a vehicle model; use one of "
                          "sprung-mass, quarter-car, half-car, rigid-truck, "
                          "tractor-semitrailer\n")


def test_schema_prints_the_json_schema(tmp_path):
    res = runner.invoke(app, ["schema"])
    assert res.exit_code == 0
    schema = json.loads(res.stdout)
    assert schema == json.loads(json.dumps(json_schema()))
    assert schema["title"] == "vbicheck case file"
    assert set(schema["properties"]) == {"title", "project", "bridge", "vehicle", "vehicles",
                                         "surface", "analysis", "check"}
    bridge = schema["$defs"]["BridgeModel"]
    assert bridge["additionalProperties"] is False
    # span (simply supported) or spans (continuous): one of the two, checked by the loader
    assert {"mass_per_length", "flexural_rigidity"} <= set(bridge["required"])
    assert {"span", "spans"} <= set(bridge["properties"])
    assert runner.invoke(app, ["schema", "-o", str(tmp_path / "s.json")]).exit_code == 0
    assert json.loads((tmp_path / "s.json").read_text(encoding="utf-8")) == schema


def test_schema_accepts_the_examples_and_rejects_a_typo():
    jsonschema = pytest.importorskip("jsonschema")
    schema = json_schema()
    for f in sorted((ROOT / "examples").glob("*.toml")):
        jsonschema.validate(tomllib.loads(f.read_text(encoding="utf-8")), schema)
    doc = tomllib.loads((ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8"))
    doc["bridge"]["spam"] = 1
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(doc, schema)


@pytest.mark.parametrize("vehicle, valid", [
    ({"preset": "paper-half-car"}, True),
    ({"preset": "paper-half-car", "body_mass": 30000.0, "model": "half-car"}, True),
    ({"preset": "cantero-2a3", "trailer": {"cg_distance": 6.0}}, True),  # key by key
    ({"preset": "paper-half-car", "bodymass": 5}, False),  # a typo
    ({"preset": "paper-half-car", "axle_masses": "lots"}, False),
    ({"preset": "paper-half-car", "body_mass": -5}, False),
    ({"preset": "paper-half-car", "model": "quarter-car"}, False),
    ({"preset": "cantero-2a3", "trailer": {"cg_distanc": 6.0}}, False),
    ({"preset": "nope"}, False),
])
def test_schema_checks_the_keys_beside_a_preset_as_its_model_does(vehicle, valid):
    # the preset branch let anything through beside `preset` (found by a user test)
    jsonschema = pytest.importorskip("jsonschema")
    doc = tomllib.loads((ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8"))
    doc["vehicle"] = vehicle
    assert _valid(jsonschema, doc) is valid
    del doc["vehicle"]
    doc["vehicles"] = [{"preset": "paper-half-car"}, {**vehicle, "gap": 10.0}]
    assert _valid(jsonschema, doc) is valid


def test_schema_refuses_a_convoy_gap_and_repeat_out_of_range_and_an_unknown_class():
    jsonschema = pytest.importorskip("jsonschema")
    doc = tomllib.loads((ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8"))
    del doc["vehicle"]
    doc["vehicles"] = [{"preset": "paper-half-car"}, {"preset": "paper-half-car", "gap": 10.0}]
    assert _valid(jsonschema, doc)
    doc["vehicles"][1] = {"preset": "paper-half-car", "gap": -1e9, "repeat": 1000}
    assert not _valid(jsonschema, doc)
    doc["vehicles"][1] = {"preset": "paper-half-car", "gap": 10.0}
    doc["surface"]["classes"] = ["good", "excellent"]
    assert not _valid(jsonschema, doc)


def _valid(jsonschema, doc) -> bool:
    try:
        jsonschema.validate(doc, json_schema())
    except jsonschema.ValidationError:
        return False
    return True


@pytest.mark.parametrize("key, value", [
    ("speeds", [2.0]), ("speeds", [150.0]), ("speeds", [0.009]), ("speeds", [150.1]),
    ("speeds", [1e6]), ("speeds_kmh", [540.0]), ("speeds_kmh", [541.0]),
    ("speeds_kmh", [0.03]), ("roughness_coefficients", [0.1]),
    ("roughness_coefficients", [0.11]), ("roughness_coefficients", [0.033]),
])
def test_schema_bounds_a_speed_and_a_coefficient_as_vbicheck_does(key, value):
    # a tester's finding: the schema let speeds = [1e6] through, which vbicheck refuses
    # (at most 150 m/s), so a pipeline validating with the schema accepted what run refused.
    # (A speed the schema allows can still be refused by a guard across fields: 0.01 m/s,
    # the least speed, by the cost guard; a schema cannot say that.)
    jsonschema = pytest.importorskip("jsonschema")
    from vbicheck.case import parse_case
    from vbicheck.errors import InputError

    doc = tomllib.loads((ROOT / "examples" / "paper-example-2.toml").read_text(encoding="utf-8"))
    section = "surface" if key == "roughness_coefficients" else "analysis"
    if key == "speeds_kmh":
        del doc["analysis"]["speeds"]
    if key == "roughness_coefficients":
        del doc["surface"]["classes"]
    doc[section][key] = value
    try:
        parse_case(_toml(doc), "c")
        loads = True
    except InputError:
        loads = False
    assert _valid(jsonschema, doc) is loads


def _toml(doc: dict) -> str:
    """A case document as TOML (tables of scalars and lists, as the examples have)."""
    def value(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    lines = [f"{k} = {value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for name, table in doc.items():
        if isinstance(table, dict):
            lines.append(f"[{name}]")
            lines.extend(f"{k} = {value(v)}" for k, v in table.items())
    return "\n".join(lines) + "\n"


def test_init_with_a_library_vehicle_says_how_to_use_it():
    res = runner.invoke(app, ["init", "--vehicle", "cantero-2a3"])
    assert res.exit_code == 2
    assert "'cantero-2a3': not a vehicle model" in res.stderr
    assert 'set [vehicle] preset = "cantero-2a3"' in res.stderr
    other = runner.invoke(app, ["init", "--vehicle", "no-such-thing"])
    assert other.exit_code == 2 and "library vehicle" not in other.stderr
