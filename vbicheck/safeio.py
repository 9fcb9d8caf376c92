"""Reading and writing user files safely, and text that other programs read safely.

Reading: regular files only, never more than a hard byte cap.

A path named ``*.toml`` may be a FIFO (reading it waits forever), a device
(``/dev/zero`` never ends) or a symlink to either; ``st_size`` of those says
nothing. :func:`read_capped` refuses anything but a regular file before
reading (the file is opened non-blocking, so even a FIFO swapped in between
the check and the open cannot hang) and reads at most ``cap + 1`` bytes
whatever the file claims to hold. Case files and provision files are read
through it.

Writing:

* :func:`check_distinct`: no output is an input, or another output, of the same command.
* :func:`write_atomic` / :func:`staged`: a file is written to a temporary name in its
  own folder and renamed over the target only when complete, so a full disk, a file-size
  limit or a kill never leaves a truncated file that looks like a report, and never
  destroys the previous good one. Only regular files are replaced so: a device or a
  FIFO (``/dev/stdout``, ``/dev/null``) is written as it is, and a symlink's target is
  replaced, not the link. Every write error is one :class:`InputError` line.

Text: :func:`xml_text`, :func:`csv_cell`, :func:`console_text`, :func:`display_path`
make user text safe for XML 1.0, spreadsheets, terminals and UTF-8 output.
"""

from __future__ import annotations

import csv
import errno
import functools
import io
import math
import os
import re
import stat
import tempfile
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from .errors import InputError

_CHUNK = 1 << 16


class UnreadableFileError(InputError):
    """A user file that is missing, not a regular file, unreadable or too large.

    ``path`` and ``detail`` are kept apart so that a loader can re-raise its own error
    (``CaseFileError(e.path, e.detail)``); the message is ``"{path}: {detail}"``.
    """

    def __init__(self, path: str, detail: str) -> None:
        self.path = path
        self.detail = detail
        super().__init__(f"{path}: {detail}")


def kind_of(mode: int) -> str:
    """What a file of this ``st_mode`` is, in words (``"a FIFO"``, ``"a folder"``, ...)."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode):
        return "a character device"
    if stat.S_ISBLK(mode):
        return "a block device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _refuse(path: str, mode: int, what: str) -> UnreadableFileError:
    kind = kind_of(mode)
    if kind == "a folder":
        return UnreadableFileError(path, f"is a folder, not a {what}")
    return UnreadableFileError(path, f"is {kind}, not a regular file; give the path of a {what}")


def read_capped(path: str | Path, cap: int, what: str = "file") -> bytes:
    """The bytes of a regular file of at most ``cap`` bytes.

    Parameters
    ----------
    path : str or Path
        The file; a symlink is followed, and what it points to must be a regular file.
    cap : int
        Largest size accepted. [bytes] At most ``cap + 1`` bytes are ever read, so a
        file that grows, a device or a lying ``st_size`` cannot exhaust the memory.
    what : str
        What the file should be, for the messages (``"case file"``, ``"provision file"``).

    Returns
    -------
    bytes
        The whole file.

    Raises
    ------
    UnreadableFileError
        One line: no such file; a folder, FIFO, device or socket (refused before it is
        read, and opened non-blocking so that a FIFO cannot hang); permission denied; or
        more than ``cap`` bytes.
    """
    name = str(path)
    try:
        st = os.stat(path)
        if not stat.S_ISREG(st.st_mode):
            raise _refuse(name, st.st_mode, what)
        flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise UnreadableFileError(name, "no such file") from None
    except PermissionError:
        raise UnreadableFileError(name, "cannot be read (permission denied)") from None
    except OSError as exc:
        if exc.errno == errno.ELOOP:
            raise UnreadableFileError(name, "a loop of symbolic links") from None
        raise UnreadableFileError(name, f"cannot be read ({exc.strerror or exc})") from None
    try:
        st = os.fstat(fd)  # what was opened, not what was checked
        if not stat.S_ISREG(st.st_mode):
            raise _refuse(name, st.st_mode, what)
        chunks: list[bytes] = []
        size = 0
        while size <= cap:
            chunk = os.read(fd, min(_CHUNK, cap + 1 - size))
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise UnreadableFileError(name, f"cannot be read ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if size > cap:  # (only the cap and one byte more were read: the size as stat gave it)
        size_of = f"{st.st_size} bytes, " if st.st_size > cap else ""
        raise UnreadableFileError(name, f"{size_of}more than {cap} bytes: far larger than a "
                                        f"{what}; is this the right file?")
    return b"".join(chunks)


PathLike = str | os.PathLike[str]


# ---------------------------------------------------------------------------
# Which files a command reads and writes
# ---------------------------------------------------------------------------


def _key(path: PathLike) -> tuple[str, tuple[int, int] | None]:
    """A path's identity: its resolved name, and (device, inode) when it exists."""
    p = Path(path)
    try:
        st = p.stat()
        ident = (st.st_dev, st.st_ino)
    except OSError:
        ident = None
    try:
        name = str(p.resolve())
    except (OSError, RuntimeError):  # a symlink loop
        name = os.path.abspath(p)
    return name, ident


