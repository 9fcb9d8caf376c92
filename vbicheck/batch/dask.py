"""Running many items on a Dask distributed cluster, with bounded waits.

The address is checked before anything connects (only ``tcp://host:port``, a bare
``host:port`` and in-process ``inproc://`` schedulers); a scheduler without workers,
or whose last worker leaves, is given :data:`WORKER_WAIT` seconds (environment
``VBICHECK_DASK_WAIT``) and then refused with one line, never waited on for ever.
"""

from __future__ import annotations

import os
import re
import time
import uuid
from collections.abc import Callable
from typing import Any

from ..errors import InputError

#: Seconds a review waits for a Dask worker to appear (or come back) [s].
WORKER_WAIT = 30.0
#: Seconds to connect to the scheduler [s].
CONNECT_TIMEOUT = 10.0

_HOST_PORT = re.compile(r"^(?:\[(?P<ip6>[0-9A-Fa-f:.]+)\]|(?P<host>[A-Za-z0-9._-]+)):"
                        r"(?P<port>\d{1,5})/?$")
_UNSUPPORTED = {"tls": "needs TLS certificates and a security configuration",
                "ucx": "needs the UCX transport (ucx-py)", "ucxx": "needs the UCX transport",
                "ws": "needs the websocket transport", "wss": "needs the websocket transport "
                                                         "and TLS certificates"}


def worker_wait() -> float:
    """:data:`WORKER_WAIT`, or ``VBICHECK_DASK_WAIT`` seconds when set."""
    raw = os.environ.get("VBICHECK_DASK_WAIT")
    if raw is None or not raw.strip():
        return WORKER_WAIT
    try:
        value = float(raw)
    except ValueError:
        value = float("nan")
    if not 0 < value <= 86400:
        raise InputError(f"VBICHECK_DASK_WAIT: {raw!r}: give the seconds to wait for a Dask "
                         "worker, from 0 to 86400")
    return value


def check_address(address: Any) -> tuple[str, str, int] | None:
    """Refuse, in one line and before connecting, an address vbicheck cannot use.

    Returns ``(scheme, host, port)``, or ``None`` for an in-process scheduler."""
    if not isinstance(address, str) or not address.strip():
        raise InputError(f"Dask scheduler {address!r}: give the scheduler address, e.g. "
                         "tcp://10.0.0.5:8786")
    text = address.strip()
    scheme, sep, rest = text.partition("://")
    if not sep:
        scheme, rest = "tcp", text
    scheme = scheme.lower()
    if scheme == "inproc":
        return None
    if scheme in _UNSUPPORTED:
        raise InputError(f"Dask scheduler {text}: {scheme}:// {_UNSUPPORTED[scheme]}, which "
                         "vbicheck does not configure; use a tcp:// address")
    if scheme != "tcp":
        raise InputError(f"Dask scheduler {text}: unknown protocol {scheme}://; use "
                         "tcp://host:port, e.g. tcp://10.0.0.5:8786")
    m = _HOST_PORT.match(rest)
    if not m or not 1 <= int(m.group("port")) <= 65535:
        raise InputError(f"Dask scheduler {text}: not an address of the form "
                         "tcp://host:port (port 1 to 65535), e.g. tcp://10.0.0.5:8786")
    return scheme, m.group("ip6") or m.group("host"), int(m.group("port"))


def _probe(address: str, host: str, port: int, timeout: float = 5.0) -> None:
    """Fail fast (rather than after Dask's connect timeout) when nothing listens."""
    import socket

    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except OSError as exc:
        raise InputError(f"Dask scheduler {address}: cannot connect to a Dask scheduler "
                         f"({exc.strerror or exc}); check the address or start one with "
                         "`dask scheduler`") from None


