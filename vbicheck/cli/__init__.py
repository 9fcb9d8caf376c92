"""The ``vbicheck`` command line: a thin layer over :mod:`vbicheck.workflow`.

Errors raised on purpose (:class:`~vbicheck.errors.VbiCheckError`) become one
``error: ...`` line on stderr and exit status 2 here, in one place; anything
else is a bug and keeps its traceback.
"""

from __future__ import annotations

import sys

import click
import typer
from typer.core import TyperGroup

from ..errors import VbiCheckError


class _Group(TyperGroup):
    """Maps vbicheck errors to ``error: ...`` and their exit status for every command."""

    def invoke(self, ctx: click.Context):  # type: ignore[override]
        try:
            return super().invoke(ctx)
        except VbiCheckError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(exc.exit_code) from None


app = typer.Typer(
    cls=_Group, no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
    help="Check whether design-code dynamic allowances cover the dynamic amplification of "
         "traffic on a bridge (evolutionary spectral vehicle-bridge interaction).",
)

from . import analysis as _analysis  # noqa: E402
from . import batch as _batch  # noqa: E402
from . import casefiles as _casefiles  # noqa: E402
from . import codes as _codes  # noqa: E402
from . import validate as _validate  # noqa: E402

for _module in (_analysis, _codes, _batch, _casefiles, _validate):
    _module.register(app)


def main() -> None:
    """Console-script entry point."""
    sys.exit(app(standalone_mode=True))
