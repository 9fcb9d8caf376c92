"""The library of published vehicle models (the ``vehicles/`` folder, see its README).

Each file holds one vehicle: its id, a citation, the table or figure the values
come from, a confirmation status with the reference mark, what was derived and
how, optionally the values the model must reproduce, and the ``[vehicle]`` table
itself. A case picks one with ``[vehicle] preset = "ID"``; keys given beside it
override the preset's (a nested ``[vehicle.tractor]`` key by key).
"""

from __future__ import annotations

import functools
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, ValidationError, model_validator

from ..errors import InputError
from ..resources import vehicles_dir
from .fields import Strict
from .registry import VehicleModel

FORMAT_VERSION = 1
#: Confirmation status (as the code provisions have) and the reference marks each allows.
STATUS_MARKS = {"confirmed": ("C2",), "secondary source": ("C1", "C1+"),
                "unconfirmed": ("R",)}

Text = Annotated[str, Field(min_length=1, max_length=4000)]


class SourceTable(Strict):
    citation: Text = Field(description="Full citation: authors, title, where published, "
                                       "repository and commit for code")
    values_from: Text = Field(description="The table, figure or code block the values come "
                                          "from, with the values as published")
    status: Literal["confirmed", "secondary source", "unconfirmed"]
    mark: Literal["C2", "C1+", "C1", "R"] = Field(
        description="C2: two independent sources; C1: one; C1+: one plus an unattributed "
                    "copy; R: recalled, not found")
    derived: list[Text] = Field([], description="Every value not read as published: what "
                                                "and how it was derived")
    notes: Annotated[str, Field(max_length=4000)] = ""

    @model_validator(mode="after")
    def _mark_fits(self) -> SourceTable:
        if self.mark not in STATUS_MARKS[self.status]:
            raise ValueError(f"mark: {self.mark!r}: does not fit status {self.status!r}; use "
                             f"{' or '.join(STATUS_MARKS[self.status])}")
        return self


class ExpectedTable(Strict):
    basis: Text = Field(description="Stated in the source, or derived from its numbers")
    frequencies_hz: list[float] | None = None
    frequency_decimals: int | None = None
    frequency_significant: int | None = None
    static_axle_loads_kn: list[float] | None = None
    load_decimals: int | None = None


class PresetFile(Strict):
    format: Literal[1]
    id: Annotated[str, Field(pattern=r"^[a-z0-9][a-z0-9._-]*$", max_length=100)]
    name: Text
    description: Text
    source: SourceTable
    expected: ExpectedTable | None = None
    vehicle: VehicleModel


@dataclass(frozen=True)
class Preset:
    """One library vehicle: the validated file and where it was read."""

    data: PresetFile
    table: dict[str, Any]
    path: Path

    @property
    def id(self) -> str:
        return self.data.id

    @property
    def model(self) -> str:
        return self.data.vehicle.model


def _error(path: Path, exc: ValidationError) -> InputError:
    err = exc.errors()[0]
    where = ".".join(str(p) for p in err.get("loc", ()) if not str(p).startswith(
        ("function-", "tagged-union")))
    msg = str(err.get("msg", "invalid")).removeprefix("Value error, ")
    head, _, rest = msg.partition(": ")
    if rest and head.isidentifier():  # a validator's "key: value: allowed"
        where, msg = f"{where}.{head}" if where else head, rest
    return InputError(f"{path.name}: {where or '(file)'}: {msg}")


def read_preset(path: Path) -> Preset:
    """Read and validate one library file; :class:`InputError` naming the file and field."""
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise InputError(f"{path.name}: cannot be read as TOML ({exc})") from None
    if isinstance(doc.get("vehicle"), dict) and "preset" in doc["vehicle"]:
        raise InputError(f"{path.name}: vehicle.preset: a library file gives every key itself")
    try:
        data = PresetFile.model_validate(doc)
    except ValidationError as exc:
        raise _error(path, exc) from None
    if data.id != path.stem:
        raise InputError(f"{path.name}: id: {data.id!r}: must be the file name without .toml")
    return Preset(data=data, table=doc["vehicle"], path=path)


@functools.cache
def presets() -> dict[str, Preset]:
    """Every shipped library vehicle, by id (sorted)."""
    folder = vehicles_dir()
    found = [read_preset(p) for p in sorted(folder.glob("*.toml"))]
    return {p.id: p for p in found}


def preset(name: str, where: str = "vehicle.preset") -> Preset:
    """The library vehicle ``name``; an :class:`InputError` naming the ids otherwise."""
    known = presets()
    if not isinstance(name, str) or name not in known:
        shown = repr(name) if isinstance(name, str) else "not text"
        raise InputError(f"{where}: {shown}: not a library vehicle; use one of "
                         f"{', '.join(known)} (`vbicheck vehicles list`)")
    return known[name]


def preset_json_schema(defs: dict, mapping: dict[str, str]) -> dict:
    """JSON Schema of a vehicle table that names a library preset: one branch per model,
    whose other keys are that model's (``mapping``: model -> the ``$ref`` of its table in
    ``defs``, the case schema's ``$defs``, to which a ``...Overrides`` table is added),
    each optional (they override the preset's, nested tables key by key) and checked as
    that model checks them; no other key. (The loader checks the filled-in table again.)"""
    by_model: dict[str, list[str]] = {}
    for pid, p in presets().items():
        by_model.setdefault(p.model, []).append(pid)
    branches = []
    for model, ids in by_model.items():
        name = mapping[model].rsplit("/", 1)[-1]
        table = defs[name]
        over = f"{name}Overrides"
        defs[over] = {"type": "object", "additionalProperties": False,
                      "properties": {k: _optional(v, defs) for k, v in
                                     table["properties"].items()}}
        branches.append({"$ref": f"#/$defs/{over}", "required": ["preset"],
                         "properties": {"preset": {
                             "enum": ids, "description": "Library vehicle (`vbicheck "
                                                         "vehicles list`)"}}})
    return {"anyOf": branches}


def _optional(prop: dict, defs: dict) -> dict:
    """``prop`` with a nested table's required keys made optional (a preset's nested
    table is overridden key by key)."""
    ref = prop.get("$ref")
    if ref is None:
        return prop
    table = defs[ref.rsplit("/", 1)[-1]]
    return {k: v for k, v in table.items() if k != "required"}


def expand(table: Any, where: str = "vehicle") -> Any:
    """A vehicle table with its ``preset`` filled in: the preset's keys, then the table's
    own (nested tables merged key by key); ``preset`` is kept. Anything else is returned
    as it is (the schema reports it)."""
    if not isinstance(table, dict) or "preset" not in table:
        return table
    p = preset(table["preset"], f"{where}.preset")
    if "model" in table and table["model"] != p.model:
        raise InputError(f"{where}.model: {table['model']!r}: preset {p.id!r} is a "
                         f"{p.model}; leave model out or give {p.model!r}")
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in p.table.items()}
    for key, value in table.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = {**out[key], **value}
        else:
            out[key] = value
    return out


def expand_document(doc: Any) -> Any:
    """A case document with the presets of ``[vehicle]`` and every ``[[vehicles]]``
    member filled in (see :func:`expand`)."""
    if not isinstance(doc, dict):
        return doc
    out = dict(doc)
    if "vehicle" in out:
        out["vehicle"] = expand(out["vehicle"])
    if isinstance(out.get("vehicles"), list):
        out["vehicles"] = [expand(m, f"vehicles[{i}]") for i, m in enumerate(out["vehicles"])]
    return out
