"""Issue 14, item 16: Dask addresses checked before connecting, bounded waits."""

from __future__ import annotations

import time

import pytest
from hostile_helpers import GOOD, one_error_line, vbicheck

from vbicheck.batch.dask import check_address
from vbicheck.errors import InputError


@pytest.mark.parametrize("address, words", [
    ("tls://127.0.0.1:8786", "TLS certificates"),
    ("ucx://127.0.0.1:8786", "UCX"),
    ("tcp://127.0.0.1", "tcp://host:port"),
    ("tcp://127.0.0.1:99999", "port 1 to 65535"),
    ("not an address", "tcp://host:port"),
    ("gopher://x:70", "unknown protocol"),
    ("tcp://127.0.0.1:9", "cannot connect"),
])
def test_bad_addresses_are_one_line_at_once(address, words):
    t0 = time.monotonic()
    line = one_error_line(vbicheck("review", GOOD, "--scheduler", address, timeout=60))
    assert words in line and line.startswith("error: Dask scheduler ")
    assert time.monotonic() - t0 < 20  # not Dask's 40 s connect timeout


def test_an_inproc_scheduler_of_another_process_is_one_line():
    line = one_error_line(vbicheck("review", GOOD, "--scheduler", "inproc://192.0.2.2/1/1"))
    assert "another process" in line


def test_good_addresses_pass_the_check():
    assert check_address("tcp://10.0.0.5:8786") == ("tcp", "10.0.0.5", 8786)
    assert check_address("scheduler:8786") == ("tcp", "scheduler", 8786)
    assert check_address("tcp://[::1]:8786") == ("tcp", "::1", 8786)
    assert check_address("inproc://192.0.2.2/1/1") is None
    with pytest.raises(InputError):
        check_address("")


def test_a_scheduler_without_workers_is_refused_after_a_bounded_wait():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=None,
                                  protocol="tcp://") as cluster:
        address = cluster.scheduler_address
        t0 = time.monotonic()
        res = vbicheck("review", GOOD, "--scheduler", address, timeout=120,
                       VBICHECK_DASK_WAIT="2")
    line = one_error_line(res)
    assert "has no workers (waited 2 s)" in line and "dask worker" in line
    assert time.monotonic() - t0 < 60


def test_the_last_worker_leaving_ends_the_wait(monkeypatch):
    distributed = pytest.importorskip("distributed")
    from vbicheck.batch import run_many

    monkeypatch.setenv("VBICHECK_DASK_WAIT", "2")
    with distributed.LocalCluster(n_workers=1, processes=False, dashboard_address=None,
                                  threads_per_worker=1) as cluster:
        import threading

        def leave():
            time.sleep(1.5)
            cluster.scale(0)

        threading.Thread(target=leave, daemon=True).start()
        t0 = time.monotonic()
        with pytest.raises(InputError, match="last worker left and none came back within 2 s"):
            run_many(time.sleep, [3.0] * 4, scheduler=cluster.scheduler_address)
        assert time.monotonic() - t0 < 60


def test_a_peer_that_never_answers_is_a_bounded_wait_and_one_line():
    """Something listens but is no Dask scheduler (the handshake never completes): the
    connection attempt is bounded, one line, and no "Exception ignored" traceback."""
    import socket
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(5)
    held = []
    threading.Thread(target=lambda: held.append(server.accept()), daemon=True).start()
    t0 = time.monotonic()
    line = one_error_line(vbicheck("review", GOOD, "--scheduler",
                                   f"tcp://127.0.0.1:{server.getsockname()[1]}", timeout=120))
    assert "cannot connect to a Dask scheduler" in line
    assert time.monotonic() - t0 < 90
    server.close()
