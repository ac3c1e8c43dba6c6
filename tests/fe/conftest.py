"""Shared fixtures for the finite element tests."""

from __future__ import annotations

import numpy as np
import pytest


class StandInWheel:
    """Duck-typed wheel of Zhou & Li (2012) Table 1: flywheel 4.0 kg + base 2.0 kg;
    transverse inertia Ifx + Ibx = 0.021 + 0.014, axial Ifz + Ibz = 0.040 + 0.020;
    only the flywheel spins (Ifz = 0.040)."""

    mass = 6.0
    inertia = np.array([0.035, 0.035, 0.060])
    spin_inertia = 0.040


@pytest.fixture
def wheel() -> StandInWheel:
    return StandInWheel()
