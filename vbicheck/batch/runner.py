"""Running many items: in-process, in local worker processes or on a Dask cluster.

Every item is computed by the same pure function of its input and the results
are put back in input order, so every way of running gives identical results.
"""

from __future__ import annotations

import os
import re
import uuid
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from typing import Any, TypeVar

from ..errors import InputError

T = TypeVar("T")
R = TypeVar("R")
#: progress(stage, done, total)
Progress = Callable[[str, int, int], None]

#: Most local worker processes accepted.
MAX_WORKERS = 256

def check_workers(workers: int) -> int:
    """``workers`` as a count of local processes (1 = in this process)."""
    if isinstance(workers, bool) or not isinstance(workers, int) or not 1 <= workers <= MAX_WORKERS:
        raise InputError(f"workers: {workers!r}: must be a whole number from 1 to {MAX_WORKERS}")
    return workers


def run_many(fn: Callable[[T], R], items: Sequence[T], *, workers: int = 1,
             scheduler: str | None = None, progress: Progress | None = None,
             stage: str = "items") -> list[R]:
    """``[fn(item) for item in items]``, in order, optionally in parallel.

    ``fn`` must be a module-level function (it is pickled by reference) that
    does not raise for a bad item. ``workers > 1`` uses a pool of local
    processes (started with "spawn", so that nothing of this process's state
    leaks into them); ``scheduler`` an existing Dask distributed scheduler
    (``tcp://host:8786``; needs the optional extra ``vbicheck[dask]``).
    """
    workers = check_workers(workers)
    items = list(items)
    total = len(items)
    if progress:
        progress(stage, 0, total)
    if scheduler is not None:
        return _run_dask(fn, items, scheduler, progress, stage)
    if workers == 1 or total <= 1:
        out = []
        for k, item in enumerate(items):
            out.append(fn(item))
            if progress:
                progress(stage, k + 1, total)
        return out
    import multiprocessing

    results: list[Any] = [None] * total
    ctx = multiprocessing.get_context("spawn")
    with _single_threaded_children(), ProcessPoolExecutor(
            max_workers=min(workers, total), mp_context=ctx) as pool:
        futures = {pool.submit(fn, item): k for k, item in enumerate(items)}
        for done, fut in enumerate(as_completed(futures), start=1):
            results[futures[fut]] = fut.result()
            if progress:
                progress(stage, done, total)
    return results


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


def _probe(address: str, timeout: float = 5.0) -> None:
    """Fail fast (rather than after Dask's connect timeout) when nothing listens at a
    tcp:// address."""
    import socket

    m = re.match(r"^(?:tcp://)?\[?([^\[\]/]+?)\]?:(\d+)/?$", address.strip())
    if not m or address.strip().startswith(("inproc://", "tls://", "ucx://", "ws://", "wss://")):
        return
    try:
        with socket.create_connection((m.group(1), int(m.group(2))), timeout=timeout):
            pass
    except OSError as exc:
        raise InputError(f"Dask scheduler {address}: cannot connect to a Dask scheduler "
                         f"({exc.strerror or exc}); check the address or start one with "
                         "`dask scheduler`") from None


def _run_dask(fn: Callable[[T], R], items: list[T], address: str, progress: Progress | None,
              stage: str) -> list[R]:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise InputError(f"Dask scheduler {address}: Dask distributed is not installed; install "
                         "the optional extra: pip install 'vbicheck[dask]'") from None
    if not isinstance(address, str) or not address.strip():
        raise InputError(f"Dask scheduler {address!r}: give the scheduler address, e.g. "
                         "tcp://10.0.0.5:8786")
    _probe(address)
    try:
        client = Client(address, timeout=20, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        detail = " ".join(str(exc).split())[:160]
        raise InputError(f"Dask scheduler {address}: cannot connect to a Dask scheduler "
                         f"({detail}); check the address or start one with `dask scheduler`"
                         ) from None
    tag = uuid.uuid4().hex[:12]
    try:
        futures = [client.submit(fn, item, key=f"vbicheck-{stage}-{tag}-{k}", pure=False)
                   for k, item in enumerate(items)]
        for done, _ in enumerate(dask_completed(futures, loop=client.loop), start=1):
            if progress:
                progress(stage, done, len(items))
        return list(client.gather(futures))
    finally:
        client.close()

