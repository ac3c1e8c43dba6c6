"""The "wrote ..." line names an explicit ``--out`` (or a file) as given when it is
printable, and with every character that is not written as its escape otherwise: an
escape sequence in a folder's name never reaches the terminal (the rule of errors,
:func:`wheeliso.errors.quoted`). Source of the expected text: Python's
``unicode_escape`` codec, the escapes :func:`wheeliso.errors.excerpt` writes."""

from __future__ import annotations

from pathlib import Path

from wheeliso.cli import main

ROOT = Path(__file__).resolve().parents[2]
#: A colour change and a bell: a terminal would act on both.
ODD = "o\x1b[31mred\x07"
SHOWN = "o\\x1b[31mred\\x07"


def test_analyze_names_an_unprintable_out_folder_by_its_escapes(tmp_path, capsys):
    out = tmp_path / ODD
    assert main(["analyze", str(ROOT / "examples" / "zhou_li_2012.toml"), "--out", str(out),
                 "--no-figures"]) == 0
    printed = capsys.readouterr().out
    assert "\x1b" not in printed and "\x07" not in printed
    assert f"wrote {tmp_path}/{SHOWN}/: summary.json, summary.md" in printed
    assert (out / "summary.md").is_file()  # the folder is the one given


def test_init_config_names_an_unprintable_file_by_its_escapes(tmp_path, capsys):
    assert main(["init-config", str(tmp_path / f"{ODD}.toml")]) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path}/{SHOWN}.toml\n"
    assert (tmp_path / f"{ODD}.toml").is_file()


def test_a_printable_path_is_named_as_given(tmp_path, capsys):
    # a backslash and a quote are printable: not escaped (only what a terminal acts on is)
    assert main(["init-config", str(tmp_path / "a\\b 'c'.toml")]) == 0
    assert capsys.readouterr().out == f"wrote {tmp_path}/a\\b 'c'.toml\n"


def test_log_lines_name_an_unprintable_path_by_its_escapes(tmp_path, capsys):
    # -v logs "wrote <file>", --strict "(see <out>/summary.md)": stderr as the "wrote" line
    assert main(["init-config", str(tmp_path / f"{ODD}.toml"), "-v"]) == 0
    assert f"wheeliso: info: wrote {tmp_path}/{SHOWN}.toml\n" in capsys.readouterr().err
    out = tmp_path / ODD
    assert main(["analyze", str(ROOT / "examples" / "zhou_li_2012.toml"), "--out", str(out),
                 "--no-figures", "--quiet", "--strict"]) == 1  # the paper design fails
    err = capsys.readouterr().err
    assert "\x1b" not in err and "\x07" not in err
    assert f"(see {tmp_path}/{SHOWN}/summary.md)" in err


def test_a_traceback_in_the_log_shows_a_values_escapes():
    # -v logs an internal error's traceback: an exception message holding an escape
    # sequence (a user's value in it) reaches stderr by its escapes, line by line
    import logging

    from wheeliso.cli.terminal import _Formatter

    try:
        raise RuntimeError(f"bad value {ODD}")
    except RuntimeError:
        record = logging.LogRecord("wheeliso", logging.DEBUG, __file__, 1,
                                   "traceback of the internal error:", None,
                                   exc_info=__import__("sys").exc_info())
    text = _Formatter().format(record)
    assert "\x1b" not in text and "\x07" not in text
    assert f"RuntimeError: bad value {SHOWN}" in text
    assert text.splitlines()[1] == "Traceback (most recent call last):"
