"""``wheeliso presets [NAME]``: the list with sources, one preset in full, bad names."""

from __future__ import annotations

import subprocess
import sys

from wheeliso.cli import main
from wheeliso.io.designfile.presets import presets


def test_presets_lists_every_preset_with_kind_summary_and_source(capsys):
    assert main(["presets"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    for name, p in presets().items():
        i = lines.index(f"{name} ({p.kind})")
        assert lines[i + 1].strip() == p.summary()  # one line each
        assert lines[i + 2].startswith(f"    source: {p.source['citation'][:40]}")
    assert ("    RWA; Us 0.48 g cm, Ud 15.4 g cm^2; -6000 to 6000 rpm; not given: mass "
            "properties\n") in out  # HR16, 100 N m s
    assert "; 29 harmonics; not given: mass properties, speed range\n" in out  # 10 + 9 + 10
    assert "    MWA; mass properties, Us 1.8 g cm, Ud 3.6 g cm^2; 3600 to 6000 rpm\n" in out
    assert "NOT checked against Masterson, Miller & Grogan (2002)" in " ".join(out.split())
    assert 'preset = "NAME"' in out and "override" in out


def test_presets_name_shows_the_source_block(capsys):
    assert main(["presets", "honeywell_hr16_100nms"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    for key in ("citation", "where", "licence", "transcription", "derived", "not_given",
                "caveats"):
        assert f"{key}: " in out
    assert "static_imbalance_g_cm = 0.48" in out
    assert ("not given (the design file must give them): flywheel_mass_kg, "
            "flywheel_inertia_kg_m2, base_mass_kg, base_inertia_kg_m2") in out
    assert "unit_mass_kg = 12.0" in out  # [reference], shown, not used


def test_presets_unknown_name_exits_2_with_one_line(capsys):
    assert main(["presets", "hr16"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    (line,) = captured.err.splitlines()
    assert line.startswith("wheeliso: error: presets 'hr16' is not a known preset; did you "
                           "mean 'honeywell_hr16_100nms'")


def test_presets_through_the_entry_point():
    run = subprocess.run([sys.executable, "-m", "wheeliso", "presets", "ithaco_e_wheel"],
                         capture_output=True, text=True, check=False)
    assert run.returncode == 0, run.stderr
    assert "radial_force_N_per_rpm2 = [7.852e-08," in run.stdout
