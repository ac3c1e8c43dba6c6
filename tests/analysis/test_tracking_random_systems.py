"""The Campbell tracking (campbell_tracking.track) on random small gyroscopic systems
``M q'' + (C + W G) q' + K q = 0``, their modes ordered by frequency as the row solvers
order them (so a crossing or a veering permutes the matches):

* the batched step verdicts (``_unresolved_steps``) equal the single-step rule
  (``_unresolved``, checked in closed form in tests/unit/test_campbell_tracking.py) on
  every step, with the assignments those steps really have (not the identity);
* the branches track follows over a coarse grid (its finer paths solved by the same
  solver) are those a 400 times finer grid follows by plain continuity: each mode's best
  MAC above 0.9 and 0.3 above its second on every fine step (checked), the matches
  composed. That reference is independent of the tracking's rules (no cost, no
  thresholds of its own beyond those checks).

The systems: coupled (veerings), weakly gyroscopic, two decoupled blocks (exact
crossings that keep their shapes) and two blocks coupled by 1e-3..1e-1 of their stiffness
(sharp veerings); grids from rest or from -W, uniform or squashed toward their start, of
2 to 33 speeds.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.analysis import campbell_tracking as ct

KINDS = ("coupled", "weak", "blocks", "near")


def _block(rng: np.random.Generator, n: int, kind: str) -> list[np.ndarray]:
    M = np.diag(rng.uniform(0.5, 2.0, n))
    R = rng.standard_normal((n, n))
    K = R @ R.T + n * np.diag(rng.uniform(0.2, 3.0, n))
    S = rng.standard_normal((n, n))
    G = (S - S.T) * (0.05 if kind == "weak" else 1.0)
    C = rng.uniform(1e-3, 2e-2) * K / np.sqrt(np.trace(K))
    return [M, C, K, G]


def _system(rng: np.random.Generator, n: int, kind: str) -> list[np.ndarray]:
    """``M, C, K, G`` of one random system of ``n`` dofs."""
    if kind not in ("blocks", "near"):
        return _block(rng, n, kind)
    a = n // 2
    parts = [_block(rng, m, "coupled") for m in (a, n - a)]
    out = []
    for j in range(4):
        Z = np.zeros((n, n))
        Z[:a, :a], Z[a:, a:] = parts[0][j], parts[1][j]
        out.append(Z)
    if kind == "near":
        E = rng.standard_normal((n, n)) * 10 ** rng.uniform(-3, -1)
        out[2] = out[2] + (E + E.T) * np.sqrt(np.abs(np.diag(out[2])).mean())
    return out


def _solver(M: np.ndarray, C: np.ndarray, K: np.ndarray, G: np.ndarray):  # noqa: ANN202
    """A row solver (modal.RowSolver's form) of the system: its ``n`` modes of positive
    frequency, by frequency; rows ``v`` and energy-weighted rows ``(L^T v)^T``
    (``M = L L^T``) at unit norm."""
    n = M.shape[0]
    L = np.linalg.cholesky(M)
    Mi = np.linalg.inv(M)

    def solve(speeds):  # noqa: ANN001, ANN202
        w = np.atleast_1d(np.asarray(speeds, dtype=float))
        A = np.zeros((w.size, 2 * n, 2 * n))
        A[:, :n, n:] = np.eye(n)
        A[:, n:, :n] = -Mi @ K
        A[:, n:, n:] = -Mi @ C - w[:, None, None] * (Mi @ G)
        lam, vec = np.linalg.eig(A)
        order = np.argsort(np.where(lam.imag > 0, lam.imag, np.inf), axis=1,
                           kind="stable")[:, :n]
        rows = np.arange(w.size)[:, None]
        lam = lam[rows, order]
        vt = np.swapaxes(vec, 1, 2)[rows, order, :n]
        wt = vt @ L
        norm = np.linalg.norm(wt, axis=2)[:, :, None]
        return lam, vt / norm, wt / norm, np.full(w.size, n)

    return solve


def _case(seed: int, n_fine: int = 400):  # noqa: ANN202
    """One random system's solver, its fine grid and the coarse grid (every
    ``n_fine``-th fine speed, the same doubles)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 5))
    solve = _solver(*_system(rng, n, KINDS[seed % 4]))
    N = int(rng.choice([2, 3, 5, 9, 17, 33]))
    W = float(rng.uniform(1.0, 30.0))
    lo = -W if seed % 3 == 0 else 0.0
    fine = np.linspace(lo, W, (N - 1) * n_fine + 1)
    if seed % 5 == 1:  # non-uniform: squashed toward the start
        fine = lo + (W - lo) * ((fine - lo) / (W - lo)) ** 2
    return solve, fine, fine[::n_fine]


