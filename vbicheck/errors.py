"""The vbicheck error hierarchy.

Every error a user can cause subclasses :class:`VbiCheckError` and also the
matching builtin, so that library users can catch ``ValueError`` as usual.
The CLI maps these to a one-line ``error: ...`` message and an exit status in
one place (:mod:`vbicheck.cli`); anything else is a bug and keeps its
traceback.
"""

from __future__ import annotations


class VbiCheckError(Exception):
    """Base class of all errors vbicheck raises on purpose."""

    exit_code = 2


class InputError(VbiCheckError, ValueError):
    """A case file, option or argument is not acceptable.

    The message names the field, the value and what is allowed.
    """


class CaseFileError(InputError):
    """A case file cannot be read or does not follow the schema."""

    def __init__(self, path: str, message: str) -> None:
        self.path = path
        self.detail = message
        super().__init__(f"{path}: {message}" if path else message)


class ProvisionError(InputError):
    """A code-provision file is malformed, or an id is unknown."""


class NotApplicableError(VbiCheckError, ValueError):
    """A provision is evaluated outside its valid range."""


class PhysicsError(InputError):
    """Physical preconditions of the core numerics are violated."""


class RenderError(VbiCheckError, RuntimeError):
    """A report cannot be rendered (for example WeasyPrint cannot load Pango)."""
