"""The study's per-design frequency check solves its three speeds at once
(study/fe_basis.reduce_fe via models/damped.frequencies_at): the same eigenvalues as one
first-order form per speed (damped_frequencies: state_matrices and LAPACK), exactly."""

import numpy as np

from wheeliso.design.settings import AnalysisSettings
from wheeliso.models.damped import frequencies_at
from wheeliso.models.modal_basis import damped_frequencies, mode_set
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import basis_check_speeds, design_model, speed_grid


def test_batched_check_frequencies_are_the_per_speed_ones() -> None:
    design = zhou_li_2012_platform()
    modes = mode_set(design_model(design), 10)
    speeds = basis_check_speeds(speed_grid(design, AnalysisSettings()))
    for model in (modes.reduction(8), modes.frequency_model(10)):
        want = np.array([damped_frequencies(model, s, 7) for s in speeds])
        np.testing.assert_array_equal(frequencies_at(model, speeds, 7), want)
