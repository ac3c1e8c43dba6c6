"""Regenerate ``fe_golden.json``: today's FE numbers of the paper's platform design.

Run from the repository root: ``PYTHONPATH=src python tests/fe/data/make_fe_golden.py``.

The stored file was written by this script at commit 6556bb1, the last commit of the dense
FE path (dense ``eigh`` modes, dense ``solve`` for K_A, dense 2n x 2n damped eigenvalues).
``tests/fe/test_sparse_path.py`` checks that the sparse path reproduces every number to
1e-9 relative; regenerating on a later commit must give the same numbers within that.

``piezo_open_hz`` only was rewritten after the laminate's torsion changed (issue 22,
section 2: the layers' GJ from the corrected rectangle formula) by
``PYTHONPATH=src python tests/fe/data/make_fe_golden.py piezo``: the laminated platform
built on the dense system and its modes from the dense branch of ``undamped_modes``, so it
stays a dense-path number beside the sparse path's.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.design.settings import AnalysisSettings
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.models.modal_basis import damped_frequencies, select_basis, undamped_modes
from wheeliso.papers.zhou_li_2012.designs import zhou_li_2012_platform
from wheeliso.pipeline import BASIS_CANDIDATES, BASIS_COMPARE, speed_grid

OUT = Path(__file__).with_name("fe_golden.json")


def golden() -> dict[str, object]:
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    kw = dict(h_AF=pd.h_AF, h_AO=pd.h_AO, rayleigh=pd.rayleigh)
    full = wheel_on_platform(pd.platform, design.wheel, **kw)
    w2, _ = undamped_modes(full, 40)
    speeds = speed_grid(design, AnalysisSettings())
    check = np.array([0.0, speeds[speeds.size // 2], speeds[-1]])
    damped = [damped_frequencies(full, s, BASIS_COMPARE).tolist() for s in check]
    n_modes, conv = select_basis(full, tol=pd.modal_tolerance, speeds=check,
                                 n_compare=BASIS_COMPARE, candidates=BASIS_CANDIDATES)
    massless = wheel_on_platform(pd.platform, design.wheel, include_beam_mass=False, **kw)
    w2_massless, _ = undamped_modes(massless, 6)
    piezo = piezo_platform(full, rayleigh=pd.rayleigh).system
    w2_piezo, _ = undamped_modes(piezo, 20)
    return {
        "elements_per_segment": pd.platform.elements_per_segment,
        "n_dofs": full.n_dofs,
        "undamped_hz": (np.sqrt(w2) / (2 * np.pi)).tolist(),
        "K_A": effective_stiffness(pd.platform).K_A.tolist(),
        "check_speeds_rad_s": check.tolist(),
        "damped_hz": damped,
        "basis_n_modes": n_modes,
        "basis_candidates": list(conv.n_modes),
        "basis_max_error": conv.max_error().tolist(),
        "massless_hz": (np.sqrt(w2_massless) / (2 * np.pi)).tolist(),
        "piezo_open_hz": (np.sqrt(w2_piezo) / (2 * np.pi)).tolist(),
    }


def piezo_open_hz_dense() -> list[float]:
    """The 20 lowest undamped frequencies [Hz] of the laminated platform (open
    electrodes), built on the dense FE system and solved on the dense path."""
    design = zhou_li_2012_platform()
    pd = design.platform
    assert pd is not None
    full = wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO,
                             rayleigh=pd.rayleigh).dense()
    piezo = piezo_platform(full, rayleigh=pd.rayleigh).system
    assert not piezo.is_sparse
    w2, _ = undamped_modes(piezo, 20)
    return (np.sqrt(w2) / (2 * np.pi)).tolist()


if __name__ == "__main__":
    if sys.argv[1:] == ["piezo"]:  # rewrite piezo_open_hz only (module docstring)
        data = json.loads(OUT.read_text())
        data["piezo_open_hz"] = piezo_open_hz_dense()
        OUT.write_text(json.dumps(data, indent=1) + "\n")
        print(f"rewrote piezo_open_hz in {OUT}")
        raise SystemExit(0)
    OUT.write_text(json.dumps(golden(), indent=1) + "\n")
    print(f"wrote {OUT}")
