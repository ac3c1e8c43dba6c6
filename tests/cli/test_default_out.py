"""`wheeliso analyze` without --out writes to a folder named for the job (issue 23,
section 3): `wheeliso-out` for the built-in design, `wheeliso-out-<design file stem>`
for a design file, `-<speed>rpm` appended with --speed, so `--speed 681` no longer
replaces the quick start's folder. The README names the folders its commands write."""

from __future__ import annotations

import re
from pathlib import Path

from wheeliso.cli import main
from wheeliso.cli.analyze import default_out

ROOT = Path(__file__).resolve().parents[2]


def test_the_folder_is_named_for_the_job():
    assert default_out(None, None) == Path("wheeliso-out")
    assert default_out(None, 681.0) == Path("wheeliso-out-681rpm")
    intelligent = Path("examples/zhou_li_2012_intelligent.toml")
    assert default_out(intelligent, None) == Path("wheeliso-out-zhou_li_2012_intelligent")
    assert default_out(intelligent, 681.0) == Path(
        "wheeliso-out-zhou_li_2012_intelligent-681rpm")
    assert default_out(Path("d/my wheel;x.toml"), -2500.5) == Path(
        "wheeliso-out-my_wheel_x--2500.5rpm")  # a name in the current folder, nowhere else
    assert len(default_out(Path("x" * 300 + ".toml"), None).name) == len("wheeliso-out-") + 80


def test_a_speed_run_leaves_the_quick_starts_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["analyze", "--no-figures", "--quiet"]) == 0
    first = {p.name: p.read_bytes() for p in (tmp_path / "wheeliso-out").iterdir()}
    assert main(["analyze", "--no-figures", "--speed", "681"]) == 0
    assert capsys.readouterr().out.rstrip().splitlines()[-1].startswith(
        "wrote wheeliso-out-681rpm/: ")
    assert {p.name: p.read_bytes() for p in (tmp_path / "wheeliso-out").iterdir()} == first
    assert (tmp_path / "wheeliso-out-681rpm" / "summary.json").is_file()


def test_the_readme_names_the_folders_its_commands_write():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "The first command writes `wheeliso-out/`" in text  # the quick start's
    lines = [ln for ln in text.splitlines() if re.match(r"wheeliso analyze examples/", ln)
             and "--out" not in ln]
    assert lines, "the README shows a run without --out"
    for line in lines:
        args = line.partition("#")[0].split()
        config = Path(args[2])
        speed = float(args[args.index("--speed") + 1]) if "--speed" in args else None
        assert f"{default_out(config, speed)}/" in line, line
