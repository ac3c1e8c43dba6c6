"""Nastran deck in (io/designfile/nastran_deck.py): wheeliso's own free-field reader.

Round trip: the committed deck of the paper platform (tests/fe/data/zhou_li_2012_platform.bdf,
written by ``wheeliso export``) read back gives the same FE model as the design it came
from: the first 20 frequencies, K_A, Ks and h_AS to 1e-9 relative (issue 10, section 3).
The deck keeps every real to at least 10 significant digits, so 1e-9 has room.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse.linalg as spl

from wheeliso.errors import InputError
from wheeliso.fe.model import wheel_on_platform
from wheeliso.fe.stiffness import effective_stiffness
from wheeliso.io.designfile.config import load_design
from wheeliso.io.designfile.nastran_deck import parse_cards, read_platform

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_platform.toml"
DECK = Path(__file__).parent / "data" / "zhou_li_2012_platform.bdf"


def _first_20(system) -> np.ndarray:
    """Undamped angular frequencies by shift-invert Lanczos about 0 (a dense eigh(K, M)
    loses ~1e-5 on the low modes of this ill-scaled pencil)."""
    w2 = spl.eigsh(system.K.tocsc(), 20, system.M.tocsc(), sigma=0.0, which="LM",
                   tol=1e-14)[0]
    return _cluster_means(np.sqrt(np.sort(w2)))


def _cluster_means(w: np.ndarray, rel: float = 1e-8) -> np.ndarray:
    """``w`` (ascending) with each cluster of (nearly) equal values -- the symmetric pairs
    of the four-beam platform, within ``rel`` of each other -- replaced by its mean. How
    round-off splits a repeated eigenvalue depends on the Lanczos start vector (random) and
    reaches ~1e-9 of 6.4e3 rad/s; the mean of a cluster is well conditioned."""
    out = w.copy()
    start = 0
    for i in range(1, w.size + 1):
        if i == w.size or w[i] - w[i - 1] > rel * w[i]:
            out[start:i] = w[start:i].mean()
            start = i
    return out


@pytest.fixture(scope="module")
def pair():
    design, _ = load_design(EXAMPLE)
    pd = design.platform
    assert pd is not None
    mp, wheel = read_platform(DECK)
    a = wheel_on_platform(pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO)
    b = wheel_on_platform(mp, design.wheel, h_AF=mp.master_height, h_AO=pd.h_AO)
    return design, mp, wheel, a, b


def test_deck_reads_to_the_designs_mesh(pair):
    design, mp, wheel, _, _ = pair
    assert mp.frame.n_nodes == 85 and mp.frame.n_elements == 80
    assert mp.master_height == pytest.approx(0.02, rel=1e-15)  # h_AF of the design file
    assert mp.plate_radius == pytest.approx(0.025, rel=1e-12)  # lh4
    assert mp.n_beams == 4 and sorted(mp.frame.clamped) == [81, 82, 83, 84]
    assert wheel is not None and wheel.mass == 6.0 and wheel.inertia == (0.035, 0.035, 0.06)


def test_round_trip_first_20_frequencies(pair):
    *_, a, b = pair
    np.testing.assert_allclose(_first_20(b), _first_20(a), rtol=1e-9)


def test_round_trip_effective_stiffness(pair):
    design, mp, *_ = pair
    ea = effective_stiffness(design.platform.platform)
    eb = effective_stiffness(mp.mesh(master_height=0.0))
    scale = np.max(np.abs(ea.K_A))
    assert np.max(np.abs(eb.K_A - ea.K_A)) <= 1e-9 * scale
    np.testing.assert_allclose(eb.Ks, ea.Ks, rtol=1e-9)
    assert eb.h_AS == pytest.approx(ea.h_AS, rel=1e-9)


def test_pbeaml_bar_gives_the_rectangle_formulas(tmp_path):
    """PBEAML BAR DIM1 (local y) x DIM2 (local z) = the strip b x t: same rigidities as
    the PBAR of the exported deck (A = b t, I1 = t b^3/12, I2 = b t^3/12, Roark J)."""
    text = DECK.read_text().replace(
        "PBAR,1,1,1.5e-05,1.25e-10,2.8125e-12,1.0186919851e-11,0.0",
        "PBEAML,1,1,,BAR\n,0.01,0.0015")
    assert "PBEAML" in text
    path = tmp_path / "pbeaml.bdf"
    path.write_text(text)
    mp, _ = read_platform(path)
    ref, _ = read_platform(DECK)
    for k in ("EA", "EIy", "EIz", "GJ", "rhoA", "rhoIp"):
        np.testing.assert_allclose(getattr(mp.frame.props, k), getattr(ref.frame.props, k),
                                   rtol=1e-10)


def _deck(tmp_path: Path, body: str) -> Path:
    p = tmp_path / "d.bdf"
    p.write_text("SOL 103\nCEND\nBEGIN BULK\n" + body + "\nENDDATA\n")
    return p


SMALL = """GRID,1,,0.0,0.0,0.02
GRID,2,,0.1,0.0,0.0
GRID,3,,0.2,0.0,0.0
CBAR,1,1,2,3,0.0,1.0,0.0
PBAR,1,1,1.0e-4,1.0e-9,2.0e-9,3.0e-9
MAT1,1,2.1e11,8.0e10,,7850.0
RBE2,9,1,123456,2
SPC1,1,123456,3
"""


def test_unsupported_cards_are_listed_in_one_error(tmp_path):
    path = _deck(tmp_path, SMALL + "CQUAD4,5,1,1,2,3,4\nCELAS2,6,1.0,2,1\nFORCE,1,2,,1.0\n")
    with pytest.raises(InputError) as e:
        read_platform(path)
    msg = str(e.value)
    assert "\n" not in msg and "CELAS2, CQUAD4, FORCE" in msg and "bdf" in msg


def test_small_deck_builds_and_clamps(tmp_path):
    mp, wheel = read_platform(_deck(tmp_path, SMALL))
    assert wheel is None and mp.frame.clamped == (2,) and mp.frame.rigid == {0: (1,)}
    # I1 (plane 1 = local y, the reference vector) -> EIz; I2 -> EIy
    assert mp.frame.props.EIz[0] == pytest.approx(2.1e11 * 1.0e-9)
    assert mp.frame.props.EIy[0] == pytest.approx(2.1e11 * 2.0e-9)
    assert mp.frame.props.GAy is None


@pytest.mark.parametrize("edit, words", [
    (("CBAR,1,1,2,3,0.0,1.0,0.0", "CBAR,1,1,2,3,7"), "G0"),
    (("SPC1,1,123456,3", "SPC1,1,123,3"), "C must be 123456"),
    (("RBE2,9,1,123456,2", "RBE2,9,1,123,2"), "CM must be 123456"),
    (("GRID,2,,0.1,0.0,0.0", "GRID,2,5,0.1,0.0,0.0"), "GRID"),
    (("GRID,3,,0.2,0.0,0.0", "GRID,4,,0.2,0.0,0.0"), "no GRID card"),
    (("GRID,1,,0.0,0.0,0.02", "GRID,1,,0.01,0.0,0.02"), "z axis"),
])
def test_bad_decks_get_one_line_errors(tmp_path, edit, words):
    with pytest.raises(InputError, match=words) as e:
        read_platform(_deck(tmp_path, SMALL.replace(*edit)))
    assert "\n" not in str(e.value)


def test_reals_in_nastran_notations():
    (card,) = parse_cards("BEGIN BULK\nGRID,1,,1.5-3,2.0D+1,-3.+2\nENDDATA\n")
    from wheeliso.io.designfile.nastran_deck import _real

    assert [_real(card, i) for i in (2, 3, 4)] == [1.5e-3, 20.0, -300.0]


def _design_file(tmp_path: Path, platform_lines: str, deck: Path = DECK,
                 extra: str = "") -> Path:
    wheel = EXAMPLE.read_text().split("[platform]")[0]
    (tmp_path / "deck.bdf").write_text(deck.read_text())
    path = tmp_path / "d.toml"
    path.write_text(wheel.replace('reference = "zhou_li_2012"', "") + "[platform]\n"
                    'bdf = "deck.bdf"\n' + platform_lines + extra)
    return path


def test_design_with_bdf_gives_the_template_designs_analysis(tmp_path):
    """Through the design file and the pipeline: the same frequencies and Ks as the
    template design the deck was exported from (the round trip at 1e-9)."""
    from wheeliso.fe.stiffness import effective_stiffness
    from wheeliso.pipeline import design_model

    design_b, _ = load_design(_design_file(tmp_path, "h_AO_m = 0.055\n"))
    design_a, _ = load_design(EXAMPLE)
    assert design_b.platform.h_AF == pytest.approx(design_a.platform.h_AF, rel=1e-15)
    np.testing.assert_allclose(_first_20(design_model(design_b)),
                               _first_20(design_model(design_a)), rtol=1e-9)
    np.testing.assert_allclose(effective_stiffness(design_b.platform.platform).Ks,
                               effective_stiffness(design_a.platform.platform).Ks, rtol=1e-9)


@pytest.mark.parametrize("lines, words", [
    ("h_AF_m = 0.02\n", "platform.h_AF_m cannot be set beside it"),
    ("lh1_m = 0.02\n", "platform.lh1_m cannot be set beside it"),
    ("h_AO_m = 0.01\n", "lowest node"),
])
def test_bdf_design_errors_name_the_key(tmp_path, lines, words):
    with pytest.raises(InputError, match=words) as e:
        load_design(_design_file(tmp_path, lines))
    assert "\n" not in str(e.value)


def test_bdf_conm2_must_agree_with_the_wheel(tmp_path):
    path = _design_file(tmp_path, "")
    deck = tmp_path / "deck.bdf"
    deck.write_text(deck.read_text().replace("CONM2,82,1,0,6.0,", "CONM2,82,1,0,7.0,"))
    with pytest.raises(InputError, match=r"CONM2 .* differs from \[wheel\]"):
        load_design(path)


def test_bdf_with_reference_or_control_is_refused(tmp_path):
    path = _design_file(tmp_path, "", extra="\n[control]\ngain = 1.0\n")
    with pytest.raises(InputError, match="control"):
        load_design(path)


def test_timoshenko_round_trip(tmp_path):
    """A Timoshenko platform exported (PBAR K1 = K2 = 5/6) and read back: same first 20
    frequencies and Ks to 1e-9 (K1 G A is wheeliso's kappa G A)."""
    from dataclasses import replace

    from wheeliso.io.exports.nastran import bdf_text

    design, _ = load_design(EXAMPLE)
    pd = design.platform
    shear = replace(pd.platform, shear_deformation=True)
    path = tmp_path / "shear.bdf"
    path.write_text(bdf_text(replace(design, reference=None,
                                     platform=replace(pd, platform=shear)),
                             design_sha256="0" * 64, source="x.toml"))
    mp, _ = read_platform(path)
    assert mp.frame.props.GAy is not None
    a = wheel_on_platform(shear, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO)
    b = wheel_on_platform(mp, design.wheel, h_AF=mp.master_height, h_AO=pd.h_AO)
    np.testing.assert_allclose(_first_20(b), _first_20(a), rtol=1e-9)
    assert _first_20(a)[6] < _first_20(wheel_on_platform(
        pd.platform, design.wheel, h_AF=pd.h_AF, h_AO=pd.h_AO))[6]  # shear softens
    np.testing.assert_allclose(effective_stiffness(mp.mesh()).Ks,
                               effective_stiffness(shear).Ks, rtol=1e-9)


def test_massless_deck_needs_include_beam_mass_false(tmp_path):
    path = _design_file(tmp_path, "")
    deck = tmp_path / "deck.bdf"
    deck.write_text(deck.read_text().replace("MAT1,1,210000000000.0,80000000000.0,0.3125,"
                                             "7850.0", "MAT1,1,210000000000.0,80000000000.0"
                                             ",0.3125,0.0"))
    with pytest.raises(InputError, match="include_beam_mass = false"):
        load_design(path)
    path.write_text(path.read_text() + "include_beam_mass = false\n")
    assert load_design(path)[0].platform.include_beam_mass is False
