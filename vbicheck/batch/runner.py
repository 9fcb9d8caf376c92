"""Running many items: in-process, in local worker processes or on a Dask cluster.

Every item is computed by the same pure function of its input and the results
are put back in input order, so every way of running gives identical results.

The local pool is a small one of our own rather than
:class:`concurrent.futures.ProcessPoolExecutor`, because it must know which item each
worker is running: a worker killed from outside (the out-of-memory killer's SIGKILL)
costs that one item a retry in a fresh worker, and a second death makes it an error
entry (``on_lost``) while every other item completes. Workers pay their start-up once
(spawned, then warmed by an initializer that imports the analysis), take one item at a
time through a pipe, ignore SIGINT (the parent decides) and end when the parent's end
of the pipe closes, so that an interrupted or killed parent leaves no orphans.
"""

from __future__ import annotations

import os
import signal
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, TypeVar

from ..errors import InputError
from .limits import MAX_WORKERS

T = TypeVar("T")
R = TypeVar("R")
#: progress(stage, done, total)
Progress = Callable[[str, int, int], None]
#: on_lost(item, reason): the result standing for an item whose worker died twice
OnLost = Callable[[Any, str], Any]

#: Attempts of one item when its worker process dies (the first and one retry).
ATTEMPTS = 2
#: Seconds a worker is given to leave on its own before it is terminated [s].
_GRACE = 2.0


def check_workers(workers: int) -> int:
    """``workers`` as a count of local processes (1 = in this process)."""
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise InputError(f"workers: {workers!r}: must be a whole number from 1 to {MAX_WORKERS}")
    return workers


def run_many(fn: Callable[[T], R], items: Sequence[T], *, workers: int = 1,
             scheduler: str | None = None, progress: Progress | None = None,
             stage: str = "items", on_lost: OnLost | None = None) -> list[R]:
    """``[fn(item) for item in items]``, in order, optionally in parallel.

    ``fn`` must be a module-level function (it is pickled by reference) that
    does not raise for a bad item. ``workers > 1`` uses a pool of local
    processes (started with "spawn", so that nothing of this process's state
    leaks into them); ``scheduler`` an existing Dask distributed scheduler
    (``tcp://host:8786``; needs the optional extra ``vbicheck[dask]``).
    ``on_lost(item, reason)`` gives the result of an item whose worker process
    died on both attempts (default: raise :class:`RuntimeError`).
    """
    workers = check_workers(workers)
    items = list(items)
    total = len(items)
    if scheduler is not None:
        from .dask import check_address, run_dask

        check_address(scheduler)
        if progress:
            progress(stage, 0, total)
        return run_dask(fn, items, scheduler, progress, stage, on_lost)
    if progress:
        progress(stage, 0, total)
    if workers == 1 or total <= 1:
        out = []
        for k, item in enumerate(items):
            out.append(fn(item))
            if progress:
                progress(stage, k + 1, total)
        return out
    with _single_threaded_children():
        return _Pool(fn, min(workers, total), on_lost).run(items, progress, stage)


#: Thread-count variables of the BLAS libraries numpy and scipy may use.
_BLAS_THREADS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
                 "BLIS_NUM_THREADS", "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


@contextmanager
def _single_threaded_children() -> Iterator[None]:
    """One BLAS thread per worker process (unless the user set a count): N processes with
    a multi-threaded BLAS each oversubscribe the cores and run several times slower than
    one process. Spawned children read the environment when they start."""
    saved = {k: os.environ.get(k) for k in _BLAS_THREADS}
    for k, v in saved.items():
        if v is None:
            os.environ[k] = "1"
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)


# ---------------------------------------------------------------------------
# Worker side
# ---------------------------------------------------------------------------


def warm_up() -> None:
    """Import what every analysis needs, once per worker process, before the first item."""
    from .. import compare, workflow  # noqa: F401
    from ..case import load_case  # noqa: F401


def _worker_main(conn: Any, fn: Callable[[Any], Any]) -> None:
    """A worker: items in, results out, until the pipe closes or ``None`` arrives."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C: the parent stops us
    # no SIGTERM handler on purpose: a worker ends at once (unwinding from the signal inside
    # logging printed tracebacks); the parent removes its reports' temporary files
    # the workers already share the cores: no child process of their own per analysis
    from ..forking import ANALYSIS_SWITCH, die_with_parent

    os.environ[ANALYSIS_SWITCH] = "0"
    die_with_parent()
    warm_up()
    while True:
        try:
            msg = conn.recv()
        except (EOFError, OSError):
            return
        if msg is None:
            return
        k, item = msg
        try:
            reply = (k, True, fn(item))
        except Exception:  # a bug in fn: the parent raises it
            reply = (k, False, traceback.format_exc())
        try:
            conn.send(reply)
        except (BrokenPipeError, OSError):
            return


# ---------------------------------------------------------------------------
# Parent side
# ---------------------------------------------------------------------------


@dataclass(eq=False)
class _Worker:
    process: Any
    conn: Any
    job: int | None = None
    started: float = field(default_factory=time.perf_counter)


def describe_exit(exitcode: int | None) -> str:
    """How a worker process ended, in words."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        hint = " (as the out-of-memory killer does)" if name == "SIGKILL" else ""
        return f"the worker process was killed by {name}{hint}"
    return f"the worker process exited with status {exitcode}"


