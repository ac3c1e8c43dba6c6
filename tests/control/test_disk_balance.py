"""The disk margin balances only the frequencies that can hold its peak
(control/laws/margins._balanced_peaks): the same margin and frequency as balancing every
frequency (the rule before issue 28, written out here as the reference)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from wheeliso.control.laws.margins import disk_margin_from_sensitivity


def _every_frequency(S: np.ndarray) -> tuple[float, int]:
    M = S - 0.5 * np.eye(S.shape[1])[None]
    scale = np.empty(M.shape[:2])
    for j, m in enumerate(M):
        _, (scale[j], _) = scipy.linalg.matrix_balance(np.abs(m), permute=False,
                                                       separate=True)
    bal = M / scale[:, :, None] * scale[:, None, :]
    peak = np.minimum(np.linalg.svd(M, compute_uv=False)[:, 0],
                      np.linalg.svd(bal, compute_uv=False)[:, 0])
    j = int(np.argmax(peak))
    return float(1.0 / peak[j]), j


@pytest.mark.parametrize("seed", range(6))
def test_pruned_balancing_gives_the_peak_of_balancing_everywhere(seed):
    rng = np.random.default_rng(seed)
    k, n = 2 + seed % 3, 200
    # badly scaled sensitivities (balancing lowers their norms) with a resonance-like peak
    D = np.diag(10.0 ** rng.uniform(-3, 3, k))
    base = rng.normal(size=(n, k, k)) + 1j * rng.normal(size=(n, k, k))
    bump = 1.0 + 20.0 * np.exp(-((np.arange(n) - rng.integers(n)) / 5.0) ** 2)
    S = D @ (base * bump[:, None, None]) @ np.linalg.inv(D)
    assert disk_margin_from_sensitivity(S) == _every_frequency(S)


def test_equal_plain_norms_keep_the_first_frequency():
    S = np.tile(np.array([[1.0, 1e3], [1e-3, 2.0]], dtype=complex), (5, 1, 1))
    assert disk_margin_from_sensitivity(S) == _every_frequency(S)
    assert disk_margin_from_sensitivity(S)[1] == 0
