"""Finding and reading the submissions of a review, without surprises.

A folder is searched for ``*.toml`` without following symlinks out of it (unless
asked); every entry that is not a readable regular file (a FIFO, a device, a socket,
a dangling symlink, a symlink leaving the folder) becomes a submission with a
``problem``, reported like any invalid one, never dropped and never opened. A file is
read through :func:`vbicheck.safeio.read_capped` (``O_NONBLOCK``: a FIFO swapped in
later cannot hang the review; a hard byte cap: ``/dev/zero`` cannot exhaust memory).
"""

from __future__ import annotations

import os
import re
import stat
import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from ..errors import CaseFileError, InputError
from ..limits import MAX_FILE_BYTES
from ..safeio import UnreadableFileError, display_path, kind_of, read_capped


@dataclass(frozen=True)
class Submission:
    """One case file to review.

    path: the file to read (as found; may hold bytes of a non-UTF-8 name);
    name: as the user sees it (the path given, or found in a folder given),
    printable; report_stem: a file-name-safe stem for its reports, unique in the
    review; problem: why it is not read at all ("" for a regular file).
    """

    path: str
    name: str
    report_stem: str
    problem: str = ""


#: The problem of a folder argument holding no ``*.toml`` case files.
EMPTY_FOLDER = "a folder with no *.toml case files; nothing in it was reviewed"

_RESERVED = {"con", "prn", "aux", "nul", *(f"com{i}" for i in (*range(1, 10), *"¹²³")),
             *(f"lpt{i}" for i in (*range(1, 10), *"¹²³"))}
#: the longest stem [bytes of UTF-8]: a file name may have 255, and the stem takes "-k",
#: ".html" and a temporary name's ".<random>.part" beside it
_MAX_STEM_BYTES = 200


def _kept(c: str) -> bool:
    """Letters, marks (a Devanagari vowel sign) and digits of any script, ``.``, ``_``,
    ``-`` (a name in Chinese or with umlauts keeps its meaning: "桥.toml" was
    "submission", the next "submission-2")."""
    return c in "._-" or unicodedata.category(c)[0] in "LMN"


def safe_stem(name: str, limit: int = 80) -> str:
    """A file-name stem made from a submission name: letters, marks and digits of any
    script (NFC-normalised), ``.``, ``_``, ``-``; at most ``limit`` characters and 200
    bytes of UTF-8.

    ``"north/Bridge A (rev 2).toml"`` -> ``"north-Bridge-A-rev-2"``, ``"brücke 桥.toml"`` ->
    ``"brücke-桥"``.
    """
    text = unicodedata.normalize("NFC", name)
    text = re.sub(r"\.toml$", "", text.replace("\\", "/"), flags=re.I)
    text = "".join(c if _kept(c) else "-" for c in text.replace("/", "-")).strip("-.")
    text = re.sub(r"-{2,}", "-", text)[:limit]
    while len(text.encode("utf-8")) > _MAX_STEM_BYTES:
        text = text[:-1]
    text = text.strip("-.")
    if not text:
        text = "submission"
    if text.split(".")[0].lower() in _RESERVED:
        text = "_" + text
    return text


def _problem(path: Path, root: Path | None, follow_symlinks: bool) -> str:
    """Why ``path`` (found under ``root``, or given as it is) is not read, or ""."""
    try:
        st = path.lstat()
    except FileNotFoundError:
        return "" if root is None else "vanished while the folder was searched"
    except OSError as exc:
        return f"cannot be examined ({exc.strerror or exc})"
    if stat.S_ISLNK(st.st_mode):
        try:
            target = path.resolve(strict=True)
        except (OSError, RuntimeError):
            return "a dangling symlink (or a symlink loop); not read"
        st = target.stat()
        if stat.S_ISDIR(st.st_mode) and root is not None and not follow_symlinks:
            # only a folder symlink leading out is an entry (see _found_in)
            return ("a symlink to a folder outside the submitted folder; not followed (use "
                    "--follow-symlinks to review the case files in it)")
        if not stat.S_ISREG(st.st_mode):
            return f"a symlink to {kind_of(st.st_mode)}, not a case file; not read"
        if root is not None and not follow_symlinks:
            base = root.resolve()
            if target != base and base not in target.parents:
                return ("a symlink to a file outside the submitted folder; not followed "
                        "(use --follow-symlinks to allow it)")
    if not stat.S_ISREG(st.st_mode):
        return f"{kind_of(st.st_mode)}, not a case file; not read"
    return ""


def _leads_out(link: Path, root: Path) -> bool:
    """Whether the symlink ``link`` to a folder leads out of ``root``."""
    try:
        target, base = link.resolve(strict=True), root.resolve()
    except (OSError, RuntimeError):
        return True
    return target != base and base not in target.parents


