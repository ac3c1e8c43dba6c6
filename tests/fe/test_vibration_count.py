"""The pipeline's look at the largest candidate basis (pipeline/platform.py): how many
vibration modes it has at rest and which are the wheel's own, which set how many
frequencies the basis check compares. The look reads only the eigenvalues of the
first-order form of the basis's projected ``K`` and ``C`` where that is all it needs; the
reference here is the definition it replaces, :func:`wheeliso.analysis.modal.modal` on
the whole reduction (eigenvectors, every map, the types), on a mode set of its own. Counts
are integers: they must be equal, on light and heavy Rayleigh damping (few vibration
modes, or the lowest overdamped), a root slow enough to be a rigid-body motion (the
eigenvectors are read, :func:`~wheeliso.analysis.modal.rigid_body`) and a two-body wheel
(its own modes typed)."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.analysis.modal import RIGID_MODE_HZ, is_wheel_mode, modal
from wheeliso.fe.model import wheel_on_platform
from wheeliso.models.modal_basis import mode_set
from wheeliso.papers.zhou_li_2012 import zhou_li_2012_platform
from wheeliso.papers.zhou_li_2012.designs import paper_bearing
from wheeliso.pipeline.platform import _vibration_modes_at_rest

DESIGN = zhou_li_2012_platform()


def _model(rayleigh: tuple[float, float] | None = None, *,
           two_body: bool = False):  # type: ignore[no-untyped-def]
    pd = DESIGN.platform
    assert pd is not None
    wheel = DESIGN.wheel.with_bearing(paper_bearing(DESIGN.wheel.flywheel)) if two_body \
        else DESIGN.wheel
    return wheel_on_platform(pd.platform.with_elements_per_segment(2), wheel, h_AF=pd.h_AF,
                             h_AO=pd.h_AO, rayleigh=rayleigh or pd.rayleigh)


@pytest.mark.parametrize(("rayleigh", "two_body", "count"), [
    (None, False, 34),  # the paper's damping
    ((0.0, 3e-3), False, 6),  # few vibrate
    ((0.0, 3e-2), False, 3),
    ((300.0, 1e-4), False, 28),  # the lowest overdamped
    ((1e5, 1e-4), False, None),  # slow real roots, below RIGID_MODE_HZ
    (None, True, None),  # a two-body wheel
])
def test_the_count_and_the_wheel_modes_are_modal_s(
        rayleigh: tuple[float, float] | None, two_body: bool, count: int | None) -> None:
    full = _model(rayleigh, two_body=two_body)
    m = min(40, full.n_dofs)
    probe = modal(mode_set(full, m).reduction(m), 0.0)
    want = (probe.eigenvalues.size, [i for i, t in enumerate(probe.types) if is_wheel_mode(t)])
    assert _vibration_modes_at_rest(mode_set(full, m)) == want
    if count is not None:  # the cases do what they are named for
        assert want == (count, [])
    if two_body:
        assert want[1]


def test_a_slow_root_takes_the_eigenvectors() -> None:
    """The case above that reads the eigenvectors does have a root below RIGID_MODE_HZ."""
    ms = mode_set(_model((1e5, 1e-4)), 40)
    lam = np.linalg.eigvals(ms.frequency_model(40).state_matrices(0.0)[0])
    assert np.abs(lam).min() < 2 * np.pi * RIGID_MODE_HZ
