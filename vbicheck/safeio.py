"""Reading user files safely: regular files only, never more than a hard byte cap.

A path named ``*.toml`` may be a FIFO (reading it waits forever), a device
(``/dev/zero`` never ends) or a symlink to either; ``st_size`` of those says
nothing. :func:`read_capped` refuses anything but a regular file before
reading (the file is opened non-blocking, so even a FIFO swapped in between
the check and the open cannot hang) and reads at most ``cap + 1`` bytes
whatever the file claims to hold. Case files and provision files are read
through it.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path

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
    if size > cap:
        raise UnreadableFileError(name, f"more than {cap} bytes: far larger than a {what} (at "
                                        f"most {cap} bytes); is this the right file?")
    return b"".join(chunks)
