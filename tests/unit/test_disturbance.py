"""Imbalance disturbance, Zhou & Li (2012) Eqs. (1)-(5)."""

from __future__ import annotations

import numpy as np
import pytest

from wheeliso import g_cm, g_cm2, imbalance_force, imbalance_phasor, rpm


def test_time_history_is_the_real_part_of_the_phasor(paper_design):
    from dataclasses import replace

    wheel = replace(paper_design.wheel, static_phase=0.4, dynamic_phase=-1.1)
    W = rpm(681.0)
    t = np.linspace(0.0, 0.2, 57)
    f_t = imbalance_force(wheel, W, t)
    F = imbalance_phasor(wheel, [W])[0]
    np.testing.assert_allclose(f_t, np.real(F[None, :] * np.exp(1j * W * t)[:, None]),
                               atol=1e-15)
    # Eq. (2): Fx = Us W^2 cos(W t + phs), Fy = Us W^2 sin(W t + phs)
    us = g_cm(1.8)
    np.testing.assert_allclose(f_t[:, 1], us * W**2 * np.sin(W * t + 0.4), atol=1e-15)
    np.testing.assert_allclose(f_t[:, 3], g_cm2(3.6) * W**2 * np.cos(W * t - 1.1), atol=1e-15)
    assert np.all(f_t[:, [2, 5]] == 0.0)


def test_reverse_spin_rotates_backwards(paper_design):
    # an RWA spinning at -W: the force vector turns clockwise
    f = imbalance_force(paper_design.wheel, -rpm(600.0), [0.0, 1e-3])
    angle = np.arctan2(f[:, 1], f[:, 0])
    assert angle[1] < angle[0]


def test_units():
    assert g_cm(1.8) == pytest.approx(1.8e-5)  # 1 g cm = 1e-3 kg * 1e-2 m
    assert g_cm2(3.6) == pytest.approx(3.6e-7)  # 1 g cm^2 = 1e-3 kg * 1e-4 m^2
    assert rpm(60.0) == pytest.approx(2 * np.pi)
