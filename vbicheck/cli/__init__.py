"""The ``vbicheck`` command line: a thin layer over :mod:`vbicheck.workflow`.

Errors raised on purpose (:class:`~vbicheck.errors.VbiCheckError`) become one
``error: ...`` line on stderr and exit status 2 here, in one place; anything
else is a bug and keeps its traceback.
"""

from __future__ import annotations

import os
import sys

# The analysis multiplies many small matrices: a multi-threaded BLAS only adds
# overhead, and with several worker processes it oversubscribes the cores
# (review throughput fell 4x). One thread unless the user says otherwise; set
# before numpy is imported.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import typer  # noqa: E402
from typer.core import TyperGroup  # noqa: E402

from ..errors import VbiCheckError  # noqa: E402

# Typer >= 0.26 vendors its own click; its UsageError is the parent of typer.BadParameter
_UsageError = typer.BadParameter.__mro__[1]


class _Group(TyperGroup):
    """Maps vbicheck errors to ``error: ...`` and their exit status for every command."""

    def invoke(self, ctx):  # type: ignore[override]
        try:
            return super().invoke(ctx)
        except VbiCheckError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(exc.exit_code) from None

    def main(self, *args, standalone_mode: bool = True, **kwargs):  # type: ignore[override]
        """Usage errors (unknown option, missing argument, bad value) as one line, exit 2."""
        if not standalone_mode:
            return super().main(*args, standalone_mode=False, **kwargs)
        try:
            rv = super().main(*args, standalone_mode=False, **kwargs)
        except _UsageError as exc:
            ctx = getattr(exc, "ctx", None)
            hint = f" (see `{ctx.command_path} --help`)" if ctx is not None else ""
            message = " ".join(exc.format_message().split())
            typer.echo(f"error: {message}{hint}", err=True)
            sys.exit(2)
        except typer.Abort:
            typer.echo("error: aborted", err=True)
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(
    cls=_Group, no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts carry units in [brackets]: no markup, no emoji codes
    help="Check whether design-code dynamic allowances cover the dynamic amplification of "
         "traffic on a bridge (evolutionary spectral vehicle-bridge interaction).",
)



def _version(value: bool) -> None:
    if value:
        from .. import __version__

        typer.echo(f"vbicheck {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
) -> None:
    """Check whether design-code dynamic allowances cover the dynamic amplification of
    traffic on a bridge (evolutionary spectral vehicle-bridge interaction)."""


from . import analysis as _analysis  # noqa: E402
from . import batch as _batch  # noqa: E402
from . import casefiles as _casefiles  # noqa: E402
from . import codes as _codes  # noqa: E402
from . import surface as _surface  # noqa: E402
from . import validate as _validate  # noqa: E402

for _module in (_analysis, _codes, _batch, _casefiles, _validate, _surface):
    _module.register(app)


def main() -> None:
    """Console-script entry point."""
    sys.exit(app(standalone_mode=True))
