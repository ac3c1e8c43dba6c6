"""A candidate basis's ``K``, ``C`` and ``G1`` projected once for both its frequency model
and its reduction (models/modal_basis.py, ``ModeSet``): the numbers are those of
``project_onto_basis`` made anew on the same vectors (to the bit), in either order, and
neither system shares its arrays with the other. The case: the paper's platform at 4
elements a segment (462 dofs), 8 of its 10 lowest modes with their residual vectors."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import wheeliso.models.modal_basis as modal_basis
from wheeliso.models.modal_basis import mode_set, project_onto_basis
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.pipeline.stages import design_model


@pytest.fixture(scope="module")
def full() -> Any:
    return design_model(zhou_li_2012_platform())


def _anew(modes: Any, n: int) -> Any:
    """The reduction made without the set's projections (the code before)."""
    w2, V, m = modes._basis(n, True)
    return project_onto_basis(modes.system, w2, V, n_modes=m)


@pytest.mark.parametrize("frequencies_first", [True, False])
def test_both_read_one_projection_equal_to_a_new_one(full, monkeypatch,
                                                     frequencies_first: bool) -> None:
    modes = mode_set(full, 10)
    made: list[int] = []
    real = modal_basis._project

    def counting(A: Any, phi: np.ndarray) -> np.ndarray:
        made.append(phi.shape[1])
        return real(A, phi)

    monkeypatch.setattr(modal_basis, "_project", counting)
    if frequencies_first:
        fm = modes.frequency_model(8)
        red = modes.reduction(8)
    else:
        red = modes.reduction(8)
        fm = modes.frequency_model(8)
    assert len(made) == 3  # K, G1, C once, for both
    monkeypatch.setattr(modal_basis, "_project", real)
    ref = _anew(modes, 8)
    for name in ("M", "K", "C", "G1"):
        a, b, c = (np.asarray(getattr(s, name)) for s in (fm, red, ref))
        assert np.array_equal(a, c) and np.array_equal(b, c), name
        assert not np.shares_memory(a, b), name
    assert np.array_equal(red.B, ref.B) and np.array_equal(red.Cd, ref.Cd)
