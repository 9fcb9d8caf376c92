"""The crossings shared with a forked child (vbicheck.forking): the same results as in one
process, in order, every failure of the child made good here, and off where asked."""

from __future__ import annotations

import json
import os

import pytest

from vbicheck import forking

_FRESH = "VBICHECK_TEST_FORKING_FRESH"


@pytest.fixture
def may_fork():
    """Skip unless this process may fork now: a suite that ran the Dask tests first has
    Dask's offload thread alive (no fork then, by design), and test_in_a_fresh_interpreter
    runs these tests again in a new interpreter."""
    if not forking.fork_allowed(forking.ANALYSIS_SWITCH):
        pytest.skip("this process may not fork (other threads, one core, not Linux or "
                    "switched off): test_in_a_fresh_interpreter runs these")


def _count_forks(monkeypatch) -> list[int]:
    """Wrap os.fork as vbicheck.forking sees it; returns the list of child pids."""
    real, pids = os.fork, []

    def counting():
        pid = real()
        if pid:
            pids.append(pid)
        return pid

    monkeypatch.setattr(forking.os, "fork", counting)
    return pids


def _reaped(pids):
    """Every child in ``pids`` is gone (waited for, no zombie)."""
    for pid in pids:
        with pytest.raises(ChildProcessError):
            os.waitpid(pid, os.WNOHANG)
    return True


def test_shared_jobs_come_back_in_order_from_both_processes(may_fork, monkeypatch):
    pids = _count_forks(monkeypatch)
    parent = os.getpid()
    counts = []
    # each job says which process ran it; 40 jobs of a few ms give both a share
    jobs = [lambda k=k: (k, os.getpid(), sum(range(20000))) for k in range(40)]
    out = forking.share(jobs, done=counts.append)
    assert [k for k, _, _ in out] == list(range(40))
    assert {s for _, _, s in out} == {sum(range(20000))}
    assert len(pids) == 1
    assert {p for _, p, _ in out} <= {parent, pids[0]}
    assert counts == sorted(counts) and counts[-1] == 40
    assert _reaped(pids)


def test_a_job_that_fails_in_the_child_fails_here(may_fork, monkeypatch):
    pids = _count_forks(monkeypatch)
    parent = os.getpid()

    def bad():
        raise ValueError("speed 0 m/s")

    jobs = [lambda: 1, bad, lambda: 3, lambda: 4]
    with pytest.raises(ValueError, match="speed 0 m/s"):
        forking.share(jobs)
    assert len(pids) == 1 and _reaped(pids)
    # the child's own failure alone (the job works here): the result is complete
    only_there = [lambda k=k: k if os.getpid() == parent else 1 / 0 for k in range(6)]
    assert forking.share(only_there) == list(range(6))
    assert len(pids) == 2 and _reaped(pids)


def test_a_child_that_dies_costs_its_jobs_a_second_run_here(may_fork, monkeypatch):
    pids = _count_forks(monkeypatch)
    parent = os.getpid()

    def job(k):
        if os.getpid() != parent:
            os._exit(7)  # the child dies on its first job
        return k * k

    assert forking.share([lambda k=k: job(k) for k in range(8)]) == [k * k for k in range(8)]
    assert len(pids) == 1 and _reaped(pids)


def test_an_interrupt_here_stops_the_child(may_fork, monkeypatch):
    """Ctrl-C (or the CLI's SIGTERM exception) while this process runs a job: the child is
    killed and reaped at once, not waited for through its remaining jobs."""
    import time

    pids = _count_forks(monkeypatch)
    parent = os.getpid()

    def job(k):
        if os.getpid() == parent:
            raise KeyboardInterrupt
        time.sleep(5)  # the child's jobs would take 20 s
        return k

    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        forking.share([lambda k=k: job(k) for k in range(4)])
    assert time.perf_counter() - t0 < 4
    assert len(pids) == 1 and _reaped(pids)


