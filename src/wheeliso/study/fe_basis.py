"""The modal basis of FE designs in a batch: the nominal design's size, checked per design.

The pipeline chooses each FE design's basis (modes and their residual vectors, the static
correction) by comparing candidate reductions with the full FE model's damped
frequencies at three speeds (rest, mid-sweep, top) and with its responses at O at the
peak speeds, the smallest within ``platform.modal_basis_tolerance`` by both
(:func:`wheeliso.pipeline.analyze_design`); the full model's damped eigen-solutions are
most of an FE design's cost. A batch given a ``nominal`` design runs that check once, on
the nominal, and gives every FE design the nominal's size ``n``, checked per design: the
``n``-mode reduction's ``n_compare`` lowest damped frequencies (the nominal check's count)
against those of the next candidate size at the same three speeds, from one
eigen-solution of the larger basis, and its responses at O against the design's own full
model at its peak speeds (a few sparse complex solves,
:func:`wheeliso.analysis.basis_check.response_error`). When either error exceeds the
design's own tolerance, the design gets the pipeline's full check instead, on the
factorisation of ``K`` and the direct solves the failed check made (the same numbers, not
solved again); so does a design with nearly overdamped modes above the larger basis among
its lowest damped frequencies (:func:`wheeliso.models.overdamped.carrying`), which the
pipeline's check carries. Without a nominal, every design gets the full check. The reduced model's
sweep of the check that passed is handed on (:attr:`ReducedFE.swept`): the batch's peaks
metric reads it rather than solving that model again.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar

import numpy as np

from wheeliso.analysis.basis_check import FullSolves, response_error
from wheeliso.analysis.basis_sweep import SweptResponses
from wheeliso.design.settings import AnalysisSettings
from wheeliso.disturbance import check_disturbances
from wheeliso.errors import InputError
from wheeliso.models.damped import frequencies_at
from wheeliso.models.modal_basis import ModeSet, mode_set
from wheeliso.models.overdamped import beyond_the_modes, carried_limit, carrying
from wheeliso.models.system import SecondOrderSystem
from wheeliso.pipeline import (
    BASIS_CANDIDATES,
    basis_check_speeds,
    basis_size,
    choose_basis,
    design_model,
    speed_grid,
)
from wheeliso.spec import Design

__all__ = ["NominalBasis", "ReducedFE", "nominal_basis", "remembered_nominal_basis",
           "reduce_fe", "MAX_REMEMBERED"]


@dataclass(frozen=True)
class NominalBasis:
    """The nominal design's basis size and how many frequencies its check compared."""

    n_modes: int
    n_compare: int


@dataclass(frozen=True)
class ReducedFE:
    """An FE design's modal reduction and the check its size passed.

    ``error``: the largest relative frequency error the check found (against the next
    candidate basis, or the full FE model when ``full_check``); ``response_error``: the
    largest relative error of the responses at O against the full model's direct solves;
    ``swept``: that check's sweep of ``system`` (the peaks metric reads it).
    """

    system: SecondOrderSystem
    n_modes: int
    error: float
    full_check: bool
    response_error: float = 0.0
    swept: SweptResponses | None = None


#: Most nominal checks remembered per process (a study needs one per sweep setting).
MAX_REMEMBERED = 8
_REMEMBERED: dict[tuple[object, AnalysisSettings], Any] = {}
_T = TypeVar("_T")


def nominal_basis(nominal: Design, settings: AnalysisSettings, key: object = None
                  ) -> NominalBasis:
    """The pipeline's basis check on ``nominal`` (an FE design), remembered in this process
    for the last :data:`MAX_REMEMBERED` (key, settings) pairs, so chunks of one study sent
    to the same worker run it once. ``key`` names the nominal (a study gives its hash: a
    platform read from a deck holds arrays and cannot be hashed); without it the design
    itself is the key, and an unhashable design is checked every time."""
    if key is None:
        try:
            hash(nominal)
        except (TypeError, ValueError):
            return _nominal_basis(nominal, settings)
        key = nominal
    return _remember((key, settings), lambda: _nominal_basis(nominal, settings))


def remembered_nominal_basis(nominal: Design, settings: AnalysisSettings, key: object
                             ) -> NominalBasis | None:
    """:func:`nominal_basis` for a study's workers, or None when the nominal's own check
    fails (each design then gets the full check, and its own error); the failure is
    remembered too, so a worker does not repeat it for every chunk."""
    def check() -> NominalBasis | None:
        try:
            return _nominal_basis(nominal, settings)
        except InputError:
            return None
    return _remember((("or-none", key), settings), check)


