"""Draw the report's figures in a forked child while the parent lays out the PDF.

Drawing the figures (loading matplotlib included) and laying out the PDF
(loading WeasyPrint included) take about the same time and need nothing from
each other until WeasyPrint reaches the first figure, so on a machine with two
cores they overlap. The child runs exactly the same code as the parent would
(:func:`vbicheck.report.figures.report_figures`), so the output is the same
bytes either way.

The fork is used only where it is safe and useful: a POSIX ``fork``, no other
Python thread in the process, and ``VBICHECK_REPORT_FORK`` not set to ``0``.
Otherwise, or if the child fails for any reason, the figures are drawn in the
calling process.
"""

from __future__ import annotations

import os
import pickle
import threading
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult

ENV_SWITCH = "VBICHECK_REPORT_FORK"


def fork_allowed() -> bool:
    """True when a child process may draw the figures (see the module docstring)."""
    if os.environ.get(ENV_SWITCH, "1").strip() == "0":
        return False
    if not hasattr(os, "fork") or os.name != "posix":
        return False
    return threading.active_count() == 1 and (os.cpu_count() or 1) > 1


class FigureJob:
    """The report figures of ``result``: drawn in a child process when allowed.

    ``svg(key)`` returns one figure's SVG text, waiting for the child the first
    time; ``figures()`` all of them in report order.
    """

    def __init__(self, result: CaseResult, curves: Sequence[Any] = (), *,
                 fork: bool | None = None) -> None:
        self._result = result
        self._curves = list(curves)
        self._svgs: dict[str, str] | None = None
        self._order: list[str] = []
        self._pid: int | None = None
        self._fd: int | None = None
        if fork if fork is not None else fork_allowed():
            self._start()

    # -- child ------------------------------------------------------------------------
    def _start(self) -> None:
        try:
            read_fd, write_fd = os.pipe()
            pid = os.fork()
        except OSError:
            return
        if pid == 0:  # the child: draw, send, leave without running the parent's cleanup
            status = 1
            try:
                os.close(read_fd)
                from .figures import report_figures

                data = pickle.dumps([(f.key, f.svg) for f in
                                     report_figures(self._result, self._curves)])
                with os.fdopen(write_fd, "wb") as pipe:
                    pipe.write(data)
                status = 0
            except BaseException:  # noqa: BLE001 - the parent draws them itself
                status = 1
            finally:
                os._exit(status)
        os.close(write_fd)
        self._pid, self._fd = pid, read_fd

    def _collect(self) -> list[tuple[str, str]] | None:
        assert self._pid is not None and self._fd is not None
        chunks = []
        try:
            with os.fdopen(self._fd, "rb") as pipe:
                while chunk := pipe.read(1 << 16):
                    chunks.append(chunk)
        finally:
            _, status = os.waitpid(self._pid, 0)
            self._pid = self._fd = None
        if status != 0 or not chunks:
            return None
        try:
            return pickle.loads(b"".join(chunks))
        except Exception:  # noqa: BLE001 - draw locally instead
            return None

    # -- results ----------------------------------------------------------------------
    def _ensure(self) -> dict[str, str]:
        if self._svgs is None:
            pairs = self._collect() if self._pid is not None else None
            if pairs is None:
                from .figures import report_figures

                pairs = [(f.key, f.svg) for f in report_figures(self._result, self._curves)]
            self._order = [k for k, _ in pairs]
            self._svgs = dict(pairs)
        return self._svgs

    def svg(self, key: str) -> str:
        """The SVG text of figure ``key``."""
        return self._ensure()[key]

    def figures(self) -> list[tuple[str, str]]:
        """(key, SVG text) of every figure, in report order."""
        svgs = self._ensure()
        return [(k, svgs[k]) for k in self._order]

    def close(self) -> None:
        """Reap the child if its figures were never asked for."""
        if self._pid is not None:
            self._collect()

    def __del__(self) -> None:  # pragma: no cover - safety net
        try:
            self.close()
        except Exception:  # noqa: BLE001
            pass
