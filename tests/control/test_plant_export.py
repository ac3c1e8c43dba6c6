"""The open-loop plant and closed loop as named python-control systems; the .mat export.

Independent reference: the open-loop plant closed by hand, ``Va = H Vs`` through
``control.feedback`` (positive feedback of the gain matrix), against the library's
closed loop (second-order Eq. 25 path), and eigenvalues recomputed from the loaded file.
"""

from __future__ import annotations

from pathlib import Path

import control
import numpy as np
import pytest
from scipy.io import loadmat

from wheeliso import zhou_li_2012
from wheeliso.cli import main
from wheeliso.control.laws.law import VelocityFeedback
from wheeliso.control.piezo.layers import piezo_platform
from wheeliso.control.study.basis import control_basis
from wheeliso.control.study.plant_export import open_loop_plant, plant_export, signal_unit
from wheeliso.fe import FoldedBeamPlatform
from wheeliso.fe.model import wheel_on_platform
from wheeliso.units import rpm

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "zhou_li_2012_intelligent.toml"


def _fast_example() -> str:
    """The shipped example on the 2-element mesh with a 12-mode basis (quick to build)."""
    text = EXAMPLE.read_text()
    for key, value in (("elements_per_segment", "2"), ("n_modes", "12")):
        lines = [ln for ln in text.splitlines() if ln.startswith(f"{key} =")]
        assert len(lines) == 1, key
        text = text.replace(lines[0], f"{key} = {value}")
    return text


@pytest.fixture(scope="module")
def plant():
    w = zhou_li_2012().wheel
    fe = wheel_on_platform(FoldedBeamPlatform(elements_per_segment=2), w)
    pp = piezo_platform(fe)
    return control_basis(pp.system, pp.loops, 12)


def _sorted(lam):
    lam = np.asarray(lam, dtype=complex)
    return lam[np.lexsort((lam.real, lam.imag))]


def test_open_loop_plant_is_named_and_closes_to_the_library_loop(plant):
    red, loops = plant
    W = rpm(681.0)
    ol = open_loop_plant(red, loops, W)
    k = loops.n_pairs
    assert list(ol.input_labels) == list(red.inputs) + [f"Va_{m}" for m in loops.names]
    assert list(ol.output_labels) == list(red.outputs) + [f"Vs_{m}" for m in loops.names]
    assert list(ol.state_labels)[:2] == [red.dofs[0], red.dofs[1]]
    assert list(ol.state_labels)[red.n_dofs] == f"{red.dofs[0]}_dot"
    law = VelocityFeedback(200.0, groups="common")
    H = law.gain_matrix(loops)
    va = [f"Va_{m}" for m in loops.names]
    vs = [f"Vs_{m}" for m in loops.names]
    sub = ol[vs, va]  # Vs from Va
    # Va = H Vs is positive feedback of H around the Va -> Vs path
    by_hand = control.feedback(sub, control.ss([], [], [], H), sign=+1)
    lib = law.close(red, loops, W)
    np.testing.assert_allclose(_sorted(by_hand.poles()), _sorted(lib.eigenvalues()),
                               rtol=1e-7, atol=1e-6)
    assert k == 8


def test_plant_export_carries_the_closed_loop_and_units(plant):
    red, loops = plant
    ex = plant_export(red, loops, VelocityFeedback(200.0), rpm(681.0))
    assert ex.speed == pytest.approx(rpm(681.0))
    assert list(ex.closed_loop.output_labels)[-1] == f"Va_{loops.names[-1]}"
    assert signal_unit("Va_b0_s2") == "V" and signal_unit("Mx_out") == "N m"
    assert signal_unit("Fx") == "N" and signal_unit("Tz") == "N m"


def test_mat_export_reproduces_the_closed_loop_eigenvalues(tmp_path):
    cfg = tmp_path / "intelligent.toml"
    cfg.write_text(_fast_example())
    mat = tmp_path / "plant.mat"
    assert main(["export", str(cfg), "--mat", str(mat), "--speed", "681", "--quiet"]) == 0
    m = loadmat(mat)
    assert float(m["speed_rpm"].item()) == pytest.approx(681.0)
    names = [str(c[0]) for c in m["inputs_open"].ravel()]
    va = [i for i, s in enumerate(names) if s.startswith("Va_")]
    outs = [str(c[0]) for c in m["outputs_open"].ravel()]
    vs = [i for i, s in enumerate(outs) if s.startswith("Vs_")]
    assert len(va) == len(vs) == 8
    # independent: close the loaded open-loop plant by hand, Va = Gc Vs (Gc of the file)
    gc = 200.0
    A = m["A_open"] + gc * m["B_open"][:, va] @ m["C_open"][vs]
    np.testing.assert_allclose(_sorted(np.linalg.eigvals(A)),
                               _sorted(np.linalg.eigvals(m["A"])), rtol=1e-7, atol=1e-6)
    # and the library's closed loop, rebuilt from the design
    from wheeliso.io.designfile.config import load_design
    from wheeliso.pipeline import design_plant_export

    design, _ = load_design(cfg)
    lib = design_plant_export(design, rpm(681.0)).closed_loop
    np.testing.assert_allclose(_sorted(np.linalg.eigvals(m["A"])), _sorted(lib.poles()),
                               rtol=1e-9, atol=1e-6)
    units = [str(c[0]) for c in m["output_units"].ravel()]
    assert units[:6] == ["N"] * 3 + ["N m"] * 3 and units[-1] == "V"


def test_mat_export_of_a_passive_design_at_a_speed(tmp_path, paper_design, paper_system):
    from wheeliso.analysis.modal import modal

    cfg = tmp_path / "passive.toml"
    assert main(["init-config", str(cfg), "--quiet"]) == 0
    mat = tmp_path / "p.mat"
    assert main(["export", str(cfg), "--mat", str(mat), "--speed", "3000", "--quiet"]) == 0
    m = loadmat(mat)
    lam = np.linalg.eigvals(m["A"])
    lam = np.sort_complex(lam[lam.imag > 0])
    ref = np.sort_complex(modal(paper_system, rpm(3000.0)).eigenvalues)
    np.testing.assert_allclose(lam, ref, rtol=1e-9)
    assert "A_open" not in m and str(m["law"][0]) == "none (passive)"
