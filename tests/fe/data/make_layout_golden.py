"""Regenerate ``layout_golden.json``: the template layouts' numbers before the general
fold geometry (issue 10, section 2).

Run from the repository root: ``PYTHONPATH=src python tests/fe/data/make_layout_golden.py``.

The stored file was written by this script at commit 465ebe4 (main before the general
platforms), when ``FoldedBeamPlatform.mesh`` built its own five-segment mesh. Since then
the template is a named preset of :class:`wheeliso.fe.fold.GeneralPlatform`;
``tests/fe/test_general_platform.py`` checks that every number is reproduced (K_A, Ks,
h_AS: the template's path against the general one is exact, 0) and against these values
to the round-off the eigensolver and the condensation allow (its ``_round_off``).
Frequencies come from a dense ``scipy.linalg.eigh`` of the assembled M and K (independent
of wheeliso's modal code).

To regenerate at the stored commit without touching a checkout:
``git archive 465ebe4 src | tar -x -C /tmp/base`` and
``PYTHONPATH=/tmp/base/src python tests/fe/data/make_layout_golden.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from wheeliso.fe.folded_beam import LAYOUTS, FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness

OUT = Path(__file__).with_name("layout_golden.json")


class _Wheel:  # Zhou & Li (2012) Table 1 wheel (tests/fe/conftest.py)
    mass = 6.0
    inertia = np.array([0.035, 0.035, 0.060])
    spin_inertia = 0.040


#: (name, FoldedBeamPlatform keyword arguments) of the stored cases.
CASES: dict[str, dict[str, object]] = {
    **{layout: {"layout": layout, "elements_per_segment": 2} for layout in LAYOUTS},
    "paper_6_beams_shear": {"n_beams": 6, "shear_deformation": True,
                            "elements_per_segment": 3, "lh4": 0.04},
    "paper_3_beams_fold_plane": {"n_beams": 3, "width_orientation": "fold_plane",
                                 "elements_per_segment": 2},
}


def case(kwargs: dict[str, object]) -> dict[str, object]:
    plat = FoldedBeamPlatform(**kwargs)  # type: ignore[arg-type]
    sys = wheel_on_platform(plat, _Wheel(), h_AF=0.02, h_AO=0.055)
    # M phi = mu K phi, largest mu = 1/omega^2 first: full relative accuracy of the low
    # modes (K phi = omega^2 M phi loses ~5e-7 of them to the element modes' round-off)
    n = sys.n_dofs
    mu = sla.eigh(sys.M.toarray(), sys.K.toarray(), eigvals_only=True,
                  subset_by_index=(n - 20, n - 1))
    w2 = np.sort(1.0 / mu)
    eff = effective_stiffness(plat)
    return {"kwargs": kwargs, "undamped_hz": (np.sqrt(w2) / (2 * np.pi)).tolist(),
            "K_A": eff.K_A.tolist(), "Ks": eff.Ks.tolist(), "h_AS": eff.h_AS,
            "beam_mass_kg": plat.mesh().total_beam_mass()}


if __name__ == "__main__":
    OUT.write_text(json.dumps({k: case(v) for k, v in CASES.items()}, indent=1) + "\n")
