"""One-line messages of provision files: the shared formatter :mod:`vbicheck.messages`
with the vocabulary of a provision file (its rule forms are the union's tags).

msgspec reports the first error of a validation as one sentence and a path
(``Expected `str`, got `int` - at `$.code.edition```); :func:`as_error_dict` turns it
into the error form the shared formatter reads (a type, a location with the rule-form
tags in it, the value as typed, the context), so a provision file's slips read as a case
file's do: ``code.edition: 1: must be text in quotes, not a number``.
"""

from __future__ import annotations

import re
import typing
from collections.abc import Mapping, Sequence
from typing import Any

from ..messages import (
    Vocabulary,
    annotation_at,
    fields_of,
    location,
    model_at,
    one_line_error,
    show,
)
from .rules import FORMS


def options(opts: Sequence[str]) -> str:
    """``'a', 'b', 'c'`` (the allowed values of a key, quoted as in the file)."""
    return ", ".join(repr(o) for o in opts)


def vocabulary() -> Vocabulary:
    """What a provision file's messages may name: the file model, the rule forms."""
    from . import rules
    from .model import ProvisionFile

    forms = {"constant": rules.Constant, "table": rules.Table,
             "reciprocal": rules.Reciprocal, "logarithmic": rules.Logarithmic,
             "linear-decay": rules.LinearDecay, "piecewise": rules.Piecewise}
    assert tuple(forms) == FORMS
    return Vocabulary(
        root=ProvisionFile, tags=forms, tag_noun="rule form", units={},
        refused_tags={"piecewise": "piecewise segments cannot nest"},
        not_here={"cap": "a piecewise rule takes cap and floor on its segments",
                  "floor": "a piecewise rule takes cap and floor on its segments"})


_STEP = re.compile(r"\.([^.\[]+)|\[(\d+)\]")
_TYPES = {"str": "string_type", "float": "float_type", "int": "int_type",
          "bool": "bool_type", "array": "list_type", "object": "model_type",
          "null": "none_required"}
_MISSING = object()


def _path(text: str) -> list[str | int]:
    return [int(i) if i else k for k, i in _STEP.findall(text or "")]


def _value(doc: Any, path: Sequence[str | int]) -> Any:
    """The value at ``path`` in the document (``_MISSING`` when it is not there)."""
    v = doc
    for p in path:
        try:
            v = v[p]
        except (KeyError, IndexError, TypeError):
            return _MISSING
    return v


def _tagged(doc: Any, path: Sequence[str | int], tag_field: str = "form",
            vocab: Vocabulary | None = None) -> list[Any]:
    """``path`` with each table's rule form put after it (as pydantic's locations have
    the tag of a union's branch), so the shared formatter finds the branch's keys; only
    where the schema has a tagged union (a ``form`` key elsewhere is an unknown key)."""
    vocab = vocab or vocabulary()
    out: list[Any] = []
    v = doc
    for p in path:
        out.append(p)
        v = _value(v, [p])
        if (isinstance(v, Mapping) and isinstance(v.get(tag_field), str)
                and v[tag_field] in _union_tags(annotation_at(out, vocab))):
            out.append(v[tag_field])
    return out


def _literal_values(ann: Any) -> tuple[Any, ...]:
    """The values of the first ``Literal`` inside an annotation."""
    if typing.get_origin(ann) is typing.Literal:
        return typing.get_args(ann)
    for a in typing.get_args(ann):
        found = _literal_values(a)
        if found:
            return found
    return ()


def _union_tags(ann: Any) -> list[str]:
    """The tags of the tagged structs inside an annotation (a union's branches)."""
    if isinstance(ann, type) and hasattr(ann, "__struct_config__"):
        tag = ann.__struct_config__.tag
        return [tag] if isinstance(tag, str) else []
    out: list[str] = []
    for a in typing.get_args(ann):
        out.extend(t for t in _union_tags(a) if t not in out)
    return out


def _quoted(values: Sequence[Any]) -> str:
    """``'a', 'b' or 'c'`` (pydantic's form of a literal's expected values)."""
    parts = [repr(v) for v in values]
    if not parts:
        return "an allowed value"
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " or " + parts[-1]


def as_error_dict(exc: Exception, doc: Any, vocab: Vocabulary | None = None) -> dict:
    """A :class:`msgspec.ValidationError` of ``doc`` as the shared formatter's error dict
    (``type``, ``loc``, ``input``, ``ctx``, ``msg``)."""
    vocab = vocab or vocabulary()
    text = str(exc)
    msg, sep, at = text.rpartition(" - at `$")  # the last: a key may hold the words
    if sep and at.endswith("`"):
        at = at[:-1]
    else:
        msg, at = text, ""
    path = _path(at)
    loc = _tagged(doc, path, vocab=vocab)
    value = _value(doc, path)
    err: dict[str, Any] = {"type": "value_error", "loc": tuple(loc), "msg": msg,
                           "input": None if value is _MISSING else value, "ctx": {}}
    if k := re.match(r"^Object contains unknown field `(.*)`$", msg, re.S):
        err.update(type="extra_forbidden", loc=(*loc, k.group(1)),
                   input=_value(doc, [*path, k.group(1)]))
    elif k := re.match(r"^Object missing required field `(.*)`$", msg, re.S):
        key = k.group(1)
        if key == "form" and not fields_of(model_at(loc, vocab)):  # a union's tag
            err.update(type="union_tag_not_found", ctx=_tag_ctx(loc, vocab))
        else:
            err.update(type="missing", loc=(*loc, key))
    elif path and path[-1] == "form" and msg.startswith("Invalid value "):
        union = path[:-1]  # the key holding the union, its bad tag not put in
        at = (*_tagged(doc, union[:-1], vocab=vocab), *union[-1:])
        err.update(type="union_tag_invalid", loc=at, input=_value(doc, union),
                   ctx=_tag_ctx(at, vocab))
    elif re.match(r"^Invalid enum value ", msg):
        allowed = _literal_values(annotation_at(loc, vocab))
        err.update(type="literal_error", ctx={"expected": _quoted(allowed)})
    elif k := re.match(r"^Expected `array` of length (>=|<=) (\d+)$", msg):
        n = int(k.group(2))
        err.update(type="too_short" if k.group(1) == ">=" else "too_long",
                   ctx={"min_length": n} if k.group(1) == ">=" else {"max_length": n})
    elif k := re.match(r"^Expected `([a-z]+)(?: \| null)?`, got `.*`$", msg):
        err["type"] = _TYPES.get(k.group(1), "value_error")
    else:
        err["msg"] = f"Value error, {msg}"
    return err


def _tag_ctx(union: Sequence[Any], vocab: Vocabulary) -> dict[str, str]:
    """The context of a rule-form error at ``union`` (the location of the key holding the
    union, with the tags of the tables above it)."""
    tags = _union_tags(annotation_at(union, vocab)) or list(vocab.tags)
    return {"discriminator": "'form'", "expected_tags": ", ".join(repr(t) for t in tags)}


def format_error(exc: Exception, doc: Any) -> str:
    """The msgspec error ``exc`` of validating ``doc`` as one line,
    ``FIELD: VALUE: what is allowed``."""
    vocab = vocabulary()
    return one_line_error([as_error_dict(exc, doc, vocab)], vocabulary=vocab)


def where(loc: Sequence[object]) -> str:
    """An error location in a provision file as the dotted key a reader sees
    (``rule.segments[0].to``: the rule-form tags left out)."""
    return location(loc, vocabulary())


__all__ = ["as_error_dict", "format_error", "options", "show", "vocabulary", "where"]
