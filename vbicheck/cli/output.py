"""Shared output helpers for the CLI: tables on stdout, diagnostics on stderr, output files.

Every file is written through :mod:`vbicheck.safeio` (a temporary file in the same
folder, then a rename; one-line errors); ``-`` means standard output for every
machine-readable output; user text on the console is stripped of escape sequences.
"""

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


def write_text(text: str, target: str | Path, option: str) -> None:
    """Write ``text`` to a file (atomically; one-line error naming ``option``), or to
    stdout when ``target`` is ``-``."""
    from ..safeio import write_atomic

    if str(target) == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        write_atomic(target, text, option)


def write_json(data: Any, target: str | Path, option: str = "--json") -> None:
    """Write JSON to a file, or to stdout when ``target`` is ``-``."""
    write_text(dumps(data) + "\n", target, option)


def echo(text: Any = "", err: bool = False) -> None:
    """A line of user-facing text, stripped of escape sequences and control characters
    (a title cannot retitle the terminal or write the clipboard)."""
    from ..safeio import console_text

    typer.echo("\n".join(console_text(line) for line in str(text).split("\n")), err=err)


def echo_line(text: Any, err: bool = False) -> None:
    """:func:`echo` of user text that must stay one console line (a case title):
    newlines, CR and other runs of whitespace folded to one space, so that it cannot print
    a line of its own (a ``verdict: pass`` over a failing run)."""
    echo(" ".join(str(text).split()), err=err)


