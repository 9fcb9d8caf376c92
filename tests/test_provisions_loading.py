"""Reading provision files safely (issue 14 items 6 and 10) and the one-line messages of
the schema (issue 9 item 3; msgspec's errors read through the shared formatter).

The DAF sanity band is checked analytically over every segment and breakpoint: a segment
narrower than any sampling (3.20005-3.2002 Hz with factor 1000) is refused at load time.
"""

from __future__ import annotations

import os
import threading
from pathlib import Path

import pytest

from vbicheck.errors import ProvisionError
from vbicheck.provisions import DAF_SANITY, MAX_FILE_BYTES, get_provision, load_file

BASE = """\
format = 2
id = "t"

[code]
name = "T"
title = "Test code"
edition = "1"
clause = "1"
table = "1"

[applies_to]
load_model = "test"
load_effect = "test"
limit_state = "test"
effects = ["moment"]
scope = "global"

[quantity]
kind = "{kind}"
symbol = "X"
unit = "-"

[variable]
name = "frequency"
symbol = "f"
unit = "Hz"
description = "frequency"

[valid]
min = {vmin}
max = {vmax}
min_inclusive = {min_inc}

{rule}

[source]
transcribed_from = "a test"
status = "unconfirmed"
mark = "R"
"""

NARROW = """[rule]
form = "piecewise"

[[rule.segments]]
to = 3.20005
form = "constant"
value = 1.4

[[rule.segments]]
to = 3.2002
form = "constant"
value = 1000.0

[[rule.segments]]
to = inf
form = "constant"
value = 1.4
"""


def write(tmp_path: Path, rule: str, kind: str = "factor", vmin: str = "1.0",
          vmax: str = "inf", min_inc: str = "true", name: str = "t") -> Path:
    path = tmp_path / "x" / "1" / f"{name}.toml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(BASE.format(kind=kind, vmin=vmin, vmax=vmax, min_inc=min_inc,
                                rule=rule).replace('id = "t"', f'id = "{name}"'))
    return path


def refused(path: Path, *parts: str) -> str:
    with pytest.raises(ProvisionError) as exc:
        load_file(path)
    msg = str(exc.value)
    assert "\n" not in msg and path.name in msg
    for part in parts:
        assert part in msg, msg
    return msg


def test_narrow_piecewise_segment_is_refused(tmp_path: Path) -> None:
    # issue 14 item 6: the segment is 0.15 mHz wide, far below any sampling step
    msg = refused(write(tmp_path, NARROW), ": rule.segments[1]: ", "gives DAF 1000",
                  "3.20005..3.2002 Hz")
    assert f"{DAF_SANITY[0]:g}..{DAF_SANITY[1]:g}" in msg


def test_narrow_segment_at_the_top_of_an_exclusive_end(tmp_path: Path) -> None:
    # a single point x = 3.2 (include_to on a segment that starts just below): still seen
    rule = NARROW.replace("to = 3.20005", "to = 3.2").replace("to = 3.2002", "to = 3.2000001")
    refused(write(tmp_path, rule), "rule.segments[1]", "gives DAF 1000")


@pytest.mark.parametrize("rule, kind, vmax, where", [
    # an unbounded logarithmic tail (no cap) over an infinite valid range
    ('[rule]\nform = "logarithmic"\nc0 = 0.0\nc1 = 0.1', "increment", "inf",
     "gives DAF inf"),
    # a linear decay that falls below DAF 1 (no floor)
    ('[rule]\nform = "linear-decay"\na = 0.3\nb = 26.0', "increment", "inf", "rule:"),
    # a table spike between two breakpoints (the extreme sits at a point)
    ('[rule]\nform = "table"\npoints = [[1.0, 1.2], [3.2, 9.0], [3.3, 1.2], [inf, 1.2]]',
     "factor", "inf", "gives DAF 9"),
    # a percentage typed as a fraction in one segment of a piecewise rule
    ('[rule]\nform = "piecewise"\n[[rule.segments]]\nto = 5.0\nform = "constant"\n'
     'value = 0.3\n[[rule.segments]]\nto = inf\nform = "constant"\nvalue = 30.0',
     "increment", "inf", "rule.segments[1]"),
])
def test_sanity_band_analytic(tmp_path: Path, rule: str, kind: str, vmax: str,
                              where: str) -> None:
    refused(write(tmp_path, rule, kind=kind, vmax=vmax), where)


