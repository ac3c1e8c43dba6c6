"""A critical speed is reported refined only when certified within XTOL of its root.

Expected roots, independent of the Campbell tracking and of Brent's method: an undamped
gyroscopic system ``M q'' + W G1 q' + K q = 0`` has the free vibration ``omega = k W``
(``q = x e^{i k W t}``, ``W > 0``) where ``(K - W^2 (k^2 M - i k G1)) x = 0``: with
``K > 0`` and ``k^2 M - i k G1`` Hermitian, ``1 / W^2`` are the positive eigenvalues of
the Hermitian pencil ``(k^2 M - i k G1, K)`` (scipy's ``eigh``); W < 0 mirrors W > 0.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg

from wheeliso import (
    ElasticSupport,
    RigidBody,
    SecondOrderSystem,
    Wheel,
    campbell,
    critical_speeds,
    reduced_model,
)
from wheeliso.analysis import campbell_tracking
from wheeliso.analysis.critical import XTOL
from wheeliso.analysis.critical_refine import certified_root


def _closed_form(system: SecondOrderSystem, k: float = 1.0) -> np.ndarray:
    """Every speed W > 0 [rad/s] where a mode of the undamped ``system`` has omega = k W."""
    mu = scipy.linalg.eigh(k**2 * system.M - 1j * k * system.G1, system.K, eigvals_only=True)
    return np.sort(1.0 / np.sqrt(mu[mu > 0]))


def _soft_pair() -> SecondOrderSystem:
    # the property test's example (tests/property/test_properties.py, SOFT_PAIR)
    wheel = Wheel(flywheel=RigidBody(1.0, (10**-3.25, 10**-3.25, 2 * 10**-3.25)),
                  base=RigidBody(1.0, (0.20908, 0.20908, 2 * 0.20908)))
    return reduced_model(wheel, ElasticSupport.proportional(
        (1e3, 1e3, 1e3, 1.0, 1.0, 1.0), h_AS=0.0, h_AF=0.0, h_AO=0.125, beta=0.0))


def test_two_close_whirls_from_rest_are_refined_to_their_roots():
    # From rest, where the tilt pair is degenerate, the backward and forward whirls
    # cross omega = W 0.0117 rad/s apart inside the first grid step; the MAC-followed
    # branch used to jump between them and Brent's method stopped on the jump 2.3e-5
    # rad/s (23 XTOL) from the backward root, reported refined and typed forward.
    sys = _soft_pair()
    want = _closed_form(sys)
    pair = want[(want > 2.0) & (want < 3.0)]
    assert pair.size == 2 and 0.01 < pair[1] - pair[0] < 0.02
    got = critical_speeds(sys, campbell(sys, np.linspace(0.0, 100.0, 9)))
    assert all(c.refined for c in got)
    # Brent's XTOL on the speed; eigh's roots are exact to ~1e-15 relative
    for c in got:
        assert np.abs(want - c.speed).min() <= XTOL
    # omega_f > omega_b at every W > 0 and both fall below the line (slopes < 1): the
    # backward whirl crosses first
    whirls = [(c.mode_type, c.speed) for c in got if c.mode_type in ("forward", "backward")]
    assert [t for t, _ in whirls] == ["backward", "forward"]
    np.testing.assert_allclose([s for _, s in whirls], pair, rtol=0, atol=XTOL)


def test_a_jump_of_the_residual_next_to_a_root_is_not_certified():
    # mode A crosses at 1 + 1.3e-5; the followed mode jumps to B (0.0117 lower) at s = 1,
    # so the residual's only sign change is the jump: Brent's method ends there with a
    # residual of 1.3e-5 (13 XTOL), which a one-sided test of the residual took for a root
    def jumping(s: float) -> float:
        return (1.0 + 1.3e-5 - s) if s < 1.0 else (1.0 - 0.0117 - s)

    assert certified_root(jumping, 0.0, 12.5, 1.0) is None
    # the same mode A without the jump, and a steep one (slope 20): certified within XTOL
    assert certified_root(lambda s: 1.0 + 1.3e-5 - s, 0.0, 12.5, 1.0) == pytest.approx(
        1.0 + 1.3e-5, abs=XTOL)
    assert certified_root(lambda s: 20.0 * (1.5 - s), 0.0, 12.5, 1.0) == pytest.approx(
        1.5, abs=XTOL)


def _coarse_case() -> SecondOrderSystem:
    # a 112 rad/s grid step over which the backward branch falls from 39.7 to 15.8 rad/s,
    # its shape changing with it (MAC below campbell_tracking.MAC_CLEAR from one end to the other)
    wheel = Wheel(flywheel=RigidBody(16.17, (0.01567, 0.01567, 0.02264)),
                  base=RigidBody(0.2083, (2.011e-4, 2.011e-4, 3.429e-4)))
    return reduced_model(wheel, ElasticSupport.proportional(
        (1257.0, 1959.0, 2049.0, 1.821, 21.15, 246.2), h_AS=0.0875, h_AF=0.0170,
        h_AO=0.0194, beta=0.0))


def test_a_crossing_in_a_step_where_the_branch_changes_shape_is_refined_on_a_finer_path():
    # the branch is followed over the step bisected (as the tracking follows it): every
    # crossing of the closed form is found and certified, none flagged
    sys = _coarse_case()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = critical_speeds(sys, campbell(sys, np.linspace(0.0, 900.0, 9)))
    want = _closed_form(sys)
    want = want[want < 900.0]
    assert all(c.refined for c in got)
    np.testing.assert_allclose([c.speed for c in got], want, rtol=0, atol=XTOL)


def test_a_crossing_that_cannot_be_certified_says_so(monkeypatch):
    # without the finer path (no bisection: MAX_SOLVES 0), no followed mode is the
    # branch's at both ends of that step: the crossing is flagged, with the grid's estimate
    monkeypatch.setattr(campbell_tracking, "MAX_SOLVES", 0)
    sys = _coarse_case()
    diag = campbell(sys, np.linspace(0.0, 900.0, 9))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        got = critical_speeds(sys, diag)
    flagged = [c for c in got if not c.refined]
    assert len(flagged) == 1 and len(caught) == 1
    assert "could not be refined" in str(caught[0].message)
    want = _closed_form(sys)
    for c in got:
        if c.refined:
            assert np.abs(want - c.speed).min() <= XTOL
    # the flagged one: the linear interpolation of the branch on the grid
    c = flagged[0]
    g = np.abs(diag.eigenvalues[:2, c.branch].imag) - diag.speeds[:2]
    assert c.speed == pytest.approx(-g[0] * 112.5 / (g[1] - g[0]), rel=1e-12)