def _remember(key: tuple[object, AnalysisSettings], compute: Callable[[], _T]) -> _T:
    if key not in _REMEMBERED:
        if len(_REMEMBERED) >= MAX_REMEMBERED:
            del _REMEMBERED[next(iter(_REMEMBERED))]  # the oldest
        _REMEMBERED[key] = compute()
    value: _T = _REMEMBERED[key]
    return value


def _nominal_basis(nominal: Design, settings: AnalysisSettings) -> NominalBasis:
    speeds = speed_grid(nominal, settings)
    n_modes, conv = basis_size(nominal, design_model(nominal), speeds)
    return NominalBasis(n_modes=n_modes, n_compare=int(conv.reference_hz.shape[1]))


def _next_size(n: int, n_dofs: int) -> int:
    bigger = [c for c in BASIS_CANDIDATES if c > n]
    return min(bigger[0] if bigger else n + 8, n_dofs)


def _full(design: Design, full: SecondOrderSystem, speeds: np.ndarray,
          solves: FullSolves | None = None, modes: ModeSet | None = None) -> ReducedFE:
    """The pipeline's full check, with the full solves and the factorisation of ``K`` the
    per-design check made already."""
    basis = choose_basis(design, full, speeds, solves=solves,
                         stiffness=None if modes is None else modes.stiffness)
    conv = basis.convergence
    err = float(conv.max_error()[conv.n_modes.index(basis.n_modes)])
    return ReducedFE(basis.system, basis.n_modes, err, full_check=True,
                     response_error=basis.response.error, swept=basis.swept)


def _carried(modes: ModeSet, k: int, rayleigh: tuple[float, float]) -> bool:
    """Whether :func:`~wheeliso.models.overdamped.carrying` would grow ``modes`` for the
    ``k`` lowest damped frequencies (damped as ``rayleigh`` says), by its count
    (:func:`~wheeliso.models.overdamped.beyond_the_modes`) without solving the grown set:
    the full check that follows solves its own mode set and does not read it. Where
    ``carrying`` refuses (more modes to carry than its check verifies), its refusal."""
    pair = (float(rayleigh[0]), float(rayleigh[1]))
    got = beyond_the_modes(modes.system, modes.w2, k, pair)
    if got is None:
        return False
    if got.needed > carried_limit(modes)[1]:
        carrying(modes, k, pair, ())  # raises its one-line refusal
    return True


def reduce_fe(design: Design, full: SecondOrderSystem, speeds: np.ndarray,
              nominal: NominalBasis | None) -> ReducedFE:
    """The reduction of ``full`` (the FE model of ``design``) the batch analyses."""
    if nominal is None or nominal.n_modes >= full.n_dofs:
        return _full(design, full, speeds)
    assert design.platform is not None
    n = nominal.n_modes
    modes = mode_set(full, _next_size(n, full.n_dofs))
    k = min(nominal.n_compare, n)
    # nearly overdamped modes above both sizes among the k lowest damped frequencies: no
    # comparison of the two sees them; the full check carries them (or the refusal)
    if _carried(modes, k, design.platform.rayleigh):
        return _full(design, full, speeds, modes=modes)
    small = modes.reduction(n)
    big = modes.frequency_model(modes.phi.shape[1])  # its frequencies only
    check = basis_check_speeds(speeds)
    try:  # the three speeds' first-order forms at once (the same eigenvalues, batched)
        ref = frequencies_at(big, check, k)
        err = float(np.max(np.abs(frequencies_at(small, check, k) - ref) / ref))
    except InputError:  # fewer oscillatory modes than the nominal's: the full check
        err = np.inf
    tol = design.platform.modal_tolerance
    if err > tol:
        return _full(design, full, speeds, modes=modes)
    solves = FullSolves(full)  # against the direct solves only: no accurate solve made
    resp, _ = response_error(small, solves, design.wheel,
                             check_disturbances(design.disturbances), speeds,
                             design.wheel.abs_speed_range)
    if resp > tol:
        return _full(design, full, speeds, solves, modes)
    return ReducedFE(small, n, err, full_check=False, response_error=resp, swept=solves.swept)
