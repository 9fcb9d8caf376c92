"""The one-line messages of case files: :mod:`vbicheck.messages` (shared with the
provision files since the two formatters became one), under the name the case modules
have always imported."""

from __future__ import annotations

from ..messages import Vocabulary, location, meant, one_line, one_line_error, show, toml_error

__all__ = ["Vocabulary", "location", "meant", "one_line", "one_line_error", "show",
           "toml_error"]
