"""``wheeliso analyze`` on a design with ``[spectrum]`` and a broadband PSD CSV: the files,
their columns, the summary, the resolved design, the progress count."""

from __future__ import annotations

import csv
import json
import math
from collections import defaultdict

import pytest

from wheeliso import InputError, analyze_design
from wheeliso.cli import main
from wheeliso.io.designfile.config import load_design, parse_design, template_text
from wheeliso.io.reports.spectra_files import SPECTRA_COLUMNS
from wheeliso.io.reports.write import report_files
from wheeliso.pipeline import run_size

#: whole analyze runs in a module fixture: the full suite's (``--full``), to keep the
#: fast default run under 2 minutes
pytestmark = pytest.mark.slow

H_COM = 0.02 + 0.055  # h_AF + h_AO of the template (Zhou & Li 2012 Table 1) [m]
# a power law between two rows: S = S1 (f / f1)^n, n = log(S2 / S1) / log(f2 / f1)
F1, F2, S1, S2 = 1.0, 1000.0, 1e-6, 1e-8
PSD_CSV = f"frequency_hz,Fx_N2_per_Hz,Tz_N2_m2_per_Hz\n{F1},{S1},1e-9\n{F2},{S2},1e-9\n"
SPECTRUM = """
[spectrum]
speed_distribution = "histogram"
speed_bin_edges_rpm = [3600.0, 4800.0, 6000.0]
speed_bin_weights = [1.0, 3.0]
n_frequencies = 200

[disturbance]
broadband_psd_csv = "psd.csv"
broadband_speed_rpm = 4000.0
"""


def _design_file(tmp_path):
    text = template_text().replace("n_speeds = 1321", "n_speeds = 101")
    text = "\n".join(ln for ln in text.splitlines() if not ln.startswith("reference ="))
    (tmp_path / "psd.csv").write_text(PSD_CSV, encoding="utf-8")
    cfg = tmp_path / "design.toml"
    cfg.write_text(text + "\n" + SPECTRUM, encoding="utf-8")
    return cfg


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("spectra")
    cfg = _design_file(tmp)
    out = tmp / "out"
    assert main(["analyze", str(cfg), "--out", str(out), "--quiet"]) == 0
    return cfg, out


def test_the_run_writes_spectra_csv_and_the_figure(run):
    cfg, out = run
    design, _ = load_design(cfg)
    names = {p.name for p in out.iterdir()}
    files = {"spectra.csv", "spectra_force.png", "spectra_moment.png"}
    assert files <= names and "spectra.png" not in names
    assert files <= set(report_files(design))


def test_the_report_links_the_shared_csv_under_both_spectra_figures(run):
    """spectra.csv holds the curves of both spectra figures: each figure's "Files:" line
    in report.html links it beside the figure's own PNG."""
    _, out = run
    page = (out / "report.html").read_text(encoding="utf-8")
    lines = [ln for ln in page.split("Files: ")[1:] if "spectra_" in ln.split("</figcaption>")[0]]
    assert len(lines) == 2
    for line in lines:
        caption = line.split("</figcaption>")[0]
        assert '<a href="spectra.csv">' in caption


def test_a_design_without_spectrum_writes_no_spectra(tmp_path):
    cfg = tmp_path / "plain.toml"
    cfg.write_text(template_text(), encoding="utf-8")
    design, _ = load_design(cfg)
    assert not any(n.startswith("spectra") for n in report_files(design))


