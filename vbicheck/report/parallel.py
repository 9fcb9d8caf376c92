"""Draw the report's figures in a forked child while the parent lays out the PDF.

Drawing the figures (loading matplotlib included) and laying out the PDF
(loading WeasyPrint included) take about the same time and need nothing from
each other until WeasyPrint reaches the first figure, so on a machine with two
cores they overlap. The child runs exactly the same code as the parent would
(:func:`vbicheck.report.figures.report_figures`), so the output is the same
bytes either way.

The fork is used only where it is safe and useful (:func:`vbicheck.forking.fork_allowed`:
Linux, no other Python thread in the process, more than one core, and
``VBICHECK_REPORT_FORK`` not set to ``0``). Otherwise, or if the child fails for any
reason, the figures are drawn in the calling process.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from .. import forking

if TYPE_CHECKING:  # pragma: no cover
    from ..results import CaseResult

ENV_SWITCH = "VBICHECK_REPORT_FORK"


def fork_allowed() -> bool:
    """True when a child process may draw the figures (see the module docstring)."""
    return forking.fork_allowed(ENV_SWITCH)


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
        self._child: forking.Child | None = None
        if fork if fork is not None else fork_allowed():
            self._child = forking.Child(self._draw)

    def _draw(self) -> list[tuple[str, str]]:
        from .figures import report_figures

        return [(f.key, f.svg) for f in report_figures(self._result, self._curves)]

    @property
    def drawing_elsewhere(self) -> bool:
        """Whether a child process is drawing the figures (not yet collected)."""
        return self._child is not None and self._child.pid is not None

    # -- results ----------------------------------------------------------------------
    def _ensure(self) -> dict[str, str]:
        if self._svgs is None:
            ok, pairs = self._child.result() if self._child is not None else (False, None)
            self._child = None
            if not ok:
                pairs = self._draw()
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
        if self._child is not None:
            self._child.result()
            self._child = None

    def __del__(self) -> None:  # pragma: no cover - safety net
        try:
            self.close()
        except Exception:  # noqa: BLE001
            pass