def _continued(solve, fine: np.ndarray) -> np.ndarray:  # noqa: ANN001
    """The raw mode of each branch (raw order at the first speed) at each fine speed,
    followed by the best MAC of each step, every step checked unambiguous."""
    _, _, wt, _ = solve(fine)
    n = wt.shape[1]
    mac = np.abs(np.conj(wt[:-1]) @ np.swapaxes(wt[1:], 1, 2)) ** 2
    two = np.sort(mac, axis=2)[:, :, -2:]
    assert np.all(two[:, :, 1] > 0.9) and np.all(two[:, :, 1] - two[:, :, 0] > 0.3)
    best = np.argmax(mac, axis=2)
    assert np.all(np.sort(best, axis=1) == np.arange(n))
    order = [np.arange(n)]
    for b in best:
        order.append(b[order[-1]])
    return np.array(order)


@pytest.mark.parametrize("seed", range(24))
def test_the_batched_verdicts_are_the_single_step_rule_on_random_systems(seed: int) -> None:
    solve, _, w = _case(seed, n_fine=1)
    w = np.linspace(w[0], w[-1], 9 + seed)
    lam, _, wt, _ = solve(w)
    _, mac, cost = ct._cost(lam[:-1], wt[:-1], lam[1:], wt[1:])
    cols = ct._assign(cost)
    for width in ((w[-1] - w[0]) / ct.RESOLUTION, 10 * (w[-1] - w[0])):  # wide, narrow
        got = ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w), width)
        want = [ct._unresolved((w[i], lam[i], wt[i], wt[i]),
                               (w[i + 1], lam[i + 1], wt[i + 1], wt[i + 1]), width)
                for i in range(w.size - 1)]
        assert got.tolist() == want


def test_the_random_verdicts_hold_both_verdicts_and_permuted_matches() -> None:
    # the comparison above is not vacuous: its steps are judged both ways, and some of
    # the judged steps' matches permute the modes
    seen, permuted = set(), 0
    for seed in range(24):
        solve, _, w = _case(seed, n_fine=1)
        w = np.linspace(w[0], w[-1], 9 + seed)
        lam, _, wt, _ = solve(w)
        _, mac, cost = ct._cost(lam[:-1], wt[:-1], lam[1:], wt[1:])
        cols = ct._assign(cost)
        got = ct._unresolved_steps(lam[:-1], lam[1:], mac, cols, np.diff(w),
                                   (w[-1] - w[0]) / ct.RESOLUTION)
        seen.update(got.tolist())
        permuted += int(np.any(got & np.any(cols != np.arange(lam.shape[1]), axis=1)))
    assert seen == {True, False} and permuted >= 3


@pytest.mark.parametrize("seed", range(24))
def test_tracked_branches_are_the_fine_grids_continued_branches(seed: int) -> None:
    solve, fine, w = _case(seed)
    lam, _, wt, _ = solve(w)
    perm, _ = ct.track(lam, wt, w, solve)
    assert np.array_equal(perm, _continued(solve, fine)[::400])


def test_the_random_branches_swap_and_are_refined() -> None:
    # not vacuous: among the cases above, branches change raw order (crossings and
    # veerings), and track solves speeds between the coarse ones
    swaps = solves = 0
    for seed in range(24):
        solve, _, w = _case(seed)
        lam, _, wt, _ = solve(w)
        calls: list[int] = []

        def counted(s, solve=solve, calls=calls):  # noqa: ANN001, ANN202
            calls.append(1)
            return solve(s)

        perm, _ = ct.track(lam, wt, w, counted)
        swaps += int(np.any(perm[1:] != perm[:-1]))
        solves += len(calls)
    assert swaps >= 3 and solves >= 20
