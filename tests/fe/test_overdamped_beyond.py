"""Nearly overdamped modes far above the basis among the lowest damped frequencies.

With Rayleigh damping ``C = aa M + bb K`` a mode's damping ratio ``zeta = aa / 2 omega +
bb omega / 2`` nears 1 as ``omega`` nears ``2 / bb`` (3183 Hz at ``bb = 1e-4 s``), so its
damped frequency ``omega (1 - zeta^2)^1/2`` falls back towards 0 there. On a platform of
many equal long folds (7 beams of 20 segments, 5 and 10 mm, one element each: 804 dofs,
the smallest of these found to show it) the seventh lowest damped frequency at rest is
then a mode at 3107 Hz undamped (zeta 0.977, 675 Hz damped), the 41st, above the 40
lowest modes the pipeline's candidate bases were cut from. Before, the check's reference
(ARPACK's eigenvalues nearest 0) missed that mode and passed 8 modes, whose seventh
frequency is 947 Hz. Now the pipeline counts such modes from the eigenvalues
(models/overdamped.py, ``beyond_the_modes``: Sylvester's inertia) and takes every mode
below ``2 / bb`` (41 here), or refuses the design in one line naming
``platform.rayleigh_beta_s`` where its reference could not verify that many.

The references: LAPACK's ``eigh`` of the dense ``(K, M)`` with the closed-form damped
frequency of a proportionally damped mode (fast), and LAPACK's ``eigvals`` of the dense
first-order form, which assumes nothing of the damping (slow). The 25-beam design of
docs/fe.md (95,856 dofs) failed the same way after 709 s.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.linalg as sla

from long_folds import long_folds
from wheeliso.design.settings import AnalysisSettings
from wheeliso.errors import InputError
from wheeliso.io.designfile.config import parse_design
from wheeliso.models.modal_basis import mode_set, oscillatory
from wheeliso.models.overdamped import beyond_the_modes, modes_below
from wheeliso.pipeline import choose_basis, speed_grid
from wheeliso.pipeline.stages import design_model
from wheeliso.spec import Design

RAYLEIGH = (1e-4, 1e-4)  # the example's aa [1/s], bb [s]


def _design(n_beams: int = 7, n_segments: int = 20, eps: int = 1) -> Design:
    """The three-fold example with ``n_beams`` long folds (tests/long_folds.py)."""
    return parse_design(long_folds(n_beams, n_segments, eps))[0]


@pytest.fixture(scope="module")
def case() -> tuple[Design, Any, np.ndarray]:
    design = _design()
    full = design_model(design)
    w2 = sla.eigh(full.dense().K, full.dense().M, eigvals_only=True)
    return design, full, w2


def _damped_at_rest(w2: np.ndarray, aa: float, bb: float) -> np.ndarray:
    """Damped frequency [Hz] of each proportionally damped mode, NaN where overdamped:
    the roots of ``lambda^2 + (aa + bb omega^2) lambda + omega^2 = 0``."""
    w = np.sqrt(w2)
    zeta = aa / (2 * w) + bb * w / 2
    return np.where(zeta < 0.999, w * np.sqrt(np.abs(1 - zeta**2)), np.nan) / (2 * np.pi)


def test_the_seventh_damped_frequency_lies_above_the_forty_lowest_modes(case) -> None:
    design, full, w2 = case
    assert design.platform is not None
    aa, bb = design.platform.rayleigh
    fd = _damped_at_rest(w2, aa, bb)
    seventh = int(np.argsort(np.nan_to_num(fd, nan=np.inf), kind="stable")[6])
    assert seventh >= 40  # the mode of the seventh frequency is not among the 40 lowest
    own = np.sort(fd[:40][~np.isnan(fd[:40])])[6]  # the 40 modes' own seventh
    beyond = np.flatnonzero(fd[40:] < own)  # above the 40, damped frequency below it
    modes = mode_set(full, 40)
    got = beyond_the_modes(full, modes.w2, 7, RAYLEIGH)
    assert got is not None
    assert got.count == beyond.size
    assert got.top_hz == pytest.approx(own, rel=1e-9)  # both from omega exactly
    # the inertia count: the modes below a shift, as LAPACK's eigenvalues say. Each shift
    # lies in the widest gap of the eigenvalues near lo, hi and 2000 Hz (lo is the 40th
    # eigenvalue itself, where the count would be round-off's): half a gap from either
    # neighbour, far beyond both solvers' error
    w2 = np.sort(w2)
    for hz in (got.lo_hz, got.hi_hz, 2000.0):
        k = int(np.searchsorted(w2, (2 * np.pi * hz) ** 2))
        near = np.arange(max(k - 3, 1), min(k + 4, w2.size))
        k = int(near[np.argmax((w2[near] - w2[near - 1]) / w2[near])])
        assert (w2[k] - w2[k - 1]) / w2[k] > 1e-6  # a gap, not a cluster
        assert modes_below(full, 0.5 * (w2[k - 1] + w2[k])) == k



def test_a_damping_other_than_rayleighs_is_not_counted_this_way(case) -> None:
    # the closed form holds for C = aa M + bb K only: a damper on one dof (a fifth of the
    # diagonal's mean) is not Rayleigh's, and nothing is counted (the check as before)
    _, full, _ = case
    C = full.C.tocsr(copy=True) if hasattr(full.C, "tocsr") else full.C.copy()
    C[10, 10] += 0.2 * abs(C.diagonal()).mean()
    modes = mode_set(full, 40)
    assert beyond_the_modes(full.with_damping(C), modes.w2, 7, RAYLEIGH) is None
    assert beyond_the_modes(full, modes.w2, 7, RAYLEIGH) is not None

def test_the_pipeline_takes_every_mode_below_the_overdamped_bound(case) -> None:
    # fails on the code before: 8 modes, their seventh damped frequency 947 Hz
    design, full, w2 = case
    assert design.platform is not None
    aa, bb = design.platform.rayleigh
    fd = _damped_at_rest(w2, aa, bb)
    exact = np.sort(fd[~np.isnan(fd)])
    chosen = choose_basis(design, full, speed_grid(design, AnalysisSettings()))
    assert chosen.n_modes == exact.size == 41  # every oscillatory mode: all below 2 / bb
    red = np.linalg.eigvals(chosen.system.state_matrices(0.0)[0])
    got = np.sort(red.imag[oscillatory(red)])[:7] / (2 * np.pi)
    # the check's tolerance 1e-4; the basis holds these modes exactly (1e-8 measured)
    assert got == pytest.approx(exact[:7], rel=1e-6)


def test_where_the_check_cannot_verify_that_many_it_refuses_early_in_one_line(
        case, monkeypatch) -> None:
    # a reference of at most 60 vectors (8 loads x 3 blocks: 36 modes) cannot hold the 41
    design, full, _ = case
    import wheeliso.models.overdamped as overdamped
    import wheeliso.pipeline.platform as platform

    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("a candidate basis was tried")

    monkeypatch.setattr(platform, "select_basis", never)
    monkeypatch.setattr(overdamped, "REFERENCE_MAX_VECTORS", 60)
    with pytest.raises(InputError, match=r"^platform\.rayleigh_beta_s = 0\.0001: 1 nearly "
                                         r"overdamped mode above the 40 lowest .* every one "
                                         r"of the 41 modes below 3180 Hz; the basis check "
                                         r"verifies at most 36 .*; allowed: ") as exc:
        choose_basis(design, full, speed_grid(design, AnalysisSettings()))
    assert "\n" not in str(exc.value)


def test_a_platform_whose_seventh_frequency_is_in_its_forty_modes_is_not_refused() -> None:
    # three such beams, meshed 2: the seventh damped frequency at rest (688.55 Hz, zeta
    # 0.975, by the dense first-order form) is the 21st mode's, among the 40 lowest, so
    # the candidates of 24 modes and more carry it and the check goes on to them
    design = _design(n_beams=3, eps=2)
    full = design_model(design)
    modes = mode_set(full, 40)
    assert beyond_the_modes(full, modes.w2, 7, RAYLEIGH) is None


@pytest.mark.slow
def test_the_smallest_candidate_that_carries_it_is_chosen() -> None:
    design = _design(n_beams=3, eps=2)
    full = design_model(design)
    chosen = choose_basis(design, full, speed_grid(design, AnalysisSettings()))
    assert chosen.n_modes == 24  # the smallest candidate holding the 21st mode


@pytest.mark.slow
def test_what_the_pipeline_reports_is_the_full_models_lowest_frequencies(case) -> None:
    # the reference: every eigenvalue of the dense first-order form (LAPACK), no
    # assumption on the damping, at rest and at the top of the sweep; fails on the code
    # before (8 modes chosen, their seventh damped frequency 947 Hz against 675.47 Hz)
    design, full, _ = case
    speeds = speed_grid(design, AnalysisSettings())
    chosen = choose_basis(design, full, speeds)
    for speed in (0.0, speeds[-1]):
        lam = np.linalg.eigvals(full.dense().state_matrices(speed)[0])
        exact = np.sort(lam.imag[oscillatory(lam)])[:7] / (2 * np.pi)
        red = np.linalg.eigvals(chosen.system.state_matrices(speed)[0])
        got = np.sort(red.imag[oscillatory(red)])[:7] / (2 * np.pi)
        assert got == pytest.approx(exact, rel=1e-4)  # the check's tolerance
        assert exact[6] == pytest.approx(675.466, abs=1e-3)  # at the top speed too
