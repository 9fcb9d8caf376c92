"""The maxima of sampled histories (``amplification.peaks``, every row at once).

Closed form: the parabola through the largest sample and its neighbours is exact for a
sampled parabola. Invariants: each row of ``peaks`` is the one-row ``peak`` of that row;
no parabola at an end, next to a jump or over masked samples.
"""

from __future__ import annotations

import numpy as np
import pytest

from vbicheck.core.amplification import peak, peaks


def test_a_sampled_parabola_gives_its_vertex():
    x = np.arange(10.0)
    # vertex 3.0 at x = 4.37, between the samples 4 and 5
    best, k = peaks(np.stack([3.0 - 2.0 * (x - 4.37) ** 2, 1.0 - (x - 6.8) ** 2]))
    assert best == pytest.approx([3.0, 1.0], rel=1e-13)  # round-off of the samples only
    assert list(k) == [4, 7]


def _one_row(v, mask=None, jumps=None):
    """The rule for one history written out sample by sample (the reference)."""
    v = [(x if mask is None or mask[i] else -np.inf) for i, x in enumerate(v)]
    k = max(range(len(v)), key=lambda i: (v[i], -i))  # the first of equal maxima
    a, b, c = (v[k - 1] if k > 0 else None), v[k], (v[k + 1] if k + 1 < len(v) else None)
    near_jump = jumps is not None and any(abs(j - k) <= 1 for j in jumps)
    if a is None or c is None or near_jump or not (np.isfinite(a) and np.isfinite(c)):
        return b, k
    denom = a - 2 * b + c
    return (b - (a - c) ** 2 / (8.0 * denom) if denom < 0 else b), k


def test_each_row_follows_the_one_history_rule():
    rng = np.random.default_rng(7)
    values = rng.standard_normal((12, 40)).cumsum(axis=1)
    mask = rng.random((12, 40)) > 0.2
    jumps = np.array([5, 17, 30])
    jumpy = np.arange(12) % 3 == 0
    # rows 0 (jumps) and 1 (none) peak at sample 16, next to the jump at 17
    values[:2, 16] = 100.0
    mask[:2, 15:18] = True
    best, k = peaks(values, mask, jumps, jumpy)
    assert best[0] == 100.0 and best[1] > 100.0
    one = [peak(values[i], mask[i], jumps if jumpy[i] else None) for i in range(12)]
    for i in range(12):
        b, j = _one_row(values[i], mask[i], jumps if jumpy[i] else None)
        assert best[i] == pytest.approx(b, rel=1e-15, abs=0) and k[i] == j
        assert one[i] == (best[i], k[i])  # the one-row form is the same function


def test_no_parabola_at_an_end_next_to_a_jump_or_beside_a_masked_sample():
    v = np.array([[5.0, 4.0, 1.0, 0.0, 0.0],     # largest at the start
                  [0.0, 1.0, 2.0, 3.0, 4.5],      # largest at the end
                  [0.0, 2.0, 3.0, 2.5, 0.0],      # a jump at sample 3
                  [0.0, 2.0, 3.0, 2.5, 0.0]])     # sample 3 masked
    mask = np.ones_like(v, dtype=bool)
    mask[3, 3] = False
    best, k = peaks(v, mask, np.array([3]), np.array([False, False, True, False]))
    assert list(best) == [5.0, 4.5, 3.0, 3.0] and list(k) == [0, 4, 2, 2]
    # the same third row without the jump is refined above its largest sample
    assert peaks(v[2:3])[0][0] > 3.0


def test_masked_samples_never_count():
    v = np.array([[0.0, 9.0, 1.0, 2.0, 1.5, 0.0]])
    mask = np.array([[True, False, True, True, True, True]])
    best, k = peaks(v, mask)
    assert k[0] == 3 and 2.0 < best[0] < 2.1
