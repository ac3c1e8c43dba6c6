"""The clipped run-up's right-hand side and Jacobian (control.limits.clipped_rhs).

Independent reference: the formula written out with full matrices,
``f = (A0 + W A1 + W' Aa) X + B u + B_va (clip(Va) - Va)``, ``Va = (V0 + W V1) X + Vu u``,
on a random model whose speed terms reach rows that are one run (slices) and rows that
are not, with a voltage feed-through ``Vu`` and a speed-dependent ``V1`` (the paths the
paper's laws do not take). The stacked product sums in another order, so the two agree to
round-off (1e-13 of the terms' size), not to the bit. Where no actuator is clipped the
correction is skipped: the clipped run's value is then the linear run's to the bit.
"""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso.control.limits.clipped import MAX_SOLVER_EVALUATIONS
from wheeliso.control.limits.clipped_model import ClippedModel
from wheeliso.control.limits.clipped_rhs import dynamics
from wheeliso.errors import InputError

NS, K, M = 10, 3, 2
LIMIT = 1.0


class _Inputs:
    """``one(t)`` of a run-up: ``W``, ``W'`` and ``u`` at time ``t`` (any smooth law)."""

    def one(self, tk: float) -> tuple[float, float, np.ndarray]:
        return 50.0 + 3.0 * tk, 3.0, np.array([np.cos(7.0 * tk), np.sin(5.0 * tk)])


def _model(seed: int = 0, *, feedthrough: bool = True) -> ClippedModel:
    rng = np.random.default_rng(seed)
    A0 = rng.standard_normal((NS, NS))
    A1, Aa, V1 = np.zeros((NS, NS)), np.zeros((NS, NS)), np.zeros((K, NS))
    A1[[2, 3, 4]] = rng.standard_normal((3, NS))  # one run of rows: a slice
    Aa[[1, 5, 8]] = rng.standard_normal((3, NS))  # rows apart: an index
    V1[[0, 2]] = 0.01 * rng.standard_normal((2, NS))
    z = np.zeros((1, NS))
    return ClippedModel(
        A0=A0, A1=A1, Aa=Aa, B=rng.standard_normal((NS, M)), C0=z, C1=z, Ca=z,
        D=np.zeros((1, M)), Dva=np.zeros((1, K)), V0=rng.standard_normal((K, NS)), V1=V1,
        Vu=rng.standard_normal((K, M)) if feedthrough else np.zeros((K, M)),
        Bva=rng.standard_normal((NS, K)), Bwin=np.zeros((NS, K)), work=np.zeros((K, NS)),
        outputs=("Fx_out",))


def _plain(mod: ClippedModel, tk: float, x: np.ndarray, limit: float
           ) -> tuple[np.ndarray, np.ndarray]:
    W, a, u = _Inputs().one(tk)
    va = (mod.V0 + W * mod.V1) @ x + mod.Vu @ u
    f = (mod.A0 + W * mod.A1 + a * mod.Aa) @ x + mod.B @ u
    return f + mod.Bva @ (np.clip(va, -limit, limit) - va), va


def _state(mod: ClippedModel, tk: float, target: np.ndarray) -> np.ndarray:
    """A state whose commanded voltages at ``tk`` are ``target`` (least squares)."""
    W, _, u = _Inputs().one(tk)
    return np.linalg.lstsq(mod.V0 + W * mod.V1, target - mod.Vu @ u, rcond=None)[0]


@pytest.mark.parametrize("feedthrough", [True, False])
@pytest.mark.parametrize("volts", [[0.2, -0.5, 0.9],     # none clipped
                                   [1.7, 0.1, -0.3],     # one above the limit
                                   [0.3, -2.5, 0.0],     # one below it only
                                   [3.0, -3.0, 1.5]])    # all
def test_rhs_is_the_formula_written_out(volts, feedthrough):
    mod = _model(feedthrough=feedthrough)
    tk = 0.37
    x = _state(mod, tk, np.array(volts))
    want, va = _plain(mod, tk, x, LIMIT)
    assert np.allclose(va, volts, atol=1e-9)
    clipped, _, _ = dynamics(mod, _Inputs(), LIMIT, MAX_SOLVER_EVALUATIONS)  # type: ignore[arg-type]
    linear, _, _ = dynamics(mod, _Inputs(), float("inf"), MAX_SOLVER_EVALUATIONS)  # type: ignore[arg-type]
    got = clipped(tk, x)
    scale = np.abs(mod.A0).sum(axis=1) * np.abs(x).max() + np.abs(want)
    assert np.all(np.abs(got - want) <= 1e-13 * scale)
    lin = linear(tk, x)
    if np.all(np.abs(np.asarray(volts)) <= LIMIT):
        assert got.tobytes() == lin.tobytes()  # the correction skipped, not merely small
    else:  # the correction is applied: the clipped value moved by it
        moved = mod.Bva @ (np.clip(va, -LIMIT, LIMIT) - va)
        assert np.allclose(got - lin, moved, rtol=1e-9, atol=1e-12 * scale.max())


def test_each_call_returns_a_new_array_and_the_jacobian_cuts_the_clipped_channels():
    mod = _model(1)
    rhs, jac, count = dynamics(mod, _Inputs(), LIMIT, MAX_SOLVER_EVALUATIONS)  # type: ignore[arg-type]
    x1 = _state(mod, 0.1, np.array([2.0, 0.0, 0.5]))
    first = rhs(0.1, x1)
    kept = first.copy()
    second = rhs(0.2, 3.0 * x1)
    assert second is not first and first.tobytes() == kept.tobytes()
    # the Jacobian: A minus the feedback of the clipped channel (channel 0 here)
    W, a, _ = _Inputs().one(0.1)
    V = mod.V0 + W * mod.V1
    want = mod.A0 + W * mod.A1 + a * mod.Aa - np.outer(mod.Bva[:, 0], V[0])
    assert np.allclose(jac(0.1, x1), want, rtol=1e-13, atol=1e-13)
    # a finite difference of the right-hand side away from the switching
    h = 1e-6 * np.abs(x1).max()
    fd = np.column_stack([(rhs(0.1, x1 + h * e) - rhs(0.1, x1 - h * e)) / (2 * h)
                          for e in np.eye(NS)])
    assert np.allclose(fd, want, rtol=1e-6, atol=1e-6 * np.abs(want).max())
    assert count[0] == 3 + 2 * NS


def test_the_evaluations_are_bounded():
    rhs, _, count = dynamics(_model(2), _Inputs(), LIMIT, 5)  # type: ignore[arg-type]
    for _ in range(5):
        rhs(0.0, np.zeros(NS))
    with pytest.raises(InputError, match="more than 5 .*MAX_SOLVER_EVALUATIONS"):
        rhs(0.0, np.zeros(NS))
    assert count[0] == 6
