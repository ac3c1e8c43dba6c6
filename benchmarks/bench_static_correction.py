"""Benchmark: accuracy of the FE responses at O against basis size, with and without the
static correction (issue 22; docs/fe.md, "Static correction").

Run: ``python benchmarks/bench_static_correction.py [example ...]`` (default: the paper's
platform, ``examples/zhou_li_2012_platform.toml``). For each basis size: the largest error
of the six outputs at O over 45 speeds of the design's sweep, relative to the largest
output of its panel (forces, moments), against a direct sparse solve of the full FE model
at each speed; for the combined imbalance and for the harmonic orders 1, 2 and 5.3 of a
table (the table of tests/fe/test_static_correction.py). "modes" is the basis of modes
alone, then the same modes with the first block of residual vectors of the loads only
(``K^-1 F``, M-orthogonalised), then with both blocks (the default); last, the
reduction's time with and without the correction (best of 5, one core). Not part of the
test suite.
"""

from __future__ import annotations

import os
import sys
import timeit
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402
import scipy.sparse as sp  # noqa: E402
import scipy.sparse.linalg as spla  # noqa: E402

from wheeliso.analysis.response import disturbance_response  # noqa: E402
from wheeliso.disturbance import HarmonicTable, Imbalance  # noqa: E402
from wheeliso.io.designfile.config import load_design  # noqa: E402
from wheeliso.models.modal_basis import (  # noqa: E402
    modal_reduction,
    mode_set,
    project_onto_basis,
    residual_vectors,
)
from wheeliso.pipeline import design_model, speed_grid  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SIZES = (8, 10, 12, 16, 20, 24, 30, 40)
TABLE = HarmonicTable(
    orders=(1.0, 2.0, 5.3), radial_force=(1e-6, 5e-7, 2e-7), axial_force=(1e-6, 5e-7, 2e-7),
    radial_torque=(1e-7, 5e-8, 2e-8), radial_force_phase=(0.0, 0.3, 1.0),
    axial_force_phase=(0.0, 0.5, 2.0), radial_torque_phase=(0.1, 0.2, 0.3))


def _direct(full, speeds, order, forcing):  # type: ignore[no-untyped-def]
    out = np.empty((speeds.size, full.n_outputs), dtype=complex)
    for i, (W, F) in enumerate(zip(speeds, forcing, strict=True)):
        w = order * W
        Z = sp.csc_array(full.K + 1j * w * (full.C + W * full.G1) - w**2 * full.M,
                         dtype=complex)
        x = spla.spsolve(Z, full.B @ F)
        out[i] = full.Cd @ x + 1j * w * (full.Cv @ x) - w**2 * (full.Ca @ x)
    return out


def _error(got: np.ndarray, want: np.ndarray) -> float:
    return max(float(np.abs(got[:, p] - want[:, p]).max() / np.abs(want[:, p]).max())
               for p in (slice(0, 3), slice(3, 6)))


def main(example: str) -> None:
    design, settings = load_design(ROOT / "examples" / f"{example}.toml")
    design = replace(design, disturbances=(Imbalance("combined"), TABLE))
    full = design_model(design)
    sweep = speed_grid(design, settings)
    speeds = np.linspace(sweep[1], sweep[-1], 45)
    cases = [(d, k) for d in design.disturbances
             for k in disturbance_response(full, design.wheel, d, speeds[:1]).orders]
    want = {}
    for d in design.disturbances:
        for k, hr in zip(*(lambda r: (r.orders, r.harmonics))(
                disturbance_response(full, design.wheel, d, speeds)), strict=True):
            want[d.name, k] = _direct(full, speeds, k, hr.inputs)
    modes = mode_set(full, max(SIZES))
    print(f"{example}: {full.n_dofs} dofs, sweep to {sweep[-1] * 30 / np.pi:.0f} rpm, "
          f"{speeds.size} speeds; error relative to the largest output of its panel")
    head = " | ".join(f"{d.name} {k:g}" for d, k in cases)
    print(f"| modes | highest mode [Hz] | basis | {head} |")
    print("|---" * (3 + len(cases)) + "|")
    for n in SIZES:
        f_n = np.sqrt(modes.w2[n - 1]) / (2 * np.pi)
        for blocks in (0, 1, 2):
            if blocks == 2:
                red = modes.reduction(n)
            elif blocks == 0:
                red = modes.reduction(n, static_correction=False)
            else:
                w2r, V = residual_vectors(full, modes.phi[:, :n], stiffness=modes.stiffness,
                                          blocks=1)
                red = project_onto_basis(full, np.concatenate([modes.w2[:n], w2r]),
                                         np.hstack([modes.phi[:, :n], V]), n_modes=n)
            errs = []
            for d in design.disturbances:
                r = disturbance_response(red, design.wheel, d, speeds)
                errs += [_error(h.outputs, want[d.name, k])
                         for k, h in zip(r.orders, r.harmonics, strict=True)]
            label = ("modes", "+ K^-1 F", "+ K^-1 F, K^-1 M K^-1 F")[blocks]
            if blocks:
                label += f" ({red.basis.n_residual})"
            print(f"| {n} | {f_n:.0f} | {label} | " + " | ".join(f"{e:.1e}" for e in errs)
                  + " |")
    for corrected in (False, True):
        t = min(timeit.repeat(lambda c=corrected: modal_reduction(full, 10,
                                                                  static_correction=c),
                              number=1, repeat=5))
        print(f"modal_reduction(10 modes, static_correction={corrected}): {t * 1e3:.1f} ms")


if __name__ == "__main__":
    for name in sys.argv[1:] or ["zhou_li_2012_platform"]:
        main(name)
