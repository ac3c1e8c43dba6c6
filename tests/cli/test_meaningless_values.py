"""Values valid in syntax but physically meaningless, and numbers that are not numbers
(issue 21, sections 4 and 5): one line naming the key, exit 2, nothing written.

Each case is a shipped design with one value replaced or one table appended; before these
checks every case here ran to exit 0 (a harmonic coefficient of 1e300 kg m reported a
peak of 7e303 N) or ended in an internal error (exit 3). The bounds and their reasons are
those of docs/input.md (constants in io/designfile/bounds.py, disturbance/table.py and
disturbance/broadband.py); each expected message quotes the bound it names.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from wheeliso.cli import main

ROOT = Path(__file__).resolve().parents[2]
DEFAULT = ROOT / "src" / "wheeliso" / "data" / "zhou_li_2012.toml"
EXAMPLES = ROOT / "examples"
BASES = {"default": DEFAULT, "intelligent": EXAMPLES / "zhou_li_2012_intelligent.toml",
         "spectra": EXAMPLES / "zhou_li_2012_spectra.toml",
         "two_body": EXAMPLES / "zhou_li_2012_two_body.toml",
         "platform": EXAMPLES / "zhou_li_2012_platform.toml",
         "three_fold": EXAMPLES / "three_fold_platform.toml"}

Make = Callable[[Path], Path]


def _set(base: str, key: str, value: str) -> Make:
    """The design ``base`` with the line ``key = ...`` (its first) set to ``value``."""
    def make(tmp: Path) -> Path:
        text, n = re.subn(rf"(?m)^{re.escape(key)} = .*$", f"{key} = {value}",
                          BASES[base].read_text("utf-8"), count=1)
        assert n == 1, key
        p = tmp / "design.toml"
        p.write_text(text, "utf-8")
        return p
    return make


def _append(base: str, toml: str, files: dict[str, str] | None = None) -> Make:
    """The design ``base`` with ``toml`` appended and ``files`` written beside it."""
    def make(tmp: Path) -> Path:
        for name, content in (files or {}).items():
            (tmp / name).write_text(content, "utf-8")
        p = tmp / "design.toml"
        p.write_text(BASES[base].read_text("utf-8") + "\n" + toml, "utf-8")
        return p
    return make


def _harmonic(**cells: str) -> Make:
    return _append("default", "[[disturbance.harmonics]]\n"
                   + "".join(f"{k} = {v}\n" for k, v in cells.items()))


def _harmonic_csv(header: str, row: str) -> Make:
    return _append("default", '[disturbance]\nharmonics_csv = "h.csv"\n',
                   {"h.csv": f"{header}\n{row}\n"})


def _psd(f1: str, f2: str, s: str = "1e-6") -> Make:
    rows = "".join(f"[[disturbance.broadband_psd]]\nfrequency_hz = {f}\nFx_N2_per_Hz = {s}\n"
                   for f in (f1, f2))
    return _append("default", rows)


def _patches(patches: str) -> Make:  # [control] placement stays off in this example
    return _append("intelligent", f'[[control.placement_candidates]]\nname = "mine"\n'
                                  f"patches = {patches}\n")


CASES: list[tuple[str, Make, str]] = [
    # --- harmonic tables: coefficients (<= 10 kg m, 10 kg m^2) and orders (0.01..20)
    ("coefficient 1e300 kg m", _harmonic(harmonic="1.0", radial_force_kg_m="1e300"),
     "column 'radial_force_kg_m': must be <= 10 kg m"),
    ("coefficient 1000 kg m", _harmonic(harmonic="2.0", axial_force_kg_m="1000.0"),
     "column 'axial_force_kg_m': must be <= 10 kg m"),
    ("torque coefficient 11 kg m^2", _harmonic(harmonic="1.0", radial_torque_kg_m2="11.0"),
     "column 'radial_torque_kg_m2': must be <= 10 kg m^2"),
    # 10 kg m = C_Hz / (2 pi)^2: C_Hz <= 394.8 N/Hz^2 (table.py's docstring conversion)
    ("coefficient 1000 N/Hz^2", _harmonic(harmonic="3.0", radial_force_N_per_Hz2="1000.0"),
     "column 'radial_force_N_per_Hz2': must be <= 394.8 N/Hz^2"),
    # 10 kg m = C_rpm (60 / (2 pi))^2: C_rpm <= 0.1097 N/rpm^2
    ("csv coefficient 1 N/rpm^2", _harmonic_csv("harmonic,radial_force_N_per_rpm2", "1,1"),
     "column 'radial_force_N_per_rpm2': must be <= 0.1097 N/rpm^2"),
    ("order 1e6", _harmonic(harmonic="1e6", radial_force_kg_m="1e-6"),
     "column 'harmonic': must be within 0.01 <= |h| <= 20"),
    ("order 1e-300", _harmonic(harmonic="1e-300", radial_force_kg_m="1e-6"),
     "column 'harmonic': must be within 0.01 <= |h| <= 20"),
    ("order -25", _harmonic(harmonic="-25.0", radial_force_kg_m="1e-6"),
     "got -25"),
    ("csv order 0.005", _harmonic_csv("harmonic,radial_force_kg_m", "0.005,1e-6"),
     "column 'harmonic': must be within 0.01"),
    ("analysis order 1e-300", _set("default", "harmonic_orders", "[1e-300]"),
     "analysis.harmonic_orders must be a non-empty list of numbers (whole or fractional), "
     "each >= 0.01 and <= 20"),
    # --- numbers are numbers: a TOML string, digit separators, non-ASCII digits
    ('toml string "1"', _harmonic(harmonic='"1"', radial_force_kg_m="1e-6"),
     "column 'harmonic': expected a number, got the string '1'"),
    ('toml string "1e-6"', _harmonic(harmonic="1.0", radial_force_kg_m='"1e-6"'),
     "column 'radial_force_kg_m': expected a number, got the string '1e-6'"),
    ("csv 1_0", _harmonic_csv("harmonic,radial_force_kg_m", "1_0,1e-6"),
     "column 'harmonic': expected a number in ASCII decimal"),
    ("csv 1e-6_0", _harmonic_csv("harmonic,radial_force_kg_m", "1,1e-6_0"),
     "column 'radial_force_kg_m': expected a number in ASCII decimal"),
    ("csv full-width 1", _harmonic_csv("harmonic,radial_force_kg_m", "\uff11,1e-6"),
     "column 'harmonic': expected a number in ASCII decimal"),
    ("csv arabic-indic 3", _harmonic_csv("harmonic,radial_force_kg_m", "\u0663,1e-6"),
     "column 'harmonic': expected a number in ASCII decimal"),
    ("csv devanagari 2 in a coefficient",
     _harmonic_csv("harmonic,radial_force_kg_m", "1,\u0968e-6"),
     "column 'radial_force_kg_m': expected a number in ASCII decimal"),
    ("psd string frequency", _psd('"10"', "20.0"),
     "column 'frequency_hz': expected a number, got the string '10'"),
    ("psd csv full-width", _append(
        "default", '[disturbance]\nbroadband_psd_csv = "p.csv"\n',
        {"p.csv": "frequency_hz,Fx_N2_per_Hz\n10,1e-6\n\uff12\uff10,1e-6\n"}),
     "column 'frequency_hz': expected a number in ASCII decimal"),
    ("speed profile 1_0", _append(
        "default", '[run_up]\nprofile_csv = "s.csv"\n',
        {"s.csv": "time_s,speed_rpm\n0,3600\n1_0,6000\n"}),
     "column 'time_s': expected a number in ASCII decimal"),
    # --- broadband PSD: frequencies 1 mHz .. 100 kHz, values <= 1e6
    ("psd frequency 1e300 Hz", _psd("10.0", "1e300"),
     "row 2, column 'frequency_hz': must be within 0.001 .. 100000 Hz"),
    ("psd frequency 1e-300 Hz", _psd("1e-300", "10.0"),
     "row 1, column 'frequency_hz': must be within 0.001 .. 100000 Hz"),
    ("psd value 1e300", _psd("10.0", "20.0", "1e300"),
     "column 'Fx_N2_per_Hz': must be <= 1e+06"),
    # --- the wheel: masses >= 1 g, inertias >= 1e-9 kg m^2
    ("base mass 1e-300 kg", _set("default", "base_mass_kg", "1e-300"),
     "wheel.base_mass_kg must be >= 0.001 kg and <= 1000 kg"),
    ("flywheel mass 0.1 g", _set("default", "flywheel_mass_kg", "1e-4"),
     "wheel.flywheel_mass_kg must be >= 0.001 kg"),
    ("base inertia 1e-300", _set("default", "base_inertia_kg_m2", "[1e-300, 1e-300, 1e-300]"),
     "wheel.base_inertia_kg_m2[0] (Ix) must be >= 1e-09 kg m^2"),
    # --- criteria: frequency limits <= 100 kHz
    ("criterion 1e300 Hz", _set("default", "first_six_max_hz", "1e300"),
     "criteria.first_six_max_hz must be > 0 Hz and <= 100000 Hz"),
    ("axial criterion 1e6 Hz", _set("default", "axial_rotation_min_hz", "1e6"),
     "criteria.axial_rotation_min_hz must be >= 0 Hz and <= 100000 Hz"),
    # --- the support: stiffness >= 1 N/m, >= 1e-3 N m/rad
    ("stiffness 1e-300", _set("default", "stiffness_N_per_m", "[1e-300, 42816.0, 46056.0]"),
     "support.stiffness_N_per_m[0] (kx) must be >= 1 N/m"),
    ("rotational stiffness 1e-9",
     _set("default", "rotational_stiffness_N_m_per_rad", "[112.0, 112.0, 1e-9]"),
     "support.rotational_stiffness_N_m_per_rad[2] (kg) must be >= 0.001 N m/rad"),
    # --- a bearing's rigid-mount frequencies >= 1 Hz, given or from a stiffness
    ("bearing 1e-300 Hz", _set("two_body", "radial_frequency_hz", "1e-300"),
     "wheel.bearing.radial_frequency_hz must be >= 1 Hz"),
    # 1e-3 N/m on the 4 kg flywheel: sqrt(k/m) / 2 pi = 2.5e-3 Hz
    ("bearing stiffness 1e-3 N/m", _append("default", (
        "[wheel.bearing]\nradial_stiffness_N_per_m = 1e-3\naxial_stiffness_N_per_m = 1e6\n"
        "rocking_stiffness_N_m_per_rad = 1e4\n")),
     "wheel.bearing.radial_stiffness_N_per_m = 0.001 gives the flywheel a rigid-mount "
     "frequency of 0.002516 Hz; at least 1 Hz"),
    # --- control: an amplifier constant that is a short circuit, a weight that is a zero
    ("amplifier 1e-300 Ohm", _set("intelligent", "amplifier_constant_ohm", "1e-300"),
     "control.amplifier_constant_ohm must be >= 1 Ohm"),
    ("lqg weight 1e-300", _append("intelligent", (
        '[[control.compare]]\nlaw = "lqg"\nforce_weight_per_N2 = 1e-300\n')),
     "force_weight_per_N2 must be >= 1e-12 1/N^2"),
    # --- speed-bin weights (their sum overflowed: exit 3)
    ("speed_bin_weights 1e308", _set("spectra", "speed_bin_weights", "[1e308, 1e308, 1.0, 1.0]"),
     "spectrum.speed_bin_weights[0] must be <= 1e+15"),
    # --- placement patches on beams and segments that exist (placement off)
    ("patch on beam 7 of 4", _patches("[[7, 2]]"),
     "control.placement_candidates[0].patches[0]: beam 7 does not exist; the platform's "
     "beams are 0..3"),
    ("patch on beam -1", _patches("[[0, 2], [-1, 2]]"),
     "control.placement_candidates[0].patches[1]: beam -1 does not exist"),
    ("patch on segment 6", _patches("[[1, 6, 0.0, 0.5]]"),
     "segment 6 of beam 1 does not exist; its segments are 1..5"),
    ("patch on segment 0", _patches("[[1, 0]]"),
     "segment 0 of beam 1 does not exist"),
    # a general platform: three beams, folds of seven segments (examples/three_fold_platform)
    ("general platform: beam 3 of 3", _append(
        "three_fold", '[control]\n[[control.placement_candidates]]\nname = "x"\n'
                      "patches = [[3, 1]]\n"),
     "beam 3 does not exist; the platform's beams are 0..2 (platform.n_beams = 3)"),
    ("general platform: segment 8 of 7", _append(
        "three_fold", '[control]\n[[control.placement_candidates]]\nname = "x"\n'
                      "patches = [[2, 7], [2, 8]]\n"),
     "patches[1]: segment 8 of beam 2 does not exist; its segments are 1..7"),
]


def test_cases_are_distinct():
    ids = [c[0] for c in CASES]
    assert len(set(ids)) == len(ids)


@pytest.mark.parametrize(("make", "expect"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_meaningless_value_is_one_line_naming_the_key(make, expect, tmp_path, capsys):
    src = tmp_path / "in"
    src.mkdir()
    cfg = make(src)
    out = tmp_path / "out"
    capsys.readouterr()
    status = main(["analyze", str(cfg), "--out", str(out), "--quiet", "--no-figures"])
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert status == 2, captured
    assert len(lines) == 1, lines
    assert lines[0].startswith("wheeliso: error: ")
    assert expect in lines[0], lines[0]
    assert not out.exists()  # refused on reading, before the output folder


def test_the_bounds_are_inclusive(tmp_path):
    # the edges themselves are allowed: order 20 and 0.01, 10 kg m, 1 g, 1 N/m
    from wheeliso.io.designfile.config import load_design

    for make in (_harmonic(harmonic="20.0", radial_force_kg_m="10.0"),
                 _harmonic(harmonic="-0.01", radial_torque_kg_m2="10.0"),
                 _set("default", "base_mass_kg", "0.001"),
                 _set("default", "stiffness_N_per_m", "[1.0, 42816.0, 46056.0]")):
        folder = tmp_path / str(len(list(tmp_path.iterdir())))
        folder.mkdir()
        load_design(make(folder))


# ---------------------------------------------------------------------------- export
def test_export_refuses_one_file_for_mat_and_bdf(tmp_path, capsys):
    design = EXAMPLES / "zhou_li_2012_platform.toml"
    (tmp_path / "x.bin").touch()
    (tmp_path / "link.bin").symlink_to(tmp_path / "x.bin")
    for mat, bdf in (("x.bin", "x.bin"), ("x.bin", "./sub/../x.bin"),
                     ("x.bin", str(tmp_path / "x.bin")), ("x.bin", "link.bin")):
        capsys.readouterr()
        cwd = os.getcwd()
        os.chdir(tmp_path)
        try:
            status = main(["export", str(design), "--mat", mat, "--bdf", bdf])
        finally:
            os.chdir(cwd)
        lines = capsys.readouterr().err.splitlines()
        assert status == 2 and len(lines) == 1, (mat, bdf, lines)
        assert "both name the same file" in lines[0]
        assert (tmp_path / "x.bin").read_bytes() == b""  # nothing written
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.bin", "x.bin"]


# ---------------------------------------------------------------------------- locale
def _wheeliso(args: list[str], **env: str) -> subprocess.CompletedProcess[str]:
    full = {k: v for k, v in os.environ.items() if not k.startswith(("LC_", "PYTHONUTF8",
                                                                       "PYTHONIOENCODING"))}
    full.update(PYTHONPATH=str(ROOT / "src"), OPENBLAS_NUM_THREADS="1", **env)
    return subprocess.run([sys.executable, "-m", "wheeliso", *args], capture_output=True,
                          text=True, encoding="utf-8", errors="backslashreplace", env=full,
                          timeout=300)


def test_a_path_the_c_locale_cannot_decode_is_refused_before_the_run(tmp_path):
    # C locale without UTF-8 mode: the bytes of "d\u00e9" reach Python as surrogates,
    # which the UTF-8 records (summary.json, the manifest) cannot hold: exit 3 after the
    # whole analysis, before
    folder = tmp_path / "d\u00e9"
    folder.mkdir()
    design = folder / "design.toml"
    design.write_text(DEFAULT.read_text("utf-8"), "utf-8")
    r = _wheeliso(["analyze", str(design), "--out", str(folder / "out"), "--no-figures"],
                  LC_ALL="C", PYTHONUTF8="0")
    lines = r.stderr.splitlines()
    assert r.returncode == 2, r.stderr
    assert len(lines) == 1 and "is not text in this system's file-name encoding" in lines[0]
    assert "LC_ALL=C.UTF-8" in lines[0]
    assert sorted(p.name for p in folder.iterdir()) == ["design.toml"]


def test_a_file_the_design_names_that_the_c_locale_cannot_name_is_refused(tmp_path):
    # the design file is UTF-8, so its "h\u00e9.csv" is text; an ASCII file-name encoding
    # cannot name it ("no such file" before, which it is not)
    (tmp_path / "h\u00e9.csv").write_text("harmonic,radial_force_kg_m\n1,1e-6\n", "utf-8")
    design = tmp_path / "design.toml"
    design.write_text(DEFAULT.read_text("utf-8")
                      + '\n[disturbance]\nharmonics_csv = "h\u00e9.csv"\n', "utf-8")
    r = _wheeliso(["analyze", str(design), "--out", str(tmp_path / "out"), "--quiet"],
                  LC_ALL="C", PYTHONUTF8="0")
    lines = r.stderr.splitlines()
    assert r.returncode == 2 and len(lines) == 1, r.stderr
    assert "disturbance.harmonics_csv = 'h\\xe9.csv' cannot be named in this system's " \
           "file-name encoding (ascii" in lines[0]
    assert not (tmp_path / "out").exists()


@pytest.mark.slow  # runs with --full (the fast run stays under 2 min)
def test_an_ascii_terminal_gets_escapes_not_a_crash(tmp_path):
    # stdout that cannot encode "\u00e9": the table and the "wrote" line are printed with
    # escapes (exit 0), not an internal error after the run
    out = tmp_path / "r\u00e9sultats"
    r = _wheeliso(["analyze", str(DEFAULT), "--out", str(out), "--no-figures"],
                  LC_ALL="C", PYTHONIOENCODING="ascii")
    assert r.returncode == 0, r.stderr
    assert "r\\xe9sultats" in r.stdout
    assert (out / "summary.json").is_file()


# ---------------------------------------------------------------------------- options
@pytest.mark.parametrize(("args", "expect"), [
    (["analyze", "--speed", "\uff13\uff10\uff10\uff10"],  # full-width 3000
     "argument --speed: expected a number in ASCII decimal, got"),
    (["analyze", "--speed", "3_000"], "argument --speed: expected a number in ASCII decimal"),
    (["export", str(DEFAULT), "--mat", "m.mat", "--speed", "\u0663"],
     "argument --speed: expected a number in ASCII decimal"),
    (["study", "s.toml", "--workers", "1_0"],
     "argument --workers: expected a whole number in ASCII digits, got '1_0'"),
    (["study", "s.toml", "--workers", "\uff12"], "argument --workers: expected a whole number"),
    (["study", "s.toml", "--scheduler-timeout", "1_0"],
     "argument --scheduler-timeout: expected a number in ASCII decimal"),
])
def test_option_numbers_are_ascii(args, expect, tmp_path, capsys):
    capsys.readouterr()
    with pytest.raises(SystemExit) as e:
        main([*args, "--out", str(tmp_path / "out")] if args[0] != "export" else args)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert expect in err
    assert not (tmp_path / "out").exists()
