"""Shared fixtures: the bundled examples and their (cached) analyses."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


@pytest.fixture(scope="session")
def examples_dir() -> Path:
    return EXAMPLES


@pytest.fixture(scope="session")
def example2_result():
    """vbicheck run on the paper's Example 2 with the paper's settings (computed once)."""
    from vbicheck.case import load_case
    from vbicheck.workflow import run_case

    return run_case(load_case(EXAMPLES / "paper-example-2.toml"))
