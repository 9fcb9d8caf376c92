"""One-line messages from validation errors and TOML syntax errors.

A user's mistake becomes one line naming the field, the value as typed and
what is allowed::

    vehicle.tyre_stiffness[1]: -3.6e+07: must be > 0 [N/m]

The translation knows nothing of case files beyond a :class:`Vocabulary`
(root model for spelling hints, units, hints, discriminator tags): the case files
(:data:`vbicheck.case.schema.CASE_VOCABULARY`) and the provision files
(:func:`vbicheck.provisions.messages.vocabulary`) are read with this one formatter, which
takes pydantic's error dicts (the case files' models) and msgspec's errors in that form
(:func:`vbicheck.provisions.messages.as_error_dict`, the provision files' parts). It
imports neither library, no numpy and no case schema, so ``vbicheck codes ...`` stays light.
"""

from __future__ import annotations

import datetime as _dt
import difflib
import math
import re
import tomllib
import typing
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from .units import UNITS, key_of


@dataclass(frozen=True)
class Vocabulary:
    """What the messages of one kind of file may name.

    Attributes
    ----------
    root : type or None
        The model of the whole document, a pydantic model or a msgspec Struct (for "did
        you mean ...?" hints on unknown keys), or None.
    tags : mapping of str to type
        Discriminator value -> model of that branch (``"half-car"`` -> its model). The
        tags put in error locations are left out of the shown location.
    tag_noun : str
        What a discriminator value names, e.g. ``"vehicle model"``.
    units : mapping of str to str
        Key -> SI unit, shown with "what is allowed".
    hints : mapping of str to str
        Key -> what the value means, added to range errors (the usual slip is a percentage).
    upper_hints : mapping of str to str
        Key -> likely slip when the upper bound is exceeded (``"is it in mm?"``).
    lower_hints : mapping of str to str
        Key -> why the lower bound is there, added only when a value is below it.
    pair_fields : tuple of str
        Keys that hold one value per axle of a two-axle model.
    refused_tags : mapping of str to str
        Discriminator value -> why it is refused where a narrower union does not take it
        (``"piecewise"`` -> ``"piecewise segments cannot nest"``).
    not_here : mapping of str to str
        Key -> why the key may not be given where it was (a field that must stay unset).
    """

    root: type | None = None
    tags: Mapping[str, type] = field(default_factory=dict)
    tag_noun: str = "model"
    units: Mapping[str, str] = field(default_factory=lambda: dict(UNITS))
    hints: Mapping[str, str] = field(default_factory=dict)
    upper_hints: Mapping[str, str] = field(default_factory=dict)
    lower_hints: Mapping[str, str] = field(default_factory=dict)
    pair_fields: tuple[str, ...] = ()
    refused_tags: Mapping[str, str] = field(default_factory=dict)
    not_here: Mapping[str, str] = field(default_factory=dict)


_SHOWN = 60  # characters of a value shown at most


def meant(name: str, known: Sequence[str], *, typos: bool = False) -> str:
    """" (did you mean 'iso-C'?)" for a ``name`` that differs from one of ``known`` only in
    case, surrounding spaces, or spaces and underscores for hyphens, and (``typos``) by a
    typo ("goood": difflib, cutoff 0.85); "" otherwise."""
    alias = name.strip().lower().replace(" ", "-").replace("_", "-")
    by_lower = {k.lower(): k for k in known}
    close = ([by_lower[alias]] if alias in by_lower else
             [by_lower[c] for c in difflib.get_close_matches(alias, list(by_lower), n=1,
                                                             cutoff=0.85)] if typos else [])
    return f" (did you mean {close[0]!r}?)" if close else ""


def show(value: Any) -> str:
    """A value as the user typed it (short, one line: at most 60 characters, lists cut
    after a few levels, so a huge or deeply nested value costs nothing to show)."""
    text = _show(value, 0)
    text = text.replace("\n", "\\n")
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def _show(value: Any, depth: int) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = f"{value:g}"
        if float(text) != value and math.isfinite(value):
            text = repr(value)
        return text
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return repr(value[: 2 * _SHOWN])
    if isinstance(value, list | tuple):
        if depth >= 4:
            return "[...]"
        parts: list[str] = []
        length = 0
        for v in value:
            if length > _SHOWN:
                parts.append("...")
                break
            parts.append(_show(v, depth + 1))
            length += len(parts[-1]) + 2
        return "[" + ", ".join(parts) + "]"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, _dt.date | _dt.time):
        return value.isoformat()
    return repr(value)[: 2 * _SHOWN]