def _groups(out):
    with (out / "spectra.csv").open(encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        assert tuple(reader.fieldnames or ()) == SPECTRA_COLUMNS
        groups: dict[tuple[str, str, str], list[dict[str, str]]] = defaultdict(list)
        for row in reader:
            groups[(row["source"], row["disturbance"], row["mount"])].append(row)
    return groups


def test_spectra_csv_holds_every_source_and_mount(run):
    _, out = run
    groups = _groups(out)
    expected = {(s, d, m) for s, d in [("speed_averaged", "static"),
                                       ("speed_averaged", "dynamic"),
                                       ("speed_averaged", "combined"),
                                       ("broadband", "broadband")]
                for m in ("isolator", "hard_mounted")}
    assert set(groups) == expected
    for key, rows in groups.items():
        f = [float(r["frequency_hz"]) for r in rows]
        assert all(b > a for a, b in zip(f, f[1:], strict=False)), key
        assert all(float(r[c]) >= 0.0 for r in rows for c in SPECTRA_COLUMNS[4:]), key
    assert len(groups[("speed_averaged", "static", "isolator")]) == 200


def test_broadband_hard_mounted_rms_is_the_power_law_integral(run):
    """Hard-mounted: Fx_out = Fx, My_out = h Fx, Mz_out = Tz; a power law integrates to
    S1 f1 ((f2 / f1)^(n + 1) - 1) / (n + 1). Trapezoids on 200 log-spaced points of
    spacing d = ln(1000) / 199 err by ~(d^2 / 12) n (n - 1) = 1.1e-4 of the mean square,
    half that of the RMS."""
    _, out = run
    n = math.log(S2 / S1) / math.log(F2 / F1)
    ms = S1 * F1 * ((F2 / F1) ** (n + 1) - 1) / (n + 1)
    s = json.loads((out / "summary.json").read_text())["spectra"]
    (bb,) = [e for e in s["sources"] if e["source"] == "broadband"]
    assert bb["speed_rpm"] == 4000.0
    rms = bb["rms"]
    assert rms["Fx_out_N"]["hard_mounted"] == pytest.approx(math.sqrt(ms), rel=1e-4)
    assert rms["My_out_N_m"]["hard_mounted"] == pytest.approx(H_COM * math.sqrt(ms), rel=1e-4)
    assert rms["Mz_out_N_m"]["hard_mounted"] == pytest.approx(math.sqrt(1e-9 * (F2 - F1)),
                                                              rel=1e-9)
    assert rms["Fy_out_N"]["hard_mounted"] == 0.0
    assert rms["Fy_out_N"]["isolator_over_hard_mounted_db"] is None
    # the CSV's PSD columns: Fx_out = S_Fx (the power law), My_out = h^2 S_Fx, Mz_out = S_Tz
    rows = _groups(out)[("broadband", "broadband", "hard_mounted")]
    for r in rows[::37]:
        s_fx = S1 * (float(r["frequency_hz"]) / F1) ** n
        assert float(r["Fx_out_N2_per_Hz"]) == pytest.approx(s_fx, rel=1e-9)
        assert float(r["My_out_N2_m2_per_Hz"]) == pytest.approx(H_COM**2 * s_fx, rel=1e-9)
        assert float(r["Mz_out_N2_m2_per_Hz"]) == pytest.approx(1e-9, rel=1e-12)
        assert float(r["Fy_out_N2_per_Hz"]) == float(r["Mx_out_N2_m2_per_Hz"]) == 0.0
    # the CSV's last cumulative RMS is the summary's RMS
    last = rows[-1]
    assert float(last["Fx_out_cumulative_rms_N"]) == pytest.approx(
        rms["Fx_out_N"]["hard_mounted"], rel=1e-9)


def test_summary_reports_the_isolation_in_db(run):
    _, out = run
    s = json.loads((out / "summary.json").read_text())["spectra"]
    assert s["speed_distribution"]["bin_edges_rpm"] == [3600.0, 4800.0, 6000.0]
    assert s["speed_distribution"]["bin_probabilities"] == [0.25, 0.75]
    assert s["hard_mount_com_height_above_O_m"] == pytest.approx(H_COM)
    combined = next(e for e in s["sources"] if e["disturbance"] == "combined")
    fx = combined["rms"]["Fx_out_N"]
    # 60-100 Hz is far above the 7-16 Hz modes: the isolator attenuates
    assert fx["isolator_over_hard_mounted_db"] == pytest.approx(
        20 * math.log10(fx["isolator"] / fx["hard_mounted"]), rel=1e-8)
    assert fx["isolator_over_hard_mounted_db"] < -20.0
    md = (out / "summary.md").read_text()
    assert "## Spectra at O: on the isolator and hard-mounted" in md
    assert "| isolator / hard-mounted [dB] |" in md
    assert f"{fx['isolator_over_hard_mounted_db']:+.1f}" in md


def test_the_resolved_design_reads_back_to_the_same_design(run):
    cfg, out = run
    p = json.loads((out / "summary.json").read_text())["provenance"]
    resolved = p["design_resolved"]
    assert resolved["spectrum"]["speed_bin_weights"] == [1.0, 3.0]
    assert [r["frequency_hz"] for r in resolved["disturbance"]["broadband_psd"]] == [F1, F2]
    assert parse_design(resolved) == load_design(cfg)


def test_progress_still_ends_at_run_size(tmp_path):
    class Count:
        units = 0

        def stage(self, name: str) -> None:
            pass

        def advance(self, n: int) -> None:
            self.units += n

    design, settings = load_design(_design_file(tmp_path))
    count = Count()
    analysis = analyze_design(design, settings, progress=count)
    assert analysis.spectra is not None
    assert count.units == run_size(design, settings)


def test_the_readme_example_reads_and_runs(tmp_path):
    """The README's [spectrum] / [disturbance] block and its PSD CSV, as written."""
    import re
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text()
    section = readme.split("## Spectra for a jitter budget", 1)[1].split("\n## ", 1)[0]
    (toml,) = re.findall(r"```toml\n(.*?)```", section, flags=re.S)
    (table,) = re.findall(r"```csv\n(.*?)```", section, flags=re.S)
    (tmp_path / "wheel_psd.csv").write_text(table, encoding="utf-8")
    text = template_text().replace("n_speeds = 1321", "n_speeds = 61")
    text = "\n".join(ln for ln in text.splitlines() if not ln.startswith("reference ="))
    cfg = tmp_path / "design.toml"
    cfg.write_text(text + "\n" + toml, encoding="utf-8")
    design, settings = load_design(cfg)
    assert design.spectrum is not None and design.spectrum.broadband is not None
    assert design.spectrum.broadband.components == ("Fx", "Fy", "Fz", "Tz")
    spectra = analyze_design(design, settings).spectra
    assert spectra is not None
    assert [e.name for e in spectra.entries] == ["static", "dynamic", "combined", "broadband"]


def test_an_undamped_crossing_in_the_speed_range_is_refused_naming_the_damping_keys(
        tmp_path):
    """No damping and an RWA range through the 644 rpm forward crossing: the mean square
    diverges, the refinement stops at its bound and says which keys add damping."""
    text = (template_text().replace("damping_beta_s = 1.0e-4", "damping_beta_s = 0.0")
            .replace('kind = "MWA"', 'kind = "RWA"')
            .replace("speed_range_rpm = [3600.0, 6000.0]", "speed_range_rpm = [-3000.0, 3000.0]")
            .replace("n_speeds = 1321", "n_speeds = 101")
            .replace("campbell_max_rpm = 6600.0", "campbell_max_rpm = 3300.0"))
    text = "\n".join(ln for ln in text.splitlines()
                     if not ln.startswith(("reference =", "first_six_max_hz")))
    cfg = tmp_path / "undamped.toml"
    cfg.write_text(text + "\n[spectrum]\n", encoding="utf-8")
    design, settings = load_design(cfg)
    with pytest.raises(InputError, match=r"spectrum of 'static' does not converge within "
                       r"50000 speeds .* add damping: support.damping_beta_s"):
        analyze_design(design, settings)