def test_a_child_that_hangs_is_killed_and_its_jobs_run_here(may_fork, monkeypatch):
    import time

    pids = _count_forks(monkeypatch)
    monkeypatch.setattr(forking, "CHILD_GRACE", 0.5)
    parent = os.getpid()

    def job(k):
        if os.getpid() != parent:
            time.sleep(3600)  # the child never answers
        return -k

    t0 = time.perf_counter()
    assert forking.share([lambda k=k: job(k) for k in range(4)]) == [0, -1, -2, -3]
    assert time.perf_counter() - t0 < 10
    assert len(pids) == 1 and _reaped(pids)


def test_switched_off_nothing_forks(monkeypatch):
    monkeypatch.setenv(forking.ANALYSIS_SWITCH, "0")

    def no_fork():
        raise AssertionError("forked although switched off")

    monkeypatch.setattr(forking.os, "fork", no_fork)
    assert forking.share([lambda k=k: k for k in range(5)]) == list(range(5))


def test_the_analysis_gives_the_same_bytes_with_and_without_the_child(may_fork, monkeypatch):
    """Example 2 at two speeds with its four error-estimate companions: ten crossings,
    shared with a child by default; every number of the JSON result is the same bit for
    bit without it (one BLAS thread per crossing in both)."""
    import dataclasses
    from pathlib import Path

    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    case = load_case(Path(__file__).resolve().parents[1] / "examples" / "example-2-defaults.toml")
    case = dataclasses.replace(case, speeds=(25.0, 35.0))

    def numbers():  # the JSON result holds no timing
        return json.dumps(run_case(case).to_json_dict(), sort_keys=True)

    pids = _count_forks(monkeypatch)
    shared = numbers()
    assert len(pids) == 1  # one child for the ten crossings
    monkeypatch.setenv(forking.ANALYSIS_SWITCH, "0")
    alone = numbers()
    assert len(pids) == 1
    assert shared == alone


def test_what_the_crossings_share_is_made_before_the_jobs_are_handed_out(monkeypatch):
    """The frequency grids of every run and the BLAS thread limiter are made before the
    fork (workflow._crossings), so that the child inherits them instead of making them
    again: when the jobs are handed out the limiter exists, and a job that built a grid
    or made a limiter fails here."""
    import dataclasses
    from pathlib import Path

    import threadpoolctl

    from vbicheck.case import load_case
    from vbicheck.core import linalg, settings
    from vbicheck.workflow import analyse

    case = load_case(Path(__file__).resolve().parents[1] / "examples" / "example-2-defaults.toml")
    case = dataclasses.replace(case, speeds=(35.0,))
    monkeypatch.setattr(linalg, "_BLAS", None)  # as in a fresh process
    handed_out = []

    def made_after(*args, **kwargs):
        raise AssertionError("made by a job, after the fork")

    def share(jobs, **kwargs):
        assert linalg._BLAS is not None
        monkeypatch.setattr(settings, "analysis_grid", made_after)
        monkeypatch.setattr(threadpoolctl, "ThreadpoolController", made_after)
        handed_out.append(len(jobs))
        return [job() for job in jobs]

    monkeypatch.setattr(forking, "share", share)
    runs = analyse(case)
    assert handed_out == [5]  # the analysis and its four companions at one speed
    assert runs.base[35.0].variance.any() and runs.step[35.0].variance.any()
    assert runs.more[35.0].variance.any()


def test_in_a_fresh_interpreter():
    """The tests above in a new process, where nothing but the main thread runs."""
    import subprocess
    import sys

    if os.environ.get(_FRESH) or forking.fork_allowed(forking.ANALYSIS_SWITCH):
        pytest.skip("the tests above ran in this process")  # (they are run first)
    if not sys.platform.startswith("linux") or (os.cpu_count() or 1) < 2:
        pytest.skip("no fork on this machine (Linux with two cores only): one process")
    env = {k: v for k, v in os.environ.items() if k != forking.ANALYSIS_SWITCH}
    env[_FRESH] = "1"
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           __file__], env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    assert "8 passed, 1 skipped" in done.stdout, done.stdout[-500:]