def one_line(text: str) -> str:
    """``text`` with every run of whitespace (newlines included) made one space."""
    return " ".join(str(text).split())


def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int | float):
        return "a number"
    if isinstance(value, str):
        return "text"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a table"
    return f"a {type(value).__name__}"


def _number(x: Any) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


_RANGE = ("greater_than", "greater_than_equal", "less_than", "less_than_equal")


def _allowed(err: dict, where: str, vocab: Vocabulary) -> str:
    """What is allowed, from an error dict."""
    text = _allowed_bare(err, where, vocab)
    hint = vocab.hints.get(key_of(where))
    if hint and err.get("type", "") in _RANGE:
        text += f" ({hint})"
    return text


def _allowed_bare(err: dict, where: str, vocab: Vocabulary) -> str:  # noqa: C901 (one table)
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    value = err.get("input")
    key = key_of(where)
    unit = f" [{vocab.units[key]}]" if vocab.units.get(key) else ""
    low = f" ({vocab.lower_hints[key]})" if key in vocab.lower_hints else ""
    if kind == "greater_than":
        return f"must be > {_number(ctx.get('gt'))}{unit}{low}"
    if kind == "greater_than_equal":
        return f"must be >= {_number(ctx.get('ge'))}{unit}{low}"
    if kind == "less_than":
        return f"must be < {_number(ctx.get('lt'))}{unit}"
    if kind == "less_than_equal":
        extra = f" ({vocab.upper_hints[key]})" if key in vocab.upper_hints else ""
        return f"must be <= {_number(ctx.get('le'))}{unit}{extra}"
    if kind == "finite_number":
        return f"must be a finite number{unit}, not inf or nan"
    if kind in ("float_type", "float_parsing"):
        quoted = " (write numbers without quotes)" if isinstance(value, str) else ""
        return f"must be a number{unit}, not {_type_name(value)}{quoted}"
    if kind in ("int_type", "int_parsing", "int_from_float"):
        if isinstance(value, float):
            return "must be a whole number, written without a decimal point"
        return f"must be a whole number, not {_type_name(value)}"
    if kind in ("string_type", "string_sub_type"):
        return f"must be text in quotes, not {_type_name(value)}"
    if kind == "bool_type":
        return f"must be true or false, not {_type_name(value)}"
    if kind == "list_type":
        return f"must be a list [...], not {_type_name(value)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            return f"must be one table [{where}], not an array of tables [[{where}]]"
        return f"must be a table of keys, not {_type_name(value)}"
    if kind in ("too_short", "too_long"):
        n = len(value) if isinstance(value, list) else "?"
        if key in vocab.pair_fields:
            return f"must have 2 values (front, rear axle), not {n}"
        lo, hi = ctx.get("min_length"), ctx.get("max_length")
        if kind == "too_short":
            return f"must have at least {lo} value{'s' if lo != 1 else ''}, not {n}"
        return f"must have at most {hi} values, not {n}"
    if kind == "string_too_long":
        return f"must be at most {ctx.get('max_length')} characters"
    if kind == "literal_error":
        return f"must be one of {ctx.get('expected', '')}".replace(" or ", ", ")
    msg = str(err.get("msg", "invalid"))
    if msg.startswith("Input should be "):
        msg = "must be " + msg[len("Input should be "):]
    return msg


_TAG = re.compile(r"^(constrained-|list\[|function-|nullable|int$|float$|str$|bool$|"
                  r"tagged-union|union)")


def location(loc: Sequence[Any], vocab: Vocabulary = Vocabulary()) -> str:
    """An error location as the dotted key a user reads (``vehicle.tyre_stiffness[1]``),
    without the union and discriminator tags put in it."""
    parts: list[str] = []
    for p in loc:
        if isinstance(p, int):
            if parts:
                parts[-1] += f"[{p}]"
            continue
        p = str(p)
        if p in vocab.tags or _TAG.match(p):
            continue
        parts.append(p)
    return ".".join(parts)


def fields_of(model: Any) -> dict[str, Any]:
    """Key -> annotation of a model: a pydantic model's fields, or a msgspec Struct's with
    its tag first (``form``: the ``Literal`` of its tag value), in the order a file writes
    them; ``{}`` for anything else."""
    if hasattr(model, "model_fields"):
        return {k: f.annotation for k, f in model.model_fields.items()}
    if not hasattr(model, "__struct_fields__"):
        return {}
    out: dict[str, Any] = {}
    config = model.__struct_config__
    if config.tag_field is not None:
        out[config.tag_field] = typing.Literal[config.tag]
    hints = typing.get_type_hints(model, include_extras=True)
    out.update((k, hints[k]) for k in model.__struct_fields__)
    return out