def _connect(address: str) -> Any:
    try:
        from distributed import Client
    except ImportError:
        raise InputError(f"Dask scheduler {address}: Dask distributed is not installed; "
                         "install the optional extra: pip install 'vbicheck[dask]'") from None
    where = check_address(address)
    if where is not None:
        _probe(address, where[1], where[2])
    else:
        _check_inproc(address)
    import threading

    box: dict[str, Any] = {}

    def connect() -> None:  # in a thread: a peer that never answers the handshake hangs
        try:
            box["client"] = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError, ValueError, TypeError) as exc:
            _disarm(exc)
            box["error"] = " ".join(str(exc).split())[:160]

    worker = threading.Thread(target=connect, name="vbicheck-dask-connect", daemon=True)
    worker.start()
    worker.join(2 * CONNECT_TIMEOUT)
    if "client" in box:
        return box["client"]
    detail = box.get("error") or (f"no answer as a Dask scheduler within "
                                  f"{2 * CONNECT_TIMEOUT:g} s")
    raise InputError(f"Dask scheduler {address}: cannot connect to a Dask scheduler "
                     f"({detail}); check the address or start one with `dask scheduler`")


def _check_inproc(address: str) -> None:
    """An ``inproc://`` scheduler lives in this very process (``inproc://host/pid/n``)."""
    parts = address.strip().split("://", 1)[1].split("/")
    if len(parts) < 2 or parts[1] != str(os.getpid()):
        raise InputError(f"Dask scheduler {address}: an inproc:// scheduler runs inside "
                         "another process and cannot be reached from here; use its tcp:// "
                         "address")


def _disarm(exc: BaseException) -> None:
    """A Client that failed to connect would try to close itself again when collected,
    wait 20 s and print an "Exception ignored" traceback: mark it closed."""
    tb = exc.__traceback__
    while tb is not None:
        obj = tb.tb_frame.f_locals.get("self")
        if type(obj).__name__ == "Client" and hasattr(obj, "status"):
            try:
                obj.status = "closed"
            except AttributeError:  # pragma: no cover
                pass
        tb = tb.tb_next


def _n_workers(client: Any) -> int:
    try:
        return len(client.scheduler_info().get("workers", {}))
    except (OSError, TimeoutError):
        return 0


def run_dask(fn: Callable[[Any], Any], items: list[Any], address: str, progress: Any,
             stage: str, on_lost: Callable[[Any, str], Any] | None) -> list[Any]:
    """``[fn(item) for item in items]`` on the scheduler at ``address``, in order."""
    patience = worker_wait()
    client = _connect(address)
    from distributed import wait
    from distributed.client import FutureCancelledError

    try:
        try:
            client.wait_for_workers(1, timeout=patience)
        except (TimeoutError, OSError):
            raise InputError(f"Dask scheduler {address}: has no workers (waited "
                             f"{patience:g} s); start one with `dask worker {address}`"
                             ) from None
        tag = uuid.uuid4().hex[:12]
        futures = [client.submit(fn, item, key=f"vbicheck-{stage}-{tag}-{k}", pure=False)
                   for k, item in enumerate(items)]
        pending = set(futures)
        alone_since: float | None = None
        while pending:
            try:
                with client.as_current():
                    finished, pending = wait(pending, timeout=1.0,
                                             return_when="FIRST_COMPLETED")
            except TimeoutError:
                finished = set()
            if progress and finished:
                progress(stage, len(items) - len(pending), len(items))
            if not pending:
                break
            if _n_workers(client) == 0:
                alone_since = alone_since or time.monotonic()
                if time.monotonic() - alone_since > patience:
                    raise InputError(
                        f"Dask scheduler {address}: its last worker left and none came "
                        f"back within {patience:g} s; {len(pending)} of {len(items)} items "
                        "not computed")
            else:
                alone_since = None
        out = []
        for item, f in zip(items, futures, strict=True):
            if f.status == "finished":
                out.append(f.result())
                continue
            try:
                exc = f.exception()
            except FutureCancelledError:
                exc = None
            name = type(exc).__name__ if exc is not None else "cancelled"
            if name == "KilledWorker" and on_lost is not None:
                out.append(on_lost(item, "every Dask worker that ran it died (as by the "
                                         "out-of-memory killer)"))
                continue
            raise RuntimeError(f"a Dask task failed: {name}: {exc}")
        return out
    finally:
        client.close()


__all__ = ["CONNECT_TIMEOUT", "WORKER_WAIT", "check_address", "run_dask", "worker_wait"]
