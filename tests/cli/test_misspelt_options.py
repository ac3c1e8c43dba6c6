"""A misspelt option is refused (exit 2, before anything runs) with the command's own
usage and the nearest option it takes: ``--output`` -> ``--out``, as a user typed it."""

from __future__ import annotations

import pytest

from wheeliso.cli import main


@pytest.mark.parametrize(("argv", "last"), [
    (["analyze", "--output", "x"],
     "wheeliso analyze: error: unrecognized argument: --output (--output: did you mean "
     "--out?)"),
    (["export", "d.toml", "--mtl", "m.mat"],
     "wheeliso export: error: unrecognized arguments: --mtl m.mat (--mtl: did you mean "
     "--mat?)"),
    # nothing near enough: no guess
    (["analyze", "--frobnicate"], "wheeliso analyze: error: unrecognized argument: "
     "--frobnicate"),
])
def test_misspelt_option_names_the_nearest_one(argv, last, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith(f"usage: wheeliso {argv[0]} ")
    assert err[-1] == last
    assert list(tmp_path.iterdir()) == []  # nothing written
