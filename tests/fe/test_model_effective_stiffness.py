"""K_A from a wheel-on-platform model's own K (``model_effective_stiffness``) against the
mesh's own solve with the master at A (``effective_stiffness``, Zhou & Li 2012 Eq. 6).

Independent computations: a different mesh (master at A, not at the wheel CoM), its own
assembly and factorisation, against the model's K condensed onto the CoM and moved to A
by the rigid transfer. Tolerance: both are the same static solve in double precision, so
they differ by round-off of the order cond(K) eps; measured 1e-11 (4 elements per
segment) to 2e-9 (16), hence 1e-8 on K_A scaled by its diagonal and on Ks. A wrong sign
of the transfer (``+h_AF``) moves h_AS by 2 h_AF (0.04 m), far outside it.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness, model_effective_stiffness
from wheeliso.io.designfile.config import load_design
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.papers.zhou_li_2012 import paper_bearing
from wheeliso.pipeline import design_model

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TOL = 1e-8


def _close(design_name: str, **platform_changes: object) -> None:
    design, _ = load_design(EXAMPLES / design_name)
    assert design.platform is not None
    design = replace(design, platform=replace(design.platform, **platform_changes))
    assert design.platform is not None
    ref = effective_stiffness(design.platform.platform)
    got = model_effective_stiffness(design_model(design))
    assert got is not None
    d = np.sqrt(np.abs(np.diag(ref.K_A)))
    assert np.max(np.abs(got.K_A - ref.K_A) / np.outer(d, d)) < TOL
    np.testing.assert_allclose(got.Ks, ref.Ks, rtol=TOL)
    assert got.h_AS == pytest.approx(ref.h_AS, rel=TOL)
    assert got.residual == pytest.approx(ref.residual, abs=TOL)


@pytest.mark.parametrize("name", ["zhou_li_2012_platform.toml", "zhou_li_2012_mounts.toml",
                                  "zhou_li_2012_hexapod.toml", "uneven_four_beam.toml"])
def test_the_models_k_a_is_the_meshs(name: str) -> None:
    _close(name)


def test_a_condensed_model_and_another_wheel_height_give_the_same_k_a() -> None:
    _close("zhou_li_2012_platform.toml", include_beam_mass=False)
    _close("zhou_li_2012_platform.toml", h_AF=0.05)


def test_models_it_does_not_describe_give_none() -> None:
    design, _ = load_design(EXAMPLES / "zhou_li_2012_platform.toml")
    pd = design.platform
    assert pd is not None
    free = wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                             free_base=True)
    assert model_effective_stiffness(free) is None
    assert model_effective_stiffness(modal_reduction(design_model(design), 8)) is None
    wheel = design.wheel.with_bearing(paper_bearing(design.wheel.flywheel))
    two_body = wheel_on_platform(pd.platform, wheel, h_AF=pd.h_AF, h_AO=pd.h_AO)
    assert two_body.n_dofs == design_model(design).n_dofs + 5  # the flywheel's dofs
    assert model_effective_stiffness(two_body) is None
