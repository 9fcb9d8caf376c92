"""Small dense linear algebra in numpy alone (the light commands need no scipy).

* :func:`eigh`: the generalised symmetric-definite eigenproblem ``K v = w2 M v`` by
  the Cholesky transform ``M = L L^T``, ``(L^-1 K L^-T) y = w2 y``, ``v = L^-T y``
  (Golub & Van Loan, *Matrix Computations*, 4th ed., Sec. 8.7.2): eigenvalues
  ascending, eigenvectors M-orthonormal, as ``scipy.linalg.eigh(K, M)`` returns them.
* :func:`lowest_modes`: the lowest modes of a stiff pencil (a finite-element beam) by
  the dense analogue of shift-invert about 0: the Cholesky factor of K, not M, so that
  the *largest* eigenvalues ``1/w2`` of ``L_K^-1 M L_K^-T`` are computed, each to
  round-off relative to itself (the smallest ``w2`` of ``L_M^-1 K L_M^-T`` would carry
  an absolute error of round-off times the largest).
"""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np

_BLAS = None


def sorted_unique(values) -> np.ndarray:
    """The distinct values, ascending (``np.unique`` without its import of ``numpy.ma``,
    some 20-35 ms that ``info`` and ``run`` need not pay)."""
    a = np.sort(np.asarray(values).ravel())
    if a.size < 2:
        return a
    return a[np.concatenate(([True], a[1:] != a[:-1]))]


def unique_groups(values) -> tuple[np.ndarray, np.ndarray]:
    """``np.unique(values, return_index=True, return_inverse=True)[1:]`` for a 1-D array:
    the index of each distinct value's first occurrence (by value) and, for every entry,
    which distinct value it is."""
    a = np.asarray(values).ravel()
    order = np.argsort(a, kind="stable")
    s = a[order]
    new = np.concatenate(([True], s[1:] != s[:-1])) if a.size else np.zeros(0, dtype=bool)
    which = np.empty(a.size, dtype=int)
    which[order] = np.cumsum(new) - 1
    return order[new], which


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the block in one BLAS thread (threadpoolctl).

    The crossing's matrix products are small (tens of states by a few hundred
    frequencies); OpenBLAS's threads cost more in start-up and spinning than they
    save there (benchmarks/bench_analysis.py: about 1.5x the CPU time with two
    threads on two cores), and batch work runs one analysis per core anyway.
    """
    # threadpoolctl's limit is process-wide, and OpenBLAS did not take it back when the
    # limits of analyses in several threads were restored (it stayed at one thread for the
    # whole process): only the main thread limits; an analysis in another thread (a
    # program embedding vbicheck) runs with the BLAS as it finds it
    if not _limits_blas():
        yield
        return
    with _blas_controller().limit(limits=1, user_api="blas"):
        yield


def _limits_blas() -> bool:
    """Whether :func:`one_blas_thread` limits the BLAS in this thread (the main one only)."""
    return threading.current_thread() is threading.main_thread()


def prepare_blas_limit() -> None:
    """Make what :func:`one_blas_thread` will use in this thread now (importing
    threadpoolctl and finding the BLAS libraries costs about 10 ms): before a fork, so that
    the child inherits it instead of making it again."""
    if _limits_blas():
        _blas_controller()


def _blas_controller():
    """The process's threadpoolctl ``ThreadpoolController``, made on first use."""
    global _BLAS
    if _BLAS is None:
        from threadpoolctl import ThreadpoolController

        _BLAS = ThreadpoolController()
    return _BLAS


def _lower_inverse(L: np.ndarray) -> np.ndarray:
    """``L^-1`` of a lower-triangular ``L`` (a solve with the identity)."""
    return np.linalg.solve(L, np.eye(L.shape[0]))


def eigh(a: np.ndarray, b: np.ndarray, eigvals_only: bool = False):
    """Eigenvalues (ascending) and M-orthonormal eigenvectors (columns) of ``a v = w b v``.

    ``a`` symmetric, ``b`` symmetric positive definite (a mass matrix). Returns the
    eigenvalues alone when ``eigvals_only``.
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    Linv = _lower_inverse(np.linalg.cholesky(b))
    c = Linv @ a @ Linv.T
    c = 0.5 * (c + c.T)
    if eigvals_only:
        return np.linalg.eigvalsh(c)
    w, y = np.linalg.eigh(c)
    return w, Linv.T @ y


def lowest_modes(k: np.ndarray, m: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``count`` lowest eigenpairs of ``k v = w2 m v`` (both symmetric positive
    definite): ``w2`` ascending and M-orthonormal vectors (columns)."""
    k = np.asarray(k, dtype=float)
    m = np.asarray(m, dtype=float)
    Linv = _lower_inverse(np.linalg.cholesky(k))
    c = Linv @ m @ Linv.T
    c = 0.5 * (c + c.T)
    mu, y = np.linalg.eigh(c)  # ascending: the largest mu are the lowest modes
    mu, y = mu[::-1][:count], y[:, ::-1][:, :count]
    v = Linv.T @ y
    # v^T m v = y^T c y / ... : normalise to unit modal mass explicitly
    v = v / np.sqrt(np.einsum("ij,ij->j", v, m @ v))
    return 1.0 / mu, v


def block_diag(*blocks: np.ndarray) -> np.ndarray:
    """The block-diagonal matrix of 2-D ``blocks`` (rectangular ones too), as
    ``scipy.linalg.block_diag`` builds it from 2-D arrays."""
    mats = [np.atleast_2d(np.asarray(b, dtype=float)) for b in blocks]
    rows = sum(m.shape[0] for m in mats)
    cols = sum(m.shape[1] for m in mats)
    out = np.zeros((rows, cols))
    r = c = 0
    for m in mats:
        out[r : r + m.shape[0], c : c + m.shape[1]] = m
        r, c = r + m.shape[0], c + m.shape[1]
    return out
