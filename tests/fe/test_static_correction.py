"""The FE responses at O converge to the full FE model (issue 22, section 1).

The pipeline analyses an FE design on a modal basis with the residual vectors of its loads
(docs/fe.md, "Static correction"), chosen by its frequencies and by its responses at O.
Here that reduced path is compared with a direct sparse solve of the full FE model,
``scipy.sparse.linalg.spsolve`` on ``-W^2 M + i W (C + Omega G1) + K`` written out in this
file (independent of the modal path and of wheeliso's own direct solves), for the four FE
examples (and the paper's platform carrying the two-body wheel of
``examples/zhou_li_2012_two_body.toml``), over the whole sweep, for the combined imbalance
and for a harmonic table with
orders 1, 2 and 5.3 (5.3 x 6600 rpm = 583 Hz: past the local beam modes, 328 and 471 Hz
on the paper's platform). Tolerance 1e-4 relative to the largest output of its panel
(forces, moments): the examples' ``modal_basis_tolerance``, which the basis is chosen by.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from wheeliso.analysis.response import disturbance_response
from wheeliso.disturbance import HarmonicTable, Imbalance
from wheeliso.io.designfile.config import load_design
from wheeliso.models.modal_basis import modal_reduction
from wheeliso.pipeline import choose_basis, design_model, speed_grid

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
TABLE = HarmonicTable(
    orders=(1.0, 2.0, 5.3), radial_force=(1e-6, 5e-7, 2e-7), axial_force=(1e-6, 5e-7, 2e-7),
    radial_torque=(1e-7, 5e-8, 2e-8), radial_force_phase=(0.0, 0.3, 1.0),
    axial_force_phase=(0.0, 0.5, 2.0), radial_torque_phase=(0.1, 0.2, 0.3))
N_SPEEDS = 45


def _direct(full, speeds, order, forcing):  # type: ignore[no-untyped-def]
    """Outputs at O of the full FE model, one sparse complex solve per speed."""
    out = np.empty((speeds.size, full.n_outputs), dtype=complex)
    for i, (W, F) in enumerate(zip(speeds, forcing, strict=True)):
        w = order * W
        Z = sp.csc_array(-w**2 * full.M + 1j * w * (full.C + W * full.G1) + full.K,
                         dtype=complex)
        x = spla.spsolve(Z, full.B @ F)
        out[i] = full.Cd @ x + 1j * w * (full.Cv @ x) - w**2 * (full.Ca @ x)
    return out


def _panel_error(got: np.ndarray, want: np.ndarray) -> float:
    err = 0.0
    for panel in (slice(0, 3), slice(3, 6)):  # forces, moments (OUTPUT_NAMES order)
        scale = np.abs(want[:, panel]).max()
        err = max(err, float(np.abs(got[:, panel] - want[:, panel]).max() / scale))
    return err


@pytest.mark.slow
@pytest.mark.parametrize("example", ["zhou_li_2012_platform", "zhou_li_2012_optimised",
                                     "three_fold_platform", "uneven_four_beam",
                                     "zhou_li_2012_platform+two_body"])
def test_reduced_path_matches_the_full_fe_model(example: str) -> None:
    name, _, wheel_from = example.partition("+")
    design, settings = load_design(EXAMPLES / f"{name}.toml")
    if wheel_from:  # the two-body wheel: its bearing damping is not proportional
        other, _ = load_design(EXAMPLES / f"zhou_li_2012_{wheel_from}.toml")
        design = replace(design, wheel=other.wheel)
    disturbances = (Imbalance("combined"), TABLE)
    design = replace(design, disturbances=disturbances)
    full = design_model(design)
    sweep = speed_grid(design, settings)
    basis = choose_basis(design, full, sweep)
    assert basis.system.basis is not None and basis.system.basis.n_residual > 0
    assert basis.response.error <= design.platform.modal_tolerance  # type: ignore[union-attr]
    speeds = np.linspace(sweep[1], sweep[-1], N_SPEEDS)
    for dist in disturbances:
        red = disturbance_response(basis.system, design.wheel, dist, speeds)
        for order, hr in zip(red.orders, red.harmonics, strict=True):
            want = _direct(full, speeds, order, hr.inputs)
            err = _panel_error(hr.outputs, want)
            assert err < 1e-4, f"{dist.name}, order {order:g}: {err:.2g}"


def test_without_the_correction_the_modes_alone_miss_the_working_range_peak() -> None:
    # issue 22's finding, and the fix on the same basis: 8 modes of the paper's platform,
    # the peak Fx_out of the static imbalance in 3600-6000 rpm against the direct solve
    design, settings = load_design(EXAMPLES / "zhou_li_2012_platform.toml")
    full = design_model(design)
    lo, hi = design.wheel.abs_speed_range
    speeds = np.linspace(lo, hi, 25)
    want = None
    peaks = {}
    for corrected in (False, True):
        red = modal_reduction(full, 8, static_correction=corrected)
        hr = disturbance_response(red, design.wheel, Imbalance("static"), speeds).harmonics[0]
        if want is None:
            want = _direct(full, speeds, 1.0, hr.inputs)
        peaks[corrected] = np.abs(hr.outputs[:, 0]).max() / np.abs(want[:, 0]).max() - 1
    assert abs(peaks[False]) > 1e-2  # modes alone: 1-6 % off (issue 22 table)
    assert abs(peaks[True]) < 1e-5


def test_the_response_check_refuses_modes_alone_and_takes_the_corrected_basis() -> None:
    # the check's own decision: on the paper's platform 8 modes alone are off by more than
    # the tolerance at the peak speeds (issue 22: 1-6 %), 8 modes with their residual
    # vectors within it
    from wheeliso.analysis.basis_check import FullSolves, response_error, select_by_response

    design, settings = load_design(EXAMPLES / "zhou_li_2012_platform.toml")
    full = design_model(design)
    sweep = speed_grid(design, settings)[::4]
    args = (design.wheel, design.disturbances, sweep, design.wheel.abs_speed_range)
    solves = FullSolves(full)
    alone, _ = response_error(modal_reduction(full, 8, static_correction=False), solves,
                              *args)
    corrected, speeds = response_error(modal_reduction(full, 8), solves, *args)
    assert alone > 1e-2 and corrected < 1e-4
    assert design.wheel.abs_speed_range[0] in speeds  # the working range's ends are compared
    n, check = select_by_response(
        [(8, modal_reduction(full, 8, static_correction=False)), (10, modal_reduction(full, 10))],
        full, *args, tol=1e-4)
    assert n == 10 and check.n_modes == (8, 10) and check.errors[0] > 1e-2