def test_reciprocal_pole_at_an_open_end_is_refused(tmp_path: Path) -> None:
    # a/x for x > 0: finite everywhere in the range but unbounded towards 0
    rule = '[rule]\nform = "reciprocal"\na = 1.0\nb = 0.0'
    refused(write(tmp_path, rule, kind="increment", vmin="0.0", min_inc="false"),
            "gives DAF inf")
    # with a cap the same rule is fine
    p = load_file(write(tmp_path, rule + "\ncap = 0.5", kind="increment", vmin="0.0",
                        min_inc="false", name="capped"))
    assert p.daf(frequency=1e-300) == 1.5 and p.daf(frequency=4.0) == 1.25


def test_bounded_rules_load(tmp_path: Path) -> None:
    # the band's edges themselves are allowed
    rule = '[rule]\nform = "table"\npoints = [[1.0, 1.0], [5.0, 3.0], [inf, 3.0]]'
    assert load_file(write(tmp_path, rule)).daf(frequency=5.0) == 3.0


def test_file_size_cap(tmp_path: Path) -> None:
    path = write(tmp_path, NARROW)
    path.write_text(path.read_text() + "# " + "x" * MAX_FILE_BYTES + "\n")
    refused(path, f"more than {MAX_FILE_BYTES} bytes")


def test_fifo_is_refused_without_blocking(tmp_path: Path) -> None:
    fifo = tmp_path / "x" / "1" / "pipe.toml"
    fifo.parent.mkdir(parents=True)
    os.mkfifo(fifo)
    out: list[BaseException] = []

    def load() -> None:
        try:
            load_file(fifo)
        except BaseException as exc:  # noqa: BLE001 - handed to the test thread
            out.append(exc)

    t = threading.Thread(target=load, daemon=True)
    t.start()
    t.join(10.0)
    assert not t.is_alive(), "reading a FIFO blocked"
    assert isinstance(out[0], ProvisionError) and "not a regular file" in str(out[0])
    # and a --codes-dir holding it refuses the folder with the same line
    with pytest.raises(ProvisionError, match="pipe.toml: not a regular file"):
        get_provision("sia160", [tmp_path])


def test_symlink_to_a_device_is_refused(tmp_path: Path) -> None:
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    refused(link, "not a regular file")


def test_dangling_symlink_is_refused(tmp_path: Path) -> None:
    link = tmp_path / "gone.toml"
    link.symlink_to(tmp_path / "missing.toml")
    refused(link, "no such provision file")


# --------------------------------------------------------------------------------------
# schema messages: file, field, value and what is allowed, on one line


@pytest.mark.parametrize("old, new, field, hint", [
    ('scope = "global"', 'scope = "regional"', "applies_to.scope", "'local'"),
    ('effects = ["moment"]', 'effects = ["torque"]', "applies_to.effects[0]", "'reaction'"),
    ('effects = ["moment"]\n', "", "applies_to.effects", "load-effect kinds"),
    ('mark = "R"', 'mark = "C2"', "source.mark", "does not go with status"),
    ('mark = "R"\n', "", "source.mark", "required key is missing"),
    ('edition = "1"', 'edition = 1', "code.edition", "1: must be text in quotes"),
    ('min_inclusive = true', 'min_inclusive = "yes"', "valid.min_inclusive",
     "true or false"),
    ("min = 1.0", 'min = "1"', "valid.min", "must be a number"),
    ("min = 1.0", "min = nan", "valid.min", "finite"),
    ('form = "piecewise"', 'form = "piecewise"\ncap = 2.0', "rule.cap", "segments"),
    ('to = 3.20005\nform = "constant"', 'to = 3.20005\nform = "piecewise"',
     "rule.segments[0].form", "cannot nest"),
    ('value = 1000.0', 'value = 1000.0\nc1 = 3', "rule.segments[1].c1",
     "unknown key; allowed here: form, cap, floor, value, to, include_to"),
    ('to = 3.20005\n', "", "rule.segments[0].to", "required key is missing"),
    ('to = 3.2002', 'to = 3.1', "rule.segments[1].to", "above the previous"),
])
def test_schema_messages(tmp_path: Path, old: str, new: str, field: str, hint: str) -> None:
    text = BASE.format(kind="factor", vmin="1.0", vmax="inf", min_inc="true", rule=NARROW)
    text = text.replace("value = 1000.0", "value = 1.5")  # a sane file ...
    old = old.replace("1000.0", "1.5")
    new = new.replace("1000.0", "1.5")
    assert old in text, old
    path = tmp_path / "x" / "1" / "t.toml"
    path.parent.mkdir(parents=True)
    path.write_text(text.replace(old, new, 1))  # ... with one slip
    refused(path, f": {field}: ", hint)


