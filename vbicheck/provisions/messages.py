"""One-line messages for pydantic errors in a provision file: ``FILE: FIELD: what is wrong``.

Kept small and local: ``vbicheck/case/messages.py`` (the case files' formatter) was not on
main when this was written; when it is, the two can share the generic part.
"""

from __future__ import annotations

import re
import typing
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel

from .rules import FORMS


def show(v: Any) -> str:
    """A value as the user typed it, short (for messages)."""
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def options(opts: Sequence[str]) -> str:
    return ", ".join(repr(o) for o in opts)


def where(loc: Sequence[Any]) -> str:
    """``('rule', 'piecewise', 'segments', 0, 'constant', 'to')`` -> ``rule.segments[0].to``.

    The discriminator tags pydantic inserts (a form name after ``rule`` or after a
    segment index) are dropped.
    """
    parts: list[str] = []
    prev: Any = None
    for p in loc:
        if isinstance(p, int):
            if parts:
                parts[-1] += f"[{p}]"
        elif not (p in FORMS and (prev == "rule" or isinstance(prev, int))):
            parts.append(str(p))
        prev = p
    return ".".join(parts)


def _models_in(ann: Any) -> list[type[BaseModel]]:
    """Pydantic models inside an annotation (through Optional, list, tuple, Annotated)."""
    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return [ann]
    out: list[type[BaseModel]] = []
    for a in typing.get_args(ann):
        out.extend(_models_in(a))
    return out


def _model_at(root: type[BaseModel], loc: Sequence[Any]) -> type[BaseModel] | None:
    model: type[BaseModel] | None = root
    for p in loc:
        if model is None:
            return None
        if isinstance(p, int):
            continue
        if p in FORMS and p not in model.model_fields:  # a discriminator tag
            continue
        field = model.model_fields.get(str(p))
        if field is None:
            return None
        models = _models_in(field.annotation)
        if len(models) > 1:  # a union: the tag comes next in loc
            i = list(loc).index(p)
            tag = loc[i + 1] if i + 1 < len(loc) else None
            if isinstance(tag, int):
                tag = loc[i + 2] if i + 2 < len(loc) else None
            models = [m for m in models
                      if tag in typing.get_args(m.model_fields.get("form").annotation
                                                if "form" in m.model_fields else ())]
        model = models[0] if models else None
    return model


def format_error(errors: list[dict], root: type[BaseModel]) -> str:
    """The most telling of pydantic's errors as ``FIELD: message`` (one line)."""
    extra = [e for e in errors if e.get("type") == "extra_forbidden"]
    err = extra[0] if extra else errors[0]
    loc = err.get("loc", ())
    fld = re.sub(r"(points\[\d+\])\[\d+\]$", r"\1", where(loc))  # the pair, not its half
    kind = err.get("type", "")
    ctx = err.get("ctx") or {}
    v = err.get("input")
    if kind == "extra_forbidden":
        model = _model_at(root, loc[:-1])
        allowed = [k for k in (model.model_fields if model else ())]
        return f"{fld}: unknown key (allowed here: {', '.join(allowed)})"
    if kind == "missing":
        model = _model_at(root, loc[:-1])
        field = model.model_fields.get(str(loc[-1])) if model else None
        is_table = field is not None and bool(_models_in(field.annotation))
        what = "required table is missing" if is_table else "required key is missing"
        hint = " (a non-empty string)" if field is not None and field.annotation is not None \
            and "str" in str(field.annotation) else ""
        return f"{fld}: {what}{hint}"
    if kind in ("union_tag_invalid", "union_tag_not_found"):
        tags = ctx.get("expected_tags", "")
        nested = "segments" in fld
        if kind == "union_tag_not_found":
            return f"{fld}.form: required key is missing (one of {tags})"
        extra_text = " (piecewise segments cannot nest)" if nested and v.get("form") == \
            "piecewise" else ""
        return (f"{fld}.form: {show(v.get('form'))} is not a rule form; use one of {tags}"
                f"{extra_text}")
    if kind == "literal_error":
        return (f"{fld}: {show(v)} is not allowed; use one of "
                f"{str(ctx.get('expected', '')).replace(' or ', ', ')}")
    if kind in ("string_type",):
        return f"{fld}: must be a string, got {show(v)}"
    if kind in ("bool_type", "bool_parsing"):
        return f"{fld}: must be true or false, got {show(v)}"
    if kind in ("float_type", "float_parsing", "int_type", "int_parsing"):
        if "points" in fld:
            return f"{fld}: must be a pair of numbers [x, y], got {show(v)}"
        return f"{fld}: must be a number, got {show(v)}"
    if kind == "finite_number":
        return f"{fld}: must be a finite number, got {v}"
    if kind in ("too_short", "too_long") and "points" in fld:
        if fld.endswith("]"):
            return f"{fld}: must be a pair of numbers [x, y], got {show(v)}"
        return f"{fld}: must be a list of at least two [x, y] pairs, got {show(v)}"
    if kind in ("model_type", "dict_type", "model_attributes_type"):
        return f"{fld}: must be a table, got {show(v)}"
    if kind in ("list_type", "tuple_type"):
        if "points" in fld and fld.endswith("]"):
            return f"{fld}: must be a pair of numbers [x, y], got {show(v)}"
        return f"{fld}: must be a list, got {show(v)}"
    if kind == "none_required":
        return f"{fld}: not allowed here (a piecewise rule takes cap and floor on its segments)"
    msg = str(err.get("msg", "invalid"))
    for prefix in ("Value error, ", "Input should be "):
        if msg.startswith(prefix):
            msg = ("must be " if prefix.startswith("Input") else "") + msg[len(prefix):]
    return f"{fld}: {msg}"


__all__ = ["format_error", "options", "show", "where"]
