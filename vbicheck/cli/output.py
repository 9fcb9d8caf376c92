"""Shared output helpers for the CLI: tables on stdout, diagnostics on stderr, JSON files."""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import typer


def _clean(obj: Any) -> Any:
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return _clean(obj.item())
    return obj


def dumps(data: Any) -> str:
    """JSON text with non-finite floats as null, stable key order."""
    return json.dumps(_clean(data), indent=2, sort_keys=False, ensure_ascii=False)


def write_json(data: Any, target: str) -> None:
    """Write JSON to a file, or to stdout when ``target`` is ``-``."""
    text = dumps(data) + "\n"
    if target == "-":
        sys.stdout.write(text)
    else:
        Path(target).write_text(text, encoding="utf-8")


def one_line(text: str, limit: int = 200) -> str:
    """``text`` folded to one line and cut to ``limit`` characters (with an ellipsis)."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A plain monospace table (right-aligned numbers)."""
    cells = [[str(h) for h in headers]] + [[_fmt(c) for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    lines = []
    for k, r in enumerate(cells):
        lines.append("  ".join(c.rjust(w) if k and _numeric(c) else c.ljust(w)
                               for c, w in zip(r, widths, strict=True)).rstrip())
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _numeric(s: str) -> bool:
    try:
        float(s.rstrip("%"))
        return True
    except ValueError:
        return False


def _fmt(c: Any) -> str:
    if isinstance(c, float):
        return f"{c:.3f}" if abs(c) < 1e4 else f"{c:.4g}"
    return str(c)


def info(msg: str, quiet: bool = False) -> None:
    """A diagnostic line on stderr."""
    if not quiet:
        typer.echo(msg, err=True)


def show_progress(quiet: bool) -> bool:
    """Progress bars only on an interactive terminal, never in CI or with --quiet."""
    return not quiet and sys.stderr.isatty() and not os.environ.get("CI")


def check_outputs(**paths: Path | str | None) -> None:
    """Every output file can be written (its folder exists), checked before computing."""
    from ..errors import InputError

    for option, p in paths.items():
        if p is None or str(p) == "-":
            continue
        folder = Path(p).parent
        if not folder.is_dir():
            raise InputError(f"--{option.replace('_', '-')} {p}: the folder {folder} does "
                             "not exist")
        if Path(p).is_dir():
            raise InputError(f"--{option.replace('_', '-')} {p}: is a folder; give a file name")


@contextmanager
def progress_bar(quiet: bool, label: str) -> Iterator[Any]:
    """A ``progress(stage, done, total)`` callback drawing a bar on stderr, or None when
    not on a terminal, under CI or with --quiet."""
    if not show_progress(quiet):
        yield None
        return
    state: dict[str, Any] = {}

    def update(stage: str, done: int, total: int) -> None:
        bar = state.get("bar")
        if bar is None:
            bar = typer.progressbar(length=max(total, 1), label=label, file=sys.stderr,
                                    show_eta=True, show_pos=True)
            bar.__enter__()
            state["bar"] = bar
        step = done - bar.pos
        if step > 0:
            bar.update(step)

    try:
        yield update
    finally:
        if "bar" in state:
            state["bar"].__exit__(None, None, None)
