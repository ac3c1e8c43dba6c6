"""Nastran deck export (``wheeliso export DESIGN --bdf``), read back by pyNastran.

pyNastran 1.4.1 pins numpy < 2, so it is never installed into wheeliso's environment: it
lives in a separate venv (``.ci/run`` makes it, at ``$WHEELISO_NASTRAN_VENV`` or
``~/.cache/wheeliso/nastran-venv``) and the checker script ``nastran/read_bdf.py`` runs
there in a subprocess, printing the cards as JSON. Without that venv the pyNastran tests
skip with a loud message, unless ``WHEELISO_REQUIRE_NASTRAN=1`` (set by ``.ci/run`` once
the venv works): then they fail.

Expected values come from the example design file (examples/zhou_li_2012_platform.toml,
Zhou & Li 2012 Table 1) and closed-form section formulas, not from the exporter.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from wheeliso.cli import main
from wheeliso.io.designfile.config import load_design
from wheeliso.io.exports.nastran import bdf_text, format_number

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_platform.toml"
FIXTURE = Path(__file__).parent / "data" / "zhou_li_2012_platform.bdf"
READER = Path(__file__).parent / "nastran" / "read_bdf.py"
DEFAULT_VENV = Path(os.environ.get("WHEELISO_NASTRAN_VENV", Path.home() / ".cache" / "wheeliso"
                                   / "nastran-venv"))

# examples/zhou_li_2012_platform.toml (Table 1)
B, T = 0.010, 0.0015  # strip width, thickness [m]
E, G, RHO = 2.1e11, 8.0e10, 7850.0
LH4, LH1, LV1, LH2, LV2, LH3 = 0.025, 0.020, 0.050, 0.030, 0.050, 0.020
H_AF = 0.02
N_BEAMS, N_ELEM_SEG = 4, 4


def _nastran_python() -> str:
    env = os.environ.get("WHEELISO_NASTRAN_PYTHON")
    candidate = Path(env) if env else DEFAULT_VENV / "bin" / "python"
    if candidate.is_file() and os.access(candidate, os.X_OK):
        return str(candidate)
    message = (f"PYNASTRAN TEST SKIPPED: no pyNastran venv python at {candidate}; run .ci/run "
               "(it makes the venv) or: python -m venv ~/.cache/wheeliso/nastran-venv && "
               "~/.cache/wheeliso/nastran-venv/bin/pip install pyNastran==1.4.1")
    if os.environ.get("WHEELISO_REQUIRE_NASTRAN") == "1":
        pytest.fail(message)
    warnings.warn(message, stacklevel=2)
    pytest.skip(message)


def _read_back(deck: Path) -> dict:
    out = subprocess.run([_nastran_python(), str(READER), str(deck)], capture_output=True,
                         text=True, check=False, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
    return json.loads(out.stdout)


def _export(tmp_path: Path, design_file: Path = EXAMPLE, name: str = "p.bdf") -> Path:
    path = tmp_path / name
    assert main(["export", str(design_file), "--bdf", str(path)]) == 0
    return path


@pytest.fixture(scope="module")
def cards(tmp_path_factory) -> dict:
    return _read_back(_export(tmp_path_factory.mktemp("bdf")))


def _roark_J(a: float, c: float) -> float:
    """Roark's torsion constant of a solid a x c rectangle (a >= c)."""
    r = c / a
    return a * c**3 * (1 / 3 - 0.21 * r * (1 - r**4 / 12))


def test_deck_holds_one_card_set_of_the_right_counts(cards):
    n_st = 5 * N_ELEM_SEG + 1
    assert cards["sol"] == 103
    assert "METHOD = 10" in cards["case_control"] and "SPC = 1" in cards["case_control"]
    assert cards["card_count"] == {
        "GRID": 1 + N_BEAMS * n_st, "CBAR": 5 * N_ELEM_SEG * N_BEAMS, "PBAR": 1, "MAT1": 1,
        "RBE2": 1, "CONM2": 1, "SPC1": 1, "EIGRL": 1, "PARAM": 1, "ENDDATA": 1}
    assert cards["params"] == {"COUPMASS": [1]}  # consistent mass, as wheeliso's element
    assert cards["eigrl"]["10"]["nd"] == 20
    assert cards["grid_cp"] == [0]


