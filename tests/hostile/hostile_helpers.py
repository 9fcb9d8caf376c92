"""Shared pieces of the hostile suite: running the real ``vbicheck`` in a child
process (signals, pipes, resource limits and file types need a real process), and
module-level functions the spawned worker processes can import."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "tests" / "cases"
GOOD = CASES / "good" / "bridge-b-quarter-car.toml"  # passes, analyses in well under 1 s
FAILING = sorted((CASES / "failing").glob("*.toml"))[0]
EXAMPLE2 = ROOT / "examples" / "example-2-defaults.toml"


def env(**extra: str) -> dict[str, str]:
    e = dict(os.environ, PYTHONPATH=str(ROOT), CI="true")
    e.pop("SOURCE_DATE_EPOCH", None)
    e.update(extra)
    return e


def command(*args: str | os.PathLike) -> list[str]:
    return [sys.executable, "-c", "from vbicheck.cli import main; main()", *map(str, args)]


def vbicheck(*args: str | os.PathLike, timeout: float = 120, preexec=None,
             **environ: str) -> subprocess.CompletedProcess:
    """Run ``vbicheck ARGS`` in a child process and return what it did."""
    return subprocess.run(command(*args), capture_output=True, text=True, timeout=timeout,
                          env=env(**environ), preexec_fn=preexec, cwd=ROOT,
                          errors="backslashreplace")


def one_error_line(res: subprocess.CompletedProcess) -> str:
    """The stderr of a refused command: exactly one ``error:`` line, no traceback."""
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    assert res.returncode == 2, (res.returncode, res.stderr[-2000:])
    assert len(lines) == 1 and lines[0].startswith("error: "), res.stderr[-2000:]
    assert "Traceback" not in res.stderr and "Exception ignored" not in res.stderr
    return lines[0]


# --- functions run by spawned workers (imported by reference) ------------------------


def die_on(item: str) -> str:
    """SIGKILL this worker (what the out-of-memory killer does) on "die"."""
    if item == "die":
        os.kill(os.getpid(), signal.SIGKILL)
    return item.upper()


def die_once(item: tuple[str, str]) -> str:
    """SIGKILL this worker the first time ``item`` is run (a marker file remembers)."""
    name, marker = item
    if name == "die-once" and not os.path.exists(marker):
        Path(marker).write_text("died")
        os.kill(os.getpid(), signal.SIGKILL)
    return name.upper()


def lost(item, reason: str) -> str:
    return f"LOST: {reason}"
