"""Work shared with one forked child process on a Linux machine with two or more cores.

Two users: the analysis (:func:`share`: the crossings of a case, the analysis and its
error-estimate companions, taken one at a time by this process and by a child from a
common pipe) and the report (:class:`Child`: the figures drawn while the PDF is laid
out). The child runs exactly the code this process would run on the same data and sends
the results back pickled through a pipe, so the results are the same bytes either way;
if the child fails for any reason (killed, an exception, a result that does not
unpickle), this process computes what is missing itself: an error is then raised here,
as without the child.

A fork is used only where it is safe and useful: on Linux (elsewhere numpy may use a BLAS
whose threads do not survive a fork, Apple's Accelerate), this process runs no other
Python thread (a Dask worker, a program embedding vbicheck with
threads), the machine has more than one core, and the switch's environment variable
(``VBICHECK_ANALYSIS_FORK``, ``VBICHECK_REPORT_FORK``) is not ``0``. Review worker
processes, which already share the cores, turn the analysis's switch off.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import struct
import sys
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

T = TypeVar("T")

#: environment switch of :func:`share` (the analysis's crossings)
ANALYSIS_SWITCH = "VBICHECK_ANALYSIS_FORK"
#: seconds :func:`share` waits for the child beyond four times its own work [s]
CHILD_GRACE = 30.0
#: jobs :func:`share` hands out through one pipe (4 bytes each, within any pipe's buffer)
MAX_SHARED_JOBS = 1024


def die_with_parent() -> None:
    """Linux: SIGTERM this (child or worker) process when its parent dies (best effort)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGTERM))  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # pragma: no cover - not Linux
        pass


def fork_allowed(switch: str) -> bool:
    """True when a child process may share the work (see the module docstring);
    ``switch`` names the environment variable that turns it off with ``0``."""
    if os.environ.get(switch, "1").strip() == "0":
        return False
    # Linux only: on macOS numpy may sit on Apple's Accelerate, whose thread pools are not
    # safe to use in a forked child (a hang there would stall the parent on its pipe)
    if not hasattr(os, "fork") or not sys.platform.startswith("linux"):
        return False
    return threading.active_count() == 1 and (os.cpu_count() or 1) > 1


class Child:
    """``fn()`` computed in a forked child process.

    :meth:`result` waits for the child and returns ``(True, value)``, or ``(False, None)``
    when no usable value came back (the caller then computes it itself). ``fn`` must not
    need anything the child cannot see (it is called after the fork, with this
    process's memory as it was at the fork).
    """

    def __init__(self, fn: Callable[[], Any]) -> None:
        self.pid: int | None = None
        self._fd: int | None = None
        try:
            read_fd, write_fd = os.pipe()
        except OSError:
            return
        try:
            with warnings.catch_warnings():
                # Python 3.12+ warns on fork when the process has any other OS thread: here
                # only BLAS's idle workers (no Python thread runs, fork_allowed), which
                # OpenBLAS prepares for a fork itself (pthread_atfork)
                warnings.filterwarnings("ignore", message=r".*multi-threaded.*fork",
                                        category=DeprecationWarning)
                pid = os.fork()
        except OSError:
            os.close(read_fd)
            os.close(write_fd)
            return
        if pid == 0:  # the child: compute, send, leave without the parent's cleanup
            status = 1
            try:
                die_with_parent()
                os.close(read_fd)
                data = pickle.dumps(fn(), protocol=pickle.HIGHEST_PROTOCOL)
                with os.fdopen(write_fd, "wb") as pipe:
                    pipe.write(data)
                status = 0
            except BaseException:  # noqa: BLE001 - the parent computes it itself
                status = 1
            finally:
                os._exit(status)
        os.close(write_fd)
        self.pid, self._fd = pid, read_fd

    def result(self, timeout: float | None = None) -> tuple[bool, Any]:
        """``(True, value)`` from the child, or ``(False, None)`` if it gave none, or none
        within ``timeout`` seconds (then it is killed). [s]"""
        if self.pid is None or self._fd is None:
            return False, None
        chunks = []
        deadline = None if timeout is None else time.monotonic() + timeout
        try:
            while True:
                if deadline is not None:
                    ready, _, _ = select.select([self._fd], [], [],
                                                max(0.0, deadline - time.monotonic()))
                    if not ready:  # a child that hangs: not waited for
                        self.kill()
                        return False, None
                chunk = os.read(self._fd, 1 << 16)
                if not chunk:
                    break
                chunks.append(chunk)
        except BaseException:  # interrupted (Ctrl-C, SIGTERM): do not wait for its work
            self.kill()
            raise
        os.close(self._fd)
        self._fd = None
        _, status = os.waitpid(self.pid, 0)
        self.pid = None
        if status != 0 or not chunks:
            return False, None
        try:
            return True, pickle.loads(b"".join(chunks))
        except Exception:  # noqa: BLE001 - computed here instead
            return False, None

    def kill(self) -> None:
        """Stop the child and reap it (its result is not wanted)."""
        if self.pid is None:
            return
        try:
            os.kill(self.pid, signal.SIGKILL)
        except OSError:
            pass
        if self._fd is not None:
            os.close(self._fd)
        os.waitpid(self.pid, 0)
        self.pid = self._fd = None


def share(jobs: Sequence[Callable[[], T]], *, switch: str = ANALYSIS_SWITCH,
          done: Callable[[int], None] | None = None) -> list[T]:
    """``[job() for job in jobs]``, the jobs shared between this process and one forked
    child when :func:`fork_allowed` (else in order here). Both take the next job from a
    common pipe as they finish one, so put the longest first. ``done(n)`` is called with
    the count of jobs finished so far: here after each of this process's jobs, and for
    the child's when its results arrive. A job that fails in the child is run again
    here, so that its exception is raised here; so are the child's jobs when it dies, or
    hangs (no result :data:`CHILD_GRACE` seconds plus four times this process's own work
    after this process ran out of jobs: it is killed)."""
    n = len(jobs)
    if n < 2 or n > MAX_SHARED_JOBS or not fork_allowed(switch):
        out = []
        for k, job in enumerate(jobs):
            out.append(job())
            if done:
                done(k + 1)
        return out
    read_fd, write_fd = os.pipe()
    try:
        tokens = struct.pack(f"<{n}I", *range(n))
        while tokens:
            tokens = tokens[os.write(write_fd, tokens):]
    finally:
        os.close(write_fd)

    def take() -> int | None:
        b = os.read(read_fd, 4)
        return struct.unpack("<I", b)[0] if len(b) == 4 else None

    def child_part() -> dict[int, Any]:
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        got: dict[int, Any] = {}
        while (k := take()) is not None:
            try:
                got[k] = jobs[k]()
            except Exception:  # noqa: BLE001 - the parent runs it again and raises
                pass
        return got

    child = Child(child_part)
    results: dict[int, Any] = {}
    start = time.monotonic()
    try:
        while (k := take()) is not None:
            results[k] = jobs[k]()
            if done:
                done(len(results))
    except BaseException:
        child.kill()
        raise
    finally:
        os.close(read_fd)
    # the child's last job started before this process ran out of jobs: it needs at most
    # about as long as this process worked; far longer means it hangs
    ok, theirs = child.result(timeout=CHILD_GRACE + 4.0 * (time.monotonic() - start))
    if ok and isinstance(theirs, dict):
        results.update(theirs)
        if done and theirs:
            done(len(results))
    for k in range(n):  # the child's failures (or the child itself): here
        if k not in results:
            results[k] = jobs[k]()
            if done:
                done(len(results))
    return [results[k] for k in range(n)]