def test_grids_sit_where_the_fold_geometry_puts_them(cards):
    xyz = {int(k): np.array(v) for k, v in cards["grids"].items()}
    np.testing.assert_allclose(xyz[1], [0.0, 0.0, H_AF], atol=1e-15)  # wheel CoM
    plate = cards["rbe2"]["81"]["gm"]
    clamps = cards["spc1"][0]["nodes"]
    for n in plate:  # plate edge: radius lh4 at the level of A
        assert np.hypot(*xyz[n][:2]) == pytest.approx(LH4, rel=1e-12)
        assert xyz[n][2] == pytest.approx(0.0, abs=1e-15)
    for n in clamps:  # clamp: out lh4 + lh1 + lh2 + lh3, down lv1, up lv2
        assert np.hypot(*xyz[n][:2]) == pytest.approx(LH4 + LH1 + LH2 + LH3, rel=1e-12)
        assert xyz[n][2] == pytest.approx(-LV1 + LV2, abs=1e-15)
    z = np.array([p[2] for p in xyz.values()])
    assert z.min() == pytest.approx(-LV1, rel=1e-12)


def test_pbar_and_mat1_follow_the_section_formulas(cards):
    (pbar,) = cards["pbars"].values()
    assert pbar["A"] == pytest.approx(B * T, rel=1e-12)
    # plane 1 = the orientation vector = the width: I1 bends across the width (t b^3/12)
    assert pbar["i1"] == pytest.approx(T * B**3 / 12, rel=1e-12)
    assert pbar["i2"] == pytest.approx(B * T**3 / 12, rel=1e-12)
    assert pbar["j"] == pytest.approx(_roark_J(B, T), rel=1e-10)
    # K1, K2 blank: no shear flexibility (pyNastran shows a blank as its default 1e8)
    assert pbar["k1"] == pbar["k2"] == 1e8 and pbar["i12"] == 0.0
    assert cards["mat1"]["1"] == {"E": E, "G": G, "nu": pytest.approx(E / (2 * G) - 1,
                                                                       rel=1e-15), "rho": RHO}


def test_cbar_orientation_is_the_strips_width_direction(cards):
    xyz = {int(k): np.array(v) for k, v in cards["grids"].items()}
    assert len(cards["cbars"]) == 80
    for el in cards["cbars"].values():
        a, b = (xyz[n] for n in el["nodes"])
        axis = (b - a) / np.linalg.norm(b - a)
        v = np.array(el["x"])
        assert el["g0"] is None and el["offt"] == "GGG"
        mid = 0.5 * (a + b)
        tangential = np.array([-mid[1], mid[0], 0.0]) / np.hypot(mid[0], mid[1])
        # "flat" strips of a radial fold: the width runs tangentially on every segment
        assert abs(v @ tangential) == pytest.approx(1.0, rel=1e-9)
        assert abs(v @ axis) < 1e-9


def test_wheel_mass_rigid_plate_and_clamps(cards):
    (conm2,) = cards["conm2"].values()
    assert conm2["nid"] == 1 and conm2["cid"] == 0 and conm2["X"] == [0.0, 0.0, 0.0]
    assert conm2["mass"] == pytest.approx(4.0 + 2.0, rel=1e-15)  # mf + mb
    # I11, I21, I22, I31, I32, I33 about the CoM: Ifx + Ibx, 0, Ify + Iby, 0, 0, Ifz + Ibz
    np.testing.assert_allclose(conm2["I"], [0.035, 0, 0.035, 0, 0, 0.060], rtol=1e-15)
    (rbe2,) = cards["rbe2"].values()
    assert rbe2["gn"] == 1 and rbe2["cm"] == "123456"
    assert sorted(rbe2["gm"]) == [2, 3, 4, 5]  # Zhou & Li Fig. 3 plate nodes
    (spc,) = cards["spc1"]
    assert spc["sid"] == 1 and spc["components"] == "123456"
    assert sorted(spc["nodes"]) == [82, 83, 84, 85]  # Fig. 3 base nodes (22-25 at 1/seg)


