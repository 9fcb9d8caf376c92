"""The ``vbicheck`` command line: a thin layer over :mod:`vbicheck.workflow`.

Errors raised on purpose (:class:`~vbicheck.errors.VbiCheckError`) become one
``error: ...`` line on stderr and exit status 2 here, in one place; anything
else is a bug and keeps its traceback. A closed standard output (``| head -1``)
ends the output quietly and the command keeps its own exit status; SIGINT exits
130 and SIGTERM 143, after the worker processes are stopped.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import io
import os
import signal
import sys
import types
from collections.abc import Sequence

# The analysis multiplies many small matrices: a multi-threaded BLAS only adds
# overhead, and with several worker processes it oversubscribes the cores
# (review throughput fell 4x). One thread unless the user says otherwise; set
# before numpy is imported.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")
# pydantic looks for plugins among the entry points of every installed distribution when
# it builds its first validator (some 20 ms here); vbicheck uses none. Set the variable
# to an empty value to have pydantic load them all the same.
os.environ.setdefault("PYDANTIC_DISABLE_PLUGINS", "__all__")


class _NoPydanticPlugins(types.ModuleType):
    """Stands for ``pydantic.plugin._loader`` while the plugins are disabled: that module
    imports ``importlib.metadata`` (with ``email``, ``zipfile``, ``csv``: about 20 ms) only
    to return no plugins then. ``get_plugins`` gives what the real one gives when they are
    disabled; any other name loads the real module (a pydantic that asks for more gets it)."""

    def get_plugins(self):
        return ()

    def __getattr__(self, name: str):
        if name.startswith("__"):  # the import system asks for __path__, __spec__, ...
            raise AttributeError(name)
        del sys.modules[self.__name__]
        return getattr(importlib.import_module(self.__name__), name)


if (os.environ.get("PYDANTIC_DISABLE_PLUGINS") in ("__all__", "1", "true")
        and "pydantic.plugin._loader" not in sys.modules):
    _stand_in = _NoPydanticPlugins("pydantic.plugin._loader")
    # a spec, so that importlib.util.find_spec() of it answers (it raises without one)
    _stand_in.__spec__ = importlib.machinery.ModuleSpec(_stand_in.__name__, None)
    sys.modules[_stand_in.__name__] = _stand_in

import typer  # noqa: E402
from typer.core import TyperGroup  # noqa: E402

from ..errors import VbiCheckError  # noqa: E402

# Typer >= 0.26 vendors its own click; its UsageError is the parent of typer.BadParameter
_UsageError = typer.BadParameter.__mro__[1]


def _check_environment() -> None:
    """``SOURCE_DATE_EPOCH`` that is not a whole number changes nothing vbicheck computes
    but would fail deep inside a library import (numpy's f2py reads it with ``int()``
    when scipy loads it; matplotlib, for a figure's metadata): it is moved aside, to
    :data:`vbicheck.report.render.INVALID_EPOCH` (child processes inherit it), and
    :func:`~vbicheck.report.render.resolve_date` refuses it where it would date a report
    (one written without ``--date``), before anything is computed."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is None or not epoch.strip():
        return
    try:
        int(epoch.strip())
    except ValueError:
        from ..report.render import INVALID_EPOCH

        os.environ[INVALID_EPOCH] = os.environ.pop("SOURCE_DATE_EPOCH")


class _Group(TyperGroup):
    """Maps vbicheck errors to ``error: ...`` and their exit status for every command."""

    def invoke(self, ctx):  # type: ignore[override]
        try:
            _check_environment()
            return super().invoke(ctx)
        except VbiCheckError as exc:
            from ..safeio import console_text

            typer.echo(f"error: {console_text(' '.join(str(exc).split()))}", err=True)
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
            message = " ".join((_case_setting(exc) or exc.format_message()).split())
            typer.echo(f"error: {message}{hint}", err=True)
            sys.exit(2)
        except typer.Abort as exc:
            if isinstance(exc.__cause__ or exc.__context__, KeyboardInterrupt):
                typer.echo("error: interrupted", err=True)
                sys.exit(130)
            typer.echo("error: aborted", err=True)
            sys.exit(1)
        except KeyboardInterrupt:
            typer.echo("error: interrupted", err=True)
            sys.exit(130)
        sys.exit(rv if isinstance(rv, int) else 0)


#: options users try on a command that has none for them, and where the setting lives
#: (click's close-match guess for ``run --speed`` was ``--prepared-by``)
_SPEEDS = "the case file's analysis.speeds (m/s) or analysis.speeds_kmh sets the speeds"
_SWEEP = " (`vbicheck sweep CASE --speeds ... --spans ...` varies speeds and spans)"
CASE_SETTINGS = {
    "speed": _SPEEDS + _SWEEP, "speeds": _SPEEDS + _SWEEP, "speeds-kmh": _SPEEDS + _SWEEP,
    "span": "the case file's bridge.span (m) sets it" + _SWEEP,
    "spans": "the case file's bridge.span (m) sets it" + _SWEEP,
    "modes": "the case file's bridge.modes sets it",
    "code": "the case file's check.codes sets them", "codes": "the case file's check.codes "
    "sets them (`vbicheck codes daf ID` evaluates one provision)",
    "effect": "the case file's check.effect sets it",
    "class": "the case file's surface.classes sets them",
    "classes": "the case file's surface.classes sets them",
    "seed": "only `vbicheck verify` takes a seed (the spectral analysis has no randomness)",
}


#: the commands that take a case file (`codes daf --code` has no case file to point to)
CASE_COMMANDS = ("run", "info", "verify", "sweep")


def _case_setting(exc: Exception) -> str:
    """For an unknown option that the case file sets: the message naming its key, in place
    of click's close-match guess; "" otherwise, or when click's guess is the same word
    (``sweep --speed``: ``--speeds``)."""
    name = getattr(exc, "option_name", None)
    ctx = getattr(exc, "ctx", None)
    if (not isinstance(name, str) or not name.startswith("--") or ctx is None
            or ctx.command.name not in CASE_COMMANDS):
        return ""
    tail = CASE_SETTINGS.get(name[2:].lower())
    stem = name[2:].lower().removesuffix("s")
    if tail is None or any(o.lstrip("-").lower().removesuffix("s") == stem
                           for o in getattr(exc, "possibilities", None) or ()):
        return ""
    return f"No such option: {name}: {tail}"


def _new_app() -> typer.Typer:
    return typer.Typer(
        cls=_Group, no_args_is_help=True, add_completion=False, pretty_exceptions_enable=False,
        rich_markup_mode=None,  # help texts carry units in [brackets]: no markup, no emoji codes
        help="Check whether design-code dynamic allowances cover the dynamic amplification "
             "of traffic on a bridge (evolutionary spectral vehicle-bridge interaction).",
    )


app = _new_app()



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
from . import vehicles as _vehicles  # noqa: E402

for _module in (_analysis, _codes, _batch, _casefiles, _validate, _vehicles, _surface):
    _module.register(app)


class _QuietPipe(io.RawIOBase):
    """A file descriptor that swallows writes once its reader has gone (EPIPE), so that
    ``vbicheck run ... | head -1`` finishes its work and exits with its own status."""

    def __init__(self, fd: int) -> None:
        super().__init__()
        self.fd = fd
        self.broken = False

    def writable(self) -> bool:
        return True

    def fileno(self) -> int:
        return self.fd

    def isatty(self) -> bool:
        return os.isatty(self.fd)

    def write(self, data) -> int:  # type: ignore[override]
        if self.broken:
            return len(data)
        try:
            return os.write(self.fd, data)
        except BrokenPipeError:
            self.broken = True
            return len(data)


def _quiet_on_closed_pipe(name: str) -> None:
    stream = getattr(sys, name)
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (tests, embedding)
        return
    wrapped = io.TextIOWrapper(io.BufferedWriter(_QuietPipe(fd)), encoding="utf-8",
                               errors="backslashreplace", line_buffering=stream.line_buffering,
                               write_through=name == "stderr")
    setattr(sys, name, wrapped)


class Terminated(SystemExit):
    """SIGTERM arrived: unwinds like an exit (``finally`` blocks stop the workers)."""


def _on_sigterm(signum, frame) -> None:  # noqa: ARG001
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # a second SIGTERM ends at once
    raise Terminated(128 + signal.SIGTERM)


def app_for(args: Sequence[str]) -> typer.Typer:
    """The app with only the command that ``args`` (the command line after the program
    name) invokes: typer builds the parameters of every command it holds, 25-30 ms of each
    start (a tenth of ``codes list``). Without a command first (``--help``, ``--version``,
    nothing) or with one it does not know, the whole app (its help and its "No such
    command" list every command)."""
    name = args[0] if args and not args[0].startswith("-") else None
    commands = [c for c in app.registered_commands
                if (c.name or typer.main.get_command_name(c.callback.__name__)) == name]
    groups = [g for g in app.registered_groups if g.name == name]
    if name is None or not (commands or groups):
        return app
    one = _new_app()
    one.registered_callback = app.registered_callback
    one.registered_commands = commands
    one.registered_groups = groups
    return one


def main() -> None:
    """Console-script entry point."""
    for name in ("stdout", "stderr"):
        _quiet_on_closed_pipe(name)
    signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        code = app_for(sys.argv[1:])(standalone_mode=True)
    except Terminated:
        typer.echo("error: terminated", err=True)
        code = 128 + signal.SIGTERM
    sys.exit(code)
