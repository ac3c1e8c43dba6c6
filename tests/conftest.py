"""Shared fixtures: the paper's design and its reduced model."""

from __future__ import annotations

import pytest

from wheeliso import Design, SecondOrderSystem, reduced_model, zhou_li_2012


@pytest.fixture(scope="session")
def paper_design() -> Design:
    """Zhou & Li (2012) Table 1 wheel on the section 3.3.1 support."""
    return zhou_li_2012()


@pytest.fixture(scope="session")
def paper_system(paper_design: Design) -> SecondOrderSystem:
    """Reduced 6-DOF model of the paper's design (Eq. 7)."""
    return reduced_model(paper_design.wheel, paper_design.support)