def test_timoshenko_platform_maps_to_pbar_k1_k2(tmp_path):
    design, _ = load_design(EXAMPLE)
    pd = design.platform
    assert pd is not None
    shear = replace(design, platform=replace(pd, platform=replace(
        pd.platform, shear_deformation=True), include_beam_mass=False))
    path = tmp_path / "shear.bdf"
    path.write_text(bdf_text(shear, design_sha256="0" * 64, source="x.toml"))
    (pbar,) = _read_back(path)["pbars"].values()
    assert pbar["k1"] == pytest.approx(5 / 6, rel=1e-15)  # kappa of a rectangle
    assert pbar["k2"] == pytest.approx(5 / 6, rel=1e-15)
    assert _read_back(path)["mat1"]["1"]["rho"] == 0.0  # massless beams


def test_committed_deck_is_regenerated_identically(tmp_path):
    """Regenerate the fixture (from the repository root):
    ``wheeliso export examples/zhou_li_2012_platform.toml --bdf /tmp/d/zhou_li_2012_platform.bdf
    && cp /tmp/d/zhou_li_2012_platform.bdf tests/fe/data/``. Only the version line may differ.
    """
    new = _export(tmp_path, name="zhou_li_2012_platform.bdf").read_text().splitlines()
    old = FIXTURE.read_text().splitlines()
    assert new[0].startswith("$ wheeliso ") and old[0].startswith("$ wheeliso ")
    assert new[1:] == old[1:]
    assert len(old) > 180


def test_every_line_fits_72_columns_and_grids_keep_10_digits():
    """Nastran reads 72 columns; shortened reals keep >= 10 significant digits, so every
    coordinate is within 5e-10 relative of the mesh (the node positions of the design)."""
    text = FIXTURE.read_text()
    lines = [ln for ln in text.splitlines() if not ln.startswith("$")]
    assert max(map(len, lines)) <= 72
    design, _ = load_design(EXAMPLE)
    assert design.platform is not None
    mesh = design.platform.platform.mesh(master_height=design.platform.h_AF)
    grids = [ln.split(",") for ln in lines if ln.startswith("GRID,")]
    xyz = np.array([[float(v) for v in g[3:6]] for g in grids])
    assert [int(g[1]) for g in grids] == list(mesh.node_ids)
    np.testing.assert_allclose(xyz, mesh.nodes, rtol=5e-10, atol=1e-30)


@pytest.mark.parametrize("x", [0.0015, 1.0 / 3.0, -2.5e-18, 2.1e11, 0.0, -1.836970198721030e-16,
                               1.2345678901234567e-300])
def test_numbers_read_back_within_a_field(x):
    text = format_number(x)
    assert len(text) <= 16
    # at least 10 significant digits: half a unit of the 10th is <= 5e-10 relative
    assert float(text) == pytest.approx(x, rel=5e-10, abs=0.0)


def test_support_design_is_refused_in_one_line(tmp_path, capsys):
    support = ROOT / "examples" / "zhou_li_2012.toml"
    assert main(["export", str(support), "--bdf", str(tmp_path / "s.bdf")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--bdf needs a [platform]" in err[0]
    assert not (tmp_path / "s.bdf").exists()


def test_export_needs_a_file_to_write(capsys):
    assert main(["export", str(EXAMPLE)]) == 2
    assert "--mat FILE, --bdf FILE or both" in capsys.readouterr().err


def test_bdf_and_mat_together(tmp_path):
    assert main(["export", str(EXAMPLE), "--bdf", str(tmp_path / "p.bdf"),
                 "--mat", str(tmp_path / "p.mat")]) == 0
    assert (tmp_path / "p.bdf").exists() and (tmp_path / "p.mat").exists()


def test_header_records_version_and_design_hash(tmp_path):
    import hashlib

    from wheeliso import __version__

    text = _export(tmp_path).read_text()
    assert text.startswith(f"$ wheeliso {__version__}:")
    assert f"$ {hashlib.sha256(EXAMPLE.read_bytes()).hexdigest()}\n" in text
    assert sys.version_info >= (3, 11)
