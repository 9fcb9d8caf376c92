"""Read provision files: regular files only, size-capped, validated, one-line errors.

Files are read through the shared :func:`vbicheck.safeio.read_capped` (regular files
only, size checked on what is read).
"""

from __future__ import annotations

import math
import os
import re
import stat
import tomllib
from collections.abc import Iterable, Mapping
from functools import lru_cache
from pathlib import Path
from typing import Any

import msgspec

from ..errors import ProvisionError
from ..resources import codes_dir, shipped_provision_files
from ..safeio import UnreadableFileError
from ..safeio import read_capped as _read_capped
from .messages import format_error, options, show
from .model import (
    FORMAT_VERSION,
    FORMATS,
    MARKS,
    PLACE_SELECTORS,
    TAKES,
    Provision,
    ProvisionFile,
    ValidRange,
)
from .rules import FORMS, Interval, Logarithmic, Piecewise, Reciprocal, Table, parse

MAX_FILE_BYTES = 256 * 1024
"""Largest provision file read [bytes] (the shipped ones are under 5 kB)."""

DAF_SANITY = (1.0, 3.0)
"""The DAF of a provision must lie in this band over its whole valid range (checked
analytically on every segment and breakpoint at load time): catches a percentage typed as
a fraction (33 -> DAF 34) and similar slips."""

_ID_RE = re.compile(r"^[a-z0-9][a-z0-9._-]*$")


def display(path: Path) -> str:
    """The path relative to the working folder when it lies below it, else absolute."""
    try:
        rel = os.path.relpath(path)
    except ValueError:  # another drive on Windows
        return str(path)
    return str(path) if rel.startswith("..") else rel