def test_per_effect_messages(tmp_path: Path) -> None:
    rule = NARROW.replace("value = 1000.0", "value = 1.5")
    for extra, field, hint in (
            ('effects = ["moment:middle"]\ntake = "mode-1"', "per_effect[0].effects[0]",
             "'interior-support'"),
            ('effects = ["moment"]\ntake = "mean-adjacent-spans"', "per_effect[0].take",
             "is not allowed for variable 'frequency'; use one of 'mode-1', 'mode-2', "
             "'mode-3', 'mode-4', 'mode-5', 'none'"),
            ('effects = ["moment"]\ntake = "none"', "per_effect[0].reason", "required")):
        path = write(tmp_path, rule)
        path.write_text(path.read_text() + f'\n[[per_effect]]\n{extra}\nstatus = '
                                           '"unconfirmed"\nsource = "a test"\n')
        refused(path, f": {field}: ", hint)


SIA160 = "sia160"


@pytest.mark.parametrize("key, value, message", [
    ("format", 2.0, "format: 2: must be a whole number, written without a decimal point"),
    ("format", True, "format: true: must be a whole number, not a boolean"),
    ("idd", "x", "idd: unknown key (did you mean 'id'?)"),
    ("quantity", {"kind": "multiplier"},
     "quantity.kind: 'multiplier': must be one of 'increment', 'factor', 'included'"),
    ("rule", [1, 2], "rule: [1, 2]: must be a table of keys, not a list"),
    ("rule", {"form": "cubic"}, "rule.form: 'cubic': not a rule form; use one of constant, "
     "table, reciprocal, logarithmic, linear-decay, piecewise"),
    ("rule", {"value": 1.3}, "rule.form: required key is missing: use one of constant, "
     "table, reciprocal, logarithmic, linear-decay, piecewise"),
    # a segment's union has no piecewise form: the tags named are the segments'
    ("rule", {"form": "piecewise", "segments": [{"value": 1.0, "to": 1.0}]},
     "rule.segments[0].form: required key is missing: use one of constant, table, "
     "reciprocal, logarithmic, linear-decay"),
    ("rule", {"form": "piecewise", "segments": [{"form": "constant", "value": 1.0,
                                                 "to": 1.0, "too": 3}]},
     "rule.segments[0].too: unknown key (did you mean 'to'?)"),
    ("rule", {"form": "constant", "value": "1.3"},
     "rule.value: '1.3': must be a number, not text (write numbers without quotes)"),
    ("rule", {"form": "table", "points": [[1.0, 2.0], [3.0]]},
     "rule.points[1]: [3]: must have at least 2 values, not 1"),
    ("rule", {"form": "linear-decay", "a": 1.0, "b": 0.0},
     "rule.b: 0: must not be 0 (value = a*(1 - x/b))"),
    ("applies_to", {"effects": ["moment", "torsion"]}, "applies_to.effects[1]: 'torsion': "
     "must be one of 'deflection', 'moment', 'shear', 'reaction'"),
    ("per_effect", {"effects": ["moment"]}, "per_effect: must be a list [...], not a table"),
])
def test_schema_messages_name_field_value_and_what_is_allowed(key, value, message):
    """msgspec's first error, put in the shared formatter's form, reads as a case file's:
    the dotted key (rule-form tags left out), the value as typed, what is allowed."""
    import tomllib

    from vbicheck.provisions.loading import parse_document

    path = Path(get_provision(SIA160).path)
    doc = tomllib.loads(path.read_text(encoding="utf-8"))
    if isinstance(value, dict) and isinstance(doc.get(key), dict) and "form" not in value \
            and key != "rule":
        doc[key] = {**doc[key], **value}
    else:
        doc[key] = value
    with pytest.raises(ProvisionError) as exc:
        parse_document(doc, path)
    assert str(exc.value).endswith(f"sia160.toml: {message}"), str(exc.value)


def test_shipped_provisions_by_id_read_only_their_files(monkeypatch) -> None:
    """A run names a few provisions: of the shipped folder only their files are read, and
    they are the same provisions, the same errors, as the loader of every file gives."""
    import vbicheck.provisions.loading as loading
    from vbicheck.compare import resolve_provisions
    from vbicheck.provisions import load_provisions, provisions_by_id

    everything = load_provisions()
    assert provisions_by_id(list(everything)) == everything  # equal provisions, every id
    read: list[str] = []
    real = loading.load_file
    monkeypatch.setattr(loading, "load_file", lambda p: read.append(Path(p).stem) or real(p))
    got = resolve_provisions(["sia160", "aashto-lrfd", "sia160"])
    assert [p.id for p in got] == ["sia160", "aashto-lrfd", "sia160"]
    assert sorted(read) == ["aashto-lrfd", "sia160"]  # nothing else was read
    with pytest.raises(ProvisionError) as exc:
        resolve_provisions(["aashto-lrfd", "sia-160"])
    assert str(exc.value) == ("check.codes: unknown code provision 'sia-160'; valid ids: "
                              + ", ".join(everything))
