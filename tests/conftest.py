"""Shared fixtures: the bundled examples and their (cached) analyses."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

# The command's environment: `vbicheck` asks for one BLAS thread before numpy loads
# (vbicheck.cli), and so does the suite, before any test module imports numpy. An analysis
# outside the main thread (a Dask worker's, which core.linalg.one_blas_thread leaves as it
# finds the BLAS) then sums its products as one in the main thread does: run alone,
# tests/test_review.py's Dask review differed from the serial one in the last bit of a DAF
# (a limit set at run time with threadpoolctl did not change that; these variables do).
# The test of how the limits are restored starts its fresh interpreter without them.
if "numpy" not in sys.modules:
    for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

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