def one_line(text: str, limit: int = 200) -> str:
    """``text`` folded to one line and cut to ``limit`` characters (with an ellipsis)."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]],
          text_columns: Sequence[int] = ()) -> str:
    """A plain monospace table (right-aligned numbers; the columns ``text_columns``, by
    index, left-aligned throughout)."""
    cells = [[str(h) for h in headers]] + [[_fmt(c) for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(headers))]
    lines = []
    for k, r in enumerate(cells):
        lines.append("  ".join(c.rjust(w) if k and _numeric(c) and i not in text_columns
                               else c.ljust(w)
                               for i, (c, w) in enumerate(zip(r, widths, strict=True)))
                     .rstrip())
        if k == 0:
            lines.append("  ".join("-" * w for w in widths))
    return "\n".join(lines)


#: the validity column's word for a row with lift-off (outside the model's validity)
LIFT_OFF = "lift-off (invalid)"


def validity(lift_off: bool) -> str:
    """A result row's validity for the console tables of ``run`` and ``sweep``:
    :data:`LIFT_OFF` or ``valid``."""
    return LIFT_OFF if lift_off else "valid"


def _numeric(s: str) -> bool:
    try:
        float(s.rstrip("%"))
        return True
    except ValueError:
        return False


def _fmt(c: Any) -> str:
    from ..safeio import console_text

    if isinstance(c, float):
        return f"{c:.3f}" if abs(c) < 1e4 else f"{c:.4g}"
    return console_text(c)


def info(msg: str, quiet: bool = False) -> None:
    """A diagnostic line on stderr."""
    if not quiet:
        echo(msg, err=True)


def show_progress(quiet: bool) -> bool:
    """Progress bars only on an interactive terminal, never in CI or with --quiet."""
    return not quiet and sys.stderr.isatty() and not os.environ.get("CI")


#: outputs that only go to a file (``-`` is refused: a PDF on a terminal, or an HTML
#: report or a figure mixed with the console's table)
NOT_TO_STDOUT = {"report": "a PDF report", "html": "an HTML report", "plot": "a figure"}


def check_outputs(inputs: dict[str, Any] | None = None,
                  folders: dict[str, Path | str | None] | None = None,
                  **paths: Path | str | None) -> None:
    """Every output file can be written (its folder exists, it is not a folder), none is
    an input or another output of the command, at most one goes to standard output (``-``)
    and none of :data:`NOT_TO_STDOUT` does; every output folder (``--reports``,
    ``--figures``) is not ``-`` (never standard output), not a file, and can be written
    into (created if needed); checked before computing.

    ``paths``: option name (``json``, ``csv``...) -> path, ``None`` or ``-``;
    ``folders``: option (``--figures``) -> folder or ``None``;
    ``inputs``: label -> the files the command reads.
    """
    from ..errors import InputError
    from ..safeio import check_distinct, check_writable_folder, display_path

    for option, p in paths.items():  # (said first: with another "-" it was "only one")
        if p is not None and str(p) == "-" and option in NOT_TO_STDOUT:
            raise InputError(f"--{option.replace('_', '-')} -: {NOT_TO_STDOUT[option]} is not "
                             "written to standard output; give a file name")
    one_stdout(**{k: v for k, v in paths.items() if k not in NOT_TO_STDOUT})
    for option, p in paths.items():
        flag = f"--{option.replace('_', '-')}"
        if p is None or str(p) == "-":
            continue
        folder = Path(p).parent
        if not folder.is_dir():
            raise InputError(f"{flag} {display_path(p)}: the folder {display_path(folder)} "
                             "does not exist")
        if Path(p).is_dir():
            raise InputError(f"{flag} {display_path(p)}: is a folder; give a file name")
        if not (Path(p).exists() and not Path(p).is_file()):  # a device is written as it is
            check_writable_folder(folder, f"{flag} {display_path(p)}: the folder")
    check_distinct({f"--{k.replace('_', '-')}": v for k, v in paths.items()}, inputs or {})
    # an output file that is an output folder (created below) would fail only when written,
    # after the work
    named = {os.path.realpath(d): flag for flag, d in (folders or {}).items()
             if d is not None and str(d) != "-"}
    for option, p in paths.items():
        if p is not None and str(p) != "-" and os.path.realpath(p) in named:
            raise InputError(f"--{option.replace('_', '-')} {display_path(p)}: is the folder "
                             f"{named[os.path.realpath(p)]} writes into; give a file name")
    for flag, d in (folders or {}).items():
        if d is None:
            continue
        if str(d) == "-":
            raise InputError(f"{flag} -: this option names a folder to write files into, "
                             "never standard output; give a folder name")
        check_writable_folder(d, flag)


def one_stdout(**targets: Path | str | None) -> None:
    """At most one output may go to standard output (``-``)."""
    from ..errors import InputError

    dashed = [f"--{k.replace('_', '-')}" for k, v in targets.items() if v is not None
              and str(v) == "-"]
    if len(dashed) > 1:
        raise InputError(f"{' and '.join(dashed)}: only one output can go to standard "
                         "output (-)")


def input_files(case: Path | str | None = None, codes_dirs: Sequence[Path | str] = ()
                ) -> dict[str, list[Path]]:
    """The files a command reads: the case file, the files it names (``[surface]
    profiles`` and ``psd``, see :func:`case_inputs`) and every provision file of the
    folders."""
    out: dict[str, list[Path]] = {}
    if case is not None:
        out["the case file"] = [Path(case)]
        for label, paths in case_inputs(case).items():
            out.setdefault(label, []).extend(paths)
    files: list[Path] = []
    for d in codes_dirs:
        if Path(d).is_dir():
            files.extend(sorted(Path(d).rglob("*.toml")))
    if files:
        out["--codes-dir"] = files
    return out


def case_inputs(case: Path | str) -> dict[str, list[Path]]:
    """The files a case file names, resolved as the loader resolves them (relative to the
    case file's folder): label (``surface.profiles``, ``surface.psd``) -> paths.

    Only the TOML is read (no profile, no validation), so that an output can be refused
    before anything is computed; a case that cannot be read or parsed names nothing here
    (loading it reports why).
    """
    import tomllib

    from ..errors import VbiCheckError
    from ..limits import MAX_FILE_BYTES
    from ..profiles.surfaces import referenced_path
    from ..safeio import read_capped

    try:
        doc = tomllib.loads(read_capped(case, MAX_FILE_BYTES, "case file").decode("utf-8-sig"))
    except (OSError, ValueError, RecursionError, VbiCheckError):
        return {}
    surface = doc.get("surface")
    if not isinstance(surface, dict):
        return {}
    base = Path(case).parent
    profiles = surface.get("profiles")
    names = {"surface.profiles": profiles if isinstance(profiles, list) else [],
             "surface.psd": [surface.get("psd")]}
    return {label: [referenced_path(n, base) for n in found if isinstance(n, str) and n]
            for label, found in names.items()
            if any(isinstance(n, str) and n for n in found)}


def load_case_file(path: Path, codes_dirs: Any = ()) -> Any:
    """:func:`vbicheck.case.load_case` with the case's source printable as UTF-8."""
    from ..case import load_case

    return printable_source(load_case(path, codes_dirs=codes_dirs))


def printable_source(case: Any) -> Any:
    """The case with its source (file name) as printable UTF-8 text: a non-UTF-8 file
    name cannot break a report, a JSON file or the console."""
    import dataclasses

    from ..safeio import display_path

    shown = display_path(case.source)
    return case if shown == case.source else dataclasses.replace(case, source=shown)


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


def write_frame_csv(frame: Any, target: str | Path, option: str) -> None:
    """A pandas frame as CSV (text cells made safe for spreadsheets), to a file or ``-``."""
    from ..safeio import csv_text

    write_text(csv_text(list(frame.columns), frame.to_dict(orient="records")), target, option)


def write_reports(result: Any, *, pdf: Path | None, html: Path | None, date: str | None) -> None:
    """The PDF and/or HTML report, each through a temporary file in its folder and a
    rename (a full disk never leaves a truncated report or destroys the previous one)."""
    from contextlib import ExitStack

    from ..report import write_report
    from ..safeio import staged

    with ExitStack() as stack:
        tmp_pdf = stack.enter_context(staged(pdf, "--report")) if pdf is not None else None
        tmp_html = stack.enter_context(staged(html, "--html")) if html is not None else None
        write_report(result, pdf=tmp_pdf, html=tmp_html, date=date)