def check_distinct(outputs: Mapping[str, PathLike | None],
                   inputs: Mapping[str, Iterable[PathLike]] | None = None) -> None:
    """Refuse an output that is one of the inputs, or the same file as another output.

    ``outputs`` maps a label (the option, e.g. ``"--json"``) to a path (``None`` or
    ``"-"``: not written to a file); ``inputs`` maps a label to the files read. Paths
    are compared resolved (symlinks followed) and by inode (hard links).
    """
    seen: dict[str, tuple[str, str]] = {}
    idents: dict[tuple[int, int], tuple[str, str]] = {}
    for label, paths in (inputs or {}).items():
        for p in paths:
            name, ident = _key(p)
            seen.setdefault(name, (f"{label} {p}", "an input"))
            if ident is not None:
                idents.setdefault(ident, (f"{label} {p}", "an input"))
    for label, p in outputs.items():
        if p is None or str(p) == "-":
            continue
        name, ident = _key(p)
        other = seen.get(name) or (idents.get(ident) if ident is not None else None)
        special = Path(p).exists() and not Path(p).is_file() and not Path(p).is_dir()
        if special and (other is None or other[1] != "an input"):
            continue  # /dev/null or /dev/stdout twice is harmless; an input never is
        if other is not None:
            raise InputError(f"{label} {display_path(p)}: is the same file as "
                             f"{display_path(other[0])} ({other[1]} of this command); "
                             "choose another name")
        seen[name] = (f"{label} {p}", "another output")
        if ident is not None:
            idents[ident] = (f"{label} {p}", "another output")


# ---------------------------------------------------------------------------
# Atomic writes
# ---------------------------------------------------------------------------


def _write_error(label: str, path: PathLike, exc: OSError) -> InputError:
    reason = exc.strerror or type(exc).__name__
    return InputError(f"{label} {path}: cannot write the file ({reason})".lstrip())


def check_writable_folder(folder: PathLike, label: str = "") -> Path:
    """Create ``folder`` if needed and make sure a file can be created in it (one
    :class:`InputError` line otherwise, naming ``label``: an existing file is refused as
    such), before anything is computed."""
    d = Path(folder)
    if d.exists() and not d.is_dir():
        raise InputError(f"{label} {display_path(folder)}: is a file, not a folder; give a "
                         "folder name".lstrip())
    try:
        d.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=".vbicheck-probe-", dir=d)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise InputError(f"{label} {folder}: cannot write into this folder "
                         f"({exc.strerror or type(exc).__name__})".lstrip()) from None
    return d


@contextmanager
def staged(path: PathLike, label: str = "") -> Iterator[Path]:
    """A temporary path in ``path``'s folder; renamed onto ``path`` when the block ends
    without an exception, removed otherwise. For writers that want a file name
    (WeasyPrint, matplotlib)."""
    target = _real_target(Path(path))
    if target.is_dir():
        raise InputError(f"{label} {path}: is a folder; give a file name".lstrip())
    if target.exists() and not target.is_file():  # /dev/null, /dev/stdout, a FIFO: as is
        try:
            yield target
        except OSError as exc:
            raise _write_error(label, path, exc) from None
        return
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name[:40]}.", suffix=".part",
                                   dir=target.parent)
        os.close(fd)
    except OSError as exc:
        raise _write_error(label, path, exc) from None
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        _keep_mode(target, tmp_path)
        os.replace(tmp_path, target)
    except OSError as exc:
        raise _write_error(label, path, exc) from None
    finally:
        if tmp_path.exists():
            try:
                tmp_path.unlink()
            except OSError:  # pragma: no cover - nothing more can be done
                pass


def _real_target(p: Path) -> Path:
    """The regular file a symlink points to (so that the link stays a link), else ``p``."""
    if p.is_symlink():
        try:
            if p.is_file():
                return p.resolve(strict=True)
        except (OSError, RuntimeError):  # dangling, or a loop: let the write fail on it
            return p
    return p


def _keep_mode(target: Path, tmp: Path) -> None:
    """The new file gets the old file's permissions, or the usual ones (mkstemp's are
    0600) for a new file."""
    try:
        mode = target.stat().st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    os.chmod(tmp, mode)