def _is_model(ann: Any) -> bool:
    return isinstance(ann, type) and (hasattr(ann, "model_fields")
                                      or hasattr(ann, "__struct_fields__"))


def _models_in(ann: Any) -> list[type]:
    """The models inside an annotation (through Optional, unions, list, Annotated)."""
    if _is_model(ann):
        return [ann]
    out: list[type] = []
    for a in typing.get_args(ann):
        out.extend(_models_in(a))
    return out


def _takes_tag(model: type, tag: str) -> bool:
    """True when a ``Literal`` field of ``model`` (its discriminator) takes ``tag``."""
    return any(tag in typing.get_args(a) for a in fields_of(model).values()
               if typing.get_origin(a) is typing.Literal)


def model_at(loc: Sequence[Any], vocab: Vocabulary) -> Any:
    """The model of the table at ``loc`` (a union's branch chosen by the tag that follows
    it in ``loc``), or None when the schema has no one model there."""
    model: Any = vocab.root
    branches: list[type] = []
    for p in loc:
        if isinstance(p, int):
            continue
        p = str(p)
        if branches:  # the tag put after a union's field names the branch
            model = next((m for m in branches if _takes_tag(m, p)), None)
            branches = []
            if model is not None:
                continue
        fields = fields_of(model)
        if p in vocab.tags and (model is None or p not in fields):
            model = vocab.tags[p]
            continue
        if p not in fields:
            return None
        models = _models_in(fields[p])
        model = models[0] if len(models) == 1 else None
        branches = models if len(models) > 1 else []
    return model


def annotation_at(loc: Sequence[Any], vocab: Vocabulary) -> Any:
    """The annotation of the key at ``loc`` (list indices after it ignored), or None."""
    keys = [i for i, p in enumerate(loc) if not isinstance(p, int)]
    if not keys:
        return None
    last = keys[-1]
    return fields_of(model_at(loc[:last], vocab)).get(str(loc[last]))


def _keys_at(loc: Sequence[Any], vocab: Vocabulary) -> list[str]:
    """The keys the schema allows in the table at ``loc`` (for spelling hints)."""
    return list(fields_of(model_at(loc, vocab)))


def _is_type_error(err: dict) -> bool:
    return err.get("type", "").endswith(("_type", "_parsing"))


def _pick(errors: list[dict], vocab: Vocabulary) -> dict:
    """The most telling error: a misspelt key before the "missing" key it causes; for a
    union (one number or a list) the branch that matches what was typed, not the type
    mismatch of the other branch."""
    extra = [e for e in errors if e.get("type") == "extra_forbidden"]
    if extra:
        return extra[0]
    first_where = location(errors[0].get("loc", ()), vocab)
    same = [e for e in errors if location(e.get("loc", ()), vocab).startswith(first_where)]
    specific = [e for e in same if not _is_type_error(e)]
    if specific:
        return specific[0]
    return errors[0]


# a validator's "FIELD: ..." head (a key may hold digits: a rule's ``c0``)
_HEAD = re.compile(r"^(\[\d+\]|[a-z_][a-z0-9_]*(?:\[\d+\])?"
                   r"(?:\.[a-z_][a-z0-9_]*(?:\[\d+\])?)*): (.*)$")