def read_capped(path: Path, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a regular provision file of at most ``limit`` [bytes].

    The shared reader (:func:`vbicheck.safeio.read_capped`: a FIFO, device or folder is
    refused before it is read, the size is checked on what is read), its refusal as a
    one-line :class:`ProvisionError` naming the file.
    """
    try:
        return _read_capped(path, limit, "provision file")
    except UnreadableFileError as exc:
        raise ProvisionError(f"{display(path)}: {exc.detail}") from None


class _Fail:
    def __init__(self, where: str) -> None:
        self.where = where

    def __call__(self, fld: str, msg: str) -> ProvisionError:
        return ProvisionError(f"{self.where}: {fld}: {msg}")


def _check_points(fail: _Fail, t: Table, prefix: str) -> None:
    pts = t.points
    for i, (x, y) in enumerate(pts):
        if math.isnan(x) or math.isnan(y) or math.isinf(y) or x == -math.inf:
            raise fail(f"{prefix}points[{i}]", f"must be finite (x may be inf in the last "
                                               f"point), got {show([x, y])}")
        if i and x <= pts[i - 1][0]:
            raise fail(f"{prefix}points[{i}]", f"x = {x:g} must be above the previous x = "
                                               f"{pts[i - 1][0]:g} (points in increasing x)")
    for i, (x, _) in enumerate(pts[:-1]):
        if math.isinf(x):
            raise fail(f"{prefix}points[{i}]", "x = inf is allowed only in the last point")
    if math.isinf(pts[-1][0]) and pts[-1][1] != pts[-2][1]:
        raise fail(f"{prefix}points[{len(pts) - 1}]",
                   f"a last point at x = inf continues a constant: its y must equal the "
                   f"previous y = {pts[-2][1]:g}, got {pts[-1][1]:g}")


def _check_rule(fail: _Fail, rule: Any, prefix: str) -> None:
    """Bounds and points of one rule (and of each segment)."""
    if rule.cap is not None and rule.floor is not None and rule.floor > rule.cap:
        raise fail(f"{prefix}floor", f"{rule.floor:g} is above cap {rule.cap:g}")
    if isinstance(rule, Table):
        _check_points(fail, rule, prefix)
    if isinstance(rule, Piecewise):
        last = -math.inf
        for i, s in enumerate(rule.segments):
            p = f"{prefix}segments[{i}]."
            if math.isnan(s.to):
                raise fail(f"{p}to", "must be a number or inf, got nan")
            if s.to <= last:
                raise fail(f"{p}to", f"{s.to:g} must be above the previous segment's end "
                                     f"{last:g}")
            last = s.to
            _check_rule(fail, s, p)


def _check_domain(fail: _Fail, rule: Any, iv: Interval, prefix: str) -> None:
    """The rule must be defined over the whole valid range; a table must cover it."""
    if isinstance(rule, Table):
        x0, x1 = rule.points[0][0], rule.points[-1][0]
        if x0 > iv.lo or x1 < iv.hi:
            raise fail(f"{prefix}points",
                       f"cover {x0:g}..{x1:g} but the valid range is {iv.lo:g}..{iv.hi:g}; the "
                       "table must span the valid range (add a last point [inf, y] for a "
                       "constant tail, or narrow [valid])")
    elif isinstance(rule, Logarithmic):
        if iv.lo < 0 or (iv.lo == 0 and iv.lo_closed):
            raise fail("valid.min", f"{iv.lo:g}: the logarithmic form needs x > 0 over the "
                                    "whole valid range")
    elif isinstance(rule, Reciprocal):
        if rule.b + iv.lo < 0 or (rule.b + iv.lo == 0 and iv.lo_closed):
            raise fail(f"{prefix}b", f"{rule.b:g}: a/(b + x) must stay finite over the "
                                     f"valid range (b + x > 0 from x = {iv.lo:g})")
    elif isinstance(rule, Piecewise):
        if rule.segments[-1].to < iv.hi:
            raise fail(f"{prefix}segments[{len(rule.segments) - 1}].to",
                       f"{rule.segments[-1].to:g}: the segments must reach the end of the "
                       f"valid range {iv.hi:g} (use to = inf)")
        for i, part in rule.segment_intervals(iv):
            _check_domain(fail, rule.segments[i], part, f"{prefix}segments[{i}].")


def _check_sanity(fail: _Fail, prov: Provision) -> None:
    """DAF within :data:`DAF_SANITY` everywhere in the valid range, analytically."""
    rule, q, var = prov.rule, prov.quantity, prov.variable
    iv = prov.valid.interval if prov.valid is not None else Interval(lo=0.0, hi=0.0)
    parts = (rule.segment_intervals(iv) if isinstance(rule, Piecewise) else [(None, iv)])
    lo_daf, hi_daf = DAF_SANITY
    for i, part in parts:
        r = rule if i is None else rule.segments[i]
        v_lo, v_hi = r.value_range(part)
        for d in (q.to_daf(v_lo), q.to_daf(v_hi)):
            if math.isnan(d) or not (lo_daf <= d <= hi_daf):
                fld = "rule" if i is None else f"rule.segments[{i}]"
                at = "" if prov.valid is None else (
                    f" for {var.symbol} in {part.lo:g}..{part.hi:g} {var.unit}")
                raise fail(fld, f"gives DAF {d:g}{at}; a dynamic allowance lies in "
                                f"{lo_daf:g}..{hi_daf:g} (is quantity.kind/unit right? "
                                f"kind = {q.kind!r}, unit = {q.unit!r})")


def _check(fail: _Fail, f: ProvisionFile, path: Path) -> None:
    """The checks that need several fields (the schema has checked each field)."""
    _check_identity(fail, f, path)
    _check_quantity(fail, f)
    _check_rule_and_ranges(fail, f)


def _check_identity(fail: _Fail, f: ProvisionFile, path: Path) -> None:
    """Format, id, citation, scope and provenance fields."""
    if f.format not in FORMATS:
        raise fail("format", f"{show(f.format)} is not supported; this vbicheck reads "
                             f"format = {FORMAT_VERSION} (and the older 1)")
    if not _ID_RE.match(f.id):
        raise fail("id", f"{f.id!r}: use lower-case letters, digits, '.', '-' and '_'")
    if f.id != path.stem:
        raise fail("id", f"{f.id!r} must equal the file name {path.stem!r} (one file per "
                         f"provision: rename the file to {f.id}.toml)")
    for key in ("name", "title", "edition", "clause", "table"):
        if not getattr(f.code, key).strip():
            raise fail(f"code.{key}", "must not be empty (write what the source says, or "
                                      "'not stated in the sources')")
    for key in ("load_model", "load_effect", "limit_state"):
        if not getattr(f.applies_to, key).strip():
            raise fail(f"applies_to.{key}", "must not be empty")
    if not f.source.transcribed_from.strip():
        raise fail("source.transcribed_from", "must not be empty")
    if f.code.superseded_by and (not _ID_RE.match(f.code.superseded_by)
                                 or f.code.superseded_by == f.id):
        raise fail("code.superseded_by", f"{f.code.superseded_by!r}: the id of the provision "
                                         "of the edition that replaced this one")
    if f.format >= 2:
        if not f.applies_to.effects and f.quantity.kind != "included":
            raise fail("applies_to.effects", "required: the load-effect kinds the value "
                                             "covers (of 'deflection', 'moment', 'shear', "
                                             "'reaction')")
        if f.source.mark is None:
            raise fail("source.mark", "required key is missing (the confidence mark: "
                                      "'C2', 'C1', 'R' or 'code text')")
        if f.source.mark not in MARKS[f.source.status]:
            raise fail("source.mark", f"{f.source.mark!r} does not go with status "
                                      f"{f.source.status!r} (use "
                                      f"{options(MARKS[f.source.status])})")


def _check_quantity(fail: _Fail, f: ProvisionFile) -> None:
    """The quantity and the variable it depends on."""
    q, v = f.quantity, f.variable
    if q.kind != "included" and not q.symbol.strip("- "):
        raise fail("quantity.symbol", "required for an increment or a factor")
    if q.kind == "factor" and q.unit != "-":
        raise fail("quantity.unit", f"{q.unit!r} is not allowed for a factor; use '-'")
    if v.name == "none":
        if v.unit not in v.spec.units:
            raise fail("variable.unit", f"{v.unit!r}: a provision without a variable has no "
                                        "unit (leave it out)")
    else:
        for key in ("symbol", "description"):
            if not getattr(v, key).strip():
                raise fail(f"variable.{key}", "required key is missing (a non-empty string)")
        if v.unit not in v.spec.units:
            raise fail("variable.unit", f"{v.unit!r} is not allowed; use one of "
                                        f"{options(tuple(v.spec.units))}")


def _check_rule_and_ranges(fail: _Fail, f: ProvisionFile) -> None:
    """The rule, its valid range, status ranges and per-effect rules."""
    q, v = f.quantity, f.variable
    if q.kind == "included":
        for key, t in (("rule", f.rule), ("valid", f.valid)):
            if t is not None:
                raise fail(key, "a provision whose dynamic amplification is included in "
                                "the load model has no rule or valid range (remove it)")
        if v.name != "none":
            raise fail("variable.name", f"{v.name!r}: an included provision has no variable "
                                        "(use 'none')")
    else:
        if f.rule is None:
            raise fail("rule", f"required table is missing (form = one of {options(FORMS)})")
        _check_rule(fail, f.rule, "rule.")
        if v.name == "none":
            if f.valid is not None:
                raise fail("valid", "a provision without a variable has no valid range")
            if f.rule.form != "constant":
                raise fail("rule.form", f"{f.rule.form!r}: a provision without a variable "
                                        "must be 'constant'")
        else:
            _check_valid(fail, f.valid, v)
            _check_domain(fail, f.rule, f.valid.interval, "rule.")
    for i, r in enumerate(f.status_range):
        if f.valid is None:
            raise fail(f"status_range[{i}]", "needs a variable with a valid range")
        if math.isnan(r.max) or r.max <= r.min:
            raise fail(f"status_range[{i}].max", f"{r.max:g} must be above min = {r.min:g}")
    for i, pe in enumerate(f.per_effect):
        _check_per_effect(fail, pe, v.name, f"per_effect[{i}].")


def _check_valid(fail: _Fail, valid: ValidRange | None, v: Any) -> None:
    if valid is None:
        raise fail("valid", f"required table is missing (min, max of {v.symbol} in {v.unit}); "
                            "outside it the provision is not applicable")
    if math.isnan(valid.max) or valid.max == -math.inf:
        raise fail("valid.max", f"must be a number or inf, got {valid.max}")
    if valid.max <= valid.min:
        raise fail("valid.max", f"{valid.max:g} must be above valid.min = {valid.min:g}")
    if valid.min < 0:
        raise fail("valid.min", f"{valid.min:g}: the {v.spec.description} cannot be negative")


def _check_per_effect(fail: _Fail, pe: Any, var: str, p: str) -> None:
    from ..quantities import EFFECT_KINDS

    for j, sel in enumerate(pe.effects):
        k, _, place = sel.partition(":")
        if k not in EFFECT_KINDS or (place and place not in PLACE_SELECTORS):
            raise fail(f"{p}effects[{j}]", f"{sel!r}: use a kind ({options(EFFECT_KINDS)}) "
                                           f"or kind:place with place one of "
                                           f"{options(PLACE_SELECTORS)}")
    if pe.take not in TAKES[var]:
        raise fail(f"{p}take", f"{pe.take!r} is not allowed for variable {var!r}; use one of "
                               f"{options(TAKES[var])}")
    if pe.take == "none" and not pe.reason.strip():
        raise fail(f"{p}reason", "required with take = 'none' (why the code gives no rule)")
    if not pe.source.strip():
        raise fail(f"{p}source", "must not be empty (the clause and where it was read)")


def parse_document(doc: Mapping[str, Any], path: Path) -> Provision:
    """Validate a parsed provision file and build the :class:`Provision`."""
    fail = _Fail(display(path))
    try:
        f = parse(dict(doc), ProvisionFile)
    except msgspec.ValidationError as exc:
        raise ProvisionError(f"{fail.where}: {format_error(exc, doc)}") from None
    _check(fail, f, path)
    prov = Provision(
        id=f.id, path=str(path), code=f.code.name.strip(), title=f.code.title.strip(),
        edition=f.code.edition.strip(), clause=f.code.clause.strip(),
        table=f.code.table.strip(), applies_to=f.applies_to, quantity=f.quantity,
        variable=f.variable, rule=f.rule, valid=f.valid, source=f.source,
        status_ranges=f.status_range, per_effect=f.per_effect,
        superseded_by=f.code.superseded_by, superseded_note=f.code.superseded_note)
    if prov.rule is not None:
        _check_sanity(fail, prov)
    return prov


@lru_cache(maxsize=512)
def _load_file(path: str, mtime_ns: int, size: int) -> Provision:
    p = Path(path)
    where = display(p)
    data = read_capped(p)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ProvisionError(f"{where}: not UTF-8 text (byte {exc.start})") from None
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProvisionError(f"{where}: not valid TOML: {' '.join(str(exc).split())}"
                             ) from None
    except RecursionError:
        raise ProvisionError(f"{where}: not valid TOML: nested too deeply") from None
    return parse_document(doc, p)


def load_file(path: str | Path) -> Provision:
    """Read and validate one provision file (a regular file of at most 256 kB).

    Errors name the path as given (a symlink by its own name, not its target's).
    """
    p = Path(path).absolute()
    try:
        st = p.stat()
    except OSError:
        raise ProvisionError(f"{display(p)}: no such provision file") from None
    if not stat.S_ISREG(st.st_mode):
        raise ProvisionError(f"{display(p)}: not a regular file (a provision file must be a "
                             "plain .toml file)")
    return _load_file(str(p), st.st_mtime_ns, st.st_size)


def _folders(codes_dirs: Iterable[str | Path]) -> list[Path]:
    out = [codes_dir()]
    for d in codes_dirs:
        p = Path(d)
        if not p.is_dir():
            raise ProvisionError(f"--codes-dir {d}: not a folder of provision files "
                                 "(<code>/<edition>/<id>.toml, see codes/README.md)")
        if p.resolve() not in [q.resolve() for q in out]:
            out.append(p)
    return out


def load_provisions(codes_dirs: Iterable[str | Path] = ()) -> dict[str, Provision]:
    """All provisions: the shipped ones plus those in ``codes_dirs``, sorted by id.

    Every ``*.toml`` below each folder is a provision file. An id defined twice is an error
    naming both files; so is a ``superseded_by`` naming no known provision.
    """
    found: dict[str, Provision] = {}
    for folder in _folders(codes_dirs):
        for f in sorted(folder.rglob("*.toml")):
            prov = load_file(f)
            if prov.id in found:
                raise ProvisionError(
                    f"{display(Path(prov.path))}: id: {prov.id!r} is already defined in "
                    f"{display(Path(found[prov.id].path))}; give the provision a new id "
                    "(and file name)")
            found[prov.id] = prov
    _check_superseded(found.values(), found)
    return dict(sorted(found.items()))


def _check_superseded(provisions: Iterable[Provision], known: Iterable[str]) -> None:
    """Refuse a ``superseded_by`` that names none of the ``known`` provision ids."""
    known = set(known)
    for prov in provisions:
        if prov.superseded_by and prov.superseded_by not in known:
            raise ProvisionError(f"{display(Path(prov.path))}: code.superseded_by: "
                                 f"{prov.superseded_by!r} is not a known provision id")


def unknown_id_message(pid: str, valid: Iterable[str], what: str = "code provision") -> str:
    return f"unknown {what} {pid!r}; valid ids: {', '.join(valid)}"


def provisions_by_id(ids: Iterable[str], codes_dirs: Iterable[str | Path] = (),
                     prefix: str = "") -> dict[str, Provision]:
    """The provisions named by ``ids`` (in that order); an unknown id raises
    :class:`ProvisionError` (``prefix`` before the message) listing the valid ids.

    A folder of ``codes_dirs`` (the user's) is validated whole, as
    :func:`load_provisions` does: a broken file in it refuses the folder. Of the shipped
    folder only the files asked for are read
    (:func:`~vbicheck.resources.shipped_provision_files`: a run names a few of them). A
    local-effect provision still reads them all, for :func:`global_use`.
    """
    ids, dirs = list(ids), tuple(codes_dirs)
    if dirs:
        known = load_provisions(dirs)
        valid = list(known)
    else:
        where = shipped_provision_files()
        known = {pid: load_file(where[pid]) for pid in dict.fromkeys(ids) if pid in where}
        _check_superseded(known.values(), where)
        valid = sorted(where)
    out: dict[str, Provision] = {}
    for pid in ids:
        if pid not in known:
            raise ProvisionError(prefix + unknown_id_message(pid, valid))
        out[pid] = known[pid]
    return out


def get_provision(pid: str, codes_dirs: Iterable[str | Path] = ()) -> Provision:
    """One provision by id; an unknown id raises :class:`ProvisionError` listing the valid ids."""
    return provisions_by_id([pid], codes_dirs)[pid]


def global_use(p: Provision, codes_dirs: Iterable[str | Path] = ()) -> str:
    """For a local-effect provision (``scope = "local"``: deck, joints, a wheel), which
    provisions of the same code, edition and kind of limit state (fatigue or not) to use for
    a span's global effects, as a clause: "use as5100.2-m1600 for the global effects" (one
    whose load model includes the amplification is named as such)."""
    def fatigue(q: Provision) -> bool:
        return "fatigue" in q.applies_to.limit_state.lower()

    others = [f"{q.id} (its load model includes the amplification)" if q.included else q.id
              for q in load_provisions(codes_dirs).values()
              if q.code == p.code and q.edition == p.edition and q.scope == "global"
              and fatigue(q) == fatigue(p)]
    return (f"use {', '.join(others)} for the global effects" if others
            else "no global-effect provision of its edition and limit state is known")
