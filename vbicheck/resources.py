"""Locate the packaged data folders (``codes/``, ``templates/`` and ``vehicles/``).

In an installed wheel they live in ``vbicheck/_data``; in a checkout (or an
editable install) they are the top-level folders beside the package.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def data_dir(name: str) -> Path:
    """Return the folder ``name`` ("codes", "templates" or "vehicles") of the installation."""
    for candidate in (_PACKAGE / "_data" / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"vbicheck data folder {name!r} not found next to {_PACKAGE}")


def case_schema_file() -> Path:
    """The JSON Schema of case files as generated from the case models and shipped in the
    package (``vbicheck schema`` prints it without building the models; a test keeps it
    equal to :func:`vbicheck.case.json_schema`; regenerate with ``python -m vbicheck.case``)."""
    return _PACKAGE / "case" / "case.schema.json"


def codes_dir() -> Path:
    """Folder of the shipped code-provision files."""
    return data_dir("codes")


def shipped_provision_files() -> dict[str, Path]:
    """The shipped provision files by id, sorted by id. A provision's id is its file name
    (the loader enforces it, and ``tests/test_provisions_loading.py`` reads every shipped
    file), so a command that names a few of them lists the folder instead of parsing it.
    Listed once per process: the folder is part of the installation (a file added to it
    while a process runs is seen by ``load_provisions``, which reads it whole, and by the
    next process)."""
    return dict(_provision_files(codes_dir()))


@lru_cache(maxsize=1)
def _provision_files(folder: Path) -> tuple[tuple[str, Path], ...]:
    return tuple(sorted((f.stem, f) for f in folder.rglob("*.toml")))


def templates_dir() -> Path:
    """Folder of the shipped Jinja2 report templates."""
    return data_dir("templates")


def vehicles_dir() -> Path:
    """Folder of the shipped library of published vehicle models."""
    return data_dir("vehicles")