def _format_error(errors: list[dict], vocab: Vocabulary) -> str:
    err = _pick(errors, vocab)
    loc = err.get("loc", ())
    where = location(loc, vocab)
    kind = err.get("type", "")
    value = err.get("input")
    if kind == "extra_forbidden":
        known = _keys_at(loc[:-1], vocab)
        key = str(loc[-1]) if loc else ""
        close = difflib.get_close_matches(key, known, n=1, cutoff=0.6)
        if close:
            return f"{where}: unknown key (did you mean {close[0]!r}?)"
        listed = f"; allowed here: {', '.join(known)}" if known else ""
        return f"{where}: unknown key{listed}"
    if kind == "missing":
        return f"{where}: required key is missing"
    if kind == "none_required" and key_of(where) in vocab.not_here:
        return f"{where}: {show(value)}: not allowed here ({vocab.not_here[key_of(where)]})"
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        ctx = err.get("ctx") or {}
        disc = str(ctx.get("discriminator", "'model'")).strip("'\"")
        tag = value.get(disc) if isinstance(value, dict) else None
        # the union's own tags (a narrower union than vocab.tags, e.g. a rule's segments)
        names = str(ctx.get("expected_tags", "")).replace("'", "") or ", ".join(vocab.tags)
        if kind == "union_tag_not_found" or tag is None:
            return f"{where}.{disc}: required key is missing: use one of {names}"
        why = f" ({vocab.refused_tags[tag]})" if isinstance(tag, str) and \
            tag in vocab.refused_tags and tag in vocab.tags else ""
        return (f"{where}.{disc}: {show(tag)}: not a {vocab.tag_noun}{' here' if why else ''}; "
                f"use one of {names}{why}")
    if kind == "value_error":
        # our validators: "FIELD: VALUE: allowed" or "[i]: VALUE: allowed" relative to `where`
        msg = str(err.get("msg", ""))
        if msg.startswith("Value error, "):
            msg = msg[len("Value error, "):]
        # (a dotted key, "analysis.sections[0]", from a validator of the whole document)
        m = _HEAD.match(msg)
        if m:
            head, rest = m.groups()
            where = f"{where}{head}" if head.startswith("[") else (
                f"{where}.{head}" if where else head)
            return f"{where}: {rest}"
        return f"{where or '(document)'}: {msg}"
    allowed = _allowed(err, where, vocab)
    if isinstance(value, dict) or (isinstance(value, list) and value
                                   and all(isinstance(v, dict) for v in value)):
        return f"{where}: {allowed}"
    return f"{where or '(document)'}: {show(value)}: {allowed}"


def one_line_error(errors: list[dict], source: str = "",
                   vocabulary: Vocabulary = Vocabulary()) -> str:
    """One line for the errors of one validation (pydantic's error dicts, or msgspec's
    error as :func:`vbicheck.provisions.messages.as_error_dict` gives it).

    Parameters
    ----------
    errors : list of dict
        ``ValidationError.errors()`` of one pydantic ``model_validate`` call (or the one
        dict of a msgspec error).
    source : str
        The file (or other origin) validated; when not empty the line starts with
        ``"{source}: "``, as :class:`~vbicheck.errors.CaseFileError` prints it.
    vocabulary : Vocabulary
        What the file's keys mean (root model, units, hints, discriminator tags).

    Returns
    -------
    str
        ``"FIELD: VALUE: what is allowed"`` for the most telling error (a misspelt key
        before the missing key it causes; the union branch that matches what was typed),
        whitespace collapsed to one line. The value is shown at most 60 characters long.

    Examples
    --------
    The case loader validates with its own model and vocabulary::

        try:
            CaseModel.model_validate(doc)
        except ValidationError as exc:
            raise CaseFileError(one_line_error(exc.errors(), str(path), CASE_VOCABULARY))
    """
    if not errors:
        text = "(document): invalid"
    else:
        text = _format_error(errors, vocabulary)
    text = one_line(text)
    return f"{source}: {text}" if source else text


#: tomllib messages that quote the file (a key, a character), with what is said instead:
#: nothing of a file that is not TOML is ever repeated (it may be a secret behind a symlink).
_TOML_QUOTING = (
    (re.compile(r"^Cannot declare .* twice$"), "a key or table is declared twice"),
    (re.compile(r"^Cannot mutate immutable namespace .*$"),
     "a table given inline cannot be extended"),
    (re.compile(r"^Cannot redefine namespace .*$"), "a table is defined twice"),
    (re.compile(r"^Duplicate inline table key .*$"), "a key appears twice in an inline table"),
    (re.compile(r"^Found invalid character .*$"), "an invalid character"),
    (re.compile(r"^Illegal character .*$"), "an illegal character"),
)
_TOML_AT = re.compile(r"^(.*?)\s*(\(at (?:line \d+, column \d+|end of document)\))?$", re.S)


def toml_error(exc: tomllib.TOMLDecodeError, text: str = "") -> str:
    """One line for a TOML syntax error: what is wrong and where (line, column).

    Nothing of the file is quoted: a file that is not TOML may be anything a symlink
    points to (``/etc/passwd``, a key file), so the parser's words that would repeat a
    key or a character are replaced by a description. ``text`` is not used (kept for
    callers of the former signature).
    """
    m = _TOML_AT.match(one_line(str(exc)))
    head, where = (m.group(1), m.group(2)) if m else (str(exc), None)
    for pattern, said in _TOML_QUOTING:
        if pattern.match(head):
            head = said
            break
    return one_line(f"not valid TOML: {head}" + (f" {where}" if where else ""))