def _found_in(folder: Path, follow_symlinks: bool,
              hidden: list[tuple[str, int]] | None = None) -> list[Path]:
    """``*.toml`` entries under ``folder`` (any type, hidden names too), sorted, hidden
    folders skipped; without ``follow_symlinks`` a symlink to a folder outside ``folder``
    is an entry too (reported, never walked): nothing under it is dropped unseen. A
    symlink to a folder inside ``folder`` is not an entry: its case files are found
    where they are. ``hidden`` receives each hidden folder not searched that holds
    ``*.toml`` files (at any depth), with their count (so that none is passed over
    silently)."""
    out = []
    visited: set[str] = set()
    for top, dirs, files in os.walk(folder, followlinks=follow_symlinks):
        top_path = Path(top)
        if follow_symlinks:  # a symlink loop is walked once
            real = os.path.realpath(top)
            if real in visited:
                dirs[:] = []
                continue
            visited.add(real)
        if hidden is not None:
            for d in sorted(d for d in dirs if d.startswith(".")):
                n = _toml_count(top_path / d)
                if n:
                    hidden.append((display_path((top_path / d).as_posix()), n))
        dirs[:] = sorted(d for d in dirs if not d.startswith("."))
        for name in files:
            if name.lower().endswith(".toml"):
                out.append(top_path / name)
        # without following, a symlink to a folder leading out of the folder is an entry
        # (reported; its case files are not read); one leading inside is not (its case
        # files are found where they are), whatever its name
        for name in [] if follow_symlinks else dirs:
            link = top_path / name
            if link.is_symlink() and _leads_out(link, folder):
                out.append(link)
    return sorted(out, key=lambda p: p.relative_to(folder).as_posix())


def _toml_count(folder: Path) -> int:
    """``*.toml`` entries anywhere under ``folder`` (symlinks not followed; what cannot be
    listed counts 0)."""
    return sum(1 for _, _, files in os.walk(folder) for f in files
               if f.lower().endswith(".toml"))


def collect_submissions(paths: Iterable[str | Path], *,
                        follow_symlinks: bool = False,
                        hidden: list[tuple[str, int]] | None = None) -> list[Submission]:
    """The case files named by ``paths``: files as given, folders searched for ``*.toml``
    (recursively, sorted, hidden ``.*.toml`` files reviewed like the others, hidden
    folders skipped, symlinks not followed out of the folder unless ``follow_symlinks``:
    such a symlink, to a file or a folder, is an invalid entry). A path that does not
    exist is kept (it becomes an invalid submission), and so is every entry that is not
    a regular file (with its ``problem``); so is a folder without case files (its
    ``problem`` says so), unless no argument holds any submission at all (every one
    missing or a folder without case files): then there is nothing to review, an error.
    ``hidden``: see :func:`_found_in`."""
    found: list[tuple[Path, str, str]] = []  # (path, name relative to the argument, problem)
    given = list(paths)
    if not given:
        raise InputError("review: no submissions given; name case files or folders of them")
    folders: set[Path] = set()
    for arg in given:
        p = Path(arg)
        if p.is_dir():
            real = p.resolve()
            if real in folders:  # the same folder again (through a symlink, ./, ..): once
                continue
            folders.add(real)
            files = _found_in(p, follow_symlinks, hidden)
            if not files:  # one invalid entry: it never stops the other arguments
                found.append((p, p.as_posix(), EMPTY_FOLDER))
            for f in files:
                found.append((f, f.relative_to(p).as_posix(), _problem(f, p, follow_symlinks)))
        else:
            found.append((p, p.name, _problem(p, None, True)))
    missing = [str(a) for a in given if not os.path.lexists(a)]
    if all(problem == EMPTY_FOLDER or not os.path.lexists(path) for path, _, problem in found):
        # nothing at all to review (a mistyped path is a usage error, not a failed review)
        names = ", ".join(display_path(str(a)) for a in given[:3])
        more = f" and {len(given) - 3} more" if len(given) > 3 else ""
        if missing:
            raise InputError(f"{names}{more}: no such file or folder"
                             + ("" if len(missing) == len(given) else
                                ", or a folder with no *.toml case files")
                             + "; nothing to review")
        where = "this folder" if len(given) == 1 else "any of these folders"
        raise InputError(f"{names}{more}: no *.toml case files in {where}; nothing to review")
    subs: list[Submission] = []
    seen: set[Path] = set()
    stems: set[str] = set()
    for path, rel, problem in found:
        # the same entry given twice (a folder and a file in it) is one submission; a
        # symlink in the folder to another of its files is an entry of its own name
        # (reviewed under that name: dropping one of the two dropped a submitter's file)
        key = Path(os.path.normpath(os.path.abspath(path)))
        if key in seen and not problem:
            continue
        seen.add(key)
        stem = base = safe_stem(display_path(rel))
        k = 2
        while stem.lower() in stems:
            stem = f"{base}-{k}"
            k += 1
        stems.add(stem.lower())
        subs.append(Submission(path=str(path), name=display_path(path.as_posix()),
                               report_stem=stem, problem=problem))
    return subs


def read_submission(sub: Submission) -> bytes:
    """The bytes of a submission: a regular file, at most ``MAX_FILE_BYTES``; never blocks
    on a FIFO swapped in after collection (:func:`vbicheck.safeio.read_capped`)."""
    if sub.problem:
        raise CaseFileError(sub.name, sub.problem)
    try:
        return read_capped(sub.path, MAX_FILE_BYTES, "case file")
    except UnreadableFileError as exc:
        raise CaseFileError(sub.name, exc.detail) from None


__all__ = ["Submission", "collect_submissions", "read_submission", "safe_stem"]