def write_atomic(path: PathLike, data: bytes | str, label: str = "") -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` through a temporary file in the same
    folder and a rename; a write error is one :class:`InputError` line naming ``label``
    (the option) and the file."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with staged(path, label) as tmp:
        try:
            with open(tmp, "wb") as fh:
                fh.write(raw)
                fh.flush()
                if tmp.is_file():
                    os.fsync(fh.fileno())
        except OSError as exc:
            raise _write_error(label, path, exc) from None
    return Path(path)


# ---------------------------------------------------------------------------
# Text for other programs
# ---------------------------------------------------------------------------

@functools.cache
def _xml_forbidden() -> re.Pattern[str]:
    """Characters XML 1.0 does not allow (Char production), surrogates included; compiled
    on first use (the wide character class takes some 4 ms to compile, which every command
    that imports this module would pay, most of them for no XML at all)."""
    return re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def display_path(path: PathLike) -> str:
    """A file name as text that can always be printed and encoded as UTF-8: bytes of a
    non-UTF-8 name become ``\\xNN``."""
    text = os.fspath(path)
    if isinstance(text, bytes):  # pragma: no cover - we pass str paths
        return text.decode("utf-8", "backslashreplace")
    try:
        text.encode("utf-8")
        return text
    except UnicodeEncodeError:
        try:  # bytes of a file name decoded with surrogateescape
            return os.fsencode(text).decode("utf-8", "backslashreplace")
        except UnicodeEncodeError:  # other lone surrogates
            return text.encode("utf-8", "backslashreplace").decode("utf-8")


def xml_text(text: Any) -> str:
    """``text`` with every character XML 1.0 forbids removed (controls except tab and
    newlines, U+FFFE, U+FFFF, lone surrogates)."""
    return _xml_forbidden().sub("", display_path(str(text)))


#: escape sequences (CSI, OSC, other ESC) and control characters except tab and newline
_ANSI = re.compile(r"\x1b\[[0-?]*[ -/]*[@-~]|\x1b\][^\x07\x1b]*(?:\x07|\x1b\\)?|\x1b[@-_]?|"
                   r"\x9b[0-?]*[ -/]*[@-~]|\x9d[^\x07\x1b\x9c]*(?:\x07|\x9c)?")
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f]")


def console_text(text: Any) -> str:
    """User text for a terminal: escape sequences (colours, OSC titles, OSC 52
    clipboard writes) and control characters removed; printable and UTF-8-encodable."""
    return _CONTROL.sub("", _ANSI.sub("", display_path(str(text))))


def shown_name(text: Any) -> str:
    """A file name for one console line: control characters shown escaped (``\\n``,
    ``\\t``, ``\\x1b``) as the JSON shows them, so that a name with a newline cannot
    break a line of its own (``evil\\nfail: everything passed.toml``)."""
    return _CONTROL_ANY.sub(lambda m: _ESCAPES.get(m.group(), f"\\x{ord(m.group()):02x}"),
                            display_path(str(text)))


_CONTROL_ANY = re.compile("[\x00-\x1f\x7f-\x9f]")
_ESCAPES = {"\n": "\\n", "\t": "\\t", "\r": "\\r"}

_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(value: Any) -> Any:
    """A value for a CSV a spreadsheet may open: text that starts like a formula gets a
    leading apostrophe, control characters become spaces; numbers stay numbers."""
    if value is None or isinstance(value, bool | int | float):
        return value
    text = display_path(str(value))
    if text.startswith(_FORMULA_START):
        try:
            float(text)  # "-0.5" is a number, not a formula
        except ValueError:
            text = "'" + text
    return _CONTROL.sub(" ", text.replace("\t", " ").replace("\r", " ").replace("\n", " "))


def _csv_value(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    if hasattr(value, "item") and callable(value.item):  # numpy scalar
        return _csv_value(value.item())
    return csv_cell(value)


def csv_text(columns: Sequence[str], rows: Iterable[Mapping[str, Any] | Sequence[Any]]) -> str:
    """CSV text (header, then one line per row; ``None`` and NaN empty) with every text
    cell made safe by :func:`csv_cell`; needs nothing but the standard library."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow([csv_cell(c) for c in columns])
    for row in rows:
        values = [row.get(c) for c in columns] if isinstance(row, Mapping) else list(row)
        w.writerow([_csv_value(v) for v in values])
    return buf.getvalue()


__all__ = ["UnreadableFileError", "check_distinct", "check_writable_folder", "console_text",
           "csv_cell", "csv_text", "display_path", "kind_of", "read_capped", "staged",
           "write_atomic", "xml_text"]
