"""``wheeliso study``: the shipped examples (shrunk to a few designs), the files it writes,
the saved design that ``wheeliso analyze`` runs as it is, one-line errors, the template."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from wheeliso.cli import main
from wheeliso.io.designfile.config import TEMPLATES, load_design, template_text
from wheeliso.study.study_file import load_study

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"


def _shrunk(tmp_path: Path, name: str, *replace: tuple[str, str]) -> Path:
    text = (EXAMPLES / name).read_text("utf-8")
    text = text.replace('design = "zhou_li_2012_platform.toml"',
                        f'design = "{EXAMPLES / "zhou_li_2012_platform.toml"}"')
    for old, new in replace:
        assert old in text
        text = text.replace(old, new)
    p = tmp_path / name
    p.write_text(text, "utf-8")
    return p


@pytest.mark.parametrize("name", ["study_tolerance.toml", "study_grid.toml"])
def test_examples_are_valid_study_files(name):
    s = load_study(EXAMPLES / name)
    assert s.design_path == EXAMPLES / "zhou_li_2012_platform.toml"


@pytest.mark.slow
def test_tolerance_example_runs_and_its_nominal_design_analyses(tmp_path, capsys):
    study = _shrunk(tmp_path, "study_tolerance.toml", ("samples = 200 ", "samples = 3 "))
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--serial", "--no-figures"]) == 0
    printed = capsys.readouterr().out
    assert "pass probability, all criteria: " in printed and "seed 2012" in printed
    for f in ("table.csv", "table.parquet", "study.md", "nominal_design.toml",
              "study_pass_probability.csv", "study_metric_distribution.csv"):
        assert (out / f).is_file(), f
    t = pd.read_parquet(out / "table.parquet")
    assert len(t) == 4 and (t.error == "").all()
    # the nominal design file is the base design: the same geometry, material and wheel
    nominal, _ = load_design(out / "nominal_design.toml")
    base, _ = load_design(EXAMPLES / "zhou_li_2012_platform.toml")
    assert nominal.platform == base.platform and nominal.wheel == base.wheel
    # the study counts the rigid-wheel models (study.criteria_apply_to), and so does the
    # design file it writes; the Table 2 two-body wheel fails in every draw, shown apart
    assert nominal.criteria.apply_to == ("rigid_wheel",) and base.criteria.apply_to == ()
    assert (t.passes_all == 1.0).all() and (t.passes_reduced_model_wheel_own_modes == 0).all()
    probs = pd.read_csv(out / "study_pass_probability.csv").set_index("criterion")
    assert probs.loc["all criteria", "passed"] == 3
    assert probs.loc["all criteria on the reduced model, wheel with its own modes",
                     "passed"] == 0
    assert probs.loc["all criteria on the FE platform, rigid wheel", "passed"] == 3
    assert main(["analyze", str(out / "nominal_design.toml"), "--out", str(tmp_path / "a"),
                 "--no-figures", "--quiet", "--strict"]) == 0  # its verdict: the study's


def test_grid_example_best_design_is_the_cheapest_passing_row(tmp_path, capsys):
    study = _shrunk(tmp_path, "study_grid.toml", ("n = 6", "n = 2"),
                    ("values = [6.0e-3, 8.0e-3, 10.0e-3, 12.0e-3, 14.0e-3]",
                     "values = [8.0e-3, 10.0e-3]"),
                    ("lower = 1.1e-3", "lower = 1.5e-3"), ("upper = 2.1e-3", "upper = 1.7e-3"))
    out = tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--serial", "--quiet"]) == 0
    t = pd.read_csv(out / "table.csv", keep_default_na=False)
    ok = t[t.passes_all == 1.0]
    row = ok.loc[ok.peak_Fx_out_N.idxmin()]
    best, _ = load_design(out / "best_design.toml")
    assert best.platform.platform.thickness == row["platform.strip_thickness_m"]
    assert best.platform.platform.width == row["platform.strip_width_m"]
    assert (out / "study.png").stat().st_size > 10_000
    assert "## Results" in (out / "study.md").read_text("utf-8")


@pytest.mark.parametrize(("args", "message"), [
    (["--workers", "0"], "--workers must be a whole number in [1, 256]"),
    (["--scheduler", "localhost"], "--scheduler must be a Dask scheduler address"),
])
def test_bad_options_exit_2_with_one_line(tmp_path, capsys, args, message):
    study = _shrunk(tmp_path, "study_grid.toml")
    assert main(["study", str(study), "--out", str(tmp_path / "o"), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
    assert not (tmp_path / "o").exists()


def test_wrong_study_file_exits_2_naming_the_key(tmp_path, capsys):
    study = _shrunk(tmp_path, "study_grid.toml", ('key = "platform.strip_width_m"',
                                                   'key = "platform.strip_widht_m"'))
    assert main(["study", str(study), "--out", str(tmp_path / "o"), "--serial"]) == 2
    err = capsys.readouterr().err.strip()
    assert "platform.strip_widht_m" in err and "platform.strip_width_m" in err
    assert "\n" not in err


def test_study_template_is_the_tolerance_example(tmp_path):
    # regenerate with: cp examples/study_tolerance.toml src/wheeliso/data/templates/study.toml
    file, example, _ = TEMPLATES["study"]
    assert example == "study_tolerance.toml"
    target = tmp_path / "study_tolerance.toml"
    assert main(["init-config", str(target), "--template", "study", "--quiet"]) == 0
    assert target.read_text() == (EXAMPLES / example).read_text() == template_text("study")
    assert main(["init-config", str(tmp_path / "zhou_li_2012_platform.toml"), "--template",
                 "platform", "--quiet"]) == 0
    assert load_study(target).kind == "tolerance"  # the template beside its base design


@pytest.mark.parametrize(("absent", "serial", "expect"), [
    ("pandas", True, "needs pandas (not installed)"),
    ("distributed", False, "needs distributed (not installed)"),
])
def test_without_the_study_extra_one_line_names_it(tmp_path, capsys, monkeypatch, absent,
                                                   serial, expect):
    # A plain `pip install wheeliso` has no pandas/pyarrow/dask: the study command says
    # which extra to install before it writes anything (not an internal error); a serial
    # run needs no Dask, so a missing distributed is not refused with --serial.
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == absent else real(name, *a))
    out = tmp_path / "out"
    args = ["study", str(EXAMPLES / "study_grid.toml"), "--out", str(out)]
    assert main(args + (["--serial"] if serial else [])) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and expect in err[0] and "wheeliso[study]" in err[0]
    assert not out.exists()
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "distributed" else real(name, *a))
    from wheeliso.cli.commands import _check_study_extra

    _check_study_extra(serial=True)  # serial: Dask not needed, nothing raised