class _Pool:
    """Local worker processes that know which item each one runs."""

    def __init__(self, fn: Callable[[Any], Any], size: int, on_lost: OnLost | None) -> None:
        import multiprocessing

        self.ctx = multiprocessing.get_context("spawn")
        self.fn, self.size, self.on_lost = fn, size, on_lost
        self.workers: list[_Worker] = []
        self.starts = 0
        self.max_starts = size

    def _start(self) -> _Worker:
        self.starts += 1
        if self.starts > self.max_starts:  # workers that die without an item: a broken setup
            raise RuntimeError("vbicheck worker processes keep dying before they take an "
                               "item; run with one worker to see why")
        parent, child = self.ctx.Pipe(duplex=True)
        proc = self.ctx.Process(target=_worker_main, args=(child, self.fn), daemon=True,
                                name="vbicheck-worker")
        proc.start()
        child.close()
        w = _Worker(process=proc, conn=parent)
        self.workers.append(w)
        return w

    def run(self, items: list[Any], progress: Progress | None, stage: str) -> list[Any]:
        from multiprocessing.connection import wait

        total = len(items)
        results: list[Any] = [None] * total
        pending = list(range(total))
        attempts = [0] * total
        done = 0
        self.max_starts = self.size + ATTEMPTS * total
        try:
            for _ in range(self.size):
                self._start()
            while done < total:
                for w in list(self.workers):
                    if w.job is None and pending:
                        k = pending.pop(0)
                        try:
                            w.conn.send((k, items[k]))
                        except (OSError, ValueError):  # died while idle: a fresh one
                            pending.insert(0, k)
                            self._retire(w)
                            self._start()
                            continue
                        attempts[k] += 1
                        w.job = k
                busy = [w for w in self.workers if w.job is not None]
                ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy]))
                for w in busy:
                    reply = None
                    if w.conn in ready or w.process.sentinel in ready:
                        try:
                            if w.conn.poll():
                                reply = w.conn.recv()
                        except (EOFError, OSError):
                            reply = None
                    else:
                        continue
                    if reply is not None:
                        k, ok, value = reply
                        if not ok:
                            raise RuntimeError(f"a vbicheck worker failed on item {k}:\n{value}")
                        results[k] = value
                        w.job = None
                        done += 1
                        if progress:
                            progress(stage, done, total)
                        continue
                    # the worker died with its item
                    w.process.join(1.0)
                    k, reason = w.job, describe_exit(w.process.exitcode)
                    self._retire(w)
                    if attempts[k] < ATTEMPTS:
                        pending.insert(0, k)
                    else:
                        if self.on_lost is None:
                            raise RuntimeError(f"item {k}: {reason} on every attempt")
                        results[k] = self.on_lost(items[k], f"{reason} on {ATTEMPTS} attempts")
                        done += 1
                        if progress:
                            progress(stage, done, total)
                    if pending and len(self.workers) < self.size:
                        self._start()
            return results
        finally:
            self.close()

    def _retire(self, w: _Worker) -> None:
        try:
            w.conn.close()
        except OSError:  # pragma: no cover
            pass
        if w in self.workers:
            self.workers.remove(w)

    def close(self) -> None:
        """Ask every worker to leave, then terminate (and kill) the ones that do not."""
        for w in self.workers:
            try:
                w.conn.send(None)
            except (OSError, ValueError):
                pass
        deadline = time.monotonic() + _GRACE
        for w in self.workers:
            if w.job is not None:  # interrupted mid-item: do not wait for it
                w.process.terminate()
        for w in self.workers:
            w.process.join(max(0.0, deadline - time.monotonic()))
            if w.process.is_alive():
                w.process.terminate()
                w.process.join(1.0)
            if w.process.is_alive():  # pragma: no cover - ignores SIGTERM
                w.process.kill()
                w.process.join(1.0)
        for w in list(self.workers):
            self._retire(w)


__all__ = ["ATTEMPTS", "MAX_WORKERS", "OnLost", "Progress", "check_workers", "describe_exit",
           "run_many", "warm_up"]
