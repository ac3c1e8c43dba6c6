"""`wheeliso analyze` on a design given by its platform geometry (FE model)."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest

from wheeliso import InputError
from wheeliso.cli import main
from wheeliso.io.designfile.config import parse_design
from wheeliso.papers.zhou_li_2012 import H_AS_PAPER_M, KS_PAPER, TABLE3_FEM_HZ

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "zhou_li_2012_platform.toml"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("fe") / "out"
    assert main(["analyze", str(EXAMPLE), "--out", str(out), "--quiet"]) == 0
    return out, json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_platform_outputs_are_written(run):
    out, _ = run
    names = {p.name for p in out.iterdir()}
    for stem in ("platform_3d", "mode_shapes", "transmission_fe_vs_reduced", "campbell"):
        assert f"{stem}.png" in names and f"{stem}.svg" not in names  # PNG only by default


@pytest.mark.slow
def test_summary_holds_the_effective_stiffness_beside_the_paper(run):
    _, s = run
    p = s["platform"]
    ks = list(p["Ks"].values())
    # paper section 3.3.1 prints Ks to 5 digits; the digest's reading of the layout
    # reproduces every term within 0.5 % (docs/fe.md): 1 % allows for the reading
    assert ks == pytest.approx(list(KS_PAPER), rel=0.01)
    assert p["h_AS_m"] == pytest.approx(H_AS_PAPER_M, rel=0.01)
    K_A = p["K_A"]["matrix"]
    # Eq. (6) structure: K_A[0][4] = -h_AS kx, K_A[4][4] = kb + h_AS^2 kx
    assert K_A[0][4] == pytest.approx(-p["h_AS_m"] * ks[0], rel=1e-6)
    assert K_A[4][4] == pytest.approx(ks[4] + p["h_AS_m"] ** 2 * ks[0], rel=1e-6)
    assert p["diagonal_fit_residual"] < 1e-8


@pytest.mark.slow
def test_summary_holds_fe_and_reduced_frequencies_and_critical_speeds(run):
    _, s = run
    p = s["platform"]
    fe = p["fe_natural_frequencies_undamped_hz"]
    assert len(fe) == 7
    # Table 3 FEM: torsion 9.36, axial 13.80, local 330.23 Hz; beam density assumed
    # (7850 kg/m^3), so 1 % on these three (docs/fe.md discusses the radial pairs)
    assert fe[2] == pytest.approx(TABLE3_FEM_HZ[2], rel=0.01)
    assert fe[3] == pytest.approx(TABLE3_FEM_HZ[3], rel=0.01)
    assert fe[6] == pytest.approx(TABLE3_FEM_HZ[6], rel=0.01)
    # FE and reduced models agree (paper section 3.3.1: "compare well"), within the
    # beam-mass effect of < 0.5 %
    assert fe[:6] == pytest.approx(p["reduced_natural_frequencies_hz"], rel=5e-3)
    crit = p["critical_speeds_rpm"]
    assert crit["fe"] == pytest.approx(crit["reduced"], rel=5e-3)
    assert crit["fe"][0] == pytest.approx(650.0, abs=15.0)  # paper Fig. 6, read off a plot
    basis = p["modal_basis"]
    chosen = basis["candidates"].index(basis["n_modes"])
    assert basis["max_relative_error_of_7_lowest_frequencies"][chosen] <= basis["tolerance"]
    # the basis carries the static correction (2 blocks x 6 inputs) and is checked by its
    # responses at O too (issue 22): the size chosen is the last tried, within tolerance
    assert basis["residual_vectors"] == 12
    rc = basis["response_check"]
    assert rc["candidates"][-1] == basis["n_modes"]
    assert rc["max_relative_error_of_outputs_at_O"][-1] <= basis["tolerance"]
    assert 3600.0 in rc["checked_at_speed_rpm"] and rc["direct_solves"] >= 5
    verdict = {c["key"]: c["verdict"] for c in s["criteria"]}
    assert verdict["seventh_above_max_speed"] == "pass"  # 328 Hz > 6000 rpm / 60 = 100 Hz


def _example() -> dict:
    return tomllib.loads(EXAMPLE.read_text())


def test_support_and_platform_together_is_an_error():
    data = _example()
    data["support"] = {"h_AS_m": 0.02}
    with pytest.raises(InputError, match=r"either \[support\] .* or \[platform\]"):
        parse_design(data)


@pytest.mark.parametrize(("key", "value", "message"), [
    ("lv1_m", -0.05, r"platform\.lv1_m must be >= 1e-06 m .*, got -0.05 m"),
    ("strip_thickness_m", 0.02, r"thickness"),
    ("layout", "zigzag", r"platform.layout must be one of paper"),
    ("elements_per_segment", 0, r"platform.elements_per_segment must be a whole number"),
])
def test_geometry_errors_name_the_parameter(key, value, message):
    data = _example()
    data["platform"][key] = value
    with pytest.raises(InputError, match=message):
        parse_design(data)


def test_cli_geometry_error_exits_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text().replace("lh2_m = 0.030", "lh2_m = 0.0"))
    assert main(["analyze", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert "platform.lh2_m must be >= 1e-06 m" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_layout_and_mesh_studies_are_reported(run):
    _, s = run
    st = {k: t["records"] for k, t in s["reference"]["studies"].items()}
    rows = {r["layout"]: r for r in st["layouts"]}
    assert set(rows) == {"paper", "plate_lh1", "last_tangential", "strip_turned"}
    # the default reading reproduces every printed term within 1 % (5-digit print,
    # docs/fe.md); every other reading misses at least one term by more than 3 %
    assert max(abs(d) for d in rows["paper"]["relative_difference"]) < 0.01
    for name in ("plate_lh1", "last_tangential", "strip_turned"):
        assert max(abs(d) for d in rows[name]["relative_difference"]) > 0.03
    mesh = [r for r in st["mesh_and_beam_mass"] if r["beam_mass"]]
    # Hermite beams: system modes converge quickly; 4 vs 8 elements per segment agree
    f4 = next(r["frequencies_hz"] for r in mesh if r["elements_per_segment"] == 4)
    f8 = next(r["frequencies_hz"] for r in mesh if r["elements_per_segment"] == 8)
    assert f4 == pytest.approx(f8, rel=1e-5)
    massless = next(r for r in st["mesh_and_beam_mass"] if not r["beam_mass"])
    # beam mass lowers the system modes ("slightly higher" without it, paper s. 3.3.1)
    assert all(a > b for a, b in zip(massless["frequencies_hz"], f4[:6], strict=True))
    assert "## Fold layouts" in (run[0] / "summary.md").read_text()


@pytest.mark.slow
def test_platform_csvs_hold_the_mesh_and_the_modes_drawn(run):
    import csv

    out, summary = run
    with (out / "platform_3d.csv").open(encoding="utf-8") as fh:
        mesh = list(csv.DictReader(fh))
    p = summary["platform"]
    # four folded beams of five segments, elements_per_segment each
    assert len(mesh) == p["n_beams"] * 5 * p["elements_per_segment"]
    with (out / "mode_shapes.csv").open(encoding="utf-8") as fh:
        modes = list(csv.DictReader(fh))
    freqs = sorted({(int(r["mode"]), float(r["frequency_hz"])) for r in modes})
    fe = p["fe_natural_frequencies_undamped_hz"]
    assert [f for _, f in freqs] == pytest.approx(fe[:len(freqs)], rel=1e-9)
    with (out / "transmission_fe_vs_reduced.csv").open(encoding="utf-8") as fh:
        comp = list(csv.DictReader(fh))
    assert {(r["case"], r["model"]) for r in comp} == {
        ("static", "FE"), ("static", "reduced"), ("dynamic", "FE"), ("dynamic", "reduced")}
